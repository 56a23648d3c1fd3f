# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``recorder``: writes the graph's topics to a rosbag2-compatible MCAP bag.

Subscribes with serialized (raw) subscriptions to every topic it discovers (or those in
``topics``), each with the reliability and durability its publishers offer, and hands the
CDR bytes to :class:`adrc_attitude.recording.bag.BagWriter`. On SIGINT/SIGTERM the bag is
finished (summary, indexes, ``metadata.yaml``). Log time is the receive time [ns] the
middleware stamped on arrival.

The subscriptions live on a second node, ``<name>_reader``, that no executor spins: a
timer (``take_period_s``) takes what DDS has queued for them, so the process wakes 50
times a second rather than once per message (a bench run sends ~2,200 a second). DDS
keeps the messages meanwhile in each reader's history (4000 deep). Each take writes, in
receive order, what arrived before it began; later arrivals wait for the next take, so the
bag's log times never run backwards across topics. ``take_period_s: 0`` takes each
message in its own callback instead (the recorder bench compares the two).
"""
import importlib
import os
import sys
import time

from rcl_interfaces.msg import ParameterType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from adrc_attitude.recording.bag import BagWriter
from adrc_attitude.recording.msgdefs import message_definition
from adrc_attitude.base.ros import declare, spin_node, values_of
from adrc_attitude.base.topics import MIRROR_NODES, loop_name, public_name


def message_class(type_name):
    pkg, sub, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{sub}"), name)


# 2 s of every topic at a bench run's highest rate (500 Hz) and more
READER_DEPTH = 4000


def reader_qos(infos, depth):
    """A reader's QoS that matches every publisher in ``infos``: reliable and transient-local
    only where all of them offer it, ``depth`` deep."""
    reliable = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos)
    latched = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
    return QoSProfile(depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE if reliable
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


def qos_yaml(infos):
    """The publishers' offered QoS profiles as rosbag2 stores them (a YAML list)."""
    out = []
    for i in infos:
        q = i.qos_profile
        out.append({"history": int(q.history), "depth": int(q.depth),
                    "reliability": int(q.reliability), "durability": int(q.durability),
                    "deadline": {"sec": 0, "nsec": 0}, "lifespan": {"sec": 0, "nsec": 0},
                    "liveliness": int(q.liveliness),
                    "liveliness_lease_duration": {"sec": 0, "nsec": 0},
                    "avoid_ros_namespace_conventions": False})
    import yaml
    return yaml.safe_dump(out, sort_keys=False) if out else ""


