# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The loop's hidden topics (adrc_attitude/base/topics.py): the remapping rules the bench
gives the controller and the plant resolve as ROS resolves them; the mirror republishes
each loop topic on its public name, in order and with its publishers' reliability; the
recorder records the loop's own messages under the public names and leaves the mirror's
copies out. The mirror reads a loop topic only while some node reads its copy."""
import math
import time

import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, MultiArrayLayout

from adrc_attitude.base.topics import (LOOP_NS, LOOP_TOPICS, MIRROR_NODE, loop_domain_id,
                                       loop_name, loop_remaps, public_name)
from adrc_attitude.base.typed import ParameterError
from adrc_attitude.nodes.mirror import MirrorNode
from adrc_attitude.nodes.recorder import RecorderNode
from adrc_attitude.recording.seq import parse_label, seq_label

pytestmark = pytest.mark.live


def test_the_remapping_rules_resolve_every_loop_topic_under_the_hidden_namespace(ros_context):
    ctx = ros_context(loop_remaps())
    node = Node("controller", context=ctx)
    try:
        for t in LOOP_TOPICS:
            pub = node.create_publisher(Float64MultiArray, t, 1)
            assert pub.topic_name == LOOP_NS + "/" + t == loop_name(t)
            assert public_name(pub.topic_name) == "/" + t
        # a topic the rules do not name keeps its name
        assert node.create_publisher(JointState, "attitude/setpoint", 1).topic_name == \
            "/attitude/setpoint"
    finally:
        node.destroy_node()
    assert public_name("/attitude/setpoint") == "/attitude/setpoint"
    assert public_name("/_loopy/x") == "/_loopy/x"          # a namespace is a whole token


def _numbered(k):
    return Float64MultiArray(layout=MultiArrayLayout(dim=[MultiArrayDimension(
        label=seq_label(k))]), data=[float(k), math.pi])


def test_the_mirror_copies_the_loop_and_the_recorder_keeps_the_loops_own(
        ros_context, tmp_path):
    ctx = ros_context()
    src = Node("controller", context=ctx)
    state = src.create_publisher(Float64MultiArray, loop_name("controller/state"),
                                 QoSProfile(depth=50))
    js = src.create_publisher(JointState, loop_name("turntable/joint_states"),
                              qos_profile_sensor_data)
    mirror = MirrorNode(context=ctx)
    public = ["/controller/state", "/turntable/joint_states"]
    rec = RecorderNode(context=ctx, parameter_overrides=[
        Parameter("output_dir", value=str(tmp_path / "bag")), Parameter("topics", value=public)])
    op = Node("operator", context=ctx)
    got = []
    op.create_subscription(Float64MultiArray, "controller/state",
                           lambda m: got.append(parse_label(m.layout.dim[-1].label)),
                           QoSProfile(depth=50))
    ex = SingleThreadedExecutor(context=ctx)
    for n in (src, mirror, rec, op):
        ex.add_node(n)
    t_end = time.monotonic() + 20
    while (len(mirror.pairs) < 2 or len(rec.subs) < 2) and time.monotonic() < t_end:
        mirror.discover()
        rec.discover()
        ex.spin_once(timeout_sec=0.05)
    assert sorted(mirror.pairs) == sorted(loop_name(t) for t in public)
    time.sleep(0.5)                    # the matching settles before the first message
    rec.discover()                     # the mirror's copies are there now: left out
    assert sorted(rec.subs) == sorted(loop_name(t) for t in public), sorted(rec.subs)
    mirror.discover()                  # the operator reads the state's copy: read it
    assert mirror.pairs[loop_name("controller/state")][0] is not None
    # no one reads the joint states' copy (the recorder takes the loop's own): not read
    assert mirror.pairs[loop_name("turntable/joint_states")][0] is None
    time.sleep(0.3)
    for k in range(40):
        state.publish(_numbered(k))
        js.publish(JointState(name=["ry"], position=[0.001 * k]))
        ex.spin_once(timeout_sec=0.005)
    t_end = time.monotonic() + 10
    while (len(got) < 40 or sum(rec.bag.counts.values()) < 80) and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.02)
    offered = [i.qos_profile.reliability for i in op.get_publishers_info_by_topic(
        "/controller/state")]
    who = {i.node_name for i in op.get_publishers_info_by_topic("/turntable/joint_states")}
    rec.destroy_node()
    counts = dict(rec.bag.counts)
    for n in (src, mirror, op):
        n.destroy_node()
    assert got == list(range(40))      # reliable in, reliable out, in the loop's order
    assert offered == [ReliabilityPolicy.RELIABLE] and who == {MIRROR_NODE}
    assert counts == {"/controller/state": 40, "/turntable/joint_states": 40}, counts


@pytest.mark.parametrize("name, value", [("depth", 0), ("loop_namespace", "/"),
                                         ("public_domain_id", 233)])
def test_a_bad_mirror_parameter_is_refused_by_name(ros_context, name, value):
    ctx = ros_context()
    with pytest.raises(ParameterError, match=name):
        MirrorNode(context=ctx, parameter_overrides=[Parameter(name, value=value)])


@pytest.mark.parametrize("name, value, says", [
    ("inbound_topics", ["diagnostics"], "both ways"),
    ("public_topics", [LOOP_NS + "/controller/state"], "loop's own")])
def test_a_topic_the_mirror_would_copy_in_circles_is_refused(ros_context, name, value, says):
    """With a public domain of its own, a topic copied out and in (or a hidden one copied
    by name) would bring the mirror's own copies back: refused, by parameter."""
    ctx = ros_context()
    other = loop_domain_id(ctx.get_domain_id())
    with pytest.raises(ParameterError, match=f"{name}.*{says}"):
        MirrorNode(context=ctx, parameter_overrides=[
            Parameter("public_domain_id", value=other), Parameter(name, value=value)])


def test_the_loop_domain_rule_pairs_ids_within_the_safe_range():
    """0-101 are the ids safe on Linux (ROS 2's domain id docs): every public id there has
    a loop id there, never 0 (the default domain) or 1 and never itself; from 2 on the rule
    undoes itself, so two benches there share a loop domain only where one's public id is
    the other's loop id."""
    loops = [loop_domain_id(p) for p in range(102)]
    assert all(2 <= d <= 101 and d != p for p, d in enumerate(loops))
    assert [loop_domain_id(d) for d in loops[2:]] == list(range(2, 102))
    with pytest.raises(ValueError, match="233"):
        loop_domain_id(233)
