"""Offline simulation of a phase: controller core and plant core, no ROS.

The controller runs at ``rate_hz``; between two of its steps the plant integrates its own
substeps. Per control step: read the latest sensor sample, step each axis controller, send
the torque (or relay state), advance the plant by one control period.
"""
from dataclasses import dataclass, replace
import math

import numpy as np

from .core import make_axis_controller, STATE_FIELDS
from .phase import Phase
from .scoring import score_axis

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


def run_phase(phase: Phase, plant_cfg=None):
    """Simulate ``phase``; returns ``{axis: AxisLog}`` for the controlled axes."""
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
        for j, (a, i, c) in enumerate(zip(ctrl.axes, idx, controllers)):
            sp = min(hi, max(lo, sched.target_at(a, t, initial[j])))
            y = plant.measured[i][0] * RAD2DEG
            u = c.step(sp, y)
            relay_state = c.relay_state
            cmd[i] = float(relay_state) if relay_mode else u * per_u[j]
            SP[k, j], MEAS[k, j], TQ[k, j] = sp, y, u * per_u[j]
            ANG[k, j] = plant.angle[i] * RAD2DEG
            DIST[k, j] = plant.dist_acc[i] * RAD2DEG
            ST[k, j] = c.state()
        plant.command(cmd)
        plant.advance(dt)
    return {a: AxisLog(T, SP[:, j], ANG[:, j], MEAS[:, j], TQ[:, j], DIST[:, j], ST[:, j])
            for j, a in enumerate(ctrl.axes)}


def score_run(phase: Phase, logs):
    """SCENARIOS.md scores of every segment of every controlled axis."""
    out = []
    sched = phase.schedule
    for a, lg in logs.items():
        has_z3 = phase.controller.core.controller_type in ("enhanced", "literal", "ladrc")
        out += score_axis(a, lg.t, lg.angle_deg, sched.times_s, sched.targets_deg[a],
                          lg.setpoint_deg[0], phase.scoring, relay=lg.col("relay"),
                          u=lg.col("u"), torque_nm=lg.torque_nm,
                          z3=lg.col("z3_deg_s2") if has_z3 else None,
                          dist_true=lg.dist_deg_s2, t_end_s=sched.duration_s)
    return out
