# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The offline simulator of :mod:`adrc_attitude.sim.simulation`, for many runs at once.

``run_batch(phase, plant_cfgs, controller_cfgs)`` runs one phase's schedule on every pair
``(plant_cfgs[i], controller_cfgs[i])`` in lockstep, with :class:`BatchPlant` and
:class:`BatchController`. The loop is :func:`run_phase`'s, step for step: read the latest
sensor sample, step the controllers, command torque (or the relay state), advance the plant
by one control period. Run ``i`` is therefore the scalar run of
``replace(phase, plant=plant_cfgs[i])`` with ``controller_cfgs[i]``; :func:`scalar_phase`
builds that phase so any run of a campaign can be replayed alone.
"""
from dataclasses import dataclass, replace
import math

import numpy as np

from adrc_attitude.core.batch import BatchController
from adrc_attitude.core.controllers import uses_applied
from adrc_attitude.sim.phase import Phase
from adrc_attitude.sim.scoring import score_axis
from sim_plant.batch import BatchPlant

RAD2DEG = 180.0 / math.pi


@dataclass
class BatchLog:
    axes: tuple
    t: np.ndarray            # (steps,)
    angle_deg: np.ndarray    # (steps, runs, axes) true angle
    u: np.ndarray            # (steps, runs, axes) normalised command (None unless recorded)
    relay: np.ndarray        # (steps, runs, axes) relay state (None unless recorded)
    initial_setpoint_deg: np.ndarray  # (runs, axes) setpoint before the first schedule time


def scalar_phase(phase: Phase, plant_cfg, controller_cfg) -> Phase:
    """The phase that replays one run of a batch in :func:`run_phase`."""
    return replace(phase, plant=plant_cfg,
                   controller=replace(phase.controller, core=controller_cfg))


def run_batch(phase: Phase, plant_cfgs=None, controller_cfgs=None, record_u=False,
              progress=None, dtype=np.float64, tick_steps=None, record_relay=False) -> BatchLog:
    """Simulate every run; the lists default to the phase's own configs (one run) and a
    list of length 1 is used for every run. ``dtype`` is the storage type of the logged
    angle (float32 halves a campaign's memory; the simulation itself is float64).
    ``tick_steps`` (shape ``(steps, runs)``, :func:`adrc_attitude.sim.timing.tick_steps` per
    run) gives the runs late ticks: a period without a tick holds the last command, a
    late tick catches up, the sample on its last step (``run_phase`` takes the same)."""
    plant_cfgs = list(plant_cfgs or [phase.plant])
    controller_cfgs = list(controller_cfgs or [phase.controller.core])
    B = max(len(plant_cfgs), len(controller_cfgs))
    for name, lst in (("plant_cfgs", plant_cfgs), ("controller_cfgs", controller_cfgs)):
        if len(lst) not in (1, B):
            raise ValueError(f"run_batch: {name} has {len(lst)} entries, expected 1 or {B}")
    plant_cfgs = plant_cfgs * (B // len(plant_cfgs))
    controller_cfgs = controller_cfgs * (B // len(controller_cfgs))
    ctrl = phase.controller
    plant = BatchPlant(plant_cfgs)
    idx = [plant.axes.index(a) for a in ctrl.axes]
    na = len(idx)
    bc = BatchController(controller_cfgs)
    dt = controller_cfgs[0].dt_s
    n_steps = int(round(phase.schedule.duration_s / dt))
    per_u = np.array([[i * math.radians(c.a_c_deg_s2) for i in ctrl.inertia_kgm2]
                      for c in controller_cfgs])
    relay_mode = plant.relay_mode
    # the runs whose observers integrate the drive's reported torque (observer_input)
    by_applied = np.array([[uses_applied(c)] for c in controller_cfgs])
    any_applied = bool(by_applied.any())
    lo, hi = ctrl.setpoint_min_deg, ctrl.setpoint_max_deg
    sched = phase.schedule
    initial = plant.angle[:, idx] * RAD2DEG
    targets = np.array([[sched.targets_deg[a][k] for a in ctrl.axes]
                        for k in range(len(sched.times_s))]).reshape(len(sched.times_s), na)
    T = np.arange(n_steps) * dt
    ANG = np.empty((n_steps, B, na), dtype=dtype)
    U = np.empty((n_steps, B, na)) if record_u else None
    REL = np.empty((n_steps, B, na), dtype=np.int8) if record_relay else None
    cmd = np.zeros((B, plant.n))
    sp = sp0 = np.minimum(hi, np.maximum(lo, initial))
    nxt = 0
    every = max(1, n_steps // 20)
    for k in range(n_steps):
        t = k * dt
        while nxt < len(sched.times_s) and t >= sched.times_s[nxt]:
            sp = np.minimum(hi, np.maximum(lo, np.broadcast_to(targets[nxt], (B, na))))
            nxt += 1
        y = plant.measured[:, idx] * RAD2DEG
        applied = plant.applied[:, idx] / per_u if any_applied else None
        if k == 0:
            bc.reset(y)
        if tick_steps is None:
            u = bc.step(sp, y, by_applied if any_applied else None, applied)
            cmd[:, idx] = bc.relay_state if relay_mode else u * per_u
        else:
            n = tick_steps[k][:, None]
            held = bc.u            # what the actuator holds: the command last sent
            for i in range(int(n.max())):
                bc.step_masked(sp, y, i < n, i == n - 1,
                               by_applied & (i == n - 1) if any_applied else None, applied)
                bc.hold_masked(i < n - 1, held)
            u = bc.u
            ticking = np.flatnonzero(n[:, 0] > 0)
            new = bc.relay_state if relay_mode else u * per_u
            cmd[np.ix_(ticking, idx)] = new[ticking]
        ANG[k] = plant.angle[:, idx] * RAD2DEG
        if record_u:
            U[k] = u
        if record_relay:
            REL[k] = bc.relay_state
        plant.command(cmd)
        plant.advance(dt)
        if progress is not None and (k + 1) % every == 0:
            progress(k + 1, n_steps)
    return BatchLog(tuple(ctrl.axes), T, ANG, U, REL, sp0)


def score_batch(phase: Phase, log: BatchLog):
    """Per run: the list of segment scores (every axis), as :func:`score_run` gives them
    (switch counts and effort only when the log recorded the relay and ``u``)."""
    sched = phase.schedule
    out = []
    for b in range(log.angle_deg.shape[1]):
        runs = []
        for j, a in enumerate(log.axes):
            runs += score_axis(a, log.t, log.angle_deg[:, b, j], sched.times_s,
                               sched.targets_deg[a], log.initial_setpoint_deg[b, j], phase.scoring,
                               t_end_s=sched.duration_s,
                               relay=None if log.relay is None else log.relay[:, b, j],
                               u=None if log.u is None else log.u[:, b, j])
        out.append(runs)
    return out
