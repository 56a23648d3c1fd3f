# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The controller node in-process, on a private context, with parameters from
``--params-file`` exactly as a user passes them. Callbacks are driven directly, so the
behaviour is tested without timing races; the wire itself is tested in test_graph.py."""
import math
import time

import pytest
import yaml
from rclpy.parameter import Parameter
from diagnostic_msgs.msg import DiagnosticStatus
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger

from adrc_attitude.nodes.controller import (ControllerNode, RejectedInput, joint_efforts,
                                            parse_joint_state)
from adrc_attitude.core.errors import ParameterError
from support import PHASE_FILES, params_args

pytestmark = pytest.mark.node


def make_node(ros_context, path):
    ctx = ros_context(params_args(path))
    return ControllerNode(context=ctx)


class Capture:
    def __init__(self, node):
        self.torques, self.relays = [], []
        node._publish = lambda t, r: (self.torques.append(list(t)), self.relays.append(list(r)))


def feedback(names, pos_rad):
    return JointState(name=names, position=pos_rad)


@pytest.mark.parametrize("path", PHASE_FILES, ids=lambda p: p.stem)
def test_every_phase_file_loads_into_the_node(ros_context, path):
    node = make_node(ros_context, path)
    doc = yaml.safe_load(path.read_text())["controller"]["ros__parameters"]
    assert list(node.axes) == doc["axes"]
    assert node.section.core.beta02 == doc["beta02"]
    assert node.get_parameter("rate_hz").value == doc["rate_hz"]
    node.destroy_node()


def test_an_integer_for_a_double_is_taken_as_the_phase_reader_takes_it(ros_context,
                                                                       tmp_path):
    """``rate_hz: 500`` loads in ``simulate`` (sim/phase.py); the node takes it too."""
    from adrc_attitude.sim.phase import load_phase
    p = bad_file(tmp_path, rate_hz=500, a_c_deg_s2=10)
    assert load_phase(p).controller.core.rate_hz == 500.0
    node = make_node(ros_context, p)
    assert node.get_parameter("rate_hz").value == 500.0
    assert node.get_parameter("rate_hz").type_ == Parameter.Type.DOUBLE
    assert node.section.core.a_c_deg_s2 == 10.0
    node.destroy_node()


def bad_file(tmp_path, **changes):
    doc = yaml.safe_load(PHASE_FILES[-1].read_text())
    doc["controller"]["ros__parameters"].update(changes)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


@pytest.mark.parametrize("changes,needle", [
    ({"beta02": 300.0}, "beta02"),
    ({"rate_hz": "fast"}, "rate_hz"),              # a string for a double
    ({"r_deg_s2": 10.0}, "r_deg_s2"),
    ({"axes": ["rx", "rq"]}, "axes"),
    ({"h0": 1.5}, "h0"),                           # outside the descriptor's range
])
def test_bad_value_in_the_file_is_refused_with_its_name(ros_context, tmp_path, changes, needle):
    with pytest.raises(ParameterError, match=needle):
        make_node(ros_context, bad_file(tmp_path, **changes))


def test_bad_file_exits_2_from_the_command_line(tmp_path):
    import subprocess
    import sys
    from support import ROOT
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.nodes.controller",
                        *params_args(bad_file(tmp_path, beta03=5.0))], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "beta03" in r.stderr and "Traceback" not in r.stderr


def test_commands_follow_feedback_and_stop_when_it_goes_stale(ros_context):
    node = make_node(ros_context, PHASE_FILES[-1])
    cap = Capture(node)
    node.on_tick()
    assert cap.torques[-1] == [0.0, 0.0]           # no feedback yet: zero
    node.on_setpoint(feedback(["rx", "rz"], [math.radians(1.0), math.radians(-0.8)]))
    for _ in range(50):
        node.on_feedback(feedback(["rx", "ry", "rz"], [0.0, 0.0, 0.0]))
        node.on_tick()
    assert any(abs(t) > 0 for t in cap.torques[-1])
    node.feedback_at = time.monotonic() - 2 * node.section.feedback_timeout_s
    node.on_tick()
    assert cap.torques[-1] == [0.0, 0.0] and cap.relays[-1] == [0, 0]
    assert node.stale
    node.publish_diagnostics()                     # ERROR while stale (checked on the wire
    # in test_graph); here: recovers by itself, bumplessly, when feedback returns
    node.on_feedback(feedback(["rx", "ry", "rz"], [0.0, 0.0, 0.0]))
    node.on_tick()
    assert not node.stale
    node.destroy_node()


def test_nan_feedback_never_reaches_the_observer(ros_context):
    node = make_node(ros_context, PHASE_FILES[-1])
    Capture(node)
    for _ in range(10):
        node.on_feedback(feedback(["rx", "rz"], [0.01, 0.02]))
        node.on_tick()
    before = [c.state() for c in node.controllers]
    node.on_feedback(feedback(["rx", "rz"], [float("nan"), 0.02]))
    node.on_feedback(feedback(["rx", "rz"], [0.01, float("inf")]))
    assert node.counts["not_finite"] == 2
    assert node.measured["rx"] == pytest.approx(math.degrees(0.01))
    assert [c.state() for c in node.controllers] == before     # nothing was stepped on it
    node.destroy_node()


@pytest.mark.parametrize("names,pos,kind", [
    (["rx", "rz"], [0.0], "wrong_length"),
    (["rx", "rw"], [0.0, 0.0], "unknown_axis"),
    (["rx"], [0.0], "missing_axis"),
    (["rx", "rx"], [0.0, 0.0], "unknown_axis"),
])
def test_malformed_feedback_is_refused_and_counted(ros_context, names, pos, kind):
    with pytest.raises(RejectedInput) as exc:
        parse_joint_state(feedback(names, pos), ("rx", "rz"), require_all=True)
    assert exc.value.kind == kind
    node = make_node(ros_context, PHASE_FILES[-1])
    node.on_feedback(feedback(names, pos))
    assert node.counts[kind] == 1 and node.feedback_at is None
    node.destroy_node()


@pytest.mark.parametrize("effort, expected", [
    ([1.0, 9.0, -2.0], {"rx": 1.0, "rz": -2.0}),    # a full report
    ([], None),                                     # none: the observer takes the sent one
    ([1.0, -2.0], None),                            # not one per name
    ([1.0, 0.0, math.nan], None),                   # not finite on a controlled axis
])
def test_the_drives_effort_report_is_taken_whole_or_not_at_all(effort, expected):
    msg = JointState(name=["rx", "ry", "rz"], position=[0.0] * 3, effort=effort)
    assert joint_efforts(msg, ("rx", "rz")) == expected


def test_the_node_gives_the_observer_the_reported_command(ros_context):
    """The effort of a feedback message [N m] reaches the loop as the normalised command
    (``/ (I a_c)``) and the state row's ``applied_u`` column says what the step took."""
    node = make_node(ros_context, PHASE_FILES[-1])
    Capture(node)
    rows = []
    node.pub_state.publish = lambda m: rows.append(list(m.data))
    k = node.per_u
    node.on_feedback(JointState(name=["rx", "ry", "rz"], position=[0.0] * 3,
                                effort=[0.5 * k[0], 0.0, -0.25 * k[1]]))
    node.on_tick()
    assert node.loop.applied_used == pytest.approx([0.5, -0.25], rel=1e-12)
    node.on_tick()                                  # no new sample: nothing applied
    assert node.loop.applied_used == [None, None]
    from adrc_attitude.nodes.controller import STATE_COLUMNS
    col = STATE_COLUMNS.index("applied_u")            # the first axis's block comes first
    assert len(rows) == 2 and rows[0][col] == pytest.approx(0.5, rel=1e-12)
    assert math.isnan(rows[-1][col])
    node.destroy_node()


