# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Scores of docs/SCENARIOS.md, computed from time series of one axis (pure numpy).

The same function scores the offline simulator's log, the bench's live data and a
recording, so the three can be compared number for number. Scores use the plant's true
angle, not the measurement.

A *segment* runs from one schedule time to the next (or the end). It is a ``step`` when the
target moves by more than the tolerance, else a ``hold``. What cannot be judged fails, with
its reason: a segment with no samples, a score that is not a number, a run with no segment
(:func:`verdict`).
"""
from dataclasses import asdict, dataclass
import math

import numpy as np


@dataclass
class SegmentScore:
    axis: str
    kind: str                         # "step" or "hold"
    t_start_s: float
    t_end_s: float
    target_deg: float
    step_deg: float
    settling_time_s: float            # NaN: not settled by the end of the segment
    overshoot_deg: float
    steady_state_error_deg: float     # max |target - angle| from t_start + settle_limit to
    steady_state_rms_deg: float       # the end (NaN: the segment is shorter than that)
    hold_error_deg: float             # max |error| over the hold window (NaN: no window)
    recovery_time_s: float            # after the last disturbance event in the segment
    relay_switches: int
    switches_per_s_settled: float
    effort_u_s: float                 # integral of |u| dt
    effort_torque_nms: float          # integral of |torque| dt
    estimation_error_rms_deg_s2: float  # RMS(z3 - true a_d) in the steady-state window
    passed: bool
    reason: str = ""                  # why it failed ("" when it passed)

    def as_dict(self):
        return json_safe(asdict(self))


def json_safe(x):
    """``x`` (dicts, lists and numbers) with every non-finite float as None, so that it
    prints as valid JSON (scores, switching rows, summaries)."""
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return None if isinstance(x, float) and not math.isfinite(x) else x


def _last_entry(t, inside, t0):
    """Time from ``t0`` to the last entry into the band; NaN if outside at the end."""
    if len(inside) == 0 or not inside[-1]:
        return math.nan
    out = np.flatnonzero(~inside)
    if len(out) == 0:
        return 0.0
    return float(t[out[-1] + 1] - t0) if out[-1] + 1 < len(t) else math.nan


def _failures(scoring, settle, over, ss, hold):
    """What a segment's scores fail, in words: each acceptance item the segment misses or
    that could not be measured (a NaN is a failure, not a pass)."""
    tol = scoring.tolerance_deg
    why = []
    if not math.isfinite(settle):
        why.append("not settled by the end of the segment")
    elif settle >= scoring.settle_limit_s:
        why.append(f"settling {settle:.3f} s >= {scoring.settle_limit_s:g} s")
    if not math.isfinite(over):
        why.append("overshoot not a number")
    elif over > scoring.overshoot_limit_deg:
        why.append(f"overshoot {over:.4f} deg > {scoring.overshoot_limit_deg:g}")
    if not math.isfinite(ss):
        why.append(f"steady-state error not measured (segment shorter than the "
                   f"{scoring.settle_limit_s:g} s settle limit)")
    elif ss > tol:
        why.append(f"steady-state error {ss:.4f} deg > {tol:g}")
    if math.isfinite(hold) and hold > tol:
        why.append(f"hold error {hold:.4f} deg > {tol:g}")
    return why


def verdict(scores):
    """``(passed, reasons)`` of a whole run: it passes only if it has segments and every
    one passed; ``reasons`` lists each failure (a run with nothing scored is a FAIL)."""
    scores = list(scores)
    if not scores:
        return False, ["no segment was scored"]
    why = [f"{s.axis} {s.kind} at {s.t_start_s:g} s: {s.reason or 'failed'}"
           for s in scores if not s.passed]
    return not why, why


def score_axis(axis, t, angle_deg, target_times_s, targets_deg, initial_target_deg, scoring,
               relay=None, u=None, torque_nm=None, z3=None, dist_true=None, t_end_s=None):
    """Score one axis. ``t`` [s] and the series are equal-length arrays; the schedule is
    ``targets_deg[k]`` from ``target_times_s[k]``. Returns a list of :class:`SegmentScore`."""
    t = np.asarray(t, dtype=float)
    angle = np.asarray(angle_deg, dtype=float)
    tol = scoring.tolerance_deg
    t_end = float(t[-1]) if t_end_s is None else float(t_end_s)
    bounds = list(target_times_s) + [t_end]
    out = []
    prev_target = initial_target_deg
    dt = np.diff(t, append=t[-1]) if len(t) > 1 else np.zeros_like(t)
    for k, t0 in enumerate(target_times_s):
        t1 = bounds[k + 1]
        m = (t >= t0) & (t < t1) if k + 1 < len(target_times_s) else (t >= t0) & (t <= t1)
        target = float(targets_deg[k])
        step = target - prev_target
        prev_target = target
        ts, ang = t[m], angle[m]
        kind = "step" if abs(step) > tol else "hold"
        if len(ts) == 0 or not np.isfinite(ang).all():
            nan = math.nan
            why = ("no samples in the segment" if len(ts) == 0 else
                   f"{int(np.sum(~np.isfinite(ang)))} angle samples are not numbers")
            out.append(SegmentScore(axis, kind, float(t0), float(t1), target, float(step), nan,
                                    nan, nan, nan, nan, nan, 0, nan, nan, nan, nan, False, why))
            continue
        err = target - ang
        inside = np.abs(err) <= tol
        settle = _last_entry(ts, inside, t0)
        if kind == "step":
            over = float(max(0.0, np.max(np.sign(step) * (ang - target))))
        else:
            over = 0.0
        # steady state: from settle_limit after the step to the next step (docs/SCENARIOS.md).
        # Measured from the last entry into the band instead, it could never exceed the
        # band and would prove nothing.
        sm = ts >= t0 + scoring.settle_limit_s
        if sm.any():
            ss = float(np.max(np.abs(err[sm])))
            ss_rms = float(np.sqrt(np.mean(err[sm] ** 2)))
        else:
            ss = ss_rms = math.nan
        hold = math.nan
        if len(scoring.hold_window_s) == 2:
            hm = (ts >= scoring.hold_window_s[0]) & (ts <= scoring.hold_window_s[1])
            if hm.any():
                hold = float(np.max(np.abs(err[hm])))
        rec = math.nan
        ev = [e for e in scoring.recovery_events_s if t0 <= e < t1]
        if ev:
            em = ts >= ev[-1]
            rec = _last_entry(ts[em], inside[em], ev[-1])
        sw, sw_rate = 0, math.nan
        if relay is not None:
            r = np.asarray(relay)[m]
            changes = np.flatnonzero(np.diff(r) != 0)
            sw = int(len(changes))
            if sm.any():
                span = float(ts[sm][-1] - ts[sm][0])
                n_set = int(np.sum(np.diff(r[sm]) != 0))
                sw_rate = n_set / span if span > 0 else 0.0
        eff_u = float(np.sum(np.abs(np.asarray(u)[m]) * dt[m])) if u is not None else math.nan
        eff_t = (float(np.sum(np.abs(np.asarray(torque_nm)[m]) * dt[m]))
                 if torque_nm is not None else math.nan)
        est = math.nan
        if z3 is not None and dist_true is not None and sm.any():
            d = np.asarray(z3)[m][sm] - np.asarray(dist_true)[m][sm]
            est = float(np.sqrt(np.mean(d ** 2)))
        why = _failures(scoring, settle, over, ss, hold)
        out.append(SegmentScore(axis, kind, float(t0), float(t1), target, float(step), settle,
                                over, ss, ss_rms, hold, rec, sw, sw_rate, eff_u, eff_t, est,
                                not why, "; ".join(why)))
    return out


def format_table(scores, title=None):
    """A fixed-width text table of segment scores, one line per segment."""
    def f(x, nd=4):
        return "-" if x is None or (isinstance(x, float)
                                    and not math.isfinite(x)) else f"{x:.{nd}f}"
    lines = []
    if title:
        lines.append(title)
    hdr = (f"{'axis':<4} {'kind':<4} {'t0_s':>6} {'target':>8} {'settle_s':>8} {'over_deg':>9} "
           f"{'ss_max':>8} {'ss_rms':>8} {'hold':>8} {'recov_s':>7} {'switch':>6} "
           f"{'sw/s':>7} {'|u|dt':>7} {'est_rms':>8} result")
    lines.append(hdr)
    lines.append("-" * len(hdr))
    for s in scores:
        lines.append(
            f"{s.axis:<4} {s.kind:<4} {s.t_start_s:6.2f} {s.target_deg:8.3f} "
            f"{f(s.settling_time_s, 3):>8} {f(s.overshoot_deg):>9} "
            f"{f(s.steady_state_error_deg):>8} {f(s.steady_state_rms_deg):>8} "
            f"{f(s.hold_error_deg):>8} {f(s.recovery_time_s, 3):>7} {s.relay_switches:>6d} "
            f"{f(s.switches_per_s_settled, 1):>7} {f(s.effort_u_s, 2):>7} "
            f"{f(s.estimation_error_rms_deg_s2):>8} "
            f"{'PASS' if s.passed else 'FAIL: ' + (s.reason or 'failed')}")
    if not scores:
        lines.append("(no segment was scored: FAIL)")
    return "\n".join(lines)


def switching_floor_per_s(band_deg: float, a_c_deg_s2: float, a_d_deg_s2: float) -> float:
    """Transitions per second of the ideal one-sided limit cycle that holds a band of
    total width ``band_deg`` against a constant disturbance ``a_d`` with authority ``a_c``
    (docs/CHATTER.md "The floor"): one pulse per period ``T = sqrt(8 W a_c / (a_d (a_c -
    a_d)))``, two transitions per pulse. 0 without a disturbance; NaN when ``a_d >= a_c``
    (no relay can hold it)."""
    a_d = abs(a_d_deg_s2)
    if a_d == 0.0:
        return 0.0
    if a_d >= a_c_deg_s2:
        return math.nan
    return 2.0 / math.sqrt(8.0 * band_deg * a_c_deg_s2 / (a_d * (a_c_deg_s2 - a_d)))


PULSE_BINS_MS = (0.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, math.inf)


def pulses(t, relay):
    """The relay's pulses in a series: ``[(start_s, width_s, sign)]``, a pulse being a run
    of one non-zero output (a pulse cut by the end of the series ends there)."""
    t = np.asarray(t, dtype=float)
    r = np.sign(np.asarray(relay, dtype=float))
    out = []
    k, n = 0, len(r)
    while k < n:
        if r[k] == 0:
            k += 1
            continue
        j = k
        while j + 1 < n and r[j + 1] == r[k]:
            j += 1
        end = t[j + 1] if j + 1 < n else t[j]
        out.append((float(t[k]), float(end - t[k]), int(r[k])))
        k = j + 1
    return out


def switching(phase, axis, t, relay, dist_deg_s2, target_times_s):
    """Per segment of one axis, the relay's switching once settled (from ``t0 +
    settle_limit`` to the segment's end): transitions/s, the floor of an ideal limit
    cycle for the segment's disturbance there (mean ``|a_d|``, :func:`switching_floor_per_s`
    on the tolerance band), their ratio, the pulse count and a histogram of pulse widths
    over :data:`PULSE_BINS_MS`. A list of dicts."""
    t = np.asarray(t, dtype=float)
    relay = np.asarray(relay, dtype=float)
    dist = np.asarray(dist_deg_s2, dtype=float)
    a_c = phase.controller.core.a_c_deg_s2
    band = 2.0 * phase.scoring.tolerance_deg
    bounds = list(target_times_s) + [phase.schedule.duration_s]
    rows = []
    for k, t0 in enumerate(target_times_s):
        m = (t >= t0 + phase.scoring.settle_limit_s) & (t <= bounds[k + 1])
        if m.sum() < 2:
            continue
        ts, r = t[m], relay[m]
        span = float(ts[-1] - ts[0])
        n_tr = int(np.sum(np.diff(np.sign(r)) != 0))
        rate = n_tr / span if span > 0 else 0.0
        d = dist[m]
        a_d = float(np.mean(np.abs(d[np.isfinite(d)]))) if np.isfinite(d).any() else math.nan
        floor = switching_floor_per_s(band, a_c, a_d) if math.isfinite(a_d) else math.nan
        ps = pulses(ts, r)
        widths_ms = [1000.0 * w for _, w, _ in ps]
        hist = np.histogram(widths_ms, bins=PULSE_BINS_MS)[0] if ps else \
            np.zeros(len(PULSE_BINS_MS) - 1, dtype=int)
        rows.append({"axis": axis, "t_start_s": float(t0), "window_s": span,
                     "transitions_per_s": rate, "disturbance_deg_s2": a_d,
                     "floor_per_s": floor,
                     "over_floor": rate / floor if floor and math.isfinite(floor) else math.nan,
                     "pulses": len(ps), "pulse_width_hist": [int(x) for x in hist]})
    return rows


def switching_table(rows) -> list:
    """Markdown lines of :func:`switching` rows: transitions/s once settled, the floor, the
    ratio, the pulse count and the pulse-width histogram (``report`` and ``simulate``)."""
    bins = [f"{lo:g}-{hi:g}" if hi != float("inf") else f">{lo:g}"
            for lo, hi in zip(PULSE_BINS_MS[:-1], PULSE_BINS_MS[1:])]
    md = ["| axis | from [s] | transitions/s | mean abs disturbance [deg/s^2] | floor [/s] "
          "| over the floor | pulses | pulse widths [ms]: " + ", ".join(bins) + " |",
          "|---|---|---|---|---|---|---|---|"]
    return md + [f"| {r['axis']} | {r['t_start_s']:g} | {r['transitions_per_s']:.1f} | "
                 f"{r['disturbance_deg_s2']:.3f} | {r['floor_per_s']:.2f} | "
                 f"{r['over_floor']:.1f} | {r['pulses']} | "
                 f"{' / '.join(str(x) for x in r['pulse_width_hist'])} |" for r in rows]
