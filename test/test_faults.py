# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Faults on the live graph: plant, controller and recorder as processes over DDS, and a
fault injector in this process between the plant's feedback and the controller.

Two timelines run once each (module fixtures), then every fault has a test that reads its
window. The plant publishes on ``fault/joint_states_in`` (remapped); the injector passes
it on to ``turntable/joint_states`` untouched or with the fault of the moment. Setpoints
(docking phase: rx 0.3 deg, rz -0.2 deg) are republished at 2 Hz, as the sequencer does.

Figures asserted and where they come from:
- feedback_timeout_s = 0.05 s (phase 3 file): commands must drop to zero within it plus
  two control periods and the transport (0.1 s allowed);
- back inside +-0.01 deg after the fault within the paper's 3 s settling plus what the NTD
  profile needs to come back from where the fault left the axis (2*sqrt(D/r));
- faults the loop rides through (delay, duplicates, reordering, a 20 ms NaN burst, the
  setpoint flood) keep the axis within RIDE_THROUGH = 2 x the band (measured in two runs of
  this file: 0.0002-0.0005 deg; the margin is for a 20 ms stall of this VM, which alone can
  move the axis by about the band: docs/ros_contract.md, "Faults on the live graph"); the
  measured largest error is printed;
- counts equal to what the injector sent (within best-effort loss on this host).