def test_setpoint_outside_the_range_is_clamped_and_counted(ros_context):
    node = make_node(ros_context, PHASE_FILES[-1])
    node.on_setpoint(feedback(["rx"], [math.radians(45.0)]))
    assert node.setpoint["rx"] == node.section.setpoint_max_deg
    assert node.counts["setpoint_clamped"] == 1
    node.on_setpoint(feedback(["rq"], [0.0]))
    assert node.counts["setpoint_rejected"] == 1
    node.destroy_node()


def test_with_no_setpoint_yet_the_hold_stays_within_the_setpoint_range(ros_context):
    """Before any setpoint the node holds the measured attitude; measured outside the
    allowed range (a mock-up left at 45 deg), the hold is the range's limit, as a setpoint
    there would be (the fuzz target found the unclamped hold)."""
    node = make_node(ros_context, PHASE_FILES[-1])
    Capture(node)
    node.on_feedback(feedback(["rx", "rz"], [math.radians(45.0), math.radians(-0.5)]))
    node.on_tick()
    assert node.setpoint["rx"] == node.section.setpoint_max_deg
    assert node.setpoint["rz"] == pytest.approx(-0.5)
    node.destroy_node()


def test_refused_runtime_change_leaves_the_old_parameters_in_force(ros_context):
    node = make_node(ros_context, PHASE_FILES[-1])
    old = node.section
    ctrls = node.controllers
    # one refused change: the old parameters stay, with the reason given
    res = node.set_parameters([Parameter("beta02", value=300.0)])
    assert not res[0].successful and "beta02" in res[0].reason
    assert node.section is old and node.controllers is ctrls
    assert node.get_parameter("beta02").value == old.core.beta02
    # a set of changes with one bad: atomically, none of them is applied
    res = node.set_parameters_atomically([Parameter("h0", value=0.05),
                                          Parameter("beta02", value=300.0)])
    assert not res.successful and "beta02" in res.reason
    assert node.section is old and node.get_parameter("h0").value == old.core.h0
    res = node.set_parameters_atomically([Parameter("h0", value=0.05)])
    assert res.successful and node.section.core.h0 == 0.05
    res = node.set_parameters([Parameter("rate_hz", value=100.0)])
    assert not res[0].successful                                    # read-only
    node.destroy_node()


