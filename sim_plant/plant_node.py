# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``plant``: the simulated mock-up as a ROS 2 node, a thin shell around ``sim_plant.Plant``.

Runs the plant core in real time on its own substep (the timer fires at the sensor rate and
integrates as many substeps as wall time has advanced; held still until the first
command), applies the latest command (torque, or relay state for the on/off actuator; if
commands stop for ``command_timeout_s``, its ``loss_action``: brake to rest, or coast; a
torque plan on ``turntable/effort_plan`` is
followed to its end instead, :mod:`sim_plant.drive`), publishes the measured joint states while a
command holds, and its true state and disturbance for scoring only.
"""
import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Vector3Stamped
from rcl_interfaces.msg import ParameterType, SetParametersResult
from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header, Int8MultiArray

from adrc_attitude.base import realtime
from adrc_attitude.base.managed import ManagedNode
from adrc_attitude.base.ros import declare, declare_from, declare_realtime, spin_node, values_of
from adrc_attitude.base.typed import require
from .config import PlantConfig
from . import kernel
from .drive import Drive
from .plant import COMMAND_TIMEOUT_S, MAX_CATCH_UP_S, Plant

# An injected disturbance beyond this [N m] is refused as not physical (and so that no
# injection can overflow the integration): 1e4 N m is 50x the largest torque limit here.
MAX_INJECT_NM = 1e4
RAD2DEG = 180.0 / math.pi
REST_DEG_S = 0.05          # a braked axis is at rest below this rate
LOSS_TEXT = {"brake": "braking to rest", "coast": "zero torque, coasting"}


class PlantNode(ManagedNode):
    """The simulated mock-up under the ROS 2 lifecycle (managed.py): configure builds the
    world from the parameters, activate runs it in real time, deactivate pauses it (no
    time passes, commands are ignored, nothing is published but diagnostics)."""

    def __init__(self, **kw):
        super().__init__("plant", **kw)
        self._names = declare_from(self, PlantConfig,
                                   element_hints={"axes": str, "disturbance_axes": str})
        declare(self, "command_axes", (), "axes of the command arrays, in order (empty: axes)",
                ptype=ParameterType.PARAMETER_STRING_ARRAY)
        declare(self, "command_timeout_s", COMMAND_TIMEOUT_S,
                "[s] no command for this long: the loss_action (brake or coast)")
        declare(self, "truth_rate_hz", 200.0, "[Hz] rate of plant/truth (scoring only)")
        declare(self, "events_clock", "schedule",
                "clock of event_times_s: 'schedule' (from the time schedule/start names; "
                "none happens before one does) or 'plant' (from the first command)")
        self.realtime = declare_realtime(self)      # applied by spin_node once built
        self.plant = None
        self.timer = None
        self._entities = []
        self._paused_at = None              # when deactivate paused a running world
        self.add_on_set_parameters_callback(self.on_set_parameters)
        self.pub_diag = self.create_publisher(
            DiagnosticArray, "/diagnostics", QoSProfile(depth=10))
        self.create_timer(0.5, self.publish_diagnostics)
        self.start()

    def on_set_parameters(self, params):
        if self.configured and any(p.name != "autostart" for p in params):
            return SetParametersResult(successful=False, reason=(
                "the plant's parameters are read at configure: cleanup, set, configure"))
        return SetParametersResult(successful=True)

    # --- lifecycle (managed.py) ----------------------------------------------------------
    def configure(self):
        self.cfg = PlantConfig.from_mapping(values_of(self, self._names))
        extra = values_of(self, ["command_axes", "command_timeout_s", "truth_rate_hz",
                                 "events_clock"])
        cmd_axes = tuple(extra["command_axes"]) or self.cfg.axes
        for a in cmd_axes:
            require(a in self.cfg.axes, "command_axes", "each must be one of axes", a)
        require(extra["command_timeout_s"] > 0, "command_timeout_s", "must be > 0",
                extra["command_timeout_s"])
        require(extra["truth_rate_hz"] > 0, "truth_rate_hz", "must be > 0",
                extra["truth_rate_hz"])
        require(extra["events_clock"] in ("schedule", "plant"), "events_clock",
                "must be 'schedule' or 'plant'", extra["events_clock"])
        self.events_on_schedule = extra["events_clock"] == "schedule"
        self.schedule_at = None             # steady-clock time of schedule time 0
        self.cmd_idx = [self.cfg.axes.index(a) for a in cmd_axes]
        self.cmd_timeout = extra["command_timeout_s"]
        kernel.warm()                       # compiled or loaded now, not on the first tick
        self.plant = Plant(self.cfg)
        if self.events_on_schedule:
            self.plant.shift_events(math.inf)   # until a schedule starts
        self.rejected = 0
        self.paused_s = 0.0                 # simulated time dropped after long stalls
        self.drive = Drive(self.cmd_timeout)
        self.brake = None                   # [sim time set in, |rate| then, to rest] braking
        self.brakes = 0                     # times the drive set in braking
        self.last_brake = None              # (|rate| [deg/s], to rest [s]) of the last stop
        self.closed = False                 # a command has come: the clock runs
        self._paused_at = None
        self.pub_js = self.create_publisher(JointState, "turntable/joint_states",
                                            qos_profile_sensor_data)
        # reliable, 2 s of history: a subscriber (the recorder) stalled for 1 s loses nothing
        self.pub_truth = self.create_publisher(
            JointState, "plant/truth",
            QoSProfile(depth=min(5000, int(2.0 * extra["truth_rate_hz"]) + 1)))
        if self.cfg.actuator_mode == "relay":
            cmd = [self.create_subscription(Int8MultiArray, "turntable/relay_command",
                                            self.on_command, qos_profile_sensor_data)]
        else:
            cmd = [self.create_subscription(Float64MultiArray, "turntable/effort_command",
                                            self.on_command, qos_profile_sensor_data),
                   self.create_subscription(Float64MultiArray, "turntable/effort_plan",
                                            self.on_plan, qos_profile_sensor_data)]
        self.cmd_sub = cmd[0]
        self._entities = [self.pub_js, self.pub_truth, *cmd,
                          self.create_subscription(Vector3Stamped, "plant/disturbance",
                                                   self.on_disturbance, QoSProfile(depth=10)),
                          self.create_subscription(
                              Header, "schedule/start", self.on_schedule_start,
                              QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))]
        self.truth_every = max(1, int(round(self.cfg.sensor_rate_hz / extra["truth_rate_hz"])))
        self.ticks = 0
        self.truth_ticks = 0
        self.truths = 0
        self.js = JointState(name=list(self.cfg.axes))
        self.truth = JointState(name=list(self.cfg.axes))
        self.t0 = time.monotonic()

    def activate(self):
        if self._paused_at is not None:     # resumed: the paused time never happened
            gap = time.monotonic() - self._paused_at
            self.t0 += gap
            if self.schedule_at is not None:
                self.schedule_at += gap
            self._paused_at = None
        self.timer = self.create_timer(1.0 / self.cfg.sensor_rate_hz, self.on_tick)

    def deactivate(self):
        self.advance_to(time.monotonic())
        self._paused_at = time.monotonic()
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None
        self.get_logger().warning("inactive: the simulated world is paused")

    def release(self):
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None
        for e in self._entities:
            if not self.destroy_publisher(e):
                self.destroy_subscription(e)
        self._entities = []
        self.plant = None

    def on_command(self, msg):
        if not self.active:                 # a paused world takes no command
            return
        data = list(msg.data)
        if len(data) != len(self.cmd_idx) or not all(math.isfinite(x) for x in data):
            self.rejected += 1
            return
        values = [0.0] * self.plant.n
        for i, v in zip(self.cmd_idx, data):
            values[i] = v
        now = time.monotonic()
        # The world runs up to now with what was held: the command acts from when it
        # arrived. After a stall of this process the queued commands arrive together; the
        # newest must not be applied to the time missed before it (a relay pulse at full
        # authority held over a 100 ms stall moved an axis by 0.1 deg in a fault test).
        self.advance_to(now)
        self.drive.take(values, now)
        self.closed = True

    def on_plan(self, msg):
        """A torque plan: ``layout.dim[0]`` the axes (``command_axes``' count), ``dim[1]``
        labelled ``period_s:P`` with the steps, ``data`` per axis its steps [N m], step 0
        the command itself (docs/ros_contract.md). Followed from its arrival."""
        if not self.active:
            return
        plan = parse_plan(msg, len(self.cmd_idx))
        if plan is None:
            self.rejected += 1
            return
        period, steps = plan
        if self.cmd_idx == list(range(self.plant.n)):
            rows = steps                    # the command's axes are the plant's, in order
        else:
            rows = []
            for step in steps:
                values = [0.0] * self.plant.n
                for i, v in zip(self.cmd_idx, step):
                    values[i] = v
                rows.append(values)
        now = time.monotonic()
        self.advance_to(now)
        self.drive.take(rows[0], now, rows, period)
        self.closed = True

    def on_disturbance(self, msg):
        if not self.active:
            return
        v = {"rx": msg.vector.x, "ry": msg.vector.y, "rz": msg.vector.z}
        if not all(math.isfinite(x) and abs(x) <= MAX_INJECT_NM for x in v.values()):
            self.rejected += 1
            self.get_logger().warn(f"plant/disturbance refused: {v} (finite, |x| <= "
                                   f"{MAX_INJECT_NM:g} N m)", throttle_duration_sec=1.0)
            return
        self.advance_to(time.monotonic())            # acts from when it arrived
        self.plant.inject([v[a] for a in self.cfg.axes])

    def on_schedule_start(self, msg):
        """Schedule time 0 was at ``msg.stamp`` (this host's clock): the disturbance events
        happen at their times from then (``events_clock: schedule``)."""
        if self.plant is None:
            return          # queued before cleanup released the plant
        st = msg.stamp.sec + msg.stamp.nanosec * 1e-9
        if not math.isfinite(st) or abs(time.time() - st) > 3600.0:
            self.rejected += 1
            self.get_logger().warn(f"schedule/start refused: stamp {st} is not this host's "
                                   "time", throttle_duration_sec=1.0)
            return
        self.schedule_at = time.monotonic() - (time.time() - st)
        self._anchor_events()

    def _anchor_events(self):
        if self.events_on_schedule and self.schedule_at is not None:
            self.plant.shift_events(self.schedule_at - self.t0)

    def advance_to(self, now):
        """Integrate the substeps due by ``now`` (monotonic) with the held command, which
        gives way to the loss action where it times out."""
        p = self.plant
        if not self.closed:
            # no loop closed yet: the mock-up is held still and its clock does not run, so a
            # phase starts from its initial conditions whenever the controller comes up
            self.t0 = now
            self._anchor_events()
        due = int((now - self.t0) / p.h) - p.k
        if due * p.h > MAX_CATCH_UP_S:            # a long stall: pause, do not spiral
            self.paused_s += due * p.h - MAX_CATCH_UP_S
            self.t0 += due * p.h - MAX_CATCH_UP_S
            self._anchor_events()
            due = int(MAX_CATCH_UP_S / p.h)
        was = self.drive.timed_out
        for n, values in self.drive.segments(p.k, p.k + due, self.t0, p.h):
            p.command(values)               # None: none holds, the loss action
            if values is None and p.braking:
                self._brake(n)
            else:
                self.brake = None
                p.run(n)
        if self.drive.timed_out and not was:
            self.get_logger().warn(f"commands stopped: {LOSS_TEXT[self.cfg.loss_action]}")

    def _brake(self, n):
        """``n`` substeps of the drive braking, a sensor period at a time, timing the stop on
        the simulated clock (the diagnostics' ``brake_*``: what the drive did, whenever
        this process got to run it)."""
        p = self.plant
        if self.brake is None:              # the brake sets in
            self.brake = [p.t, max(abs(w) for w in p.rate) * RAD2DEG, None]
            self.brakes += 1
        while n > 0:
            k = min(n, p.sensor_every)
            p.run(k)
            n -= k
            if self.brake[2] is None and max(abs(w) for w in p.rate) * RAD2DEG < REST_DEG_S:
                self.brake[2] = p.t - self.brake[0]
                self.last_brake = tuple(self.brake[1:])

    def on_tick(self):
        if self.timer is None:
            return          # queued before deactivate destroyed the timer
        self.advance_to(time.monotonic())
        if self.drive.timed_out:
            # Silent while no command holds (until the first, and once commands stop for
            # command_timeout_s; the world moves on, plant/truth goes on): a controller that
            # took a measurement before its commands reach the plant closes a loop that is
            # open, and its observer winds up. A controller publishes zero torque while it
            # has no feedback, so its first command that arrives opens the feedback: a
            # handshake. Discovery runs each way on its own time: a restarted plant's first
            # feedback came 0.5-0.7 s ahead of the first command reached it (the step back
            # overshot by 0.17-0.25 deg), and a restarted controller's commands reached the
            # running plant 1.8 s after its feedback started (an oscillation of 1.7 deg).
            self._publish_truth()
            return
        p = self.plant
        stamp = self.get_clock().now().to_msg()
        self.js.header.stamp = stamp
        # the stream's number (docs/ros_contract.md)
        self.js.header.frame_id = f"seq:{self.ticks}"
        self.js.position = [m[0] for m in p.measured]
        self.js.velocity = [m[1] for m in p.measured]
        # the drive's report: its torque setpoint over the sample's interval, mean [N m]
        self.js.effort = p.applied
        self.pub_js.publish(self.js)
        self.ticks += 1
        self._publish_truth(stamp)

    def _publish_truth(self, stamp=None):
        """plant/truth at truth_rate_hz of the ticks (scoring only; published whether the
        measurement is or not)."""
        self.truth_ticks += 1
        if self.truth_ticks % self.truth_every:
            return
        p = self.plant
        self.truth.header.stamp = stamp or self.get_clock().now().to_msg()
        self.truth.header.frame_id = f"seq:{self.truths}"
        self.truths += 1
        self.truth.position = list(p.angle)
        self.truth.velocity = list(p.rate)
        # effort carries the true disturbance torque I*a_d [N m] (friction included)
        self.truth.effort = [a * i for a, i in zip(p.dist_acc, p.inertia)]
        self.pub_truth.publish(self.truth)

    def publish_diagnostics(self):
        st = DiagnosticStatus(name="adrc_attitude: plant", hardware_id="sim_plant")
        if not self.active:
            st.level = DiagnosticStatus.WARN
            st.message = f"{self.lifecycle_state}: the simulated world is not running"
            st.values = [KeyValue(key="lifecycle_state", value=self.lifecycle_state),
                         KeyValue(key="scheduling", value=realtime.describe())]
            if self.config_error is not None:
                st.values.append(KeyValue(key="configure_error", value=str(self.config_error)))
            self._send_status(st)
            return
        st.level = DiagnosticStatus.WARN if self.drive.timed_out else DiagnosticStatus.OK
        st.message = (f"no command: {LOSS_TEXT[self.cfg.loss_action]}" if self.drive.timed_out
                      else "simulating")
        st.values = [KeyValue(key="sim_time_s", value=f"{self.plant.t:.3f}"),
                     KeyValue(key="rejected_commands", value=str(self.rejected)),
                     KeyValue(key="sim_paused_s", value=f"{self.paused_s:.3f}"),
                     KeyValue(key="brakes", value=str(self.brakes)),
                     # the readers matched to plant/truth (a recorder, a scorer): discovery
                     # of a restarted plant can take seconds, and until a recorder is among
                     # them its bag gets none of this plant's truth
                     KeyValue(key="truth_readers",
                              value=str(self.pub_truth.get_subscription_count())),
                     KeyValue(key="scheduling", value=realtime.describe()),
                     KeyValue(key="lifecycle_state", value=self.lifecycle_state)]
        if self.last_brake is not None:
            st.values += [KeyValue(key="brake_from_deg_s", value=f"{self.last_brake[0]:.3f}"),
                          KeyValue(key="brake_to_rest_s", value=f"{self.last_brake[1]:.4f}")]
        self._send_status(st)

    def _send_status(self, st):
        msg = DiagnosticArray(status=[st])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)


def parse_plan(msg, n_axes):
    """``(period_s, steps)`` of a plan message (``steps``: per step the axes' torques), or
    None where it is not one for ``n_axes`` axes: the layout, the period, the element count,
    and every value finite."""
    dims = list(msg.layout.dim)
    if len(dims) < 2 or dims[0].size != n_axes or not dims[1].label.startswith("period_s:"):
        return None
    try:
        period = float(dims[1].label[len("period_s:"):])
    except ValueError:
        return None
    h = dims[1].size
    data = msg.data
    if not (math.isfinite(period) and period > 0.0) or h < 1 or len(data) != n_axes * h \
            or not all(map(math.isfinite, data)):
        return None
    return period, list(zip(*[data[j * h:(j + 1) * h] for j in range(n_axes)]))


def main(args=None):
    sys.exit(spin_node(PlantNode, args))


if __name__ == "__main__":
    main()