Each timeline runs once: a failure is a failure. The machine's own stalls are measured
by an independent canary process (``test/canary.py``: a 1 ms sleep loop that notes how
late it wakes) and printed beside the results, so a report says what the machine did.
"""
import collections
import io
import math
import os
import signal
import subprocess
import sys
import time

import pytest

from adrc_attitude.nodes import processes
from adrc_attitude.nodes.processes import ros_env
from adrc_attitude.nodes.controller import DIAG_WINDOW_S
from support import PHASE_FILES, ROOT, next_domain_id

pytestmark = pytest.mark.live

PHASE3 = [p for p in PHASE_FILES if "phase3" in p.name][0]
TARGET = {"rx": 0.3, "rz": -0.2}
TOL = 0.01
RIDE_THROUGH = 2 * TOL
TIMEOUT = 0.05


# The plant samples at 250 Hz here (the phase file: 500) and publishes its truth at 100 Hz:
# this process relays every sample, and at 500 Hz the relay, the probes, the recorder and
# the nodes overloaded the 2 cores in heavier moments. The controller still runs at 500 Hz.
PLANT_ARGS = ("-p", "sensor_rate_hz:=250.0", "-p", "truth_rate_hz:=100.0", "-r",
              "turntable/joint_states:=fault/joint_states_in")


def monotonic_of(wall_s):
    """A system-clock time (a message's stamp, a writer's source time) on this process's
    monotonic clock."""
    return wall_s - (time.time() - time.monotonic())


# This process relays every plant sample to the controller (the injector), at normal
# priority: a controller and a plant at real-time priority would preempt their own feedback
# path. The timelines run them at normal priority (the faults they inject do not depend on
# it); test_realtime.py and test_stress.py test the priority.
NORMAL_PRIORITY = ("-p", "thread_priority:=0")


def start(name, domain, *extra, stderr=subprocess.DEVNULL):
    env = ros_env(domain)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in sys.path if p])
    prio = NORMAL_PRIORITY if name in ("controller", "plant") else ()
    return processes.start(name, ["--ros-args", "--params-file", str(PHASE3), *prio, *extra],
                           env, stderr=stderr, cwd=str(ROOT))


class Graph:
    """The processes, the injector and the probes of one timeline."""

    def __init__(self, tmp, domain):
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.qos import QoSProfile, qos_profile_sensor_data
        from diagnostic_msgs.msg import DiagnosticArray
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64MultiArray
        self.domain, self.bag = domain, tmp / "bag"
        # This process is on the loop's path (the injector). A cyclic-GC pass over the
        # test session's heap stalls it for long enough to starve the controller of
        # feedback: freeze what exists and pause the collector for the timeline, as the
        # bench does for its listener (reference counting still frees).
        import gc
        gc.collect()
        gc.freeze()
        gc.disable()
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=domain)
        self.node = Node("fault_injector", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.JointState = JointState
        self.mode = "pass"
        self.target = dict(TARGET)                 # what publish_setpoint sends
        self.off_target = 0                        # ... of it, setpoints not TARGET
        self.delay_s = 0.0
        self.queue = collections.deque()
        self.held = None
        self.sent = collections.Counter()          # what the injector published, by mode
        self.relayed = []                          # when it published feedback (monotonic)
        self.torque = []                           # (t, [torques])
        self.truth = []                            # (t, {axis: deg})
        self.rate = []                             # (t, {axis: deg/s}), the true rates
        self.diag = []                             # (t sent, level, {key: value})
        self.plant_diag = []                       # ... the plant's
        self.pub_fb = self.node.create_publisher(JointState, "turntable/joint_states",
                                                 qos_profile_sensor_data)
        self.pub_sp = self.node.create_publisher(JointState, "attitude/setpoint",
                                                 QoSProfile(depth=10))
        self.node.create_subscription(JointState, "fault/joint_states_in", self.on_feedback,
                                      qos_profile_sensor_data)
        self.sent_at = []                          # when the controller sent each (monotonic)
        self.node.create_subscription(Float64MultiArray, "turntable/effort_command",
                                      self.on_command, qos_profile_sensor_data)
        self.node.create_subscription(JointState, "plant/truth", self.on_truth,
                                      QoSProfile(depth=100))
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self.on_diag,
                                      QoSProfile(depth=20))
        self.node.create_timer(0.0005, self.release)
        self.node.create_timer(0.5, self.publish_setpoint)
        self.procs = {"recorder": start("recorder", domain, "-p", f"output_dir:={self.bag}")}
        time.sleep(1.0)                            # the recorder discovers what follows
        self.procs["plant"] = start("plant", domain, *PLANT_ARGS)
        self.procs["controller"] = start("controller", domain)
        self.t0 = time.monotonic()

    # --- the injector ------------------------------------------------------------------
    def on_feedback(self, m):
        mode = self.mode
        if mode == "drop":
            self.sent["dropped"] += 1
            return
        if mode == "delay":
            self.queue.append((time.monotonic() + self.delay_s, m))
            return
        if mode == "nan":
            m.position = [math.nan] * len(m.position)
        elif mode == "unknown":
            m.name = ["rq"] + list(m.name[1:])
        elif mode == "reorder":                    # swap each pair: the older arrives last
            if self.held is None:
                self.held = m
                return
            self.publish(m, mode)
            m, self.held = self.held, None
        self.publish(m, mode)
        if mode == "duplicate":
            self.publish(m, mode)

    def publish(self, m, mode):
        self.pub_fb.publish(m)
        self.sent[mode] += 1
        self.relayed.append(time.monotonic())

    def relay_gap(self, t0, t1):
        """[s] the longest the injector went without publishing feedback within [t0, t1]:
        when the controller goes stale, this says whether the relay (this process) did it."""
        ts = [t for t in self.relayed if t0 <= t <= t1]
        return max((b - a for a, b in zip(ts, ts[1:])), default=math.inf)

    def release(self):
        now = time.monotonic()
        while self.queue and self.queue[0][0] <= now:
            self.publish(self.queue.popleft()[1], "delay")

    def set_mode(self, mode, delay_s=0.0):
        self.release()
        if self.mode == "delay":
            while self.queue:
                self.publish(self.queue.popleft()[1], "delay")
        if self.held is not None:
            self.publish(self.held, self.mode)
            self.held = None
        self.mode, self.delay_s = mode, delay_s
        return time.monotonic()

    # --- probes ------------------------------------------------------------------------
    def publish_setpoint(self):
        m = self.JointState(name=list(self.target),
                            position=[math.radians(v) for v in self.target.values()])
        m.header.stamp = self.node.get_clock().now().to_msg()
        self.pub_sp.publish(m)
        self.off_target += self.target != TARGET

    def on_command(self, m, info):
        self.torque.append((time.monotonic(), list(m.data)))
        # the writer's source time: a gap here is the controller's, not this listener's
        self.sent_at.append(monotonic_of(info["source_timestamp"] * 1e-9))

    def send_gap(self, t0, t1):
        """[s] the longest the controller went without sending a command within [t0, t1]."""
        ts = [t for t in self.sent_at if t0 <= t <= t1]
        return max((b - a for a, b in zip(ts, ts[1:])), default=math.inf)

    def on_truth(self, m):
        now = time.monotonic()
        self.truth.append((now, {n: math.degrees(p) for n, p in zip(m.name, m.position)}))
        self.rate.append((now, {n: math.degrees(v) for n, v in zip(m.name, m.velocity)}))

    def on_diag(self, m):
        # when the controller published it (its stamp, on this clock), not when this
        # process got round to it: under load the listener can fall behind by a report
        sent = monotonic_of(m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec)
        for st in m.status:
            lv = st.level if isinstance(st.level, int) else int.from_bytes(st.level, "little")
            row = (sent, lv, {kv.key: kv.value for kv in st.values})
            if st.name == "adrc_attitude: controller":
                self.diag.append(row)
            elif st.name == "adrc_attitude: plant":
                self.plant_diag.append(row)

    def spin(self, seconds):
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            self.ex.spin_once(timeout_sec=0.0005)
            for name, p in self.procs.items():
                if p.poll() is not None and not getattr(p, "expected_exit", False):
                    raise AssertionError(f"{name} exited with {p.returncode}")

    def wait_controlling(self, timeout=30.0):
        """Until a command with torque arrives that was sent after this call."""
        t0 = time.monotonic()
        t_end = t0 + timeout
        while time.monotonic() < t_end:
            self.spin(0.05)
            if any(t > t0 and any(x != 0.0 for x in v) for t, v in self.torque[-5:]):
                return time.monotonic()
        raise AssertionError("no torque from the controller")

    def wait_in_band(self, hold=1.0, timeout=30.0):
        """Spin until the axes have been inside the band for ``hold`` s; an AssertionError
        after ``timeout`` (the timeline cannot go on from an axis that never settled)."""
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end:
            self.spin(0.1)
            now = time.monotonic()
            recent = [t for t, _ in self.truth if t >= now - hold]
            if recent and recent[0] <= now - 0.9 * hold and self.error(now - hold, now) <= TOL:
                return now
        raise AssertionError(f"not back in the band within {timeout} s: error "
                             f"{self.error(time.monotonic() - hold, time.monotonic()):.4f} deg")

    def wait_plant_report(self, holds, since, timeout=15.0):
        """Spin until a plant report sent after ``since`` satisfies ``holds`` (its values);
        returns when it was sent. An AssertionError after ``timeout``."""
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end:
            self.spin(0.1)
            sent = [t for t, _, c in self.plant_diag if t > since and holds(c)]
            if sent:
                return sent[0]
        raise AssertionError(f"no plant report as wanted within {timeout} s of waiting: "
                             f"last {self.plant_diag[-1][2] if self.plant_diag else None}")

    def kill(self, name):
        """SIGKILL one process; returns when it was sent (monotonic)."""
        p = self.procs[name]
        p.expected_exit = True
        p.send_signal(signal.SIGKILL)
        t = time.monotonic()
        p.wait(10)
        return t

    def close(self):
        processes.stop_graph(self.procs)
        self.ex.shutdown()
        self.node.destroy_node()
        import gc
        import rclpy
        rclpy.try_shutdown(context=self.ctx)
        gc.enable()
        gc.unfreeze()

    # --- reading the timeline ----------------------------------------------------------
    def error(self, t0, t1):
        """Largest |target - angle| over both axes, truth samples in [t0, t1)."""
        e = [max(abs(TARGET[a] - d[a]) for a in TARGET) for t, d in self.truth if t0 <= t < t1]
        return max(e) if e else math.nan

    def back_in_band(self, t_from, t_until):
        """Time from ``t_from`` to the last entry into the band before ``t_until``; inf when
        the window has no truth sample (nothing shows the axis in the band)."""
        tr = [(t, max(abs(TARGET[a] - d[a]) for a in TARGET)) for t, d in self.truth
              if t_from <= t < t_until]
        out = [t for t, e in tr if e > TOL]
        if not tr or tr[-1][1] > TOL:
            return math.inf                     # still outside at the end of the window
        return 0.0 if not out else out[-1] - t_from

    def recovery_bound(self, t):
        """How long the way back into the band may take from where the axis is at ``t``:
        the NTD profile needs 2*sqrt(D/r) from rest for a distance D (docs/MATH.md section 3),
        plus the paper's 3 s settling."""
        from adrc_attitude.sim.phase import load_phase
        r = load_phase(PHASE3).controller.core.r_deg_s2
        d = self.error(t - 0.05, t + 0.05)
        return 2.0 * math.sqrt((d if math.isfinite(d) else TOL) / r) + 3.0

    def zero_after(self, t):
        """Delay from ``t`` to the first all-zero command."""
        z = [tt for tt, v in self.torque if tt >= t and all(x == 0.0 for x in v)]
        return z[0] - t if z else math.inf

    def torque_after(self, t):
        """Delay from ``t`` to the first command with a non-zero torque."""
        z = [tt for tt, v in self.torque if tt >= t and any(x != 0.0 for x in v)]
        return z[0] - t if z else math.inf

    def levels(self, t0, t1):
        return {lv for t, lv, _ in self.diag if t0 <= t < t1}

    def diag_report(self, t0, t1):
        """The controller's reports sent in [t0, t1): when (from t0), level and the
        rates and counts that set it, for a failure message."""
        keys = ("rejected_per_s", "clamped_per_s", "setpoints_per_s", "unknown_axis",
                "out_of_order", "not_finite", "overruns")
        return [(round(t - t0, 2), lv, {k: c.get(k) for k in keys})
                for t, lv, c in self.diag if t0 <= t < t1]

    def last_counts(self):
        return self.diag[-1][2]