class RecorderNode(Node):
    def __init__(self, **kw):
        super().__init__("recorder", **kw)
        declare(self, "topics", (), "topics to record (empty: every topic discovered)",
                ptype=ParameterType.PARAMETER_STRING_ARRAY)
        declare(self, "output_dir", "", "bag directory to create (empty: runs/bag-<time>)")
        declare(self, "chunk_size_bytes", 16384,
                "MCAP chunk size: the most a kill can lose (16 KiB ~ 57 ms of a bench run)")
        declare(self, "discovery_period_s", 0.5, "[s] how often new topics are looked for")
        declare(self, "take_period_s", 0.02,
                "[s] how often queued messages are taken and written (0: a callback per "
                "message)", float_range=(0.0, 0.5))
        v = values_of(self, ["topics", "output_dir", "chunk_size_bytes", "discovery_period_s",
                             "take_period_s"])
        self.wanted = set(v["topics"])
        out = v["output_dir"] or os.path.join("runs", time.strftime("bag-%Y%m%d-%H%M%S"))
        self.bag = BagWriter(out, chunk_size=v["chunk_size_bytes"])
        self.subs = {}            # DDS topic -> (name in the bag, subscription)
        self.names = set()        # the names in the bag
        self.pending = []         # (received, topic, data, sent) that came after a take began
        self.per_message = v["take_period_s"] == 0.0
        self.reader = None if self.per_message else Node(
            f"{self.get_name()}_reader", context=self.context, start_parameter_services=False,
            enable_rosout=False)
        self.discover()
        self.create_timer(v["discovery_period_s"], self.discover)
        if not self.per_message:
            self.create_timer(v["take_period_s"], self.take)
        self.get_logger().info(f"recording to {out}")

    def discover(self):
        found = self.get_topic_names_and_types()
        present = {t for t, _ in found}
        for topic, types in found:
            # a loop topic is recorded under its public name (base/topics.py); its public
            # copy, which only the mirror publishes, is left out: the bag holds the loop's
            # own. What the mirror brings in from another domain (an operator's setpoints)
            # has no loop topic of its name, and is recorded.
            name = public_name(topic)
            if topic in self.subs or (self.wanted and name not in self.wanted):
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos or (all(i.node_name in MIRROR_NODES for i in infos)
                             and loop_name(topic) in present):
                continue
            if name in self.names:
                self.get_logger().warn(f"not recording {topic}: {name} is recorded already",
                                       throttle_duration_sec=10.0)
                continue
            type_name = types[0]
            try:
                cls = message_class(type_name)
                definition = message_definition(type_name)
            except (ImportError, AttributeError, LookupError, ValueError, OSError) as exc:
                self.get_logger().warn(f"not recording {topic}: {exc}",
                                       throttle_duration_sec=10.0)
                continue
            qos = reader_qos(infos, READER_DEPTH)
            self.bag.add_topic(name, type_name, definition, qos_yaml(infos))
            self.names.add(name)
            if self.per_message:
                # the EventsExecutor passes no message info: the callback's clock stamps it
                self.subs[topic] = (name, self.create_subscription(
                    cls, topic, lambda m, t=name: self.bag.write(t, m, time.time_ns()), qos,
                    raw=True))
            else:
                self.subs[topic] = (name, self.reader.create_subscription(
                    cls, topic, _unused, qos, raw=True))

    def take(self, cut_ns=None):
        """Write what arrived before now (or ``cut_ns``), oldest first."""
        cut = time.time_ns() if cut_ns is None else cut_ns
        got, later = [], []
        for topic, sub in self.subs.values():
            with sub.handle:
                while True:
                    m = sub.handle.take_message(sub.msg_type, True)
                    if m is None:
                        break
                    t = m[1].get("received_timestamp") or time.time_ns()
                    # the writer's send time, MCAP's publish_time (as rosbag2 stores it)
                    (got if t <= cut else later).append(
                        (t, topic, m[0], m[1].get("source_timestamp") or None))
        if self.pending:
            got += [p for p in self.pending if p[0] <= cut]
            later += [p for p in self.pending if p[0] > cut]
        self.pending = later
        got.sort(key=lambda x: x[0])
        for t, topic, data, sent in got:
            self.bag.write(topic, data, t, sent)

    def destroy_node(self):
        try:
            if not self.per_message:
                self.take(cut_ns=2 ** 63 - 1)     # everything still queued
        finally:
            self.bag.close()
            if self.reader is not None:
                self.reader.destroy_node()
        for t, g in self.bag.gaps().items():
            q = g.get("sequence")
            lost = f"; numbered: {q['published']} published, {q['lost']} lost" if q else ""
            line = (f"{t}: {g['count']} messages, median period {g['median_period_ms']} ms, "
                    f"{g['gaps']} gaps (longest interval {g['longest_gap_ms']} ms){lost}")
            # one call site per severity: rclpy refuses a call site whose severity changes
            if g["gaps"] or (q and q["lost"]):
                self.get_logger().warn(line)
            else:
                self.get_logger().info(line)
        return super().destroy_node()


def _unused(_msg):
    raise AssertionError("the reader node is never spun: its messages are taken by a timer")


def main(args=None):
    sys.exit(spin_node(RecorderNode, args))


if __name__ == "__main__":
    main()
