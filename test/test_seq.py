# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Sequence numbers on the streams (recording/seq.py): read straight from CDR bytes, and
counted against what was sent.

References: the CDR bytes come from rclpy's own serializer (``rclpy.serialization``), an
independent implementation of the format the parser reads; the counts are checked against
streams built by hand with known losses, duplicates, reordering and restarts."""
import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Int8MultiArray, MultiArrayDimension

from adrc_attitude.recording.seq import SeqCounter, seq_label, seq_of

pytestmark = pytest.mark.unit


def joint_state(n, frame=None):
    m = JointState(name=["rx", "rz"], position=[0.1, 0.2])
    m.header.stamp.sec, m.header.stamp.nanosec = 12, 345
    m.header.frame_id = seq_label(n) if frame is None else frame
    return m


@pytest.mark.parametrize("n", [0, 7, 123456789])
def test_seq_read_from_joint_state_bytes(n):
    assert seq_of("sensor_msgs/msg/JointState", serialize_message(joint_state(n))) == n


@pytest.mark.parametrize("cls, type_name", [(Float64MultiArray, "std_msgs/msg/Float64MultiArray"),
                                            (Int8MultiArray, "std_msgs/msg/Int8MultiArray")])
@pytest.mark.parametrize("labels", [["axis:rx,rz"], ["axis:rx", "field:a,bcd,efghij"], []])
def test_seq_read_from_the_last_dimension_of_a_multi_array(cls, type_name, labels):
    m = cls()
    m.layout.dim = [MultiArrayDimension(label=lb, size=2, stride=2) for lb in labels] + \
        [MultiArrayDimension(label=seq_label(41), size=1, stride=1)]
    m.data = [1, 2]
    assert seq_of(type_name, serialize_message(m)) == 41


def test_unnumbered_or_foreign_messages_have_no_seq():
    assert seq_of("sensor_msgs/msg/JointState", serialize_message(joint_state(0, "base"))) is None
    assert seq_of("std_msgs/msg/Float64MultiArray", serialize_message(Float64MultiArray())) is None
    assert seq_of("diagnostic_msgs/msg/DiagnosticArray", b"\x00\x01\x00\x00" + b"\x00" * 8) is None
    assert seq_of("sensor_msgs/msg/JointState", b"\x00\x01\x00") is None      # truncated


def count(seq):
    c = SeqCounter()
    for n in seq:
        c.add(n)
    return c.report()


def test_a_complete_stream_has_no_loss():
    r = count(range(5, 105))            # joined late: what was before is not a loss
    assert (r["published"], r["recorded"], r["lost"], r["gaps"]) == (100, 100, 0, 0)


def test_losses_duplicates_and_reordering_are_told_apart():
    seq = [0, 1, 2, 5, 6, 6, 4, 9, 10]   # 3, 7, 8 lost; 6 twice; 4 late
    r = count(seq)
    assert r["published"] == 11 and r["recorded"] == 8 and r["duplicates"] == 1
    assert r["lost"] == 3 and r["gap_ranges"] == [[3, 3], [7, 8]]
    assert r["recorded"] + r["lost"] == r["published"]


def test_a_restarted_publisher_opens_a_new_session():
    r = count(list(range(0, 50)) + list(range(0, 30)))
    assert r["sessions"] == 2 and r["published"] == 80 and r["lost"] == 0
    r = count([None, None, 0, 1])
    assert r["unnumbered"] == 2 and r["recorded"] == 2