def bag_messages(bag_dir):
    """Every message that can be read from the bag, a truncated one included:
    ``{topic: [(log_time_s, decoded)]}``."""
    from mcap.stream_reader import StreamReader
    from mcap_ros2.decoder import DecoderFactory
    data = next(bag_dir.glob("*.mcap")).read_bytes()
    schemas, channels, out = {}, {}, collections.defaultdict(list)
    try:
        for rec in StreamReader(io.BytesIO(data)).records:
            kind = type(rec).__name__
            if kind == "Schema":
                schemas[rec.id] = DecoderFactory().decoder_for("cdr", rec)
            elif kind == "Channel":
                channels[rec.id] = (rec.topic, rec.schema_id)
            elif kind == "Message":
                topic, sid = channels[rec.channel_id]
                out[topic].append((rec.log_time * 1e-9, schemas[sid](rec.data)))
    except Exception:        # the tail a killed recorder left: no footer, a partial record
        pass
    return out


# --- timeline A: what can go wrong with the feedback signal ---------------------------
FAULTS_A = [("drop", 1.0), ("delay", 3.0), ("duplicate", 2.0), ("reorder", 2.0),
            ("nan", 0.2), ("nan_short", 0.02), ("unknown", 0.5), ("flood", 2.0),
            ("out_of_range", 0.3)]