def test_reset_and_enable_services(ros_context):
    node = make_node(ros_context, PHASE_FILES[-1])
    cap = Capture(node)
    r = node.on_reset(Trigger.Request(), Trigger.Response())
    assert not r.success and "no feedback" in r.message
    node.on_setpoint(feedback(["rx", "rz"], [0.02, 0.0]))
    for _ in range(20):
        node.on_feedback(feedback(["rx", "rz"], [0.0, 0.0]))
        node.on_tick()
    node.on_enable(SetBool.Request(data=False), SetBool.Response())
    node.on_tick()
    assert cap.torques[-1] == [0.0, 0.0]
    node.on_enable(SetBool.Request(data=True), SetBool.Response())
    r = node.on_reset(Trigger.Request(), Trigger.Response())
    assert r.success
    assert node.controllers[0].state()[2] == pytest.approx(0.0)   # z1 on the measurement
    node.destroy_node()


def test_reordered_feedback_is_refused_until_the_feedback_lapses(ros_context):
    """Stamps must move forward while feedback flows; after feedback_timeout_s without
    good feedback, a source on another (earlier) clock is followed."""
    node = make_node(ros_context, PHASE_FILES[-1])

    def fb(sec, rx):
        m = feedback(["rx", "rz"], [math.radians(rx), 0.0])
        m.header.stamp.sec = sec
        return m
    node.on_feedback(fb(1000, 0.5))
    node.on_feedback(fb(900, 0.7))                  # older, feedback fresh: refused
    assert node.counts["out_of_order"] == 1 and node.measured["rx"] == pytest.approx(0.5)
    node.on_feedback(fb(1000, 0.7))                 # the same stamp again: a duplicate
    assert node.duplicates == 1
    time.sleep(node.section.feedback_timeout_s + 0.02)
    node.on_feedback(fb(10, 0.9))                   # lapsed: the new clock is followed
    assert node.measured["rx"] == pytest.approx(0.9) and node.counts["out_of_order"] == 1
    node.destroy_node()


def test_a_nan_in_the_observer_gives_zero_torque_and_error_within_one_period(ros_context):
    """A NaN put into the observer's disturbance estimate of one axis between two ticks: the
    next tick publishes zero torque and relay off on every axis and, in that same tick, a
    /diagnostics report at ERROR naming it and counting it; the controllers restart on the
    measurement and the tick after commands finite torques again."""
    from adrc_attitude.core import kernel as K
    node = make_node(ros_context, PHASE_FILES[-1])
    cap = Capture(node)
    reports = []
    node.pub_diag.publish = reports.append
    node.on_setpoint(feedback(["rx", "rz"], [math.radians(1.0), math.radians(-0.8)]))
    for _ in range(20):
        node.on_feedback(feedback(["rx", "ry", "rz"], [0.0, 0.0, 0.0]))
        node.on_tick()
    assert any(t != 0 for t in cap.torques[-1])
    n_reports = len(reports)
    node.controllers[0].s[K.S_Z3] = math.nan
    node.on_feedback(feedback(["rx", "ry", "rz"], [0.0, 0.0, 0.0]))
    node.on_tick()
    assert cap.torques[-1] == [0.0, 0.0] and cap.relays[-1] == [0, 0]
    assert len(reports) == n_reports + 1
    st = reports[-1].status[0]
    values = {kv.key: kv.value for kv in st.values}
    assert st.level == DiagnosticStatus.ERROR and "non-finite" in st.message
    assert values["non_finite_outputs"] == "1"
    node.on_feedback(feedback(["rx", "ry", "rz"], [0.0, 0.0, 0.0]))
    node.on_tick()
    assert all(math.isfinite(t) for t in cap.torques[-1]) and any(cap.torques[-1])
    node.destroy_node()


def test_inputs_queued_before_cleanup_are_dropped(ros_context):
    """A message or request the executor queued before a ``cleanup`` released the loop is
    delivered after it (the EventsExecutor takes what arrived first): each is dropped or
    refused, and the node stays up to answer the lifecycle (an exception here ended the
    controller's process, and a lifecycle manager then found it gone)."""
    node = make_node(ros_context, PHASE_FILES[-1])
    node.on_feedback(feedback(["rx", "rz"], [0.0, 0.0]))
    node.trigger_deactivate()
    assert node.lifecycle_state == "inactive"
    node.trigger_cleanup()
    assert node.lifecycle_state == "unconfigured"
    node.on_feedback(feedback(["rx", "rz"], [0.01, 0.0]))
    node.on_setpoint(feedback(["rx", "rz"], [0.02, 0.0]))
    node.on_tick()
    r = node.on_reset(Trigger.Request(), Trigger.Response())
    assert not r.success and "not configured" in r.message
    r = node.on_enable(SetBool.Request(data=True), SetBool.Response())
    assert not r.success and "not configured" in r.message
    node.trigger_configure()
    assert node.lifecycle_state == "inactive"
    node.destroy_node()
