# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``mirror``: republishes the loop's hidden topics on their public names.

The controller and the plant exchange their messages under ``loop_namespace``
(``/_loop``, adrc_attitude/base/topics.py). Every topic found there is read raw, with the
reliability, durability and depth its publishers offer, and each message is published
unchanged on the name without the namespace (``/_loop/turntable/joint_states`` ->
``/turntable/joint_states``), where ``ros2 topic echo`` and plotting tools find it. A tool
that dies while it reads can stall this node's writers, not the loop's data writers. The
shared-memory port such a tool leaves is removed (``shm_clean_period_s``).

A loop topic is read only while some node reads its public copy (looked for every
``discovery_period_s``), so with no one watching the mirror costs next to nothing. As the
recorder does, the subscriptions live on a second node that no executor spins: a timer
(``take_period_s``) takes what DDS has queued (up to ``depth`` a topic) and publishes it.
"""
import sys

from rclpy.node import Node
from rclpy.qos import QoSProfile

from adrc_attitude.base.dds import remove_dead_ports
from adrc_attitude.base.ros import declare, spin_node, values_of
from adrc_attitude.base.topics import LOOP_NS, MIRROR_NODE, public_name
from adrc_attitude.base.typed import ParameterError
from adrc_attitude.nodes.recorder import message_class, reader_qos


class MirrorNode(Node):
    def __init__(self, **kw):
        super().__init__(MIRROR_NODE, **kw)
        declare(self, "loop_namespace", LOOP_NS, "namespace of the loop's own topics")
        declare(self, "discovery_period_s", 0.5, "[s] how often loop topics and the readers "
                "of their copies are looked for", float_range=(0.01, 10.0))
        declare(self, "take_period_s", 0.005, "[s] how often queued messages are republished",
                float_range=(0.001, 0.5))
        declare(self, "depth", 4000, "messages kept per topic between takes (a stalled "
                "writer of this node's copies loses none of the loop's for 8 s at 500 Hz)")
        declare(self, "shm_clean_period_s", 0.5, "[s] how often the shared-memory ports of "
                "dead readers on this domain are removed (0: never)", float_range=(0.0, 10.0))
        v = values_of(self, ["loop_namespace", "discovery_period_s", "take_period_s", "depth",
                             "shm_clean_period_s"])
        self.ns = "/" + v["loop_namespace"].strip("/")
        if self.ns == "/":
            raise ParameterError("loop_namespace", "must name a namespace (/_loop)",
                                 v["loop_namespace"])
        self.depth = int(v["depth"])
        if self.depth < 1:
            raise ParameterError("depth", "must be at least 1", self.depth)
        self.pairs = {}           # loop topic -> [subscription or None, public publisher, qos]
        self.reader = Node(f"{self.get_name()}_reader", context=self.context,
                           start_parameter_services=False, enable_rosout=False)
        self.take_timer = self.create_timer(v["take_period_s"], self.take)
        self.take_timer.cancel()            # until some node reads a copy
        self.create_timer(v["discovery_period_s"], self.discover)
        self.discover()
        if v["shm_clean_period_s"] > 0:
            self.create_timer(v["shm_clean_period_s"], self.clean_ports)
        self.get_logger().info(f"mirroring {self.ns}/* on the public names")

    def discover(self):
        """New loop topics get a public publisher; a loop topic is read only while some
        node reads its public copy (looked at here, every ``discovery_period_s``)."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self.pairs or not topic.startswith(self.ns + "/"):
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            try:
                cls = message_class(types[0])
            except (ImportError, AttributeError, ValueError) as exc:
                self.get_logger().warn(f"not mirroring {topic}: {exc}",
                                       throttle_duration_sec=10.0)
                continue
            offered = reader_qos(infos, max(1, max(i.qos_profile.depth for i in infos)))
            pub = self.create_publisher(cls, public_name(topic, self.ns), QoSProfile(
                depth=offered.depth, reliability=offered.reliability,
                durability=offered.durability))
            self.pairs[topic] = [None, pub, reader_qos(infos, self.depth)]
            self.get_logger().info(f"mirroring {topic} on {pub.topic_name}")
        for topic, pair in self.pairs.items():
            sub, pub, qos = pair
            read = pub.get_subscription_count() > 0
            if read and sub is None:
                pair[0] = self.reader.create_subscription(pub.msg_type, topic, _unused, qos,
                                                          raw=True)
            elif sub is not None and not read:
                self._copy(sub, pub)
                self.reader.destroy_subscription(sub)
                pair[0] = None
        reading = any(pair[0] is not None for pair in self.pairs.values())
        if reading and self.take_timer.is_canceled():
            self.take_timer.reset()
        elif not reading and not self.take_timer.is_canceled():
            self.take_timer.cancel()

    def clean_ports(self):
        """A tool on Fast DDS's default profile that died left its shared-memory port: the
        next one of its number would make every writer to it, the loop's included, wait on
        the old port's health (base/dds.py ``remove_dead_ports``)."""
        gone = remove_dead_ports(self.context.get_domain_id())
        if gone:
            self.get_logger().info(f"removed the ports of dead readers: {', '.join(gone)}")

    def take(self):
        for sub, pub, _ in self.pairs.values():
            if sub is not None:
                self._copy(sub, pub)

    def _copy(self, sub, pub):
        with sub.handle:
            while True:
                m = sub.handle.take_message(sub.msg_type, True)
                if m is None:
                    break
                pub.publish(m[0])

    def destroy_node(self):
        self.reader.destroy_node()
        return super().destroy_node()


def _unused(_msg):
    raise AssertionError("the reader node is never spun: its messages are taken by a timer")


def main(args=None):
    sys.exit(spin_node(MirrorNode, args))


if __name__ == "__main__":
    main()
