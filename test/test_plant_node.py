# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant node's clock: what the simulated world does across a stall of the plant's own
process. The node is built in-process on a private context and driven by hand on a fake
monotonic clock (no timers spin)."""
import math
import time

import pytest

pytestmark = pytest.mark.node

INERTIA = 50.0                       # [kg m^2] the PlantConfig default
H = 1e-3                             # [s] substep: plant_rate_hz 1000


@pytest.fixture
def plant_node(ros_context, monkeypatch):
    from rclpy.parameter import Parameter
    import sim_plant.plant_node as pn
    clock = [100.0]
    monkeypatch.setattr(pn.time, "monotonic", lambda: clock[0])
    ctx = ros_context()
    node = pn.PlantNode(context=ctx, parameter_overrides=[
        Parameter("plant_rate_hz", value=1000.0), Parameter("sensor_rate_hz", value=500.0),
        Parameter("command_timeout_s", value=0.02),
        Parameter("loss_action", value="coast"), Parameter("event_times_s", value=[0.05]),
        Parameter("event_durations_s", value=[0.0]),
        Parameter("event_magnitudes_deg_s2", value=[1.0])])
    from std_msgs.msg import Float64MultiArray

    def command(rx):
        node.on_command(Float64MultiArray(data=[rx, 0.0]))
    yield node, clock, command
    node.destroy_node()


def test_commands_queued_over_a_stall_act_from_when_they_arrive(plant_node):
    """+1 N m at t = 0, then the process stalls for 110 ms; a -1 N m command that was
    queued meanwhile is taken at the end of the stall. The world must have run the +1 until
    its 20 ms timeout, then coasted with zero torque (``loss_action: coast``; braking is
    tested in test_plant.py and live in test_faults.py): angle 0.5 a T^2 + a T (t - T) with
    a = 1/I, T = 20 ms (constant acceleration, integrated exactly by the substep). Applying
    the late command to the missed time instead would have braked the axis for 110 ms at
    full torque and left it moving backwards."""
    node, clock, command = plant_node
    command(1.0)
    clock[0] += 0.0105
    node.on_tick()
    clock[0] += 0.100                                   # the stall
    command(-1.0)
    node.on_tick()
    p = node.plant
    a, T, t = 1.0 / INERTIA, 0.020, p.k * H
    assert p.k == 110
    expected = 0.5 * a * T * T + a * T * (t - T)
    # the timeout falls on a substep boundary to within one substep of thrust
    assert p.angle[0] == pytest.approx(expected, abs=1.01 * a * H * t)
    assert p.rate[0] == pytest.approx(a * T, abs=1.01 * a * H)
    assert p.angle[1] == 0.0
    # and the new command acts from here on
    clock[0] += 0.010
    node.on_tick()
    assert node.plant.rate[0] == pytest.approx(a * T - a * 0.010, abs=2.02 * a * H)


def test_a_disturbance_injected_after_a_stall_acts_from_when_it_arrives(plant_node):
    node, clock, command = plant_node
    from geometry_msgs.msg import Vector3Stamped
    command(0.0)
    clock[0] += 0.0505
    m = Vector3Stamped()
    m.vector.x = 5.0
    node.on_disturbance(m)
    assert node.plant.k == 50 and node.plant.rate[0] == 0.0
    clock[0] += 0.0105
    node.on_tick()
    # the injection acts on the substeps after it arrived, not on the 50 before
    assert node.plant.rate[0] == pytest.approx(5.0 / INERTIA * (node.plant.k - 50) * H)
    assert math.isfinite(node.plant.angle[0])


def test_the_plant_is_silent_while_no_command_holds(plant_node):
    """Before any command, and once commands stop for command_timeout_s, no measurement is
    published, matched publisher or not: only a command that arrived shows that the
    controller's commands reach the plant (a controller publishes zero torque while it has
    no feedback)."""
    import time as _time
    from std_msgs.msg import Float64MultiArray
    from rclpy.qos import qos_profile_sensor_data
    node, clock, command = plant_node
    sent = []
    node.pub_js.publish = sent.append
    pub = node.create_publisher(Float64MultiArray, "turntable/effort_command",
                                qos_profile_sensor_data)
    for _ in range(100):                       # discovery within this process
        if node.cmd_sub.get_publisher_count():
            break
        _time.sleep(0.05)
    clock[0] += 0.0105
    node.on_tick()
    assert sent == [] and node.plant.k == 0
    command(0.0)
    clock[0] += 0.0105
    node.on_tick()
    assert len(sent) == 1 and node.plant.k == 10          # the world runs from the command
    clock[0] += 0.030                                     # commands stop: 20 ms timeout
    node.on_tick()
    assert len(sent) == 1 and node.drive.timed_out and node.plant.k == 40   # silent, world on
    command(0.0)
    clock[0] += 0.002
    node.on_tick()
    assert len(sent) == 2                                  # a command opens it again
    node.destroy_publisher(pub)


def plan_msg(period_s, steps_rx, steps_rz=None):
    from std_msgs.msg import Float64MultiArray, MultiArrayDimension
    steps_rz = steps_rz or [0.0] * len(steps_rx)
    h = len(steps_rx)
    m = Float64MultiArray(data=list(steps_rx) + list(steps_rz))
    m.layout.dim = [MultiArrayDimension(label="axis:rx,rz", size=2, stride=2 * h),
                    MultiArrayDimension(label=f"period_s:{period_s!r}", size=h, stride=h),
                    MultiArrayDimension(label="seq:0", size=1, stride=1)]
    return m


def test_a_plan_is_followed_through_a_stall_then_zero(plant_node):
    """A plan of +1, +1, -1, -1 N m at 10 ms a step arrives at t = 0; the process stalls
    110 ms. The world must have run the plan step by step and then coasted: the rate is
    a (10 + 10 - 10 - 10) ms = 0 and the angle that of the +1, +1, -1, -1 profile (a
    triangle in rate: a (20 ms)^2), where the held command alone would have pushed for
    20 ms and left the axis moving."""
    node, clock, command = plant_node
    node.on_plan(plan_msg(0.01, [1.0, 1.0, -1.0, -1.0]))
    clock[0] += 0.1105
    node.on_tick()
    p = node.plant
    a = 1.0 / INERTIA
    assert p.k == 110 and node.drive.timed_out
    assert p.rate[0] == pytest.approx(0.0, abs=1e-12)
    assert p.angle[0] == pytest.approx(a * 0.020 ** 2, rel=1e-9)
    assert p.angle[1] == 0.0


def test_a_plain_command_replaces_a_plan_and_bad_plans_are_counted(plant_node):
    """A command without a plan after it cancels the plan (the drive holds it for the
    timeout). A plan with the wrong axis count, no period label, a bad period, a short data
    vector or a non-finite value is refused and counted, and what the drive held goes on."""
    node, clock, command = plant_node
    node.on_plan(plan_msg(0.01, [1.0] * 10))
    clock[0] += 0.005
    command(0.0)
    assert node.drive.plan is None
    bad = [plan_msg(0.01, [1.0, 1.0]), plan_msg(0.0, [1.0]), plan_msg(float("nan"), [1.0]),
           plan_msg(0.01, [1.0, float("inf")])]
    bad[0].layout.dim[0].size = 3                                  # axis count
    short = plan_msg(0.01, [1.0, 1.0])
    short.data = short.data[:3]
    nolabel = plan_msg(0.01, [1.0])
    nolabel.layout.dim[1].label = "step"
    for m in bad + [short, nolabel]:
        node.on_plan(m)
    assert node.rejected == 6
    assert node.drive.plan is None and node.drive.values[0] == 0.0


def test_disturbance_events_wait_for_the_schedule_and_run_on_its_clock(plant_node):
    """A step of 1 deg/s^2 scheduled at 0.05 s: with the loop closed and 0.2 s of plant
    time gone, nothing has happened yet (no schedule has started); a ``schedule/start``
    stamped now puts it 0.05 s from now on the plant's clock, to within a substep."""
    import time
    from std_msgs.msg import Header
    node, clock, command = plant_node
    command(0.0)
    for _ in range(20):
        clock[0] += 0.01
        node.on_tick()
    assert node.plant.dist_acc[0] == 0.0
    now = time.time()
    node.on_schedule_start(Header(stamp=_stamp(now)))
    t_event = node.plant.t + 0.05
    while node.plant.t < t_event - 2 * H:
        clock[0] += 0.001
        command(0.0)
        node.on_tick()
        assert node.plant.dist_acc[0] == 0.0, node.plant.t - t_event
    for _ in range(5):
        clock[0] += 0.001
        command(0.0)
        node.on_tick()
    assert node.plant.dist_acc[0] == pytest.approx(math.radians(1.0))
    node.on_schedule_start(Header(stamp=_stamp(now - 1e5)))     # not this host's time
    assert node.rejected == 1


