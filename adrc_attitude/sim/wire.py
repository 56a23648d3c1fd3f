# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What crossed the wire during a run, and its scores: the one computation behind the
bench's live scores and the report's scores from a bag (pure Python, no rclpy).

Messages come in as objects with the ROS attribute names (live rclpy messages, or the
ones ``mcap_ros2`` decodes from a bag): ``plant/truth`` (JointState: true angle, and in
``effort`` the true disturbance torque), ``controller/state`` (the self-describing
Float64MultiArray), ``attitude/setpoint`` (JointState stamped with the time each
target took effect) and ``schedule/start`` (Header: when the schedule's time 0 was).
A run is scored on its phase's schedule; each scheduled setpoint must be in the data.
"""
from dataclasses import dataclass, field
import math

import numpy as np

from adrc_attitude.core.config import OBSERVERS
from adrc_attitude.sim.scoring import score_axis


def stamp_s(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


@dataclass
class WireData:
    truth: list = field(default_factory=list)       # (t_s, names, positions, efforts)
    state: list = field(default_factory=list)       # rows of controller/state data
    state_layout: tuple = None                      # (axes, fields)
    setpoints: list = field(default_factory=list)   # (t_s, names, positions)
    feedback: list = field(default_factory=list)    # (stamp_s, receive_s): joint_states
    commands: list = field(default_factory=list)    # receive_s of effort_command
    diagnostics: dict = field(default_factory=dict)  # status name -> its last values
    plant_clock: list = field(default_factory=list)  # (stamp_s, plant's sim_time_s)
    schedule_start: float = None                    # stamp of schedule time 0 [s]

    def add_truth(self, m):
        self.truth.append((stamp_s(m.header.stamp), list(m.name), list(m.position),
                           list(m.effort)))

    def add_state(self, m):
        if self.state_layout is None:
            labels = {d.label.split(":", 1)[0]: d.label.split(":", 1)[1]
                      for d in m.layout.dim if ":" in d.label}
            if "axis" in labels and "field" in labels:
                self.state_layout = (labels["axis"].split(","), labels["field"].split(","))
        self.state.append(list(m.data))

    def add_feedback(self, m, receive_s):
        self.feedback.append((stamp_s(m.header.stamp), receive_s))

    def add_command(self, m, receive_s):
        self.commands.append(receive_s)

    def add_diagnostics(self, m):
        for st in m.status:
            v = self.diagnostics[st.name] = {kv.key: kv.value for kv in st.values}
            if "sim_time_s" in v:
                try:
                    self.plant_clock.append((stamp_s(m.header.stamp), float(v["sim_time_s"])))
                except ValueError:
                    pass

    def add_schedule_start(self, m):
        self.schedule_start = stamp_s(m.stamp)

    def add_setpoint(self, m):
        self.setpoints.append((stamp_s(m.header.stamp), list(m.name), list(m.position)))


SETPOINT_TIME_TOL_S = 0.02     # a recorded setpoint this close to its schedule time is it
SETPOINT_VALUE_TOL_DEG = 1e-6


def schedule_t0(phase, col: WireData):
    """The stamp of schedule time 0: the sequencer's ``schedule/start``, or (a recording
    without it) the first setpoint's stamp less its schedule time."""
    if col.schedule_start is not None:
        return col.schedule_start
    if not col.setpoints:
        raise ValueError("no setpoint in the data: the schedule did not run")
    return min(s[0] for s in col.setpoints) - phase.schedule.times_s[0]


def missing_setpoints(phase, col: WireData, axis, t0):
    """Indices ``k`` of the schedule's setpoints of ``axis`` that no recorded setpoint
    matches (its target, stamped within :data:`SETPOINT_TIME_TOL_S` of ``times_s[k]``)."""
    rec = [(ts - t0, math.degrees(pos[names.index(axis)]))
           for ts, names, pos in col.setpoints if axis in names]
    sched = phase.schedule
    return [k for k, (tk, x) in enumerate(zip(sched.times_s, sched.targets_deg[axis]))
            if not any(abs(t - tk) <= SETPOINT_TIME_TOL_S and abs(v - x) <= SETPOINT_VALUE_TOL_DEG
                       for t, v in rec)]


def series(phase, col: WireData):
    """Per controlled axis, the time series the scores and plots use, on the schedule's
    time base (0 = the sequencer's start): ``{axis: dict(t, angle_deg, dist_deg_s2, relay,
    u, torque_nm, z3_deg_s2, times_s, targets_deg)}``; controller signals are the state
    last published before each truth sample."""
    sched = phase.schedule
    t0 = schedule_t0(phase, col)        # raises with neither a schedule start nor setpoints
    if col.state_layout is None or not col.truth:
        raise ValueError("no controller/state or plant/truth in the data")
    axes_s, fields = col.state_layout
    nf = len(fields)
    S = np.array([r for r in col.state if len(r) == nf * len(axes_s)])
    inertia = dict(zip(phase.plant.axes, phase.plant.inertia_kgm2))
    out = {}
    for a in phase.controller.axes:
        tr = [(t - t0, p[n.index(a)], e[n.index(a)] if e else math.nan)
              for t, n, p, e in col.truth if a in n]
        tr = np.array([x for x in tr if 0.0 <= x[0] <= sched.duration_s])
        if tr.ndim != 2 or len(tr) < 2:
            raise ValueError(f"no plant/truth samples of axis {a} within the schedule")
        tr = tr[np.argsort(tr[:, 0], kind="stable")]
        t = tr[:, 0]
        j = axes_s.index(a)
        blk = S[:, j * nf:(j + 1) * nf]
        st_t = blk[:, fields.index("stamp_s")] - t0
        order = np.argsort(st_t, kind="stable")
        st_t, blk = st_t[order], blk[order]
        k = np.clip(np.searchsorted(st_t, t, side="right") - 1, 0, len(st_t) - 1)
        d = {name: blk[k, fields.index(name)] for name in ("relay", "u", "torque_nm",
                                                           "z3_deg_s2")}
        d.update(t=t, angle_deg=np.degrees(tr[:, 1]),
                 dist_deg_s2=np.degrees(tr[:, 2] / inertia[a]), times_s=list(sched.times_s),
                 targets_deg=list(sched.targets_deg[a]),
                 missing_setpoints=missing_setpoints(phase, col, a, t0))
        out[a] = d
    return out


def score_wire(phase, col: WireData):
    """docs/SCENARIOS.md scores of every controlled axis from what crossed the wire, on the
    phase's schedule: a segment whose setpoint is not in the recording fails, saying so."""
    has_z3 = phase.controller.core.controller_type in OBSERVERS
    out = []
    for a, d in series(phase, col).items():
        sc = score_axis(a, d["t"], d["angle_deg"], d["times_s"], d["targets_deg"],
                        float(d["angle_deg"][0]), phase.scoring, relay=d["relay"], u=d["u"],
                        torque_nm=d["torque_nm"], z3=d["z3_deg_s2"] if has_z3 else None,
                        dist_true=d["dist_deg_s2"], t_end_s=phase.schedule.duration_s)
        for k in d["missing_setpoints"]:
            s = sc[k]
            why = (f"setpoint {k} ({s.target_deg:g} deg at {s.t_start_s:g} s) is not in the "
                   "recording")
            s.passed, s.reason = False, "; ".join(x for x in (why, s.reason) if x)
        out += sc
    return out
