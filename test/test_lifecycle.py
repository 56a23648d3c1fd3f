# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The managed controller and plant over DDS: a test process drives ``controller/
change_state`` and ``get_state`` through every transition while the plant runs, and checks
the commands that cross the wire (none before activate, zero at once on deactivate,
bumpless on reactivate), structural parameters, a failed configure, and shutdown."""
import math
import os
import subprocess
import sys
import time

import pytest

from adrc_attitude.nodes import processes
from adrc_attitude.nodes.processes import command_for, ros_env, stop
from support import PHASE_FILES, ROOT, next_domain_id

pytestmark = pytest.mark.live

PHASE3 = [p for p in PHASE_FILES if "phase3" in p.name][0]
WINDOW_S = 0.3              # the commands compared after each activation


def start(name, domain, *extra):
    env = ros_env(domain)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in sys.path if p])
    return processes.start(name, ["--ros-args", "--params-file", str(PHASE3), *extra], env,
                           cwd=str(ROOT))


class Operator:
    """What a lifecycle manager does, and a probe of the commands (their send times)."""

    def __init__(self, domain):
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
        from diagnostic_msgs.msg import DiagnosticArray
        from lifecycle_msgs.srv import ChangeState, GetState
        from rcl_interfaces.srv import SetParameters
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64MultiArray
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=domain)
        self.node = Node("lifecycle_operator", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.commands = []                  # (send time [s, wall], torques)
        self.feedback = []                  # receive time [s, wall] of joint_states
        self.diag = []                      # (name, message, {key: value})
        # best effort as the topics are, with a queue deep enough that this process, which
        # also carries every earlier test, drops nothing while it is busy elsewhere
        probe = QoSProfile(depth=2000, history=HistoryPolicy.KEEP_LAST,
                           reliability=ReliabilityPolicy.BEST_EFFORT)
        self.node.create_subscription(Float64MultiArray, "turntable/effort_command",
                                      self.on_command, probe)
        self.node.create_subscription(JointState, "turntable/joint_states",
                                      lambda m: self.feedback.append(time.time()), probe)
        self.node.create_subscription(
            DiagnosticArray, "/diagnostics",
            lambda m: self.diag.extend((s.name, s.message, {v.key: v.value for v in s.values})
                                       for s in m.status), QoSProfile(depth=20))
        self.clients = {}
        for who in ("controller", "plant"):
            self.clients[who] = (self.node.create_client(ChangeState, f"{who}/change_state"),
                                 self.node.create_client(GetState, f"{who}/get_state"))
        self.set_params = self.node.create_client(SetParameters, "controller/set_parameters")
        self.ChangeState, self.GetState, self.SetParameters = ChangeState, GetState, SetParameters

    def on_command(self, m, info):
        self.commands.append((info["source_timestamp"] * 1e-9, list(m.data)))

    def spin(self, seconds):
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            self.ex.spin_once(timeout_sec=0.005)

    def _call(self, client, request, timeout=20.0):
        assert client.wait_for_service(timeout_sec=timeout), client.srv_name
        fut = client.call_async(request)
        self.ex.spin_until_future_complete(fut, timeout_sec=timeout)
        assert fut.done(), f"no answer from {client.srv_name}"
        return fut.result()

    def state(self, who):
        return self._call(self.clients[who][1], self.GetState.Request()).current_state.label

    def transition(self, who, label):
        """``(success, wall time asked, wall time answered)``."""
        from lifecycle_msgs.msg import Transition
        req = self.ChangeState.Request(transition=Transition(label=label))
        t0 = time.time()
        ok = self._call(self.clients[who][0], req).success
        return ok, t0, time.time()

    def set_param(self, name, value):
        from rclpy.parameter import Parameter
        msg = Parameter(name, value=value).to_parameter_msg()
        req = self.SetParameters.Request(parameters=[msg])
        return self._call(self.set_params, req).results[0]

    def close(self):
        import rclpy
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.ctx)


def since(cmds, t0, t1=math.inf):
    return [(t, u) for t, u in cmds if t0 <= t < t1]


def largest_step(cmds):
    """The largest change of any axis's torque between consecutive commands [N m]."""
    return max((max(abs(a - b) for a, b in zip(u, v)) for (_, u), (_, v) in
                zip(cmds, cmds[1:])), default=0.0)


@pytest.fixture(scope="module")
def graph():
    domain = next_domain_id()
    plant = start("plant", domain)
    ctrl = start("controller", domain, "-p", "autostart:=false")
    op = Operator(domain)
    yield op, plant, ctrl
    op.close()
    for p in (ctrl, plant):
        stop(p)