def _stamp(t):
    from std_msgs.msg import Header
    st = Header().stamp
    st.sec, st.nanosec = int(t), int((t % 1) * 1e9)
    return st


def test_inputs_queued_before_cleanup_are_dropped(plant_node):
    """A tick, command, plan, disturbance or schedule start queued before a ``cleanup``
    released the plant is delivered after it: each is dropped, the node stays up."""
    from geometry_msgs.msg import Vector3Stamped
    from std_msgs.msg import Float64MultiArray, Header
    node, _clock, command = plant_node
    node.trigger_deactivate()
    assert node.lifecycle_state == "inactive"
    node.trigger_cleanup()
    assert node.lifecycle_state == "unconfigured"
    node.on_tick()
    command(0.5)
    node.on_plan(Float64MultiArray(data=[0.5, 0.5]))
    node.on_disturbance(Vector3Stamped())
    start = Header()
    start.stamp.sec = 1
    node.on_schedule_start(start)
    node.trigger_configure()
    assert node.lifecycle_state == "inactive"


def test_the_diagnostics_count_the_readers_of_the_truth(plant_node):
    """``truth_readers`` is the publisher's matched-reader count (rmw's, no estimate): 0
    before any reader, 1 once a reader of ``plant/truth`` has matched (a node of the same
    context; the DDS match is waited for up to 10 s)."""
    from rclpy.node import Node
    from sensor_msgs.msg import JointState
    node, _, _ = plant_node
    sent = []
    node._send_status = sent.append

    def readers():
        node.publish_diagnostics()
        return {kv.key: kv.value for kv in sent[-1].values}["truth_readers"]
    assert readers() == "0"
    other = Node("truth_reader", context=node.context)
    try:
        other.create_subscription(JointState, "plant/truth", lambda m: None, 10)
        for _ in range(1000):
            if node.pub_truth.get_subscription_count():
                break
            time.sleep(0.01)            # the fixture fakes time.monotonic only
        assert readers() == "1"
    finally:
        other.destroy_node()