OUT_OF_RANGE = {"rx": 45.0, "rz": TARGET["rz"]}   # rx past setpoint_max_deg (30)
RECOVER = 5.0


def with_canary(run):
    """Run a timeline once, with the canary beside it."""
    canary = subprocess.Popen([sys.executable, str(ROOT / "test" / "canary.py")],
                              stdout=subprocess.PIPE, text=True)
    try:
        g, w = run()
    finally:
        canary.send_signal(signal.SIGINT)
        out = canary.communicate(timeout=10)[0].strip()
    print(f"machine stalls during the timeline (canary): {out}")
    w["canary"] = out            # said in the ride-through failure messages
    return g, w


@pytest.fixture(scope="module")
def timeline_a(tmp_path_factory):
    return with_canary(lambda: run_timeline_a(tmp_path_factory.mktemp("faults_a")))


def run_timeline_a(tmp):
    g = Graph(tmp, next_domain_id())
    windows = {}
    try:
        g.wait_controlling()
        g.spin(4.0)                                 # settle on the targets
        windows["before"] = (g.t0, time.monotonic())
        windows["baseline"] = (time.monotonic() - 3.0, time.monotonic())   # settled, no fault
        for fault, dur in FAULTS_A:
            g.spin(0.5)
            if fault == "flood":
                flood = subprocess.Popen(
                    [sys.executable, str(ROOT / "test" / "flood_setpoints.py"), "--rate", "10000",
                     "--seconds", str(dur), "--rx", str(TARGET["rx"]), "--rz", str(TARGET["rz"]),
                     "--subscribers", "2"],                   # controller and recorder
                    env=ros_env(g.domain), cwd=str(ROOT), stdout=subprocess.PIPE, text=True)
                t0 = time.monotonic()
                # the injector relays every sample: it keeps spinning until the flood is
                # over, never blocked on the flooding process
                t_end = t0 + dur + 30.0
                while flood.poll() is None and time.monotonic() < t_end:
                    g.spin(0.02)
                if flood.poll() is None:
                    flood.kill()
                out = flood.stdout.read()
                t1 = time.monotonic()
                windows["flood_sent"] = int(out.split()[0])
            elif fault == "out_of_range":
                t0 = time.monotonic()
                g.target = dict(OUT_OF_RANGE)
                before = g.off_target
                while time.monotonic() < t0 + dur:
                    g.publish_setpoint()
                    g.spin(0.05)
                g.target = dict(TARGET)
                g.publish_setpoint()
                t1 = time.monotonic()
                windows["out_of_range_sent"] = g.off_target - before
            else:
                mode = "nan" if fault.startswith("nan") else fault
                t0 = g.set_mode(mode, delay_s=0.005)
                g.spin(dur)
                t1 = g.set_mode("pass")
            g.spin(RECOVER)
            windows[fault] = (t0, t1)
        g.wait_in_band()
        g.spin(2.5)                                 # the loop's rate once it is over
    finally:
        g.close()
    windows["end"] = time.monotonic()
    windows["wall_minus_mono"] = time.time() - time.monotonic()
    return g, windows


def ridden_through(g, w, fault):
    """A fault the loop rides out: within RIDE_THROUGH during it, in band within 3 s after.
    Returns the largest error during the fault."""
    t0, t1 = w[fault]
    err = g.error(t0, t1)
    assert err <= RIDE_THROUGH, (fault, err, "canary: " + w["canary"])
    assert g.back_in_band(t1, t1 + RECOVER) < g.recovery_bound(t1), (fault,
                                                                     "canary: " + w["canary"])
    return err


def assert_cleared(g, w, t1):
    """After rejected feedback that ended at ``t1``: once the diagnostics window has passed,
    every report says no rejections (``rejected_per_s`` 0) and OK. The one other level
    allowed there is ERROR (stale) right after this process, the injector, stopped relaying
    for longer than the timeout: that is the stale check reporting a gap this process made
    (a stall of the machine), not a rejection that failed to clear."""
    a, b = t1 + DIAG_WINDOW_S + 1.0, t1 + RECOVER
    rows = [(t, lv, c) for t, lv, c in g.diag if a <= t < b]
    why = (g.diag_report(t1, b), f"injector's longest relay gap {g.relay_gap(a - 0.5, b):.3f} s",
           "canary: " + w["canary"])
    assert len(rows) >= 2, why
    for t, lv, c in rows:
        assert float(c["rejected_per_s"]) == 0.0, why
        assert lv == 0 or (lv == 2 and g.relay_gap(t - 0.5, t + 0.1) > TIMEOUT), why


