# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The live graph's timing, as the offline simulator can replay it (pure numpy, no ROS).

Offline, every control period is exactly ``1/rate_hz``. Live, two free-running timers fire
late now and then, the machine stalls both at once, and samples and commands take time to
cross DDS. A :class:`Timeline` holds one run's worth of that: ``tick_s`` (the controller's
timer), ``plant_s`` (the plant's), ``feedback_transport_s`` and ``command_transport_s``
(DDS, each way), ``lead_s`` (how long the loop ran ahead of the schedule's start).

A timeline comes from a recording (:func:`timeline_from_wire`) or is drawn from a
:class:`TimingModel`: parametric, or empirical (:func:`model_from_wires`: the recordings'
lateness and transport samples resampled, with the stalls longer than :data:`STALL_S` drawn
apart at the rate they occurred). Timers are modelled as rclpy's: a tick is on a grid of
the period, late by some amount, and a tick later than a whole period skips its slots."""
from dataclasses import asdict, dataclass
import json
import math
import pathlib

import numpy as np

from adrc_attitude.core.errors import ParameterError, require
from adrc_attitude.sim.wire import schedule_t0


@dataclass(frozen=True)
class Timeline:
    tick_s: np.ndarray
    plant_s: np.ndarray
    feedback_transport_s: np.ndarray
    command_transport_s: np.ndarray
    lead_s: float = 0.0      # the loop ran this long before schedule time 0 (live: the
    #                          plant's clock starts at the first command, the schedule once
    #                          every node subscribes), holding the initial attitude


@dataclass(frozen=True)
class TimingModel:
    """How late the timers fire and how long messages take. Empirical samples, where
    given, replace the parametric draw of the same quantity."""

    late_share: float = 0.0             # share of ticks (each timer) that come late
    late_max_periods: float = 3.0       # a late tick is late by U(0, this) periods
    jitter_s: float = 5e-5              # an on-time tick is late by U(0, this)
    stalls_per_s: float = 0.0           # whole-machine stalls (both timers at once)
    stall_s: float = 0.025              # their length
    feedback_transport_s: tuple = (1e-4, 5e-4)   # U(lo, hi)
    command_transport_s: tuple = (1e-4, 5e-4)
    lead_s: tuple = (0.0, 0.0)          # U(lo, hi): the loop runs this long ahead of the
    #                                     schedule (live: 0.4-1.5 s of DDS discovery)
    controller_lateness_s: tuple = ()   # empirical samples (from recordings)
    plant_lateness_s: tuple = ()
    feedback_transport_samples_s: tuple = ()
    command_transport_samples_s: tuple = ()
    lead_samples_s: tuple = ()
    # stalls (a tick later than STALL_S) of each timer, drawn as a Poisson process at the
    # rate the recordings had them, each as long as one of the recorded ones
    stall_rate_per_s: float = 0.0
    stall_samples_s: tuple = ()
    plant_stall_rate_per_s: float = 0.0
    plant_stall_samples_s: tuple = ()
    source: str = "parametric"

    def __post_init__(self):
        require(0.0 <= self.late_share <= 1.0, "late_share", "must be in [0, 1]",
                self.late_share)
        for name in ("late_max_periods", "jitter_s", "stalls_per_s", "stall_s",
                     "stall_rate_per_s", "plant_stall_rate_per_s"):
            v = getattr(self, name)
            require(isinstance(v, (int, float)) and math.isfinite(v) and v >= 0, name,
                    "must be a finite number >= 0", v)
        for name in ("feedback_transport_s", "command_transport_s", "lead_s"):
            v = tuple(getattr(self, name))
            require(len(v) == 2 and all(math.isfinite(x) and x >= 0 for x in v)
                    and v[0] <= v[1], name, "must be [lo, hi] with 0 <= lo <= hi", v)
        for name in ("controller_lateness_s", "plant_lateness_s",
                     "feedback_transport_samples_s", "command_transport_samples_s",
                     "lead_samples_s", "stall_samples_s", "plant_stall_samples_s"):
            v = getattr(self, name)
            require(all(math.isfinite(x) and x >= 0 for x in v), name,
                    "samples must be finite and >= 0", "...")
        for rate, samples in (("stall_rate_per_s", "stall_samples_s"),
                              ("plant_stall_rate_per_s", "plant_stall_samples_s")):
            require(not getattr(self, rate) or getattr(self, samples), rate,
                    f"needs {samples} to draw the stalls' lengths from", getattr(self, rate))

    def to_json(self, path):
        d = asdict(self)
        pathlib.Path(path).write_text(json.dumps(d, indent=1) + "\n")

    @classmethod
    def from_json(cls, path):
        try:
            d = json.loads(pathlib.Path(path).read_text())
        except (OSError, ValueError) as exc:
            raise ParameterError("timing", f"cannot read timing file {path}: {exc}") from None
        if not isinstance(d, dict):
            raise ParameterError("timing", f"{path}: not a timing model (a JSON object)")
        known = {f for f in cls.__dataclass_fields__}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ParameterError("timing", f"{path}: unknown fields {unknown}")
        try:
            return cls(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in d.items()})
        except TypeError as exc:
            raise ParameterError("timing", f"{path}: {exc}") from None

    def summary(self):
        def q(a, f):
            return float(np.quantile(a, f)) if len(a) else math.nan
        out = {"source": self.source}
        for name in ("controller_lateness_s", "plant_lateness_s",
                     "feedback_transport_samples_s", "command_transport_samples_s",
                     "lead_samples_s"):
            a = np.asarray(getattr(self, name))
            if len(a):
                out[name] = {"n": len(a), "p50": q(a, 0.5), "p99": q(a, 0.99),
                             "max": float(a.max())}
        for who, rate, samples in (("controller", self.stall_rate_per_s, self.stall_samples_s),
                                   ("plant", self.plant_stall_rate_per_s,
                                    self.plant_stall_samples_s)):
            if rate:
                out[f"{who}_stalls"] = {"per_s": rate, "n": len(samples),
                                        "max_ms": 1e3 * max(samples)}
        return out


def _grid_ticks(period, duration, late, rng_stalls=()):
    """Tick times of a timer on a ``period`` grid, each slot late by ``late[k]``; a tick
    late past the next slot skips the slots it overran (rcl's timer). A stall ``(a, b)``
    holds every tick due in it to ``b``."""
    out = []
    k = 0
    n = int(duration / period) + 1
    stalls = sorted(rng_stalls)
    si = 0
    while k < n:
        t = k * period + late[k]
        while si < len(stalls) and stalls[si][1] <= t:
            si += 1
        if si < len(stalls) and stalls[si][0] <= t < stalls[si][1]:
            t = stalls[si][1]
        out.append(t)
        k = max(k + 1, int(t / period) + 1)
    return np.asarray(out)


def _stalls(rng, duration_s, per_s, lengths):
    """``[(start, end)]``: a Poisson process of ``per_s`` stalls a second over
    ``duration_s``, each as long as one of ``lengths`` drawn at random."""
    out = []
    if per_s <= 0 or not len(lengths):
        return out
    lengths = np.asarray(lengths, dtype=float)
    t = rng.exponential(1.0 / per_s)
    while t < duration_s:
        d = float(lengths[0] if len(lengths) == 1 else rng.choice(lengths))
        out.append((t, t + d))
        t += d + rng.exponential(1.0 / per_s)
    return out


def stall_count(tick_s, dt_s, over_s=None):
    """How many ticks of a timer came more than ``over_s`` (default :data:`STALL_S`) after
    their slot: the stalls a timeline holds."""
    late = _lateness(tick_s, dt_s)
    return int(np.sum(late > (STALL_S if over_s is None else over_s)))


def draw_timeline(model: TimingModel, duration_s, dt_s, sensor_dt_s, seed=0):
    """A timeline of ``duration_s`` (after its lead) drawn from ``model`` (deterministic
    for ``seed``)."""
    rng = np.random.default_rng(seed)
    lead = float(rng.choice(np.asarray(model.lead_samples_s)) if model.lead_samples_s
                 else rng.uniform(*model.lead_s))
    duration_s = duration_s + lead

    def lateness(samples, n):
        if len(samples):
            return rng.choice(np.asarray(samples), n)
        late = rng.uniform(0.0, model.jitter_s, n)
        m = rng.random(n) < model.late_share
        late[m] = rng.uniform(0.0, model.late_max_periods * dt_s, int(m.sum()))
        return late

    stalls = _stalls(rng, duration_s, model.stalls_per_s, (model.stall_s,))
    # the recorded stalls of each timer, drawn apart (after the shared ones: a model
    # without them draws what it drew before)
    own_c = _stalls(rng, duration_s, model.stall_rate_per_s, model.stall_samples_s)
    own_p = _stalls(rng, duration_s, model.plant_stall_rate_per_s, model.plant_stall_samples_s)
    nc = int(duration_s / dt_s) + 2
    npl = int(duration_s / sensor_dt_s) + 2
    ticks = _grid_ticks(dt_s, duration_s, lateness(model.controller_lateness_s, nc),
                        stalls + own_c)
    phase = rng.uniform(0.0, sensor_dt_s)           # the plant's timer on its own grid
    plant = phase + _grid_ticks(sensor_dt_s, duration_s,
                                lateness(model.plant_lateness_s or
                                         model.controller_lateness_s, npl),
                                [(a - phase, b - phase) for a, b in stalls + own_p])

    def transport(samples, rng_lohi, n):
        if len(samples):
            return rng.choice(np.asarray(samples), n)
        return rng.uniform(rng_lohi[0], rng_lohi[1], n)

    return Timeline(ticks, plant,
                    transport(model.feedback_transport_samples_s, model.feedback_transport_s,
                              len(plant)),
                    transport(model.command_transport_samples_s, model.command_transport_s,
                              len(ticks)), lead_s=lead)


def _lateness(times, period):
    """Lateness of each tick of a timer on a ``period`` grid (rcl: late ticks skip slots).
    The grid's phase is where most ticks sit (the circular mean of their phases); a tick is
    given the slot at or before it, up to a quarter period early counting as on time, and a
    tick that skipped slots was late for the first slot it skipped."""
    t = np.sort(np.asarray(times, dtype=float))
    if len(t) < 3:
        return np.zeros(0)
    ph = 2 * np.pi * ((t - t[0]) % period) / period
    centre = math.atan2(float(np.mean(np.sin(ph))), float(np.mean(np.cos(ph))))
    x = (t - t[0]) / period - centre / (2 * np.pi)
    slot = np.floor(x + 0.25)
    prev = np.concatenate(([slot[0] - 1], slot[:-1]))
    late = x - slot + np.maximum(0.0, slot - prev - 1)
    return np.clip(late, 0.0, None) * period


def _series(phase, wire):
    """Controller tick times, plant publish times, per-sample feedback transport, per-tick
    command transport, on the schedule's time base, from a recording."""
    if not wire.setpoints or not wire.state or wire.state_layout is None:
        raise ParameterError("timing", "the recording has no setpoints or controller/state: "
                             "no schedule to align the timing to")
    if len(wire.feedback) < 10:
        raise ParameterError("timing", "the recording has no turntable/joint_states "
                             "(recorded before feedback was kept?)")
    t0 = schedule_t0(phase, wire)
    axes, fields = wire.state_layout
    i_stamp = fields.index("stamp_s")
    ticks = np.sort(np.array([r[i_stamp] for r in wire.state
                              if len(r) == len(axes) * len(fields)])) - t0
    fb = np.array(wire.feedback)
    fb = fb[np.argsort(fb[:, 0])]
    plant = fb[:, 0] - t0
    fb_tr = np.clip(fb[:, 1] - fb[:, 0], 0.0, None)
    cmd = np.sort(np.array(wire.commands)) - t0
    return ticks, plant, fb_tr, command_transport(ticks, cmd)


def command_transport(ticks, arrivals):
    """Per tick, the transport of its command: the arrival at the recorder (same host)
    less the tick's time. A tick's state row is stamped after its commands are published,
    so a command reaches the recorder shortly before or shortly after its own stamp: it is
    matched to the nearest stamp (to the one before it, a command that came first was
    taken for the previous tick's, a whole period late), and one that came first counts 0.
    Ticks with no command matched take the median. A delay over half a period is not
    told apart from the next tick's command; the recorder's own lateness counts in it."""
    ticks = np.asarray(ticks, dtype=float)
    arrivals = np.asarray(arrivals, dtype=float)
    if not len(arrivals) or len(ticks) < 2:
        return np.full(len(ticks), 3e-4)
    j = np.clip(np.searchsorted(ticks, arrivals), 1, len(ticks) - 1)
    k = np.where(arrivals - ticks[j - 1] <= ticks[j] - arrivals, j - 1, j)
    tr = np.clip(arrivals - ticks[k], 0.0, 0.05)
    out = np.full(len(ticks), float(np.median(tr)))
    out[k] = tr
    return out


def timeline_from_wire(phase, wire):
    """The recorded run's own timing (the run replayed as it happened), from the plant's
    start to the end of the schedule. The plant's clock (``sim_time_s`` in its
    diagnostics) tells when it started; a recording without it starts at the first
    command the recorder has."""
    ticks, plant, fb_tr, cmd_tr = _series(phase, wire)
    t0 = schedule_t0(phase, wire)
    if wire.plant_clock:
        start = float(np.median([(t - t0) - sim for t, sim in wire.plant_clock]))
    else:
        start = min(wire.commands) - t0 if wire.commands else 0.0
    start = min(0.0, start)
    end = phase.schedule.duration_s + 0.1
    keep_t = (ticks >= start) & (ticks <= end)
    keep_p = (plant >= start) & (plant <= end)
    if (ticks[keep_t] >= 0).sum() < 10 or (plant[keep_p] >= 0).sum() < 10:
        raise ParameterError("timing", "the recording does not cover the schedule")
    return Timeline(ticks[keep_t] - start, plant[keep_p] - start, fb_tr[keep_p],
                    cmd_tr[keep_t], lead_s=-start)


def _schedule_only(tl):
    """The part of a timeline within the schedule (start-up left out)."""
    kt, kp = tl.tick_s >= tl.lead_s, tl.plant_s >= tl.lead_s
    return Timeline(tl.tick_s[kt] - tl.lead_s, tl.plant_s[kp] - tl.lead_s,
                    tl.feedback_transport_s[kp], tl.command_transport_s[kt])


MODEL_QUANTILES = 2000    # an empirical distribution is kept as this many quantiles
STALL_S = 0.030           # a tick later than this is a stall, kept apart (not a quantile)


def _quantiles(a):
    """``MODEL_QUANTILES`` mid-point quantiles of ``a`` (all of it, if shorter): drawing
    uniformly from them draws from ``a``'s distribution, tails included to 1/2000."""
    a = np.sort(np.asarray(a, dtype=float))
    if len(a) > MODEL_QUANTILES:
        a = np.quantile(a, (np.arange(MODEL_QUANTILES) + 0.5) / MODEL_QUANTILES)
    return tuple(round(float(x), 7) for x in a)


def model_from_wires(phase_wires, source="recordings"):
    """An empirical :class:`TimingModel` from ``[(phase, wire), ...]``: the lateness of both
    timers and the transport times over the schedules (start-up left out), pooled."""
    cl, pl, fb, cm, leads = [], [], [], [], []
    span = 0.0
    for phase, wire in phase_wires:
        full = timeline_from_wire(phase, wire)
        leads.append(full.lead_s)
        tl = _schedule_only(full)
        span += phase.schedule.duration_s
        cl.append(_lateness(tl.tick_s, phase.controller.core.dt_s))
        pl.append(_lateness(tl.plant_s, 1.0 / phase.plant.sensor_rate_hz))
        fb.append(tl.feedback_transport_s)
        cm.append(tl.command_transport_s)

    def r(a):
        return _quantiles(np.concatenate(a))

    def split(a):
        """The lateness without its stalls (as quantiles), and the stalls (all of them)."""
        a = np.concatenate(a)
        st = a[a > STALL_S]
        return (_quantiles(a[a <= STALL_S]), len(st) / span if span else 0.0,
                tuple(round(float(x), 5) for x in np.sort(st)))
    c_q, c_rate, c_st = split(cl)
    p_q, p_rate, p_st = split(pl)
    return TimingModel(controller_lateness_s=c_q, plant_lateness_s=p_q,
                       feedback_transport_samples_s=r(fb), command_transport_samples_s=r(cm),
                       lead_samples_s=tuple(round(float(x), 4) for x in leads),
                       stall_rate_per_s=round(c_rate, 6), stall_samples_s=c_st,
                       plant_stall_rate_per_s=round(p_rate, 6), plant_stall_samples_s=p_st,
                       source=source)


def lateness_stats(late, period):
    """Share of late ticks (> half a period), periods skipped, the largest lateness."""
    late = np.asarray(late)
    if not len(late):
        return {}
    return {"ticks": int(len(late)), "late_share": float(np.mean(late > 0.5 * period)),
            "late_p99_ms": float(np.quantile(late, 0.99) * 1e3),
            "late_max_ms": float(late.max() * 1e3),
            "skipped_slots": int(np.sum(np.floor(late / period)))}
