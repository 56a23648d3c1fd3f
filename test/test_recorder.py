# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The recorder's bag: every message published is in it, and decodes with ``mcap`` and
``mcap-ros2-support`` alone (no rclpy on the reading side); metadata.yaml counts match;
a writer killed without closing leaves every finished chunk readable."""
import math
import time

import pytest
import yaml
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from adrc_attitude.nodes.recorder import RecorderNode
from adrc_attitude.recording.bag import BagWriter
from adrc_attitude.recording.msgdefs import message_definition

pytestmark = pytest.mark.live


def read_all(path):
    with open(path, "rb") as f:
        r = make_reader(f, decoder_factories=[DecoderFactory()])
        return [(ch.topic, m.log_time, dec) for _, ch, m, dec in r.iter_decoded_messages()]


def recording(ctx, src, out, topics, **params):
    """A recorder of ``topics`` into ``out`` beside the node ``src``, both on one executor,
    once it subscribes to every topic (and the matching has settled)."""
    rec = RecorderNode(context=ctx, parameter_overrides=[
        Parameter("output_dir", value=str(out)), Parameter("topics", value=topics)]
        + [Parameter(k, value=v) for k, v in params.items()])
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(src)
    ex.add_node(rec)
    t_end = time.monotonic() + 20
    while len(rec.subs) < len(topics) and time.monotonic() < t_end:
        rec.discover()
        ex.spin_once(timeout_sec=0.05)
    assert len(rec.subs) == len(topics)
    time.sleep(0.5)            # let the matching settle before the first message
    return rec, ex


def test_closing_reports_topics_with_and_without_gaps(ros_context, tmp_path):
    """The closing report mixes warnings (gaps, losses) and infos; rclpy refuses a log call
    site whose severity changes between calls, which made closing fail when the first
    topic had gaps and the next none (found by a fresh-clone CI run)."""
    ctx = ros_context()
    rec = RecorderNode(context=ctx, parameter_overrides=[
        Parameter("output_dir", value=str(tmp_path / "bag"))])
    row = {"count": 3, "median_period_ms": 1.0, "longest_gap_ms": 5.0}
    rec.bag.gaps = lambda: {"/a": {**row, "gaps": 1}, "/b": {**row, "gaps": 0},
                            "/c": {**row, "gaps": 2}, "/d": {**row, "gaps": 0}}
    rec.destroy_node()                 # raised before the fix
    assert rec.bag.closed and (tmp_path / "bag" / "metadata.yaml").is_file()


def test_recorded_messages_decode_without_rclpy_and_counts_match(ros_context, tmp_path):
    ctx = ros_context()
    out = tmp_path / "bag"
    src = Node("source", context=ctx)
    js = src.create_publisher(JointState, "turntable/joint_states", qos_profile_sensor_data)
    arr = src.create_publisher(Float64MultiArray, "controller/state", QoSProfile(depth=50))
    rec, ex = recording(ctx, src, out, ["/turntable/joint_states", "/controller/state"])
    for k in range(40):
        js.publish(JointState(name=["rx", "rz"], position=[0.001 * k, -0.002 * k]))
        arr.publish(Float64MultiArray(data=[float(k), math.pi]))
        ex.spin_once(timeout_sec=0.01)
    t_end = time.monotonic() + 10
    while sum(rec.bag.counts.values()) < 80 and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.05)
    rec.destroy_node()
    src.destroy_node()
    msgs = read_all(out / "bag_0.mcap")
    by = {}
    for topic, _, dec in msgs:
        by.setdefault(topic, []).append(dec)
    assert len(by["/controller/state"]) == 40                    # reliable: all of them
    assert [d.data[0] for d in by["/controller/state"]] == [float(k) for k in range(40)]
    got = by.get("/turntable/joint_states", [])
    assert len(got) >= 38                                       # best effort, same host
    assert got[-1].name == ["rx", "rz"] and got[-1].position[0] == pytest.approx(0.039)
    meta = yaml.safe_load((out / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["storage_identifier"] == "mcap"
    counts = {t["topic_metadata"]["name"]: t["message_count"]
              for t in meta["topics_with_message_count"]}
    assert counts == {t: len(v) for t, v in by.items()}
    assert meta["message_count"] == len(msgs)


@pytest.mark.parametrize("period", [0.02, 0.0])
def test_log_times_are_arrival_times_in_order_across_topics(ros_context, tmp_path, period):
    """Taken on a timer (the default) or per message: the bag's log times never run
    backwards across topics, and each lies between the publish and the take."""
    ctx = ros_context()
    out = tmp_path / "bag"
    src = Node("source", context=ctx)
    topics = ["/a", "/b", "/c"]
    pubs = [src.create_publisher(Float64MultiArray, t, QoSProfile(depth=100)) for t in topics]
    rec, ex = recording(ctx, src, out, topics, take_period_s=period)
    sent = []
    for k in range(60):
        p = pubs[k % 3]
        sent.append(time.time_ns())
        p.publish(Float64MultiArray(data=[float(k)]))
        if k % 7 == 0:
            ex.spin_once(timeout_sec=0.003)
    t_end = time.monotonic() + 10
    while sum(rec.bag.counts.values()) < 60 and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.05)
    done = time.time_ns()
    rec.destroy_node()
    src.destroy_node()
    msgs = read_all(out / "bag_0.mcap")
    assert len(msgs) == 60
    times = [t for _, t, _ in msgs]
    assert times == sorted(times)                      # in file order, across topics
    for _, t, dec in msgs:
        k = int(dec.data[0])
        assert sent[k] <= t <= done, (k, sent[k], t)


def test_a_take_holds_back_what_arrived_after_it_began(ros_context, tmp_path):
    """A message stamped after the take's cut waits for the next take, so a topic taken
    first cannot put a later message before an earlier one of a topic taken after it."""
    ctx = ros_context()
    rec = RecorderNode(context=ctx, parameter_overrides=[
        Parameter("output_dir", value=str(tmp_path / "bag")), Parameter("topics", value=["/x"])])
    rec.bag.add_topic("/x", "std_msgs/msg/Float64MultiArray",
                      message_definition("std_msgs/msg/Float64MultiArray"))
    written, sent = [], []
    rec.bag.write = lambda topic, data, t, s: (written.append(t), sent.append(s))
    # (received, topic, data, sent by the writer): the send time goes to MCAP's publish_time
    rec.pending = [(300, "/x", b"", 290), (100, "/x", b"", 90), (200, "/x", b"", 190)]
    rec.take(cut_ns=250)
    assert written == [100, 200] and [p[0] for p in rec.pending] == [300]
    rec.take(cut_ns=400)
    assert written == [100, 200, 300] and rec.pending == []
    assert sent == [90, 190, 290]
    rec.bag.write = BagWriter.write.__get__(rec.bag)
    rec.destroy_node()


def test_a_killed_writer_leaves_every_finished_chunk_readable(tmp_path):
    definition = message_definition("std_msgs/msg/Float64MultiArray")
    w = BagWriter(tmp_path / "killed", chunk_size=4096)
    w.add_topic("/x", "std_msgs/msg/Float64MultiArray", definition)
    from rclpy.serialization import serialize_message
    for k in range(2000):
        w.write("/x", serialize_message(Float64MultiArray(data=[float(k)])), 1_000_000 * k)
    written = w.out.tell()
    # no close(): as after SIGKILL, the file ends after the last finished chunk
    with open(tmp_path / "killed" / "killed_0.mcap", "rb") as f:
        data = f.read()
    assert len(data) == written
    import io
    n = 0
    try:
        for rec in StreamReader(io.BytesIO(data), skip_magic=False).records:
            if type(rec).__name__ == "Message":
                n += 1
    except Exception:        # the truncated tail: no footer, maybe a partial record
        pass
    # everything but the unfinished chunk (< 4096 bytes of messages, ~40 bytes each)
    assert 2000 - n <= 4096 // 30 and n > 1500


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_sigkill_at_a_random_moment_loses_at_most_the_open_chunk(ros_context, tmp_path, seed):
    """The recorder process, killed with SIGKILL at a random moment while recording 1 kHz:
    what reads back is exactly the first n messages published (no hole), and the missing
    tail is at most one chunk's worth of records (16 KiB / ~60 bytes) plus those still
    in flight."""
    import random
    import signal
    import subprocess
    import sys
    import io
    from adrc_attitude.nodes.processes import ros_env
    from support import ROOT
    ctx = ros_context()
    out = tmp_path / "bag"
    proc = subprocess.Popen([sys.executable, "-m", "adrc_attitude.nodes.recorder", "--ros-args",
                             "-p", f"output_dir:={out}", "-p", "topics:=[/seq]"],
                            env=ros_env(ctx.get_domain_id()), cwd=str(ROOT),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    src = Node("source", context=ctx)
    pub = src.create_publisher(Float64MultiArray, "/seq", QoSProfile(depth=1000))
    t_end = time.monotonic() + 30
    while pub.get_subscription_count() == 0 and time.monotonic() < t_end:
        time.sleep(0.05)
    assert pub.get_subscription_count() > 0, "recorder never subscribed"
    time.sleep(0.3)
    # a random moment counted in messages (about 1 kHz; a loaded machine sleeps longer),
    # past the first chunk: 800-2000 of them
    kill_at = int(random.Random(seed).uniform(800, 2000))
    sent = 0
    t0 = time.monotonic()
    while sent < kill_at:
        pub.publish(Float64MultiArray(data=[float(sent)]))
        sent += 1
        time.sleep(0.001)
    kill_after = time.monotonic() - t0
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    src.destroy_node()
    data = (out / "bag_0.mcap").read_bytes()
    got = []
    decode = None
    try:
        for rec in StreamReader(io.BytesIO(data)).records:
            name = type(rec).__name__
            if name == "Schema":
                decode = DecoderFactory().decoder_for("cdr", rec)
            elif name == "Message":
                got.append(decode(rec.data).data[0])
    except Exception:        # the truncated tail: no footer, maybe a partial record
        pass
    print(f"seed {seed}: killed after {kill_after:.2f} s, sent {sent}, read back {len(got)}")
    assert got == [float(k) for k in range(len(got))], "a hole in the recording"
    assert sent - len(got) <= 16384 // 60 + 50, (sent, len(got))
    assert len(got) > 0


def test_gap_report_finds_a_hole_and_not_jitter():
    from adrc_attitude.recording.gaps import gap_report
    import numpy as np
    rng = np.random.default_rng(0)
    t = np.cumsum(2_000_000 + rng.integers(-300_000, 300_000, 1000))   # 2 ms +-0.3 ms
    assert gap_report(t)["gaps"] == 0
    holed = np.concatenate([t[:500], t[520:]])                          # 20 messages lost
    g = gap_report(holed)
    assert g["gaps"] == 1 and g["longest_gap_ms"] == pytest.approx(42.0, abs=6.0)