def test_dropped_feedback_gives_zero_torque_then_recovers(timeline_a):
    g, w = timeline_a
    t0, t1 = w["drop"]
    assert g.zero_after(t0) <= TIMEOUT + 0.05
    assert 2 in g.levels(t0, t1 + 0.5)                        # ERROR while stale
    assert g.torque_after(t1) <= 0.05
    rec = g.back_in_band(t1, t1 + RECOVER)
    print(f"drop {t1 - t0:.2f} s: zero torque after {g.zero_after(t0) * 1e3:.0f} ms, "
          f"resumed {g.torque_after(t1) * 1e3:.0f} ms after, back in band {rec:.2f} s")
    assert rec < g.recovery_bound(t1)


def test_delayed_feedback_keeps_control(timeline_a):
    g, w = timeline_a
    t0, t1 = w["delay"]
    # never stale: 5 ms < timeout; on failure, say who stopped the feedback
    assert g.zero_after(t0) > t1 - t0, (
        f"zero torque {g.zero_after(t0):.3f} s into the delay; the injector's longest gap in "
        f"relaying {1e3 * g.relay_gap(t0, t1):.1f} ms; canary: {w.get('canary')}")
    err = ridden_through(g, w, "delay")
    print(f"delay 5 ms for {t1 - t0:.1f} s: max error {err:.4f} deg")


def test_duplicated_feedback_is_dropped_and_harmless(timeline_a):
    g, w = timeline_a
    err = ridden_through(g, w, "duplicate")
    dup = int(g.last_counts()["duplicates"])
    print(f"duplicate: {g.sent['duplicate']} published, {dup} dropped as duplicates, max "
          f"error {err:.4f} deg")
    assert 0.9 * g.sent["duplicate"] / 2 <= dup <= g.sent["duplicate"] / 2


def test_reordered_feedback_is_refused_and_harmless(timeline_a):
    g, w = timeline_a
    err = ridden_through(g, w, "reorder")
    ooo = int(g.last_counts()["out_of_order"])
    print(f"reorder: {g.sent['reorder']} published, {ooo} refused as out of order, max "
          f"error {err:.4f} deg")
    assert 0.9 * g.sent["reorder"] / 2 <= ooo <= g.sent["reorder"] / 2 + 1


def test_nan_bursts_never_reach_the_command(timeline_a):
    g, w = timeline_a
    assert all(math.isfinite(x) for _, v in g.torque for x in v)
    t0, t1 = w["nan"]                                     # 0.2 s: longer than the timeout
    assert g.zero_after(t0) <= TIMEOUT + 0.05
    assert g.back_in_band(t1, t1 + RECOVER) < g.recovery_bound(t1)
    s0, s1 = w["nan_short"]                               # 20 ms: control carries on
    assert g.error(s0, s1 + 0.5) <= RIDE_THROUGH
    assert g.back_in_band(s1, s1 + RECOVER) < g.recovery_bound(s1)
    assert_cleared(g, w, s1)                              # the WARN clears after it
    n = int(g.last_counts()["not_finite"])
    print(f"nan: {g.sent['nan']} NaN messages published, {n} refused; max error through the "
          f"20 ms burst {g.error(s0, s1 + 0.5):.4f} deg")
    assert 0.9 * g.sent["nan"] <= n <= g.sent["nan"]


def test_unknown_axis_names_are_refused(timeline_a):
    g, w = timeline_a
    t0, t1 = w["unknown"]
    n = int(g.last_counts()["unknown_axis"])
    assert 0.9 * g.sent["unknown"] <= n <= g.sent["unknown"]
    assert g.zero_after(t0) <= TIMEOUT + 0.05            # nothing usable: stale
    assert g.levels(t0, t1 + 0.6) & {1, 2}               # WARN (rejected) / ERROR (stale)
    assert_cleared(g, w, t1)          # the level is the recent rate: it clears once they stop
    assert g.back_in_band(t1, t1 + RECOVER) < g.recovery_bound(t1)


