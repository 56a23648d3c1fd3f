# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``sequencer``: plays a phase file's setpoint schedule on ``attitude/setpoint``, then exits.

Waits (up to ``wait_for_controller_s``) until the nodes ``wait_for_nodes`` (the controller)
subscribe, so no setpoint is lost, then at ``times_s[k]`` after its start sends every axis
to ``targets_deg.<axis>[k]``
and repeats the current targets at 2 Hz (reliable, transient-local: a late joiner gets the
latest). ``schedule/start`` (a latched Header) says when schedule time 0 was: the plant
times its disturbance events on it, and a recording is scored on it. Exits after
``duration_s``.
"""
import math
import sys
import time

from rcl_interfaces.msg import ParameterType
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from adrc_attitude.sim.schedule import schedule_section
from adrc_attitude.base.ros import declare, spin_node, values_of


WAIT_POLL_S = 0.05          # [s] how often the subscriber is looked for until the start


class SequencerNode(Node):
    def __init__(self, **kw):
        super().__init__("sequencer", **kw)
        S = ParameterType
        declare(self, "axes", (), "axes of the schedule", ptype=S.PARAMETER_STRING_ARRAY)
        declare(self, "duration_s", 10.0, "[s] length of the phase; the node exits after it")
        declare(self, "times_s", (), "[s] schedule times from the start",
                ptype=S.PARAMETER_DOUBLE_ARRAY)
        declare(self, "wait_for_controller_s", 10.0, "[s] wait this long for the subscriber")
        declare(self, "wait_for_nodes", ("controller",),
                "start once these nodes subscribe to attitude/setpoint (empty: any subscriber)",
                ptype=S.PARAMETER_STRING_ARRAY)
        axes = values_of(self, ["axes"])["axes"]
        for a in axes:
            declare(self, f"targets_deg.{a}", (), f"[deg] target of {a} at each schedule time",
                    ptype=S.PARAMETER_DOUBLE_ARRAY)
        v = values_of(self, ["axes", "duration_s", "times_s", "wait_for_controller_s"] +
                      [f"targets_deg.{a}" for a in axes])
        self.schedule = schedule_section({
            "axes": list(v["axes"]), "duration_s": v["duration_s"], "times_s": list(v["times_s"]),
            "targets_deg": {a: list(v[f"targets_deg.{a}"]) for a in axes}})
        self.wait_s = v["wait_for_controller_s"]
        self.wait_for = set(values_of(self, ["wait_for_nodes"])["wait_for_nodes"])
        # transient local: a late joiner gets the latest; depth 10 (5 s at 2 Hz) so that a
        # subscriber stalled for a second still gets every one
        qos = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pub = self.create_publisher(JointState, "attitude/setpoint", qos)
        self.pub_start = self.create_publisher(
            Header, "schedule/start",
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.start = None
        self.sent = 0
        self.next_k = 0
        self.current = None
        self.done = False
        self.created = time.monotonic()
        # nothing polls once the schedule runs: a timer set for each next setpoint (and
        # the end), the 2 Hz repeat; before it, a look for the subscriber at 20 Hz
        self.wait_timer = self.create_timer(WAIT_POLL_S, self.on_wait)
        self.event_timer = None
        self._spent = []                    # fired one-shot timers, destroyed later
        self.create_timer(0.5, self.republish)

    def _send(self):
        # the stamp is when this target took effect (its schedule time), also on repeats, so
        # a listener that joins late still knows the schedule's time base
        msg = JointState(name=list(self.schedule.axes),
                         position=[math.radians(x) for x in self.current])
        msg.header.stamp = self.current_stamp
        # the stream's number (docs/ros_contract.md)
        msg.header.frame_id = f"seq:{self.sent}"
        self.sent += 1
        self.pub.publish(msg)

    def on_wait(self):
        now = time.monotonic()
        ready = self._subscriber_ready()
        if not ready and now - self.created <= self.wait_s:
            return
        self.wait_timer.cancel()
        self.start = now
        self.pub_start.publish(Header(stamp=self.get_clock().now().to_msg(),
                                      frame_id="schedule"))
        if ready:
            self.get_logger().info("schedule started")
        else:
            self.get_logger().warn(
                f"schedule started after {self.wait_s} s without "
                f"{sorted(self.wait_for - self._subscribers()) or 'a subscriber'} "
                "subscribed to attitude/setpoint")
        self.on_event()

    def on_event(self):
        """Send what is due, then set a timer for the next setpoint or the end."""
        t = time.monotonic() - self.start
        sch = self.schedule
        while self.next_k < len(sch.times_s) and t >= sch.times_s[self.next_k]:
            self.current = [sch.targets_deg[a][self.next_k] for a in sch.axes]
            lag_ns = int((t - sch.times_s[self.next_k]) * 1e9)
            self.current_stamp = (self.get_clock().now() - Duration(nanoseconds=lag_ns)).to_msg()
            self.next_k += 1
            self._send()
        if t >= sch.duration_s:
            self.done = True
            return
        nxt = sch.times_s[self.next_k] if self.next_k < len(sch.times_s) else sch.duration_s
        for old in self._spent:
            self.destroy_timer(old)
        self._spent = []
        if self.event_timer is not None:
            self.event_timer.cancel()
            self._spent.append(self.event_timer)
        self.event_timer = self.create_timer(max(nxt - t, 1e-4), self.on_event)

    def _subscriber_ready(self):
        # a volatile subscriber that matches late misses the first setpoint: wait for the
        # one that matters, not for any listener (a recorder, the bench)
        if not self.wait_for:
            return self.pub.get_subscription_count() > 0
        return self.wait_for <= self._subscribers()

    def _subscribers(self):
        return {i.node_name for i in self.get_subscriptions_info_by_topic(self.pub.topic_name)}

    def republish(self):
        if self.current is not None:
            self._send()


def main(args=None):
    sys.exit(spin_node(SequencerNode, args, until=lambda node: node.done))


if __name__ == "__main__":
    main()
