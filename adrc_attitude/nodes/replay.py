# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``replay``: republishes a bag's topics with their original timing.

    replay BAG [--rate 2.0] [--start 3.5] [--topics /a,/b] [--loop] [--clock]
           [--ros-args ...]

Messages go out as recorded (the serialized CDR, no decode), each topic with the
reliability and durability recorded in the bag's channel metadata, at
``(log_time - first) / rate`` after the start. ``--clock`` also publishes ``/clock``
(rosgraph_msgs/Clock, the bag's time) at 100 Hz for nodes run with ``use_sim_time``.
Exits when the bag ends (or on Ctrl-C with ``--loop``).
"""
import argparse
import struct
import sys
import time

import yaml

from adrc_attitude.nodes.recorder import message_class
from adrc_attitude.recording.bag import BagError
from adrc_attitude.recording.read import mcap_file

CLOCK_PERIOD_S = 0.01


def load_messages(bag, topics=None):
    """``(channels, [(log_time_ns, topic, data), ...])`` in log-time order."""
    from mcap.exceptions import McapError
    from mcap.reader import NonSeekingReader
    path = mcap_file(bag)
    channels, msgs = {}, []
    try:
        with open(path, "rb") as f:
            # front to back: a bag cut short by a kill has no summary to seek through
            r = NonSeekingReader(f)
            for schema, ch, m in r.iter_messages(topics=topics, log_time_order=False):
                channels[ch.topic] = (schema.name, ch.metadata.get("offered_qos_profiles", ""))
                msgs.append((m.log_time, ch.topic, m.data))
    except (McapError, EOFError, ValueError, struct.error) as exc:
        if not msgs:
            raise BagError(f"{path}: not a readable MCAP file: {exc}") from None
    msgs.sort(key=lambda x: x[0])
    return channels, msgs


def qos_from(offered_yaml):
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    try:
        profiles = yaml.safe_load(offered_yaml) or []
    except yaml.YAMLError:
        profiles = []
    reliable = bool(profiles) and all(p.get("reliability") == 1 for p in profiles)
    latched = bool(profiles) and all(p.get("durability") == 1 for p in profiles)
    return QoSProfile(depth=100,
                      reliability=ReliabilityPolicy.RELIABLE if reliable or not profiles
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


def make_publishers(node, channels, clock=False):
    """One publisher per recorded topic (and ``/clock`` if asked)."""
    pubs = {t: node.create_publisher(message_class(ty), t, qos_from(q))
            for t, (ty, q) in channels.items()}
    clock_pub = None
    if clock:
        from rosgraph_msgs.msg import Clock
        clock_pub = node.create_publisher(Clock, "/clock", 10)
    return pubs, clock_pub


MATCH_SETTLE_S = 0.3    # after the last topic matched: the reader's side of the handshake


def wait_for_subscribers(node, pubs, wait_s):
    """Spin until every publisher has a subscriber (then ``MATCH_SETTLE_S`` more), or for
    ``wait_s`` at most: a volatile subscriber that matches after the first message misses
    it (discovery took up to 3 s on the 2-core machine under load, where a fixed 2 s pause
    lost the first second of a replay)."""
    import rclpy
    t_end = time.monotonic() + wait_s
    matched_at = None
    while time.monotonic() < t_end:
        rclpy.spin_once(node, timeout_sec=0.05)
        if matched_at is None and all(p.get_subscription_count() > 0 for p in pubs.values()):
            matched_at = time.monotonic()
        if matched_at is not None and time.monotonic() - matched_at >= MATCH_SETTLE_S:
            return True
    return matched_at is not None


def play(pubs, msgs, rate=1.0, start_s=0.0, loop=False, clock_pub=None):
    """Publish ``msgs`` with their recorded spacing divided by ``rate``; returns how many."""
    if not msgs:
        return 0
    clock_msg = None
    if clock_pub is not None:
        from rosgraph_msgs.msg import Clock
        clock_msg = Clock()
    first = msgs[0][0] + int(start_s * 1e9)
    todo = [m for m in msgs if m[0] >= first]
    n = 0
    while True:
        t_wall0 = time.monotonic()
        next_clock = 0.0
        for log_ns, topic, data in todo:
            due = (log_ns - first) * 1e-9 / rate
            while True:
                now = time.monotonic() - t_wall0
                if clock_msg is not None and now >= next_clock:
                    bag_ns = first + int(now * rate * 1e9)
                    clock_msg.clock.sec, clock_msg.clock.nanosec = divmod(bag_ns, 10 ** 9)
                    clock_pub.publish(clock_msg)
                    next_clock += CLOCK_PERIOD_S
                wait = due - now
                if wait <= 0:
                    break
                if wait > 0.002:
                    time.sleep(min(wait - 0.001, CLOCK_PERIOD_S))
            pubs[topic].publish(data)
            n += 1
        if not loop:
            return n


def main(argv=None):
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.node import Node
    argv = sys.argv[1:] if argv is None else argv
    own, ros = (argv[:argv.index("--ros-args")], argv[argv.index("--ros-args"):]) \
        if "--ros-args" in argv else (argv, [])
    p = argparse.ArgumentParser(prog="replay", description=__doc__.split("\n\n")[0])
    p.add_argument("bag")
    p.add_argument("--rate", type=float, default=1.0, help="speed factor (2.0: twice as fast)")
    p.add_argument("--start", type=float, default=0.0, help="[s] skip this much of the bag")
    p.add_argument("--topics", default="", help="comma-separated topics (default: all)")
    p.add_argument("--loop", action="store_true", help="start again at the end")
    p.add_argument("--clock", action="store_true", help="publish /clock with the bag's time")
    p.add_argument("--wait-s", type=float, default=1.0,
                   help="[s] at most this long for subscribers to match ahead of the first "
                        "message; playing starts once every topic has one")
    args = p.parse_args(own)
    if not args.rate > 0:
        p.error("--rate must be > 0")
    if args.start < 0:
        p.error("--start must be >= 0")
    topics = [t for t in args.topics.split(",") if t] or None
    try:
        channels, msgs = load_messages(args.bag, topics)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if topics:
        missing = [t for t in topics if t not in channels]
        if missing:
            print(f"error: {args.bag}: no messages on {', '.join(missing)}", file=sys.stderr)
            return 2
    rclpy.init(args=["replay"] + ros)
    node = Node("replay")
    try:
        # create the publishers, give subscribers time to match, then play
        pubs, clock_pub = make_publishers(node, channels, args.clock)
        wait_for_subscribers(node, pubs, args.wait_s)
        n = play(pubs, msgs, args.rate, args.start, args.loop, clock_pub)
        # reliable subscribers must have everything by the time the publishers go away
        from rclpy.duration import Duration
        for pub in pubs.values():
            pub.wait_for_all_acked(Duration(seconds=2.0))
        print(f"replay: {n} messages on {len(channels)} topics", file=sys.stderr)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def entry():
    sys.exit(main())


if __name__ == "__main__":
    entry()