def test_setpoint_flood_at_10_khz_does_not_stop_the_loop(timeline_a):
    """The flood takes CPU that the loop needs (on 2 cores: the flooding process, the
    recorder taking every message and the controller's executor taking each one). What is
    required: the loop keeps running, the axis stays within RIDE_THROUGH meanwhile, the
    output stays finite and bounded, diagnostics say what is going on, the axis comes back
    into the band, and the loop's rate returns to what it was before the flood (within
    20 %)."""
    g, w = timeline_a
    t0, t1 = w["flood"]

    def rate(a, b):
        ticks = [(t, int(c["ticks"])) for t, _, c in g.diag if a <= t <= b]
        return (ticks[-1][1] - ticks[0][1]) / (ticks[-1][0] - ticks[0][0])
    during, after = rate(t0, t1), rate(w["end"] - 2.5, w["end"])
    err = g.error(t0, t1)
    rec = g.back_in_band(t1, w["end"])
    base = rate(*w["baseline"])
    # after the flood the recorder works off its backlog (~20,000 messages) and takes CPU
    # the loop needs for several seconds; allowed: 10 s (measured: 0.6-5.2 s)
    bound = 10.0
    print(f"flood: {w['flood_sent']} setpoints in 2 s ({w['flood_sent'] / 2:.0f}/s); loop "
          f"{during:.0f} Hz meanwhile, {after:.0f} Hz once over ({base:.0f} before); max "
          f"error during {err:.4f} deg, "
          f"back in band {rec:.2f} s after it stopped (allowed {bound:.2f})")
    assert w["flood_sent"] >= 2000
    assert during >= 100.0 and after >= 0.8 * base
    assert err <= RIDE_THROUGH, ("flood", err, "canary: " + w["canary"])
    warned = [c for t, lv, c in g.diag if t0 <= t <= t1 + 0.6 and lv == 1
              and float(c.get("setpoints_per_s", 0)) > 200]
    said = [(round(t - t0, 2), lv, c.get("setpoints_per_s")) for t, lv, c in g.diag
            if t0 <= t <= t1 + 0.6]
    assert warned, ("no WARN of a setpoint flood while flooded: (s, level, setpoints/s)", said)
    # the flood warning clears once the flood is over (the loop may still be catching up)
    assert 0 in g.levels(t1 + DIAG_WINDOW_S + 1.0, w["end"]), g.levels(t1, w["end"])
    from adrc_attitude.sim.phase import load_phase
    limit = max(load_phase(PHASE3).controller.torque_per_u_nm()) * (1 + 1e-9)   # I a_c u_max
    assert all(math.isfinite(x) and abs(x) <= limit for t, v in g.torque
               if t0 <= t <= t1 for x in v)
    assert rec < bound


def test_an_out_of_range_setpoint_is_clamped_and_reported(timeline_a):
    """Setpoints of rx = 45 deg over DDS for 0.3 s, past ``setpoint_max_deg`` (30): the
    contract clamps them to the limit (docs/ros_contract.md), counts each in
    ``setpoint_clamped`` and reports WARN with a clamping rate; the recording shows the
    target the loop ran on (30.0); the WARN clears and the axis returns to the band."""
    g, w = timeline_a
    t0, t1 = w["out_of_range"]
    n_sent = w["out_of_range_sent"]
    before = [int(c["setpoint_clamped"]) for t, _, c in g.diag if t < t0]
    after = [int(c["setpoint_clamped"]) for t, _, c in g.diag if t > t1 + 0.6]
    clamped = after[-1] - (before[-1] if before else 0)
    print(f"out of range: {n_sent} setpoints sent, {clamped} clamped")
    assert n_sent >= 4 and clamped == n_sent             # reliable: every one counted
    warned = [c for t, lv, c in g.diag if t0 <= t <= t1 + 0.6 and lv == 1
              and float(c["clamped_per_s"]) > 0]
    assert warned, g.diag_report(t0, t1 + 1.0)
    assert_cleared(g, w, t1)
    msgs = bag_messages(g.bag)
    offset = w["wall_minus_mono"]
    rows = [m for t, m in msgs["/controller/state"] if t0 + 0.05 < t - offset < t1]
    labels = {d.label.split(":", 1)[0]: d.label.split(":", 1)[1] for d in rows[0].layout.dim
              if ":" in d.label}
    fields, axes = labels["field"].split(","), labels["axis"].split(",")
    col = axes.index("rx") * len(fields) + fields.index("setpoint_deg")
    assert {m.data[col] for m in rows} == {30.0}, {m.data[col] for m in rows}
    assert g.back_in_band(t1, w["end"]) < g.recovery_bound(t1)


def test_the_recording_holds_every_fault(timeline_a):
    g, w = timeline_a
    msgs = bag_messages(g.bag)
    fb = msgs["/turntable/joint_states"]
    published = sum(v for k, v in g.sent.items() if k != "dropped")
    # best effort (sensor data): under load the recorder may miss a few; measured 99.4 and
    # 99.8 % in two runs of this file
    assert 0.98 * published <= len(fb) <= published
    assert sum(1 for _, m in fb if any(math.isnan(p) for p in m.position)) >= \
        0.9 * g.sent["nan"]
    assert sum(1 for _, m in fb if "rq" in m.name) >= 0.9 * g.sent["unknown"]
    # one state row per tick; a flood or a stall lowers the rate (measured in the flood test)
    assert len(msgs["/controller/state"]) > 0.5 * 500 * (w["end"] - w["before"][1])
    sp = len(msgs["/attitude/setpoint"])
    print(f"recorded: {len(fb)} of {published} feedback messages the injector sent, "
          f"{sp} setpoints for the {w['flood_sent']} of the flood")
    assert sp >= 0.8 * w["flood_sent"]


