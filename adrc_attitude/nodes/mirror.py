# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``mirror``: republishes the loop's hidden topics on their public names and domain.

The controller and the plant exchange their messages under ``loop_namespace``
(``/_loop``, adrc_attitude/base/topics.py). Every topic found there is read raw, with its
publishers' reliability, durability and depth, and each message is published unchanged on
the name without the namespace (``/_loop/turntable/joint_states`` ->
``/turntable/joint_states``), on ``public_domain_id`` where that is another domain (the
bench's layout): there ``public_topics`` are copied out under their own names too, and
``inbound_topics`` (an operator's setpoints) are copied in. A tool that dies while it reads
can stall this node's writers, never the loop's; the shared-memory port it leaves is
removed (``shm_clean_period_s``). A loop topic is read only while some node reads its copy
(looked for every ``discovery_period_s``). The subscriptions live on nodes no executor
spins: a timer (``take_period_s``) takes what DDS has queued (up to ``depth`` a topic).
"""
import sys

import rclpy
from rclpy.context import Context
from rclpy.node import Node
from rclpy.qos import QoSProfile

from adrc_attitude.base.dds import remove_dead_ports
from adrc_attitude.base.ros import declare, spin_node, values_of
from adrc_attitude.base.topics import (INBOUND_TOPICS, LOOP_NS, MIRROR_NODE, PUBLIC_TOPICS,
                                       public_name)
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
                "dead readers on both domains are removed (0: never)", float_range=(0.0, 10.0))
        declare(self, "public_domain_id", -1, "ROS domain of the public copies (-1: this "
                "node's own; the bench runs the loop on a domain of its own)")
        declare(self, "public_topics", PUBLIC_TOPICS, "with a public domain of its own: "
                "topics copied out under their own names")
        declare(self, "inbound_topics", INBOUND_TOPICS, "with a public domain of its "
                "own: topics copied from it onto the loop's domain")
        v = values_of(self, ["loop_namespace", "discovery_period_s", "take_period_s", "depth",
                             "shm_clean_period_s", "public_domain_id", "public_topics",
                             "inbound_topics"])
        self.ns = "/" + v["loop_namespace"].strip("/")
        if self.ns == "/":
            raise ParameterError("loop_namespace", "must name a namespace (/_loop)",
                                 v["loop_namespace"])
        self.depth = int(v["depth"])
        if self.depth < 1:
            raise ParameterError("depth", "must be at least 1", self.depth)
        self.pairs = {}           # loop topic -> [subscription or None, public publisher, qos]
        self.inbound = {}         # public topic -> (its subscription, the loop's publisher)
        self.reader = Node(f"{self.get_name()}_reader", context=self.context,
                           start_parameter_services=False, enable_rosout=False)
        self.public, self.public_ctx = self._public_side(v)
        self.take_timer = self.create_timer(v["take_period_s"], self.take)
        self.take_timer.cancel()            # until some node reads a copy
        self.create_timer(v["discovery_period_s"], self.discover)
        self.discover()
        if v["shm_clean_period_s"] > 0:
            self.create_timer(v["shm_clean_period_s"], self.clean_ports)
        where = (f"domain {self.public_ctx.get_domain_id()}" if self.public_ctx is not None
                 else "this domain")
        self.get_logger().info(f"mirroring {self.ns}/* on the public names, on {where}")

    def _public_side(self, v):
        """The node (never spun) that publishes the copies, on a context of the public
        domain where that is not this node's; the topics copied by name both ways."""
        self.out_names, self.in_names = set(), set()
        public = int(v["public_domain_id"])
        if public < 0 or public == self.context.get_domain_id():
            return self, None
        if public > 232:
            raise ParameterError("public_domain_id", "must be a ROS domain id (0-232) or -1",
                                 public)
        self.out_names = {"/" + t.strip("/") for t in v["public_topics"]}
        self.in_names = {"/" + t.strip("/") for t in v["inbound_topics"]}
        both = sorted(self.out_names & self.in_names)
        if both:
            raise ParameterError("inbound_topics", "a topic copied both ways would copy its "
                                 f"own copies back: {', '.join(both)}", v["inbound_topics"])
        hidden = sorted(t for t in self.out_names | self.in_names
                        if t.startswith(self.ns + "/"))
        if hidden:
            raise ParameterError("public_topics", f"names the loop's own topics: "
                                 f"{', '.join(hidden)}", v["public_topics"])
        ctx = Context()
        rclpy.init(context=ctx, domain_id=public)
        try:
            return Node(self.get_name(), context=ctx, start_parameter_services=False,
                        enable_rosout=False), ctx
        except BaseException:
            rclpy.try_shutdown(context=ctx)
            raise

    def discover(self):
        """New loop topics get a public publisher; a loop topic is read only while some
        node reads its public copy (looked at here, every ``discovery_period_s``)."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self.pairs or not (topic.startswith(self.ns + "/")
                                           or topic in self.out_names):
                continue
            found = self._offered(self, topic, types, "mirroring")
            if found is None:
                continue
            cls, infos, offered = found
            pub = self.public.create_publisher(cls, public_name(topic, self.ns),
                                               _like(offered))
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
        self._discover_inbound()
        reading = self.inbound or any(pair[0] is not None for pair in self.pairs.values())
        if reading and self.take_timer.is_canceled():
            self.take_timer.reset()
        elif not reading and not self.take_timer.is_canceled():
            self.take_timer.cancel()

    def _discover_inbound(self):
        """An inbound topic with a publisher on the public domain is read from then on, and
        copied onto the loop's domain with the same reliability, durability and depth."""
        if not self.in_names:
            return
        for topic, types in self.public.get_topic_names_and_types():
            if topic in self.inbound or topic not in self.in_names:
                continue
            found = self._offered(self.public, topic, types, "copying in")
            if found is None:
                continue
            cls, infos, offered = found
            pub = self.create_publisher(cls, topic, _like(offered))
            sub = self.public.create_subscription(cls, topic, _unused,
                                                  reader_qos(infos, self.depth), raw=True)
            self.inbound[topic] = (sub, pub)
            self.get_logger().info(f"copying {topic} in from domain "
                                   f"{self.public_ctx.get_domain_id()}")

    def _offered(self, node, topic, types, doing):
        """``(message class, publishers' infos, the QoS they offer)`` of a topic ``node``
        sees published, or None (no publisher yet, or a type that cannot be loaded)."""
        infos = node.get_publishers_info_by_topic(topic)
        if not infos:
            return None
        try:
            cls = message_class(types[0])
        except (ImportError, AttributeError, ValueError) as exc:
            self.get_logger().warn(f"not {doing} {topic}: {exc}", throttle_duration_sec=10.0)
            return None
        return cls, infos, reader_qos(infos, max(1, max(i.qos_profile.depth for i in infos)))

    def clean_ports(self):
        """A tool on Fast DDS's default profile that died left its shared-memory port: the
        next one of its number would make every writer to it, the loop's included, wait on
        the old port's health (base/dds.py ``remove_dead_ports``)."""
        domains = {self.context.get_domain_id()}
        if self.public_ctx is not None:
            domains.add(self.public_ctx.get_domain_id())
        gone = [p for d in sorted(domains) for p in remove_dead_ports(d)]
        if gone:
            self.get_logger().info(f"removed the ports of dead readers: {', '.join(gone)}")

    def take(self):
        for sub, pub, _ in self.pairs.values():
            if sub is not None:
                self._copy(sub, pub)
        for sub, pub in self.inbound.values():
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
        if self.public_ctx is not None:
            self.public.destroy_node()
            rclpy.try_shutdown(context=self.public_ctx)
        return super().destroy_node()


def _like(offered):
    """A publisher's QoS that offers what the topic's publishers offer."""
    return QoSProfile(depth=offered.depth, reliability=offered.reliability,
                      durability=offered.durability)


def _unused(_msg):
    raise AssertionError("the reader node is never spun: its messages are taken by a timer")


def main(args=None):
    sys.exit(spin_node(MirrorNode, args))


if __name__ == "__main__":
    main()