def test_every_transition_over_dds(graph):
    op, plant, ctrl = graph
    # a plain start walks to active by itself; autostart false waits
    assert op.state("plant") == "active"
    assert op.state("controller") == "unconfigured"
    op.spin(0.5)
    assert op.commands == [], "commands from an unconfigured controller"

    ok, _, _ = op.transition("controller", "configure")
    assert ok and op.state("controller") == "inactive"
    t = time.time()
    op.spin(0.5)
    assert since(op.commands, t) == [], "commands from an inactive controller"
    assert any(d[2].get("lifecycle_state") == "inactive" for d in op.diag
               if d[0].endswith("controller")), "no inactive report on /diagnostics"

    ok, t_ask, t_ans = op.transition("controller", "activate")
    assert ok and op.state("controller") == "active"
    op.spin(2.0)
    after = since(op.commands, t_ask)
    assert after and after[0][0] <= t_ans + 0.5, "no command within 0.5 s of activate"
    t_fresh = after[0][0]                           # the window: from the first command
    fresh = since(op.commands, t_fresh, t_fresh + WINDOW_S)
    assert len(fresh) > 0.5 * WINDOW_S * 500, f"{len(fresh)} commands in {WINDOW_S} s"
    assert any(any(x != 0.0 for x in u) for _, u in since(op.commands, t_fresh))

    ok, t_ask, t_ans = op.transition("controller", "deactivate")
    assert ok and op.state("controller") == "inactive"
    op.spin(0.5)
    after = since(op.commands, t_ask)
    # the transition itself sends one command, zero on every axis, before it answers (the
    # ticks that ran while the request was on its way precede it); nothing follows it
    zeros = [(t, u) for t, u in after if all(x == 0.0 for x in u)]
    assert zeros and zeros[0][0] <= t_ans, (after[-3:], t_ask, t_ans)
    assert after[-1] == zeros[0], f"{len(after)} commands after deactivate: {after[-3:]}"

    ok, t_re, _ = op.transition("controller", "activate")
    assert ok
    op.spin(1.0)
    t_re = since(op.commands, t_re)[0][0]
    again = since(op.commands, t_re, t_re + WINDOW_S)
    assert len(again) > 0.5 * WINDOW_S * 500
    # bumpless: no step in the torque beyond what the fresh start on the same held axes
    # gave (the observers restart on the current measurement either way), with 20 % and
    # 1 % of the 10 N m limit for noise and the drive's quantised torque
    fresh_step, again_step = largest_step(fresh), largest_step(again)
    assert again_step <= 1.2 * fresh_step + 0.1, (again_step, fresh_step)
    first = again[0][1]
    assert max(abs(x) for x in first) <= max(abs(x) for _, u in fresh for x in u) + 0.1, first


def ensure_active(op, who):
    """Walk ``who`` to active from wherever an earlier test left it, so each test also runs
    alone (``-k``)."""
    if op.state(who) == "unconfigured":
        assert op.transition(who, "configure")[0]
    if op.state(who) != "active":
        assert op.transition(who, "activate")[0]


def test_structural_parameters_wait_for_inactive(graph):
    op, _plant, _ctrl = graph
    ensure_active(op, "controller")
    res = op.set_param("rate_hz", 250.0)
    assert not res.successful and "inactive" in res.reason, res.reason
    assert op.transition("controller", "deactivate")[0]
    res = op.set_param("rate_hz", 250.0)
    assert res.successful, res.reason
    ok, t, _ = op.transition("controller", "activate")
    assert ok
    op.spin(2.0)
    rate = len(since(op.commands, t + 0.5, t + 1.5))
    assert 200 <= rate <= 300, f"{rate} commands/s after rate_hz 250"
    assert op.transition("controller", "deactivate")[0]
    assert op.set_param("rate_hz", 500.0).successful


def test_cleanup_and_a_refused_configure(graph):
    op, _plant, _ctrl = graph
    if op.state("controller") == "active":
        assert op.transition("controller", "deactivate")[0]
    assert op.transition("controller", "cleanup")[0]
    assert op.state("controller") == "unconfigured"
    # a value the whole-config check refuses is refused at set time already
    res = op.set_param("beta02", 300.0)
    assert not res.successful and "beta02" in res.reason, res.reason
    t = time.time()
    assert op.transition("controller", "configure")[0]
    assert op.transition("controller", "activate")[0]
    op.spin(1.0)
    assert since(op.commands, t), "no commands after cleanup, configure, activate"


