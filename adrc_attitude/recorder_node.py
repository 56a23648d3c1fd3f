# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``recorder``: writes the graph's topics to a rosbag2-compatible MCAP bag.

Subscribes with serialized (raw) subscriptions to every topic it discovers (or those in
``topics``), each with the reliability and durability its publishers offer, and hands the
CDR bytes to :class:`adrc_attitude.recording.bag.BagWriter`. On SIGINT/SIGTERM the bag is
finished (summary, indexes, ``metadata.yaml``). Log time is the receive time [ns].
"""
import importlib
import os
import sys
import time

from rcl_interfaces.msg import ParameterType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from .recording.bag import BagWriter
from .recording.msgdefs import message_definition
from sim_plant.ros import declare, spin_node, values_of


def message_class(type_name):
    pkg, sub, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{sub}"), name)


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
        v = values_of(self, ["topics", "output_dir", "chunk_size_bytes", "discovery_period_s"])
        self.wanted = set(v["topics"])
        out = v["output_dir"] or os.path.join("runs", time.strftime("bag-%Y%m%d-%H%M%S"))
        self.bag = BagWriter(out, chunk_size=v["chunk_size_bytes"])
        self.subs = {}
        self.discover()
        self.create_timer(v["discovery_period_s"], self.discover)
        self.get_logger().info(f"recording to {out}")

    def discover(self):
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subs or (self.wanted and topic not in self.wanted):
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            type_name = types[0]
            try:
                cls = message_class(type_name)
                definition = message_definition(type_name)
            except (ImportError, AttributeError, LookupError, ValueError, OSError) as exc:
                self.get_logger().warn(f"not recording {topic}: {exc}",
                                       throttle_duration_sec=10.0)
                continue
            reliable = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos)
            latched = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                          for i in infos)
            # 4000: 2 s of every topic at a bench run's highest rate (500 Hz) and more
            qos = QoSProfile(depth=4000,
                             reliability=ReliabilityPolicy.RELIABLE if reliable
                             else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                             else DurabilityPolicy.VOLATILE)
            self.bag.add_topic(topic, type_name, definition, qos_yaml(infos))
            self.subs[topic] = self.create_subscription(
                cls, topic, lambda data, t=topic: self.bag.write(t, data, time.time_ns()), qos,
                raw=True)

    def destroy_node(self):
        self.bag.close()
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


def main(args=None):
    sys.exit(spin_node(RecorderNode, args))


if __name__ == "__main__":
    main()
