# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The offline simulator of :mod:`adrc_attitude.sim.simulation`, for many runs at once.

``run_batch(phase, plant_cfgs, controller_cfgs)`` runs one phase's schedule on every pair
``(plant_cfgs[i], controller_cfgs[i])``: the plant rows of :class:`BatchPlant`, the
controller rows of :func:`batch_params`, and every run's control periods in one compiled
loop (:func:`adrc_attitude.sim.batch_kernel.run_periods`, in parallel over the runs). The
loop is :func:`run_phase`'s, step for step: read the latest sensor sample, step the
controllers, command torque (or the relay state), advance the plant by one control period.
Run ``i`` is therefore the scalar run of
``replace(phase, plant=plant_cfgs[i])`` with ``controller_cfgs[i]``; :func:`scalar_phase`
builds that phase so any run of a campaign can be replayed alone.
"""
from dataclasses import dataclass, replace
import math

import numpy as np

from adrc_attitude.core import kernel
from adrc_attitude.core.batch import batch_params
from adrc_attitude.core.controllers import uses_applied
from adrc_attitude.sim.batch_kernel import RAD2DEG, run_periods
from adrc_attitude.sim.phase import Phase
from adrc_attitude.sim.scoring import score_axis
from sim_plant.batch import BatchPlant


@dataclass
class BatchLog:
    axes: tuple
    t: np.ndarray            # (steps,)
    angle_deg: np.ndarray    # (steps, runs, axes) true angle
    u: np.ndarray            # (steps, runs, axes) normalised command (None unless recorded)
    relay: np.ndarray        # (steps, runs, axes) relay state (None unless recorded)
    initial_setpoint_deg: np.ndarray  # (runs, axes) setpoint until the first schedule time
    rows: np.ndarray = None  # (runs,) under timelines: each run's logged rows (``t`` is
    #                          then (rows, runs), logged at the run's own plant ticks)

    def run(self, b):
        """Run ``b``'s ``(t, angle_deg, u, relay)``, its own rows where runs differ."""
        n = len(self.t) if self.rows is None else int(self.rows[b])
        t = self.t if self.rows is None else self.t[:n, b]
        pick = (lambda a: None if a is None else a[:n, b])
        return t, pick(self.angle_deg), pick(self.u), pick(self.relay)


def scalar_phase(phase: Phase, plant_cfg, controller_cfg) -> Phase:
    """The phase that replays one run of a batch in :func:`run_phase`."""
    return replace(phase, plant=plant_cfg,
                   controller=replace(phase.controller, core=controller_cfg))


def run_batch(phase: Phase, plant_cfgs=None, controller_cfgs=None, record_u=False,
              progress=None, dtype=np.float64, record_relay=False) -> BatchLog:
    """Simulate every run at ideal periods; the lists default to the phase's own configs
    (one run) and a list of length 1 is used for every run. ``dtype`` is the storage type
    of the logged angle (float32 halves a campaign's memory; the simulation itself is
    float64). Under live timelines: :func:`adrc_attitude.sim.timed_batch.run_batch_timed`."""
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
    idx = np.array([plant.axes.index(a) for a in ctrl.axes], dtype=np.int64)
    na = len(idx)
    rows = batch_params(controller_cfgs)
    dt = controller_cfgs[0].dt_s
    n_steps = int(round(phase.schedule.duration_s / dt))
    substeps = int(round(dt / plant.h))
    per_u = np.array([[i * math.radians(c.a_c_deg_s2) for i in ctrl.inertia_kgm2]
                      for c in controller_cfgs])
    # the runs whose observers integrate the drive's reported torque (observer_input)
    by_applied = np.array([uses_applied(c) for c in controller_cfgs], dtype=np.bool_)
    lo, hi = ctrl.setpoint_min_deg, ctrl.setpoint_max_deg
    sched = phase.schedule
    initial = plant.angle[:, idx] * RAD2DEG
    sp0 = np.ascontiguousarray(np.minimum(hi, np.maximum(lo, initial)))
    targets = np.array([[sched.targets_deg[a][k] for a in ctrl.axes]
                        for k in range(len(sched.times_s))]).reshape(len(sched.times_s), na)
    spk = np.ascontiguousarray(np.minimum(hi, np.maximum(lo, targets)))
    # seg[k]: the schedule entry in force in period k (-1: none yet, the start's setpoint)
    seg = np.empty(n_steps, dtype=np.int64)
    nxt = 0
    for k in range(n_steps):
        while nxt < len(sched.times_s) and k * dt >= sched.times_s[nxt]:
            nxt += 1
        seg[k] = nxt - 1
    T = np.arange(n_steps) * dt
    ANG = np.empty((n_steps, B, na), dtype=dtype)
    U = np.empty((n_steps, B, na)) if record_u else np.empty((1, 1, 1))
    REL = np.empty((n_steps, B, na), dtype=np.int8) if record_relay else \
        np.empty((1, 1, 1), dtype=np.int8)
    P = np.ascontiguousarray(np.repeat(rows, na, axis=0))   # run b's axis j: row b na + j
    S = np.zeros((P.shape[0], kernel.NS))
    # one call for the whole run, or twenty to report progress between them
    step = max(1, n_steps if progress is None else n_steps // 20)
    spans = list(range(0, n_steps, step)) + [n_steps]
    for k0, k1 in zip(spans[:-1], spans[1:]):
        run_periods(P, S, plant.PP, plant.SS, plant.EV, plant.BASES, plant.HIST, idx, per_u,
                    by_applied, sp0, spk, seg, k0, k1, substeps, plant.h, plant.coupled,
                    plant.relay_mode, plant.body, plant.sensor_every, ANG, U, REL,
                    bool(record_u), bool(record_relay))
        if progress is not None:
            progress(k1, n_steps)
    plant.k = n_steps * substeps
    U = U if record_u else None
    REL = REL if record_relay else None
    return BatchLog(tuple(ctrl.axes), T, ANG, U, REL, sp0)


def score_batch(phase: Phase, log: BatchLog):
    """Per run: the list of segment scores (every axis), as :func:`score_run` gives them
    (switch counts and effort only when the log recorded the relay and ``u``)."""
    sched = phase.schedule
    out = []
    for b in range(log.angle_deg.shape[1]):
        t, ang, u, rel = log.run(b)
        runs = []
        for j, a in enumerate(log.axes):
            runs += score_axis(a, t, ang[:, j], sched.times_s,
                               sched.targets_deg[a], log.initial_setpoint_deg[b, j], phase.scoring,
                               t_end_s=sched.duration_s,
                               relay=None if rel is None else rel[:, j],
                               u=None if u is None else u[:, j])
        out.append(runs)
    return out