def test_the_plant_pauses_while_inactive(graph):
    # the plant publishes only while commands hold: an active controller feeds it
    op, _plant, _ctrl = graph
    ensure_active(op, "controller")
    op.spin(0.5)
    assert op.transition("plant", "deactivate")[0]
    assert op.state("plant") == "inactive"
    op.spin(0.2)
    t = time.time()
    op.spin(0.5)
    assert [x for x in op.feedback if x > t] == [], "joint_states from a paused plant"
    assert op.transition("plant", "activate")[0]
    op.spin(1.0)
    assert [x for x in op.feedback if x > t + 0.5], "no joint_states after activate"


def test_shutdown_ends_the_process(graph):
    op, plant, ctrl = graph
    assert op.transition("controller", "shutdown")[0]
    assert ctrl.wait(timeout=10) == 0
    assert op.transition("plant", "shutdown")[0]
    assert plant.wait(timeout=10) == 0


def test_a_bad_file_fails_configure_with_its_name(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("controller:\n  ros__parameters:\n    beta02: 300.0\n")
    domain = next_domain_id()
    # autostart: exits 2 naming the parameter, as an unmanaged node did
    env = ros_env(domain)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in sys.path if p])
    r = subprocess.run(command_for("controller") + ["--ros-args", "--params-file",
                                                    str(PHASE3), "--params-file", str(bad)],
                       env=env, cwd=str(ROOT), capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "beta02" in r.stderr, r.stderr
    # managed: configure fails, the node stays unconfigured and says why
    ctrl = start("controller", domain, "--params-file", str(bad), "-p", "autostart:=false")
    op = Operator(domain)
    try:
        assert op.state("controller") == "unconfigured"
        assert not op.transition("controller", "configure")[0]
        assert op.state("controller") == "unconfigured"
        op.spin(1.2)
        errs = [d[2].get("configure_error", "") for d in op.diag if d[0].endswith("controller")]
        assert any("beta02" in e for e in errs), errs
    finally:
        op.close()
        stop(ctrl)


def test_a_plain_start_is_active():
    """``ros2 run adrc_attitude controller --ros-args --params-file F`` (autostart true):
    active without a lifecycle manager, and sending commands (zero: no plant answers)."""
    domain = next_domain_id()
    ctrl = start("controller", domain)
    op = Operator(domain)
    try:
        assert op.state("controller") == "active"
        op.spin(0.5)
        assert op.commands and all(u == [0.0, 0.0] for _, u in op.commands)
    finally:
        op.close()
        rc = stop(ctrl)
        assert rc == 0, f"exit {rc} on SIGINT; its stderr ends:\n{ctrl.stderr.read()[-2000:]}"


def _ends_with(script, code):
    """Run ``script`` as a process of the project's environment: it exits ``code``, with a
    traceback exactly where that is not 0."""
    env = ros_env(next_domain_id())
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in sys.path if p])
    r = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == code, r.stderr
    assert ("Traceback" in r.stderr) == (code != 0), r.stderr


@pytest.mark.parametrize("shut_down, code", [(True, 0), (False, 1)])
def test_a_signal_while_a_node_starts_ends_it_cleanly(shut_down, code):
    """A SIGINT that lands while a node is still being built shuts the context down under
    it (rclpy's handler), and the next call into rcl raises: the process then ends with 0
    and no traceback, as after a stop. The same error with the context still up is a real
    fault: a traceback and exit 1."""
    script = ("import rclpy, sys\n"
              "from adrc_attitude.base.ros import spin_node\n"
              "def factory():\n"
              f"    if {shut_down}:\n"
              "        rclpy.shutdown()\n"
              "    raise RuntimeError('publisher context is invalid')\n"
              "sys.exit(spin_node(factory))\n")
    _ends_with(script, code)


@pytest.mark.parametrize("shut_down, code", [(True, 0), (False, 1)])
def test_a_signal_while_a_callback_runs_ends_it_cleanly(shut_down, code):
    """The same once spinning: a SIGINT that shuts the context down while a timer's
    callback runs makes its next publish raise ("publisher's context is invalid"); the
    process ends with 0 and no traceback. With the context still up the error is a fault."""
    script = ("import rclpy, sys\n"
              "from rclpy.node import Node\n"
              "from std_msgs.msg import Empty\n"
              "from adrc_attitude.base.ros import spin_node\n"
              "class Ticker(Node):\n"
              "    def __init__(self):\n"
              "        super().__init__('ticker')\n"
              "        self.pub = self.create_publisher(Empty, 'tick', 1)\n"
              "        self.create_timer(0.01, self.on_tick)\n"
              "    def on_tick(self):\n"
              f"        if {shut_down}:\n"
              "            rclpy.shutdown()          # what rclpy's signal handler does\n"
              "            self.pub.publish(Empty())\n"
              "        raise RuntimeError('a real fault')\n"
              "sys.exit(spin_node(Ticker))\n")
    _ends_with(script, code)
