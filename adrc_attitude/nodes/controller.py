# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``controller``: the attitude loop as a ROS 2 node, a thin shell around the core.

Translates only: JointState feedback and setpoints in (rad), the per-axis controller core
stepped on a fixed-rate timer (degrees inside, the paper's units), torque and relay
commands out, its internal state and health published. docs/ros_contract.md is the
contract (topics, types, units, QoS, behaviour at the edges).
"""
import collections
import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import SetParametersResult
from rclpy.qos import QoSProfile, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Int8MultiArray, MultiArrayDimension
from std_srvs.srv import SetBool, Trigger

from adrc_attitude.core import STATE_FIELDS, kernel, make_axis_controller
from adrc_attitude.core.config import ControllerConfig
from adrc_attitude.core.errors import ParameterError
from adrc_attitude.core.loop import ControlLoop
from adrc_attitude.sim.phase import CONTROLLER_NODE_PARAMS, controller_section
from adrc_attitude.recording.seq import seq_label
from adrc_attitude.base import realtime
from adrc_attitude.base.managed import ManagedNode
from adrc_attitude.base.ros import (declare, declare_from, declare_realtime, param_value,
                                    spin_node, values_of)
from adrc_attitude.base.axes import AXES
from adrc_attitude.base.topics import MIRROR_NODES

RAD2DEG = 180.0 / math.pi
NODE_DOCS = {
    "axes": "controlled axes, names from rx, ry, rz (read-only)",
    "inertia_kgm2": "[kg m^2] model inertia per axis: torque = I * a_c * u",
    "feedback_timeout_s": "[s] feedback older than this gives zero torque and ERROR",
    "actuator_hold_s": "[s] how long the actuator holds a command when no new one comes, "
                       "then gives zero (the plant node's command_timeout_s); a late tick's "
                       "catch-up steps assume it",
    "command_plan_s": "[s] each tick also publishes the torques it predicts for this long "
                      "(turntable/effort_plan), which the plant follows through a stall "
                      "instead of holding the last command (0: no plan)",
    "actuator_loss_action": "what the drive does when commands stop (the plant node's "
                            "loss_action: brake or coast); a late tick's catch-up steps "
                            "assume it",
    "setpoint_min_deg": "[deg] setpoints below are clamped to it (counted, WARN)",
    "setpoint_max_deg": "[deg] setpoints above are clamped to it (counted, WARN)",
}
RANGES = {"rate_hz": (1.0, 10000.0), "u_max": (0.0, 1.0), "h0": (0.0, 1.0),
          "relay_h": (0.0, 1.0)}
SETPOINT_FLOOD_HZ = 200    # setpoints/s above which diagnostics warn of a flood
DIAG_WINDOW_S = 2.0        # levels come from rates over this recent window
FAULT_REPORT_S = 0.1       # a fault is reported at once, at most this often
# nodes that only record or mirror (base/topics.py)
RECORDERS = ("recorder", "recorder_reader", "rosbag2_recorder") + MIRROR_NODES
STAMP_CLOCK_S = 1.0        # feedback stamped up to this long ago is dated by its stamp
STATE_HISTORY_S = 2.0      # controller/state keeps this much history for a stalled reader
# One row per axis per control tick. setpoint_deg and measured_deg are the inputs the core
# was stepped on, steps how many times (a late tick catches up), sample_step which of those
# steps took the measurement (-1: none was new, every step predicted), epoch counts
# resets: with them a recording can be fed through the core again (adrc_attitude.tools.rerun).
# feedback_age_s is the feedback-to-command latency of the tick: from the stamp of the
# sample used for the command; feedback_transport_s the part of it until the sample arrived
# here (the rest is the wait for the timer). NaN for unstamped feedback. applied_u is the
# input (normalised) the step that took the sample integrated, matched to the drive's
# reported impulse (core/loop_kernel.py match_input), NaN when none was (no new sample, or one
# without a full effort vector).
STATE_COLUMNS = ("stamp_s",) + STATE_FIELDS + ("torque_nm", "setpoint_deg", "measured_deg",
                                               "steps", "sample_step", "epoch",
                                               "feedback_age_s", "feedback_transport_s",
                                               "applied_u")


class RejectedInput(ValueError):
    """A message that must not reach the observer; ``kind`` is what was wrong."""

    def __init__(self, kind, detail):
        self.kind = kind
        super().__init__(f"{kind}: {detail}")


def parse_joint_state(msg, wanted, require_all):
    """``{axis: position_rad}`` for the axes of ``wanted`` in ``msg``.

    Refuses (raises :class:`RejectedInput`) a message whose names and positions differ in
    length, that names an axis outside rx, ry, rz, repeats one, carries NaN/inf, or (with
    ``require_all``) lacks a wanted axis."""
    names, pos = list(msg.name), list(msg.position)
    if len(names) != len(pos):
        raise RejectedInput("wrong_length", f"{len(names)} names, {len(pos)} positions")
    if len(set(names)) != len(names):
        raise RejectedInput("unknown_axis", f"repeated names {names}")
    out = {}
    for n, p in zip(names, pos):
        if n not in AXES:
            raise RejectedInput("unknown_axis", f"'{n}'")
        if not math.isfinite(p):
            raise RejectedInput("not_finite", f"{n} = {p}")
        if n in wanted:
            out[n] = p
    if require_all:
        missing = [a for a in wanted if a not in out]
        if missing:
            raise RejectedInput("missing_axis", f"{missing}")
    elif not out:
        raise RejectedInput("unknown_axis", f"none of {names} is controlled here")
    return out


def joint_efforts(msg, wanted):
    """``{axis: effort}`` for the axes of ``wanted`` in ``msg`` (a message
    :func:`parse_joint_state` took), or None where the message carries no full, finite
    effort vector: the drive's report is optional, and without it the observer integrates
    the command it sent."""
    names, eff = list(msg.name), list(msg.effort)
    if len(eff) != len(names):
        return None
    out = {n: e for n, e in zip(names, eff) if n in wanted}
    if len(out) != len(wanted) or not all(math.isfinite(e) for e in out.values()):
        return None
    return out


class ControllerNode(ManagedNode):
    """The attitude loop under the ROS 2 lifecycle (adrc_attitude/base/managed.py): configure
    builds the controllers and the topics, activate starts the control timer on the
    current measurement, deactivate sends zero torque and relay off and stops it."""

    STRUCTURAL = ("axes", "rate_hz", "command_plan_s")

    def __init__(self, **kw):
        super().__init__("controller", **kw)
        node_names = []
        for name, default in CONTROLLER_NODE_PARAMS.items():
            declare(self, name, default, NODE_DOCS[name])
            node_names.append(name)
        core_names = declare_from(self, ControllerConfig, ranges=RANGES)
        self._names = node_names + core_names
        self.realtime = declare_realtime(self)      # applied by spin_node once built
        self.section = None
        self.loop = None
        self.timer = None
        self._entities = []                 # what configure made, destroyed by release
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.pub_diag = self.create_publisher(
            DiagnosticArray, "/diagnostics", QoSProfile(depth=10))
        self.diag_timer = self.create_timer(0.5, self.publish_diagnostics)
        self.start()

    # --- lifecycle (adrc_attitude/base/managed.py) ----------------------------------------------
    def configure(self):
        self.section = controller_section(values_of(self, self._names))   # raises if bad
        self.axes = self.section.axes
        # the control-law kernels compiled or loaded now, not in the first control period
        self.kernel_ready_s = kernel.warm()
        self.loop = None
        self._build(self.section)
        self.counts = {"not_finite": 0, "unknown_axis": 0, "wrong_length": 0,
                       "missing_axis": 0, "out_of_order": 0, "setpoint_clamped": 0,
                       "setpoint_rejected": 0}
        self.duplicates = 0                 # feedback with the stamp already used (dropped)
        self.feedback_stamp_ns = 0          # header stamp of the last good feedback
        self.ages = []                      # feedback age at each command [s] (stamped input)
        self.transport = math.nan           # stamp to arrival of the last good feedback [s]
        self.setpoints_received = 0         # every message on attitude/setpoint
        # (time, rejected, clamped, setpoints, non-finite outputs) at each report
        self._diag_window = collections.deque()
        self._diag_at = -math.inf           # when the last report went out
        self._t_start = time.monotonic()
        self.enabled = True
        self.measured = {}                  # axis -> deg, the last good feedback
        self.stale = True
        self.setpoint = {}                  # axis -> deg
        self.commanded = set()              # axes with a setpoint from attitude/setpoint
        self.ticks = 0
        self.overruns = 0
        self.periods = []                   # recent timer periods [s], for diagnostics
        self._last_tick = None
        self.pub_effort = self.create_publisher(Float64MultiArray, "turntable/effort_command",
                                                qos_profile_sensor_data)
        self.pub_relay = self.create_publisher(Int8MultiArray, "turntable/relay_command",
                                               qos_profile_sensor_data)
        self.pub_plan = self.create_publisher(Float64MultiArray, "turntable/effort_plan",
                                              qos_profile_sensor_data)
        # reliable, history for STATE_HISTORY_S of ticks: a subscriber (the recorder) that
        # stalls that long loses nothing
        self.pub_state = self.create_publisher(
            Float64MultiArray, "controller/state",
            QoSProfile(depth=int(STATE_HISTORY_S * self.section.core.rate_hz)))
        self.feedback_sub = self.create_subscription(
            JointState, "turntable/joint_states", self.on_feedback, qos_profile_sensor_data)
        self._entities = [
            self.pub_effort, self.pub_relay, self.pub_plan, self.pub_state, self.feedback_sub,
            self.create_subscription(JointState, "attitude/setpoint", self.on_setpoint,
                                     QoSProfile(depth=10)),
            self.create_service(Trigger, "~/reset", self.on_reset),
            self.create_service(SetBool, "~/enable", self.on_enable)]
        # every stream is numbered (recording/seq.py): the last layout dimension's label
        self._state_msg = self._make_state_msg()
        self._effort_msg = self._make_command_msg(Float64MultiArray)
        self._relay_msg = self._make_command_msg(Int8MultiArray)
        self.sent = {"effort": 0, "relay": 0, "state": 0, "plan": 0}
        self._relay_listened = True         # until the first diagnostics look
        self.get_logger().info(
            f"configured: {list(self.axes)} with '{self.section.core.controller_type}' at "
            f"{self.section.core.rate_hz:.0f} Hz (kernels ready in {self.kernel_ready_s:.2f} s"
            f"{'' if kernel.HAVE_NUMBA else ', numba absent: running them as Python'})")

    def activate(self):
        # bumpless, as a fresh start: a new loop that starts every axis on the first
        # sample it takes, with nothing from ahead of the deactivate (no sample, clock, command
        # or plan to catch up on or predict with). Setpoints an operator sent stay; an axis
        # that only held where it was holds where it is now.
        old, self.loop = self.loop, None
        self._build(self.section)
        if old is not None:         # a new epoch (controller/state's reset count) goes on
            self.loop.epoch, self.loop.missed = old.epoch + 1, old.missed
        self.measured = {}
        self.setpoint = {a: d for a, d in self.setpoint.items() if a in self.commanded}
        self._last_tick = None
        self.timer = self.create_timer(self.section.core.dt_s, self.on_tick)
        held = ", ".join(f"{a} {self.setpoint[a]:.4f} deg" for a in self.axes
                         if a in self.setpoint) or "none yet (hold where the axes are)"
        self.get_logger().info(f"active: controlling; setpoints {held}")

    def deactivate(self):
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None
        # zero torque and relay off at once (a plan in flight is replaced by the command),
        # then silence: the drive's loss action (brake by default) holds the axes
        n = len(self.axes)
        self._relay_listened = True
        self._publish([0.0] * n, [0] * n)
        self.get_logger().warning("inactive: zero torque and relay off sent, no commands "
                                  "until activate (the drive's loss action holds the axes)")
        self.publish_diagnostics()

    def release(self):
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None
        for e in self._entities:
            for destroy in (self.destroy_publisher, self.destroy_subscription,
                            self.destroy_service):
                if destroy(e):
                    break
        self._entities = []
        self.loop = None
        self.section = None

    @property
    def feedback_at(self):
        """Steady-clock time of the last good feedback (None: none yet)."""
        return self.loop.feedback_at

    @feedback_at.setter
    def feedback_at(self, t):
        """The last good feedback as arriving (and taken) at ``t``."""
        self.loop.feedback_at = self.loop.taken_at = t

    # --- configuration -----------------------------------------------------------------
    def _reset_all(self):
        """Reset every axis on its current measurement (bumpless); a new epoch."""
        self.loop.reset()

    def _build(self, section):
        """Controllers of ``section`` in a new loop; the last sample carries over, and a
        loop that already ran restarts its controllers bumplessly on it."""
        old = getattr(self, "loop", None)
        self.controllers = [make_axis_controller(section.core) for _ in section.axes]
        self.loop = ControlLoop(self.controllers, section.core.dt_s, section.feedback_timeout_s,
                                hold_s=section.actuator_hold_s, plan_steps=section.plan_steps,
                                brake=section.actuator_loss_action == "brake")
        self._plan_msg = self._make_plan_msg(section) if section.plan_steps else None
        if old is not None:
            self.loop.measured, self.loop.feedback_at = old.measured, old.feedback_at
            self.loop.taken_at = old.taken_at
            self.loop.stale, self.loop.epoch = old.stale, old.epoch
            self.loop.missed = old.missed
        self.per_u = section.torque_per_u_nm()

    def on_set_parameters(self, params):
        refused = self.structural_change(params)
        if refused:
            return SetParametersResult(successful=False, reason=refused)
        values = values_of(self, self._names)
        for p in params:
            if p.name not in values:
                continue
            values[p.name] = param_value(p)
        try:
            section = controller_section(values)
        except ParameterError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        if self.loop is None or self._reconfigure:
            return SetParametersResult(successful=True)   # built at configure / activate
        # all or nothing: the new controllers start bumplessly on the current measurement
        self.section = section
        self._build(section)
        self._reset_all()
        return SetParametersResult(successful=True)

    # --- inputs ------------------------------------------------------------------------
    def on_feedback(self, msg):
        if self.loop is None:
            return          # queued before cleanup released the loop: nothing to take it
        # Stamped feedback must move forward: an older sample arriving after a newer one
        # (reordered) is refused, a repeated one (duplicated) dropped. Unstamped feedback
        # (stamp 0) is taken as it comes. Once feedback has lapsed (stale), any stamp is
        # taken again: a restarted source may run on another clock (sim time, a replay).
        st = msg.header.stamp
        stamp = st.sec * 1_000_000_000 + st.nanosec
        lapsed = (self.feedback_at is None or
                  time.monotonic() - self.feedback_at > self.section.feedback_timeout_s)
        if stamp and stamp <= self.feedback_stamp_ns and not lapsed:
            if stamp == self.feedback_stamp_ns:
                self.duplicates += 1
            else:
                self.counts["out_of_order"] += 1
            return
        try:
            pos = parse_joint_state(msg, self.axes, require_all=True)
        except RejectedInput as exc:
            self.counts[exc.kind] += 1
            return
        self.measured = {a: p * RAD2DEG for a, p in pos.items()}
        arrival = time.monotonic()
        sample_t = arrival
        if stamp:
            self.feedback_stamp_ns = stamp
            self.transport = time.time() - stamp * 1e-9
            # when it was taken, on the steady clock (the stamp is the plant's system time);
            # a stamp on another clock (sim time, a replay) dates it by its arrival
            if 0.0 <= self.transport <= STAMP_CLOCK_S:
                sample_t = arrival - self.transport
        eff = joint_efforts(msg, self.axes)
        applied = None if eff is None else [eff[a] / k for a, k in zip(self.axes, self.per_u)]
        self.loop.feedback([self.measured[a] for a in self.axes], arrival, sample_t, applied)

    def on_setpoint(self, msg):
        if self.section is None:
            return          # queued before cleanup: an unconfigured node has no range
        self.setpoints_received += 1
        try:
            pos = parse_joint_state(msg, self.axes, require_all=False)
        except RejectedInput as exc:
            self.counts["setpoint_rejected"] += 1
            self.get_logger().warn(f"setpoint refused: {exc}", throttle_duration_sec=1.0)
            return
        lo, hi = self.section.setpoint_min_deg, self.section.setpoint_max_deg
        for a, p in pos.items():
            d = p * RAD2DEG
            if d < lo or d > hi:
                self.counts["setpoint_clamped"] += 1
                self.get_logger().warn(f"setpoint {a} = {d:.4f} deg outside [{lo}, {hi}]: "
                                       "clamped", throttle_duration_sec=1.0)
                d = min(hi, max(lo, d))
            self.setpoint[a] = d
            self.commanded.add(a)

    # --- services ----------------------------------------------------------------------
    def on_reset(self, request, response):
        if self.loop is None:
            response.success = False
            response.message = "not configured: nothing to reset"
            return response
        if not self.measured:
            response.success = False
            response.message = "no feedback yet: nothing to reset on"
            return response
        self._reset_all()
        response.success = True
        response.message = "observer and differentiator reset on the current measurement"
        return response

    def on_enable(self, request, response):
        if self.loop is None:
            response.success = False
            response.message = "not configured"
            return response
        if request.data and not self.enabled:
            self._reset_all()
        self.enabled = bool(request.data)
        response.success = True
        response.message = "enabled" if self.enabled else "disabled: zero output"
        return response

    # --- the loop ----------------------------------------------------------------------
    def on_tick(self):
        if self.timer is None:
            return          # queued before deactivate destroyed the timer: nothing more is sent
        now = time.monotonic()
        if self._last_tick is not None:
            period = now - self._last_tick
            self.periods.append(period)
            if period > 1.5 * self.section.core.dt_s:
                self.overruns += 1
            if len(self.periods) > 5000:
                del self.periods[:2500]
        self._last_tick = now
        if not self.loop.fresh(now):
            # after a stall of this process the timer runs ahead of the samples queued
            # meanwhile: take them now, so the tick judges the newest one
            self._take_queued_feedback()
        n = len(self.axes)
        for a in self.axes:
            if a not in self.setpoint and a in self.measured:
                # no setpoint yet: hold where we are, within the allowed range
                lo, hi = self.section.setpoint_min_deg, self.section.setpoint_max_deg
                self.setpoint[a] = min(hi, max(lo, self.measured[a]))
        if not self.enabled:
            self.stale = not self.loop.fresh(now)
            self._publish([0.0] * n, [0] * n)
            return
        # staleness, resume, catch-up, one correction per sample: core/loop_kernel.py
        us = self.loop.tick(now, [self.setpoint.get(a, 0.0) for a in self.axes])
        if us is None:
            if not self.stale:
                self.get_logger().error("feedback stale: zero torque, relay off")
            self.stale = True
            self._publish([0.0] * n, [0] * n)
            return
        self.stale = False
        if self.loop.faulted:
            self.get_logger().error("non-finite command or controller state: zero torque, "
                                    "relay off, controllers re-initialised",
                                    throttle_duration_sec=1.0)
            if time.monotonic() - self._diag_at > FAULT_REPORT_S:
                self.publish_diagnostics()      # ERROR now, not at the next report
        if self.loop.resumed and self.ticks:
            self.get_logger().info("feedback back: control resumed")
        torques = [u * k for u, k in zip(us, self.per_u)]
        relays = [c.relay_state for c in self.controllers]
        self._publish(torques, relays)
        if self._plan_msg is not None and self.loop.plans is not None:   # none after a fault
            self._publish_plan(self.loop.plans)
        age = math.nan
        if self.feedback_stamp_ns:
            # feedback-to-command latency: from the sample's stamp (the plant's clock, the
            # same host's) to the command computed from it
            age = time.time() - self.feedback_stamp_ns * 1e-9
            self.ages.append(age)
            if len(self.ages) > 5000:
                del self.ages[:2500]
        self.ticks += 1
        self._publish_state(torques, self.loop.steps, self.loop.sample_step, age,
                            self.transport)

    def _take_queued_feedback(self):
        """Every sample waiting in the feedback subscription's queue, in order, through
        :meth:`on_feedback` (what the executor would do after this tick)."""
        sub = self.feedback_sub
        while True:
            with sub.handle:
                taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is None:
                return
            self.on_feedback(taken[0])

    def _publish(self, torques, relays):
        # one message object per topic, refilled every tick (building one costs more than
        # the step); the relay topic only while a node other than a recorder subscribes (a
        # plant in relay mode): each publish to a matched reader is tens of microseconds
        self._effort_msg.data = torques
        self._effort_msg.layout.dim[-1].label = seq_label(self.sent["effort"])
        self.sent["effort"] += 1
        self.pub_effort.publish(self._effort_msg)
        if self._relay_listened:
            self._relay_msg.data = relays
            self._relay_msg.layout.dim[-1].label = seq_label(self.sent["relay"])
            self.sent["relay"] += 1
            self.pub_relay.publish(self._relay_msg)

    def _publish_plan(self, plans):
        data = []
        for plan, k in zip(plans, self.per_u):
            data.extend((plan * k).tolist())
        self._plan_msg.data = data
        self._plan_msg.layout.dim[-1].label = seq_label(self.sent["plan"])
        self.sent["plan"] += 1
        self.pub_plan.publish(self._plan_msg)

    def _make_plan_msg(self, section):
        """turntable/effort_plan: per axis the torques [N m] of the next ``plan_steps``
        periods, the command itself first (docs/ros_contract.md)."""
        m = Float64MultiArray()
        n, h = len(section.axes), section.plan_steps
        m.layout.dim = [MultiArrayDimension(label="axis:" + ",".join(section.axes), size=n,
                                            stride=n * h),
                        MultiArrayDimension(label=f"period_s:{section.core.dt_s!r}", size=h,
                                            stride=h),
                        MultiArrayDimension(label=seq_label(0), size=1, stride=1)]
        return m

    def _make_command_msg(self, cls):
        m = cls()
        n = len(self.axes)
        m.layout.dim = [MultiArrayDimension(label="axis:" + ",".join(self.axes), size=n,
                                            stride=n),
                        MultiArrayDimension(label=seq_label(0), size=1, stride=1)]
        return m

    def _make_state_msg(self):
        m = Float64MultiArray()
        m.layout.dim = [MultiArrayDimension(label="axis:" + ",".join(self.axes),
                                            size=len(self.axes),
                                            stride=len(self.axes) * len(STATE_COLUMNS)),
                        MultiArrayDimension(label="field:" + ",".join(STATE_COLUMNS),
                                            size=len(STATE_COLUMNS), stride=len(STATE_COLUMNS)),
                        MultiArrayDimension(label=seq_label(0), size=1, stride=1)]
        return m

    def _publish_state(self, torques, steps, sample_step, age, transport):
        stamp = self.get_clock().now().nanoseconds * 1e-9
        row = []
        applied = self.loop.applied_used
        for k, (a, c) in enumerate(zip(self.axes, self.controllers)):
            row.append(stamp)
            row.extend(c.state())
            row.extend((torques[k], self.setpoint.get(a, 0.0), self.measured.get(a, 0.0),
                        float(steps), float(sample_step), float(self.loop.epoch), age,
                        transport, math.nan if applied[k] is None else applied[k]))
        self._state_msg.data = row
        self._state_msg.layout.dim[-1].label = seq_label(self.sent["state"])
        self.sent["state"] += 1
        self.pub_state.publish(self._state_msg)

    # --- health ------------------------------------------------------------------------
    def loop_stats(self):
        p = sorted(self.periods)
        if not p:
            return {}
        dt = self.section.core.dt_s
        err = sorted(abs(x - dt) for x in p)

        def q(a, f):
            return a[min(len(a) - 1, int(f * len(a)))]
        out = {"rate_hz": len(p) / sum(p), "period_err_p50_us": q(err, 0.5) * 1e6,
               "period_err_p99_us": q(err, 0.99) * 1e6, "period_err_max_us": err[-1] * 1e6}
        if self.ages:
            ages = sorted(self.ages)
            out.update(latency_p50_us=q(ages, 0.5) * 1e6, latency_p99_us=q(ages, 0.99) * 1e6)
        return out

    def publish_diagnostics(self):
        if not self.active:
            self._publish_idle_status()
            return
        # relay commands go out while a node other than a recorder or the mirror subscribes
        # (a plant in relay mode, an operator's echo of an unmirrored loop): for a recording
        # they would repeat the relay column of controller/state, at 500 messages a second
        self._relay_listened = any(i.node_name not in RECORDERS for i in
                                   self.get_subscriptions_info_by_topic(self.pub_relay.topic_name))
        st = DiagnosticStatus(name="adrc_attitude: controller", hardware_id="turntable")
        # levels come from rates over the last DIAG_WINDOW_S, so a burst raises WARN and its
        # end clears it; the lifetime counters stay in the values
        now = self._diag_at = time.monotonic()
        rejected_total = sum(v for k, v in self.counts.items() if k != "setpoint_clamped")
        snap = (now, rejected_total, self.counts["setpoint_clamped"], self.setpoints_received,
                self.loop.non_finite)
        self._diag_window.append(snap)
        while len(self._diag_window) > 2 and now - self._diag_window[1][0] >= DIAG_WINDOW_S:
            self._diag_window.popleft()
        t_a, rej_a, clamp_a, _, nonfin_a = self._diag_window[0]
        # a non-finite output in the window (or in this report, the first of a fault)
        faulted = self.loop.non_finite > (nonfin_a if len(self._diag_window) > 1 else 0)
        span = max(now - t_a, 1e-3)
        rejected = (rejected_total - rej_a) / span if len(self._diag_window) > 1 \
            else float(rejected_total)
        clamped = (self.counts["setpoint_clamped"] - clamp_a) / span \
            if len(self._diag_window) > 1 else float(self.counts["setpoint_clamped"])
        # setpoints over the last report interval: a flood
        prev = (self._diag_window[-2] if len(self._diag_window) > 1
                else (self._t_start, 0, 0, 0, 0))
        sp_rate = (self.setpoints_received - prev[3]) / max(now - prev[0], 1e-3)
        flood = sp_rate > SETPOINT_FLOOD_HZ
        if faulted:
            st.level, st.message = DiagnosticStatus.ERROR, (
                "non-finite command or controller state: zero torque, relay off, "
                "controllers re-initialised")
        elif self.stale:
            st.level, st.message = DiagnosticStatus.ERROR, "feedback stale: zero torque"
        elif not self.enabled:
            st.level, st.message = DiagnosticStatus.WARN, "disabled: zero output"
        elif flood:
            st.level, st.message = DiagnosticStatus.WARN, (
                f"setpoint flood: {sp_rate:.0f} setpoints/s (the loop shares the CPU with them)")
        elif rejected or clamped:
            st.level, st.message = DiagnosticStatus.WARN, (
                f"inputs rejected ({rejected:.1f}/s) or clamped ({clamped:.1f}/s) in the last "
                f"{DIAG_WINDOW_S:g} s")
        else:
            st.level, st.message = DiagnosticStatus.OK, "controlling"
        vals = dict(self.counts)
        vals.update(rejected_per_s=round(rejected, 2), clamped_per_s=round(clamped, 2),
                    setpoints_per_s=round(sp_rate, 1))
        vals.update(duplicates=self.duplicates, setpoints_received=self.setpoints_received,
                    ticks=self.ticks, overruns=self.overruns, missed_cycles=self.loop.missed,
                    non_finite_outputs=self.loop.non_finite,
                    enabled=self.enabled, lifecycle_state=self.lifecycle_state,
                    controller_type=self.section.core.controller_type,
                    scheduling=realtime.describe())
        vals.update({k: round(v, 3) for k, v in self.loop_stats().items()})
        st.values = [KeyValue(key=k, value=str(v)) for k, v in vals.items()]
        msg = DiagnosticArray(status=[st])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)

    def _publish_idle_status(self):
        """/diagnostics while not active: WARN, the lifecycle state, no commands sent."""
        state = self.lifecycle_state
        text = {"unconfigured": "unconfigured: no commands (configure, then activate)",
                "inactive": "inactive: no commands; zero torque and relay off were sent, "
                            "the drive's loss action holds the axes"}
        st = DiagnosticStatus(name="adrc_attitude: controller", hardware_id="turntable",
                              level=DiagnosticStatus.WARN,
                              message=text.get(state, f"{state}: no commands"))
        vals = {"lifecycle_state": state, "scheduling": realtime.describe()}
        if self.config_error is not None:
            vals["configure_error"] = str(self.config_error)
        st.values = [KeyValue(key=k, value=str(v)) for k, v in vals.items()]
        msg = DiagnosticArray(status=[st])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)


def main(args=None):
    sys.exit(spin_node(ControllerNode, args))


if __name__ == "__main__":
    main()
