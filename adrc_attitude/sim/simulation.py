# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Offline simulation of a phase: controller core and plant core, no ROS.

The controller runs at ``rate_hz``; between two of its steps the plant integrates its own
substeps. Per control step: read the latest sensor sample, step each axis controller, send
the torque (or relay state), advance the plant by one control period.
"""
from dataclasses import dataclass, replace
import heapq
import math

import numpy as np

from adrc_attitude.core import make_axis_controller, STATE_FIELDS
from adrc_attitude.core.config import OBSERVERS
from adrc_attitude.core.errors import ParameterError
from adrc_attitude.core.loop import step_axis
from adrc_attitude.sim.phase import Phase
from adrc_attitude.sim.scoring import score_axis

RAD2DEG = 180.0 / math.pi


@dataclass
class AxisLog:
    t: np.ndarray
    setpoint_deg: np.ndarray
    angle_deg: np.ndarray          # true
    measured_deg: np.ndarray
    torque_nm: np.ndarray          # commanded
    dist_deg_s2: np.ndarray        # true disturbance (incl. friction)
    state: np.ndarray              # columns STATE_FIELDS

    def col(self, name):
        return self.state[:, STATE_FIELDS.index(name)]


def with_controller(phase: Phase, controller_type=None, **core_overrides) -> Phase:
    """The phase with another controller type and/or core parameters (validated)."""
    if controller_type is None and not core_overrides:
        return phase
    kw = dict(core_overrides)
    if controller_type is not None:
        kw["controller_type"] = controller_type
    core = phase.controller.core.from_mapping(kw, base=phase.controller.core)
    return replace(phase, controller=replace(phase.controller, core=core))


ACTUATORS = ("torque", "relay")


def with_actuator(phase: Phase, actuator: str) -> Phase:
    """The phase on another actuator: ``torque`` (proportional, the shipped phases) or
    ``relay`` (on/off at ``relay_torque_nm``: the plant's relay actuator and the
    controller's relay output, set together)."""
    if actuator not in ACTUATORS:
        raise ParameterError("--actuator", f"must be one of {', '.join(ACTUATORS)}", actuator)
    plant = phase.plant.from_mapping({"actuator_mode": actuator}, base=phase.plant)
    core = phase.controller.core.from_mapping({"output_mode": actuator},
                                              base=phase.controller.core)
    return replace(phase, plant=plant, controller=replace(phase.controller, core=core))


def run_phase(phase: Phase, plant_cfg=None, timeline=None, plant_catch_up_s=None,
              command_timeout_s=None, match_input=True):
    """Simulate ``phase``; returns ``{axis: AxisLog}`` for the controlled axes. With a
    :class:`adrc_attitude.sim.timing.Timeline`, the run has the live graph's timing instead of
    ideal periods (:func:`run_phase_timed`); at ideal periods each axis steps once a
    period through the node's step (:func:`adrc_attitude.core.loop.step_axis`)."""
    if timeline is not None:
        return run_phase_timed(phase, timeline, plant_cfg, plant_catch_up_s,
                               command_timeout_s, match_input)
    from sim_plant import Plant
    ctrl = phase.controller
    cfg = ctrl.core
    plant = Plant(plant_cfg or phase.plant)
    dt = cfg.dt_s
    n_steps = int(round(phase.schedule.duration_s / dt))
    idx = [plant.axes.index(a) for a in ctrl.axes]
    controllers = [make_axis_controller(cfg) for _ in ctrl.axes]
    per_u = ctrl.torque_per_u_nm()
    relay_mode = plant.cfg.actuator_mode == "relay"
    initial = [plant.angle[i] * RAD2DEG for i in idx]
    na = len(ctrl.axes)
    T = np.empty(n_steps)
    SP, ANG, MEAS, TQ, DIST = (np.empty((n_steps, na)) for _ in range(5))
    ST = np.empty((n_steps, na, len(STATE_FIELDS)))
    sched = phase.schedule
    lo, hi = ctrl.setpoint_min_deg, ctrl.setpoint_max_deg
    cmd = [0.0] * plant.n
    for k in range(n_steps):
        t = k * dt
        T[k] = t
        measured, applied = plant.measured, plant.applied     # this period's sample
        for j, (a, i, c) in enumerate(zip(ctrl.axes, idx, controllers)):
            sp = min(hi, max(lo, sched.target_at(a, t, initial[j])))
            y = measured[i][0] * RAD2DEG
            u = step_axis(c, sp, y, 1, 0, applied=applied[i] / per_u[j])
            cmd[i] = float(c.relay_state) if relay_mode else u * per_u[j]
            SP[k, j], MEAS[k, j], TQ[k, j] = sp, y, u * per_u[j]
            ANG[k, j] = plant.angle[i] * RAD2DEG
            DIST[k, j] = plant.dist_acc[i] * RAD2DEG
            ST[k, j] = c.state()
        plant.command(cmd)
        plant.advance(dt)
    return {a: AxisLog(T, SP[:, j], ANG[:, j], MEAS[:, j], TQ[:, j], DIST[:, j], ST[:, j])
            for j, a in enumerate(ctrl.axes)}


def score_run(phase: Phase, logs):
    """docs/SCENARIOS.md scores of every segment of every controlled axis."""
    out = []
    sched = phase.schedule
    for a, lg in logs.items():
        has_z3 = phase.controller.core.controller_type in OBSERVERS
        out += score_axis(a, lg.t, lg.angle_deg, sched.times_s, sched.targets_deg[a],
                          lg.setpoint_deg[0], phase.scoring, relay=lg.col("relay"),
                          u=lg.col("u"), torque_nm=lg.torque_nm,
                          z3=lg.col("z3_deg_s2") if has_z3 else None,
                          dist_true=lg.dist_deg_s2, t_end_s=sched.duration_s)
    return out


def run_phase_timed(phase: Phase, timeline, plant_cfg=None, plant_catch_up_s=None,
                    command_timeout_s=None, match_input=True):
    """``phase`` under a live timeline: the plant node's and the controller node's timers
    fire when the timeline says, messages take its transport times, and both sides run
    the nodes' own logic (the controller's :class:`adrc_attitude.core.loop.ControlLoop`;
    the plant integrating up to each of its ticks with the command it holds, its
    ``loss_action`` once no command came for ``command_timeout_s`` (default the plant
    node's), pausing only after a stall longer than ``plant_catch_up_s``, default the plant
    node's). The loop starts ``timeline.lead_s`` ahead of the schedule, holding the initial
    attitude, as the live graph does. Logged at the plant's ticks (the truth the live graph
    publishes), on the schedule's time base, from its start. ``match_input`` False: the
    loop without its input match (an ablation). Many runs at once, compiled:
    :func:`adrc_attitude.sim.timed_batch.run_batch_timed`."""
    run = _TimedRun(phase, timeline, plant_cfg, plant_catch_up_s, command_timeout_s,
                    match_input)
    handlers = (run.plant_tick, run.command_arrives, run.sample_arrives, run.controller_tick)
    while run.ev:
        t, kind, k = heapq.heappop(run.ev)
        handlers[kind](t, k)
    return run.logs()


class _TimedRun:
    """The state of one :func:`run_phase_timed` run, and what each of its events does.

    Events in time order: plant ticks (0), commands arriving at the plant (1), samples
    arriving at the controller (2), controller ticks (3)."""

    def __init__(self, phase, timeline, plant_cfg, plant_catch_up_s, command_timeout_s,
                 match_input=True):
        from sim_plant import Plant
        from sim_plant.drive import Drive
        from sim_plant.plant import COMMAND_TIMEOUT_S, MAX_CATCH_UP_S
        from adrc_attitude.core.loop import ControlLoop
        self.cap = MAX_CATCH_UP_S if plant_catch_up_s is None else float(plant_catch_up_s)
        if command_timeout_s is None:
            command_timeout_s = COMMAND_TIMEOUT_S
        self.timeline = timeline
        self.ctrl = ctrl = phase.controller
        self.cfg = cfg = ctrl.core
        self.plant = plant = Plant(plant_cfg or phase.plant)
        self.h = plant.h
        self.idx = [plant.axes.index(a) for a in ctrl.axes]
        self.controllers = [make_axis_controller(cfg) for _ in ctrl.axes]
        self.relay_mode = plant.cfg.actuator_mode == "relay"
        # a torque plan goes out where the plant node would subscribe to one
        self.plan_steps = 0 if self.relay_mode else ctrl.plan_steps
        self.loop = ControlLoop(self.controllers, cfg.dt_s, ctrl.feedback_timeout_s,
                                hold_s=ctrl.actuator_hold_s, plan_steps=self.plan_steps,
                                brake=(plant_cfg or phase.plant).loss_action == "brake",
                                match=match_input)
        self.per_u = ctrl.torque_per_u_nm()
        self.initial = [plant.angle[i] * RAD2DEG for i in self.idx]
        self.sched = phase.schedule
        dur = self.sched.duration_s
        self.lo, self.hi = ctrl.setpoint_min_deg, ctrl.setpoint_max_deg
        lead = float(timeline.lead_s)
        ev = [(float(t) - lead, 0, k) for k, t in enumerate(timeline.plant_s)
              if 0.0 <= t <= dur + lead]
        ev += [(float(t) - lead, 3, k) for k, t in enumerate(timeline.tick_s)
               if 0.0 <= t <= dur + lead]
        heapq.heapify(ev)
        self.ev = ev
        self.na = len(ctrl.axes)
        self.rows = {"t": [], "sp": [], "ang": [], "meas": [], "tq": [], "dist": [], "st": []}
        self.cmd = [0.0] * plant.n
        self.t0 = -lead                # the plant's steady time of sim time 0
        plant.shift_events(-self.t0)   # the events on the schedule's clock, as the node has
        self.drive = Drive(command_timeout_s)   # what the plant applies between commands
        self.last_plant = -lead        # the plant's last tick
        self.deferred = None           # a command that arrived while the plant was stalled
        self.stall_s = 1.5 / plant.cfg.sensor_rate_hz
        self.last_sp = [min(self.hi, max(self.lo, x)) for x in self.initial]
        self.torques = [0.0] * self.na
        self.samples = {}              # sample id -> (stamp, measured degrees, applied)
        self.commands = {}

    def run_to(self, now):
        """The plant integrates up to ``now`` with what the drive holds."""
        plant = self.plant
        for n, values in self.drive.segments(plant.k, int((now - self.t0) / self.h + 1e-9),
                                             self.t0, self.h):
            plant.command(values)      # None: no command holds, the drive's loss action
            plant.run(n)

    def plant_tick(self, t, k):
        """Integrate to ``t``, publish a sample; log the truth once the schedule runs."""
        plant, idx, h = self.plant, self.idx, self.h
        due = int((t - self.t0) / h + 1e-9) - plant.k
        if due * h > self.cap:         # a stall longer than the plant catches up: pause
            self.t0 += due * h - self.cap
            plant.shift_events(-self.t0)
        self.run_to(t)
        self.last_plant = t
        if self.deferred is not None:  # the plant node takes them after its timer
            self.drive.take(self.deferred[0], t, self.deferred[1], self.cfg.dt_s)
            self.deferred = None
        meas = [plant.measured[i][0] * RAD2DEG for i in idx]
        applied = plant.applied
        self.samples[k] = (t, meas, [applied[i] / q for i, q in zip(idx, self.per_u)])
        heapq.heappush(self.ev, (t + float(self.timeline.feedback_transport_s[k]), 2, k))
        if t < 0.0:                    # ahead of the schedule: not scored
            return
        r = self.rows
        r["t"].append(t)
        r["sp"].append(list(self.last_sp))
        r["ang"].append([plant.angle[i] * RAD2DEG for i in idx])
        r["meas"].append(meas)
        r["tq"].append(list(self.torques))
        r["dist"].append([plant.dist_acc[i] * RAD2DEG for i in idx])
        r["st"].append([c.state() for c in self.controllers])

    def command_arrives(self, t, k):
        """A command (and its plan) arrives: it acts from now on."""
        c = self.commands.pop(k)
        if t - self.last_plant > self.stall_s:
            # the plant's process is stalled: after it, its timer runs first and
            # integrates the stall with what the drive held before it
            self.deferred = c
        else:
            self.run_to(t)
            self.drive.take(c[0], t, c[1], self.cfg.dt_s)

    def sample_arrives(self, t, k):
        stamp, meas, applied = self.samples.pop(k)
        self.loop.feedback(meas, t, stamp, applied)

    def controller_tick(self, t, k):
        """The node's tick: setpoints, the loop, the command and its plan on their way."""
        ctrl, na, idx, per_u, cmd = self.ctrl, self.na, self.idx, self.per_u, self.cmd
        sp = [min(self.hi, max(self.lo, self.sched.target_at(a, t, self.initial[j])))
              for j, a in enumerate(ctrl.axes)]
        self.last_sp = sp
        us = self.loop.tick(t, sp)
        if us is None:                 # stale feedback: zero torque, relay off
            us = [0.0] * na
            rel = [0] * na
        else:
            rel = [c.relay_state for c in self.controllers]
        for j, i in enumerate(idx):
            cmd[i] = float(rel[j]) if self.relay_mode else us[j] * per_u[j]
        self.torques = [u * q for u, q in zip(us, per_u)]
        plan = None
        if self.loop.plans is not None:   # none while stale
            plan = [list(cmd) for _ in range(self.plan_steps)]
            for j, i in enumerate(idx):
                for m, u in enumerate(self.loop.plans[j]):
                    plan[m][i] = float(u) * per_u[j]
        self.commands[k] = (list(cmd), plan)
        heapq.heappush(self.ev, (t + float(self.timeline.command_transport_s[k]), 1, k))

    def logs(self):
        na, r = self.na, self.rows
        T = np.asarray(r["t"])
        SP, ANG, MEAS, TQ, DIST = (np.asarray(r[x], dtype=float).reshape(len(T), na)
                                   for x in ("sp", "ang", "meas", "tq", "dist"))
        ST = np.asarray(r["st"], dtype=float).reshape(len(T), na, len(STATE_FIELDS))
        return {a: AxisLog(T, SP[:, j], ANG[:, j], MEAS[:, j], TQ[:, j], DIST[:, j], ST[:, j])
                for j, a in enumerate(self.ctrl.axes)}
