# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The robustness campaign's design, run on the batch simulators: the factors and their
levels, the joint ranges, a run's plant and timeline, and one run's summary. The tool
that runs it and writes ROBUSTNESS.md: :mod:`adrc_attitude.tools.robustness`; ``tune``
scores candidates on the same runs (:mod:`adrc_attitude.sim.tuning`)."""
from dataclasses import dataclass, replace
import math

import numpy as np

from adrc_attitude.sim.batch_sim import run_batch, score_batch
from adrc_attitude.sim.timed_batch import run_batch_timed
from adrc_attitude.sim.scoring import verdict
from adrc_attitude.sim.simulation import with_controller
from sim_plant import AXES

COMPARATORS = ("enhanced", "literal", "relay", "relay_rate", "ladrc", "pid")

# factor: (label, levels of the sweep, unit)
SWEEPS = {
    "inertia": ("true inertia / model inertia", (0.7, 0.85, 1.0, 1.15, 1.3), "x"),
    "authority": ("delivered / commanded torque", (0.7, 0.85, 1.0, 1.15, 1.3), "x"),
    "noise": ("sensor noise / phase noise", (1.0, 2.0, 5.0, 10.0), "x"),
    "quantisation": ("encoder resolution", (0.0001, 0.001, 0.002, 0.005), "deg"),
    "delay": ("feedback delay", (0.0, 0.002, 0.004, 0.006, 0.008, 0.010), "s"),
    "saturation": ("torque limit / (I a_c)", (1.0, 0.9, 0.8, 0.7, 0.6), "x"),
    "disturbance": ("constant disturbance / a_c", (0.05, 0.25, 0.5, 0.75, 1.0, 1.25), "x"),
    "coupled": ("rigid-body coupling (0: decoupled, 1: Euler)", (0.0, 1.0), ""),
    "late": ("share of late timer ticks, each up to 3.5 periods late",
             (0.0, 0.02, 0.05, 0.10, 0.15), ""),
}
# joint Monte Carlo, every factor drawn uniformly at once (the coupled plant is a sweep
# level of its own): "wide" spans the widest ranges studied, "mild" what a calibrated bench sees
JOINT = {"inertia": (0.7, 1.3), "authority": (0.7, 1.3), "noise": (1.0, 10.0),
         "quantisation": (0.0001, 0.002), "delay": (0.0, 0.010), "saturation": (0.7, 1.0),
         "disturbance": (0.0, 0.5), "late": (0.0, 0.15)}
JOINT_MILD = {"inertia": (0.9, 1.1), "authority": (0.9, 1.1), "noise": (1.0, 2.0),
              "quantisation": (0.0001, 0.001), "delay": (0.0, 0.004), "saturation": (0.9, 1.0),
              "disturbance": (0.0, 0.1), "late": (0.0, 0.02)}
JOINTS = {"joint": JOINT, "joint_mild": JOINT_MILD}
NOMINAL = {"inertia": 1.0, "authority": 1.0, "noise": 1.0, "quantisation": None,
           "delay": 0.0, "saturation": 1.0, "disturbance": None, "coupled": 0.0, "late": 0.0}


@dataclass
class Run:
    id: str
    phase: str
    controller: str
    design: str          # "sweep:<factor>" or "joint"
    factors: dict
    seed: int


def plant_for(phase, factors: dict, seed: int):
    """The phase's plant with the run's factors applied (unset factors stay nominal)."""
    p = phase.plant
    f = {**NOMINAL, **factors}
    a_c = phase.controller.core.a_c_deg_s2
    kw = dict(seed=seed,
              inertia_kgm2=tuple(i * f["inertia"] for i in p.inertia_kgm2),
              torque_gain=p.torque_gain * f["authority"],
              sensor_noise_deg=p.sensor_noise_deg * f["noise"],
              sensor_delay_s=float(f["delay"]),
              torque_limit_nm=tuple(x * f["saturation"] for x in p.torque_limit_nm),
              relay_torque_nm=tuple(x * f["saturation"] for x in p.relay_torque_nm))
    if f["quantisation"] is not None:
        kw["sensor_quantisation_deg"] = float(f["quantisation"])
    if f["disturbance"] is not None:     # replaces the phase's bias; the sign follows the seed
        kw["bias_deg_s2"] = (1.0 if seed % 2 == 0 else -1.0) * f["disturbance"] * a_c
    cfg = replace(p, **kw)
    if f["coupled"]:
        cfg = _coupled(cfg)
    return cfg


def timeline_for(phase, factors: dict, seed: int, timing=None):
    """The run's live timeline, drawn with its seed: from ``timing`` (a
    :class:`adrc_attitude.sim.timing.TimingModel`) where given, else from the design's
    ``late`` factor (that share of both timers' ticks late by up to 3.5 periods, messages
    0.1-0.5 ms in flight); None (ideal periods) where neither asks for one."""
    from adrc_attitude.sim.timing import TimingModel, draw_timeline
    if timing is None:
        late = {**NOMINAL, **factors}["late"]
        if not late:
            return None
        timing = TimingModel(late_share=float(late), late_max_periods=3.5)
    dt = phase.controller.core.dt_s
    return draw_timeline(timing, phase.schedule.duration_s, dt, 1.0 / phase.plant.sensor_rate_hz,
                         seed)


def score_runs(phase, plants, controllers, timelines, record=False, progress=None):
    """The segment scores of every run ``i`` (``plants[i]``, ``controllers[i]``): at ideal
    periods in :func:`run_batch` where ``timelines[i]`` is None, else under it in
    :func:`run_batch_timed` (the node's loop), each run as it would run alone. ``record``:
    log the relay and ``u`` (switch counts and effort)."""
    out = [None] * len(plants)
    for timed in (False, True):
        ix = [i for i, t in enumerate(timelines) if (t is not None) == timed]
        if not ix:
            continue
        kw = dict(record_u=record, record_relay=record, dtype=np.float32)
        pcs, ccs = [plants[i] for i in ix], [controllers[i] for i in ix]
        if timed:
            lg = run_batch_timed(phase, [timelines[i] for i in ix], pcs, ccs, **kw)
        else:
            lg = run_batch(phase, pcs, ccs, progress=progress, **kw)
        for i, sc in zip(ix, score_batch(phase, lg)):
            out[i] = sc
    return out


def _coupled(p):
    """Euler's equation on all three axes; an axis the phase does not simulate gets the
    mean inertia, no command and no disturbance."""
    axes = tuple(AXES)
    mean_i = sum(p.inertia_kgm2) / len(p.inertia_kgm2)
    mean_l = sum(p.torque_limit_nm) / len(p.torque_limit_nm)

    def per_axis(values, fill):
        d = dict(zip(p.axes, values))
        return tuple(d.get(a, fill) for a in axes)
    return replace(p, axes=axes, dynamics="coupled",
                   inertia_kgm2=per_axis(p.inertia_kgm2, mean_i),
                   torque_limit_nm=per_axis(p.torque_limit_nm, mean_l),
                   relay_torque_nm=per_axis(p.relay_torque_nm, mean_l),
                   initial_deg=per_axis(p.initial_deg, 0.0))


def design_runs(phase, controller, seeds: int, joint: int, base_seed: int):
    """Every run of one phase and controller (deterministic for ``base_seed``)."""
    runs = []
    k = 0
    for factor, (_, levels, _) in SWEEPS.items():
        for lv in levels:
            for s in range(seeds):
                runs.append(Run(f"{phase.name}/{controller}/{k}", phase.name, controller,
                                f"sweep:{factor}", {factor: lv}, base_seed + s))
                k += 1
    for d, (design, ranges) in enumerate(JOINTS.items()):
        rng = np.random.default_rng(base_seed + d)
        for j in range(joint):
            fac = {name: float(rng.uniform(lo, hi)) for name, (lo, hi) in ranges.items()}
            runs.append(Run(f"{phase.name}/{controller}/{k}", phase.name, controller, design,
                            fac, base_seed + 1000 * (d + 1) + j))
            k += 1
    return runs


def summarise(scores):
    """One run's figures: pass, worst settling, overshoot and steady-state error."""
    steps = [s for s in scores if s.kind == "step"]
    settle = max((s.settling_time_s if math.isfinite(s.settling_time_s) else math.inf)
                 for s in steps) if steps else math.nan        # a hold phase has no step
    over = max((s.overshoot_deg for s in steps), default=0.0)
    ss = max(((s.steady_state_error_deg if math.isfinite(s.steady_state_error_deg) else math.inf)
              for s in scores), default=0.0)
    hold = [s.hold_error_deg for s in scores if math.isfinite(s.hold_error_deg)]
    if hold:
        ss = max(ss, max(hold))
    return {"passed": verdict(scores)[0], "settle_s": settle, "overshoot_deg": over,
            "ss_error_deg": ss}


def run_group(phase, runs, batch, progress):
    """Simulate ``runs`` (one phase and controller) in batches; fills in the figures."""
    out = []
    kind = runs[0].controller
    ph = with_controller(phase, kind)
    groups = {}
    for r in runs:                      # a batch shares its dynamics: coupled runs apart
        groups.setdefault(bool({**NOMINAL, **r.factors}["coupled"]), []).append(r)
    for part in groups.values():
        for i in range(0, len(part), batch):
            chunk = part[i:i + batch]
            cfgs = [plant_for(ph, r.factors, r.seed) for r in chunk]
            tls = [timeline_for(ph, r.factors, r.seed) for r in chunk]
            scores = score_runs(ph, cfgs, [ph.controller.core] * len(chunk), tls)
            for r, sc in zip(chunk, scores):
                out.append((r, summarise(sc)))
            progress(len(chunk))
    return out