# --- timeline B: processes restarted or killed ----------------------------------------
SLEW = {"rx": 12.0, "rz": TARGET["rz"]}
SPIN_DEG_S = 5.0


def rx_torque_limit_deg_s2(ph):
    """[deg/s^2] what the torque limit gives rx: ``limit / I``."""
    i = ph.plant.axes.index("rx")
    return math.degrees(ph.plant.torque_limit_nm[i] / ph.plant.inertia_kgm2[i])


def brake_allowed_s(spin_deg_s):
    """How long the drive may take to stop rx from ``spin_deg_s`` once the controller is
    killed (phase 3's plant and controller): its last plan, the plant's next tick and a
    truth sample (0.05 s), the rate the plan can add (``a_c`` over the plan) taken back at
    ``limit / I`` less the bias, and five of the brake's 10 ms rate-loop time constants."""
    from adrc_attitude.sim.phase import load_phase
    ph = load_phase(PHASE3)
    a_max = rx_torque_limit_deg_s2(ph)
    plan = ph.controller.command_plan_s
    w0 = spin_deg_s + ph.controller.core.a_c_deg_s2 * plan
    return plan + 0.05 + w0 / (a_max - ph.plant.bias_deg_s2) + 5 * 0.01


BRAKE_WATCH_S = 0.3         # the truth watched past the allowed stop, before the restart


@pytest.fixture(scope="module")
def timeline_b(tmp_path_factory):
    return with_canary(lambda: run_timeline_b(tmp_path_factory.mktemp("faults_b")))


def run_timeline_b(tmp):
    g = Graph(tmp, next_domain_id())
    w = {}
    try:
        g.wait_controlling()
        g.spin(4.0)
        w["settled"] = time.monotonic()
        # a slew of rx towards 12 deg: killed once it turns at SPIN_DEG_S or more
        g.target = dict(SLEW)
        g.publish_setpoint()
        t_end = time.monotonic() + 10.0
        while time.monotonic() < t_end and not (g.rate and g.rate[-1][1]["rx"] >= SPIN_DEG_S):
            g.spin(0.002)
        w["spin_deg_s"] = g.rate[-1][1]["rx"]
        w["controller_killed"] = g.kill("controller")
        g.target = dict(TARGET)
        g.publish_setpoint()
        # the restart waits until the stop could be seen: the faster rx turned, the longer
        g.spin(max(1.0, brake_allowed_s(w["spin_deg_s"]) + BRAKE_WATCH_S + 0.1))
        g.procs["controller"] = start("controller", g.domain)
        w["controller_started"] = time.monotonic()
        g.wait_controlling()
        g.dead = [(w["controller_killed"] - 0.1, time.monotonic())]
        g.wait_in_band()                 # the way back depends on how far it drifted
        w["plant_killed"] = g.kill("plant")
        g.spin(1.0)
        g.procs["plant"] = start("plant", g.domain, *PLANT_ARGS)
        w["plant_started"] = time.monotonic()
        g.spin(1.0)
        g.wait_in_band()
        # the recorder is killed once it reads the new plant's truth: matching a restarted
        # participant's reliable writer took 3.8 s once, and the bag had no truth of it
        w["truth_matched"] = g.wait_plant_report(
            lambda c: int(c.get("truth_readers", 0)) >= 2, w["plant_started"])
        w["recorder_killed"] = g.kill("recorder")
        g.spin(2.0)
        w["end"] = time.monotonic()
        w["wall_minus_mono"] = time.time() - time.monotonic()
    finally:
        g.close()
    return g, w


