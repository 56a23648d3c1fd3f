# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The timed simulator (:func:`adrc_attitude.sim.simulation.run_phase_timed`) for many runs
at once, each under its own timeline.

``run_batch_timed(phase, timelines, plant_cfgs, controller_cfgs)`` runs run ``i`` with
``plant_cfgs[i]``, ``controller_cfgs[i]`` and ``timelines[i]`` through the compiled event
loop :func:`adrc_attitude.sim.timed_kernel.run_timed`: the node's control period
(:mod:`adrc_attitude.core.loop_kernel`), the drive's rule and the plant's kernel, as the
scalar timed run has them. Run ``i`` is that scalar run of :func:`scalar_phase`'s phase,
bit for bit; its log is at its own plant ticks (``BatchLog.rows``).
"""
import math

import numpy as np

from adrc_attitude.core import loop_kernel as L
from adrc_attitude.core.batch import batch_params
from adrc_attitude.core.controllers import uses_applied
from adrc_attitude.core.loop import hold_periods
from adrc_attitude.sim.batch_kernel import RAD2DEG
from adrc_attitude.sim.batch_sim import BatchLog, scalar_phase
from adrc_attitude.sim import timed_kernel as T
from sim_plant.batch import BatchPlant
from sim_plant.plant import COMMAND_TIMEOUT_S, MAX_CATCH_UP_S


def _broadcast(B, **lists):
    for name, lst in lists.items():
        if len(lst) not in (1, B):
            raise ValueError(f"run_batch_timed: {name} has {len(lst)} entries, expected 1 "
                             f"or {B}")
    return [lst * (B // len(lst)) for lst in lists.values()]


def _timers(timelines, dur, RUN):
    """Each run's timer ticks and transports as the kernel reads them (padded to the
    longest), the range of each timer's ticks in ``0 .. dur + lead`` of its timeline
    (written into ``RUN``), and the most rows a run logs (its plant ticks from time 0)."""
    B = len(timelines)
    cols = [[], [], [], []]                 # plant ticks, controller ticks, transports
    logged = 1
    for b, tl in enumerate(timelines):
        lead = float(tl.lead_s)
        for (lo_slot, hi_slot), times, transport, tcol, xcol in (
                ((T.R_P_LO, T.R_P_HI), tl.plant_s, tl.feedback_transport_s, 0, 2),
                ((T.R_T_LO, T.R_T_HI), tl.tick_s, tl.command_transport_s, 1, 3)):
            times = np.asarray(times, dtype=float)
            if np.any(np.diff(times) < 0.0):
                raise ValueError("run_batch_timed: a timeline's ticks are not in time order")
            lo = int(np.searchsorted(times, 0.0, side="left"))
            hi = int(np.searchsorted(times, dur + lead, side="right"))
            RUN[b, lo_slot], RUN[b, hi_slot] = lo, max(lo, hi)
            cols[tcol].append(times)
            cols[xcol].append(np.asarray(transport, dtype=float))
            if tcol == 0:
                logged = max(logged, int(np.count_nonzero(times[lo:hi] - lead >= 0.0)))

    def pad(arrays):
        out = np.zeros((B, max(1, max(len(a) for a in arrays))))
        for b, a in enumerate(arrays):
            out[b, :len(a)] = a
        return out
    return [pad(c) for c in cols], logged


def _loops(phase, controller_cfgs, plant_cfgs, na, relay_mode):
    """Each run's loop configuration, state and axis rows (what ``_TimedRun``'s
    :class:`ControlLoop` starts with)."""
    ctrl = phase.controller
    G0, LC, A0 = [], [], []
    for cc, pc in zip(controller_cfgs, plant_cfgs):
        sec = scalar_phase(phase, pc, cc).controller
        steps = 0 if relay_mode else sec.plan_steps
        g, c, a = L.new_state(na, cc.dt_s, ctrl.feedback_timeout_s,
                              hold_periods(ctrl.actuator_hold_s, cc.dt_s), steps,
                              pc.loss_action == "brake", True, lazy_plan=True,
                              uses_applied=uses_applied(cc))
        G0.append(g)
        LC.append(c)
        A0.append(a)
    return np.array(G0), np.array(LC), np.array(A0)


def run_batch_timed(phase, timelines, plant_cfgs=None, controller_cfgs=None, record_u=False,
                    record_relay=False, dtype=np.float64, plant_catch_up_s=None,
                    command_timeout_s=None) -> BatchLog:
    """Simulate every run under its timeline; lists of length 1 serve every run.
    ``plant_catch_up_s``, ``command_timeout_s``: the plant node's, as in
    :func:`run_phase_timed`."""
    plant_cfgs = list(plant_cfgs or [phase.plant])
    controller_cfgs = list(controller_cfgs or [phase.controller.core])
    timelines = list(timelines)
    B = max(len(plant_cfgs), len(controller_cfgs), len(timelines))
    plant_cfgs, controller_cfgs, timelines = _broadcast(
        B, plant_cfgs=plant_cfgs, controller_cfgs=controller_cfgs, timelines=timelines)
    ctrl, sched = phase.controller, phase.schedule
    plant = BatchPlant(plant_cfgs)
    idx = np.array([plant.axes.index(a) for a in ctrl.axes], dtype=np.int64)
    na = len(idx)
    P = np.ascontiguousarray(np.repeat(batch_params(controller_cfgs), na, axis=0))
    S0 = np.zeros((P.shape[0], L.K.NS))
    G0, LC, A0 = _loops(phase, controller_cfgs, plant_cfgs, na, plant.relay_mode)
    per_u = np.array([[i * math.radians(c.a_c_deg_s2) for i in ctrl.inertia_kgm2]
                      for c in controller_cfgs])
    lo, hi = ctrl.setpoint_min_deg, ctrl.setpoint_max_deg
    sp0 = np.ascontiguousarray(np.minimum(hi, np.maximum(lo, plant.angle[:, idx] * RAD2DEG)))
    targets = np.array([[sched.targets_deg[a][k] for a in ctrl.axes]
                        for k in range(len(sched.times_s))]).reshape(len(sched.times_s), na)
    spk = np.ascontiguousarray(np.minimum(hi, np.maximum(lo, targets)))
    times = np.asarray(sched.times_s, dtype=float)
    RUN = np.zeros((B, T.NR))
    ticks, n_rows = _timers(timelines, sched.duration_s, RUN)
    cap = MAX_CATCH_UP_S if plant_catch_up_s is None else float(plant_catch_up_s)
    timeout = COMMAND_TIMEOUT_S if command_timeout_s is None else float(command_timeout_s)
    for b, (tl, pc) in enumerate(zip(timelines, plant_cfgs)):
        RUN[b, T.R_LEAD] = float(tl.lead_s)
        RUN[b, T.R_CAP], RUN[b, T.R_TIMEOUT] = cap, timeout
        RUN[b, T.R_STALL] = 1.5 / pc.sensor_rate_hz
        RUN[b, T.R_BRAKE] = pc.loss_action == "brake"
    LT = np.full((n_rows, B), math.nan)
    ANG = np.full((n_rows, B, na), math.nan, dtype=dtype)
    U = np.full((n_rows, B, na), math.nan) if record_u else np.empty((1, 1, 1))
    REL = np.zeros((n_rows, B, na), dtype=np.int8) if record_relay else \
        np.empty((1, 1, 1), dtype=np.int8)
    SPL = sp0.copy()
    rows = np.zeros(B, dtype=np.int64)
    T.run_timed(P, S0, G0, LC, A0, plant.PP, plant.SS, plant.EV, plant.event_t0, plant.BASES,
                plant.HIST, idx, per_u, sp0, times, spk, *ticks, RUN, plant.h, plant.coupled,
                plant.relay_mode, plant.body, plant.sensor_every, LT, ANG, U, REL, SPL, rows,
                bool(record_u), bool(record_relay))
    return BatchLog(tuple(ctrl.axes), LT, ANG, U if record_u else None,
                    REL if record_relay else None, SPL, rows)
