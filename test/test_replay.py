# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Replay into a fresh subscriber: the recorded sequence comes back whole and in order, with
its inter-arrival times. Tolerance: 2 ms on the median and 10 ms on the 95th percentile of
the spacing error (the replayer sleeps to within ~1 ms, and DDS on this host adds well
under a millisecond, except when the scheduler stalls a process for ~20 ms, as measured in
test_graph; a p95 of 6 ms was seen under the full suite's load); with --rate 2 the spacing
halves; --start skips; bad bags exit 2."""
import subprocess
import sys
import time

import numpy as np
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import serialize_message
from std_msgs.msg import Float64MultiArray

from adrc_attitude.nodes.processes import ros_env
from adrc_attitude.recording.bag import BagWriter
from adrc_attitude.recording.msgdefs import message_definition
from support import ROOT

pytestmark = pytest.mark.live

N, PERIOD_NS = 100, 20_000_000       # 100 messages at 50 Hz: 2 s


@pytest.fixture
def bag(tmp_path):
    w = BagWriter(tmp_path / "b")
    qos = "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n"
    w.add_topic("/x", "std_msgs/msg/Float64MultiArray",
                message_definition("std_msgs/msg/Float64MultiArray"), qos)
    for k in range(N):
        w.write("/x", serialize_message(Float64MultiArray(data=[float(k)])),
                1_800_000_000_000_000_000 + k * PERIOD_NS)
    w.close()
    return tmp_path / "b"


def replay_into(ros_context, bag, *extra):
    ctx = ros_context()
    node = Node("listener", context=ctx)
    got = []
    # each message with the time the replay published it (the middleware's source
    # timestamp): the replay's pacing, not this listener's wake-ups on a loaded machine
    node.create_subscription(Float64MultiArray, "/x",
                             lambda m, info: got.append((info["source_timestamp"] * 1e-9,
                                                         m.data[0])),
                             QoSProfile(depth=1000))
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    proc = subprocess.Popen([sys.executable, "-m", "adrc_attitude.nodes.replay", str(bag),
                             "--wait-s", "10.0", *extra],
                            env=ros_env(ctx.get_domain_id()), cwd=str(ROOT),
                            stderr=subprocess.PIPE, text=True)
    t_end = time.monotonic() + 30
    while proc.poll() is None and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.005)
    for _ in range(50):
        ex.spin_once(timeout_sec=0.01)
    err = proc.communicate(timeout=10)[1]
    ex.shutdown()
    node.destroy_node()
    assert proc.returncode == 0, err
    return got


def test_replay_reproduces_the_sequence_and_its_timing(ros_context, bag):
    got = replay_into(ros_context, bag)
    assert [v for _, v in got] == [float(k) for k in range(N)]
    err = np.abs(np.diff([t for t, _ in got]) - PERIOD_NS * 1e-9)
    assert np.median(err) < 0.002 and np.percentile(err, 95) < 0.010, err


def test_rate_factor_and_start_offset(ros_context, bag):
    got = replay_into(ros_context, bag, "--rate", "2.0", "--start", "1.0")
    values = [v for _, v in got]
    assert values == [float(k) for k in range(50, N)]            # 1.0 s at 50 Hz skipped
    assert np.median(np.diff([t for t, _ in got])) == pytest.approx(0.010, abs=0.002)


def test_bad_bag_exits_2_with_the_file_named(tmp_path):
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"nope")
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.nodes.replay", str(junk)],
                       capture_output=True, text=True, cwd=str(ROOT), timeout=60)
    assert r.returncode == 2 and "junk.mcap" in r.stderr


def test_clock_carries_the_bag_time(ros_context, bag):
    from rosgraph_msgs.msg import Clock
    ctx = ros_context()
    node = Node("clock_listener", context=ctx)
    stamps = []
    node.create_subscription(Clock, "/clock",
                             lambda m: stamps.append(m.clock.sec + m.clock.nanosec * 1e-9), 10)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    proc = subprocess.Popen([sys.executable, "-m", "adrc_attitude.nodes.replay", str(bag),
                             "--clock",
                             "--wait-s", "2.0"], env=ros_env(ctx.get_domain_id()),
                            cwd=str(ROOT), stderr=subprocess.PIPE, text=True)
    while proc.poll() is None:
        ex.spin_once(timeout_sec=0.01)
    proc.communicate(timeout=10)
    ex.shutdown()
    node.destroy_node()
    t_first = 1_800_000_000.0                    # the bag's first log time [s]
    assert len(stamps) > 50                      # 100 Hz over the 2 s bag
    assert min(stamps) >= t_first - 1e-6 and max(stamps) <= t_first + 2.1
    assert all(b >= a for a, b in zip(stamps, stamps[1:]))