def test_the_drive_brakes_the_axis_to_rest_when_the_controller_is_killed(timeline_b):
    """The controller SIGKILLed while rx slews at 5 deg/s or more: its last plan runs out
    (``command_plan_s``), the drive brakes (``loss_action: brake``, the default) and rx is
    at rest (below 0.05 deg/s) within what the torque limit allows: the plan, the plant's
    next tick and a truth sample (0.05 s allowed for them), the rate the plan can add
    (``a_c`` over the plan) taken back at ``limit / I`` less the bias, and five of the
    brake's 10 ms rate-loop time constants. The plant's diagnostics time the stop on its
    simulated clock (``brake_to_rest_s``, from the rate the brake set in at): within that
    rate over ``limit / I`` less the bias, plus the five time constants and a sensor
    period. That figure holds whenever the plant's process got to run the brake; the
    truth stream's, on the wall clock, only when its messages flowed meanwhile."""
    from adrc_attitude.sim.phase import load_phase
    g, w = timeline_b
    ph = load_phase(PHASE3)
    t_k = w["controller_killed"]
    a_max = rx_torque_limit_deg_s2(ph)
    allowed = brake_allowed_s(w["spin_deg_s"])
    rates = [(t, r["rx"]) for t, r in g.rate if t_k <= t < w["controller_started"]]
    moving = [t for t, r in rates if abs(r) >= 0.05]
    stop = (moving[-1] - t_k) if moving else 0.0
    print(f"brake: rx at {w['spin_deg_s']:.2f} deg/s when the controller was killed, at rest "
          f"{stop:.3f} s later (allowed {allowed:.3f})")
    assert w["spin_deg_s"] >= SPIN_DEG_S
    assert rates and rates[-1][0] > t_k + allowed + BRAKE_WATCH_S    # seen after the stop
    assert stop <= allowed
    reports = [c for t, _, c in g.plant_diag if t_k < t < w["controller_started"] + 1.0
               and "brake_to_rest_s" in c]
    assert reports, "no plant report of the stop"
    w_from, to_rest = float(reports[-1]["brake_from_deg_s"]), float(reports[-1]["brake_to_rest_s"])
    bound = w_from / (a_max - ph.plant.bias_deg_s2) + 5 * 0.01 + 1.0 / ph.plant.sensor_rate_hz
    print(f"brake (the plant's clock): from {w_from:.2f} deg/s to rest in {to_rest:.3f} s "
          f"(bound {bound:.3f})")
    assert w_from >= SPIN_DEG_S and to_rest <= bound


def test_controller_restarted_while_the_plant_runs(timeline_b):
    """The controller was killed mid-slew and the drive braked rx to rest away from its
    target. The new one starts on the measurement and steps back: the NTD profile needs
    2*sqrt(D/r) for a distance D from rest (docs/MATH.md section 3); allowed: that plus the
    paper's 3 s."""
    g, w = timeline_b
    t_k, t_s = w["controller_killed"], w["controller_started"]
    first = g.torque_after(t_s)
    drift = g.error(t_s + first - 0.05, t_s + first + 0.05)
    rec = g.back_in_band(t_s, w["plant_killed"])
    bound = first + g.recovery_bound(t_s + first)
    print(f"controller restart: down {t_s - t_k + first:.2f} s, drifted {drift:.3f} deg, first "
          f"torque {first:.2f} s after start, back in band {rec:.2f} s after start "
          f"(allowed {bound:.2f})")
    assert first < 15.0
    assert rec < bound
    assert g.error(t_s + rec + 0.01, w["plant_killed"]) <= TOL


def test_plant_restarted_under_a_running_controller(timeline_b):
    g, w = timeline_b
    t_k, t_s = w["plant_killed"], w["plant_started"]
    # seen once in 8 runs: the controller sent nothing for 1.005 s after the kill (Fast
    # DDS's shared-memory health check is 1 s; a writer to a SIGKILLed reader's locked port
    # waits for it). The message says whether the controller's sends or this listener gapped
    assert g.zero_after(t_k) <= TIMEOUT + 0.05, \
        f"controller's longest send gap after the kill: {g.send_gap(t_k - 0.1, t_k + 1.5):.3f} s"
    assert 2 in g.levels(t_k, t_s + 0.5)
    # the new plant starts at 0 deg; the controller restarts on it and steps to the target
    rec = g.back_in_band(t_s, w["recorder_killed"])
    first = g.torque_after(t_s)
    print(f"plant restart: zero torque {g.zero_after(t_k) * 1e3:.0f} ms after the kill, "
          f"torque {first:.2f} s after the new plant started, in band {rec:.2f} s after")
    assert rec < first + 3.0 + 0.5


def test_recorder_killed_keeps_what_it_had_and_the_loop_runs_on(timeline_b):
    g, w = timeline_b
    t_k = w["recorder_killed"]
    assert g.error(t_k, w["end"]) <= TOL                  # control does not notice
    msgs = bag_messages(g.bag)
    offset = w["wall_minus_mono"]
    print(f"the restarted plant's truth had the recorder as a reader "
          f"{w['truth_matched'] - w['plant_started']:.2f} s after its start")
    for topic in ("/turntable/joint_states", "/controller/state", "/plant/truth",
                  "/turntable/effort_command"):
        last = msgs[topic][-1][0] - offset                # on the monotonic clock
        print(f"{topic}: {len(msgs[topic])} messages, last {t_k - last:.3f} s before the kill")
        assert t_k - last < 1.0, topic
    # both controller incarnations are in it, the first up to its kill
    st = [t - offset for t, _ in msgs["/controller/state"]]
    before = [t for t in st if t < w["controller_killed"]]
    assert w["controller_killed"] - before[-1] < 0.1
    assert any(w["controller_started"] < t < w["plant_killed"] for t in st)
