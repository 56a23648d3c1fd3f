# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Whole-process tests, where the process boundary is the thing under test: the colcon
install and ``ros2 run``'s resolution of executables, and a test phase over DDS."""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

from adrc_attitude.nodes import processes
from adrc_attitude.tools import bench
from adrc_attitude.sim.phase import load_phase
from adrc_attitude.sim.simulation import run_phase, score_run
from support import PHASE_FILES, ROOT, next_domain_id, params_args

pytestmark = pytest.mark.live

PHASE3 = [p for p in PHASE_FILES if "phase3" in p.name][0]
EXECUTABLES = ("controller", "plant", "sequencer", "bench", "recorder", "mirror", "report",
               "replay", "rerun", "simulate", "compare", "phase-plane", "robustness", "timing",
               "live-acceptance", "tune", "benchmarks", "ablation")


@pytest.fixture(scope="module")
def install(tmp_path_factory):
    """A colcon build of this checkout into a temporary directory."""
    colcon = shutil.which("colcon")
    if colcon is None:
        pytest.fail("colcon is not on PATH: run the tests through scripts/test.sh")
    tmp = tmp_path_factory.mktemp("colcon")
    r = subprocess.run([colcon, "--log-base", str(tmp / "log"), "build", "--base-paths",
                        str(ROOT), "--build-base", str(tmp / "build"), "--install-base",
                        str(tmp / "install")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    r = subprocess.run([colcon, "--log-base", str(tmp / "log"), "list", "--base-paths",
                        str(ROOT)], capture_output=True, text=True, timeout=60)
    assert "adrc_attitude" in r.stdout and "(ros.ament_python)" in r.stdout, r.stdout
    return tmp / "install"


def resolve(install, monkeypatch, exe):
    """What ``ros2 run adrc_attitude EXE`` does: the package prefix from the ament index
    (AMENT_PREFIX_PATH, as install/setup.bash sets it), then <prefix>/lib/<pkg>/EXE."""
    from ament_index_python.packages import get_package_prefix
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(install / "adrc_attitude"))
    path = os.path.join(get_package_prefix("adrc_attitude"), "lib", "adrc_attitude", exe)
    assert os.access(path, os.X_OK), path
    return path


def test_every_executable_and_phase_file_is_installed(install, monkeypatch):
    for exe in EXECUTABLES:
        resolve(install, monkeypatch, exe)
    from ament_index_python.packages import get_package_share_directory
    share = get_package_share_directory("adrc_attitude")
    assert sorted(os.listdir(os.path.join(share, "config"))) == sorted(
        [p.name for p in PHASE_FILES]
        + ["foxglove_layout.json", "timing_live_2core.json", "timing_live_tails.json",
           "timing_stalls.json", "tuned", "paper", "onoff", "dds"])
    shipped = sorted(p.relative_to(ROOT / "config").as_posix()
                     for p in (ROOT / "config" / "tuned").glob("*/*.yaml"))
    installed = sorted(f"tuned/{c}/{f}" for c in os.listdir(os.path.join(share, "config", "tuned"))
                       for f in os.listdir(os.path.join(share, "config", "tuned", c)))
    assert installed == shipped and shipped
    for d in ("paper", "onoff"):
        files = sorted(p.name for p in (ROOT / "config" / d).glob("*.yaml"))
        assert sorted(os.listdir(os.path.join(share, "config", d))) == files and files, d
    # the Fast DDS profiles the nodes pick up when started like ``ros2 run``
    from adrc_attitude.base.dds import PROFILES, dds_profile
    for name in PROFILES:
        assert dds_profile(name) == os.path.join(share, name)
        assert open(dds_profile(name)).read() == (ROOT / name).read_text()


def test_installed_controller_started_like_ros2_run_publishes_torque(install, monkeypatch,
                                                                     ros_context):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, qos_profile_sensor_data
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64MultiArray
    exe = resolve(install, monkeypatch, "controller")
    ctx = ros_context()
    domain = ctx.get_domain_id()
    env = processes.ros_env(domain)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if "site-packages" in p)
    proc = subprocess.Popen([exe, *params_args(PHASE3)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, cwd=str(install.parent))
    node = Node("probe", context=ctx)
    torques, levels = [], []
    node.create_subscription(Float64MultiArray, "turntable/effort_command",
                             lambda m: torques.append(list(m.data)), qos_profile_sensor_data)
    node.create_subscription(DiagnosticArray, "/diagnostics",
                             lambda m: levels.extend(int.from_bytes(s.level, "little")
                                                     if isinstance(s.level, bytes) else s.level
                                                     for s in m.status
                                                     if s.name.endswith("controller")), 10)
    fb = node.create_publisher(JointState, "turntable/joint_states", qos_profile_sensor_data)
    sp = node.create_publisher(JointState, "attitude/setpoint", QoSProfile(depth=10))
    from rclpy.executors import SingleThreadedExecutor
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    try:
        t_end = time.monotonic() + 30
        while not levels and time.monotonic() < t_end:       # up, no feedback: ERROR
            ex.spin_once(timeout_sec=0.05)
            assert proc.poll() is None, proc.stdout.read()
        assert levels and levels[-1] == int.from_bytes(DiagnosticStatus.ERROR, "little")
        assert all(t == [0.0, 0.0] for t in torques)
        t_end = time.monotonic() + 20
        while time.monotonic() < t_end and not any(t[0] > 0 for t in torques):
            fb.publish(JointState(name=["rx", "rz"], position=[0.0, 0.0]))
            sp.publish(JointState(name=["rx", "rz"], position=[math.radians(1.0), 0.0]))
            ex.spin_once(timeout_sec=0.005)
        assert any(t[0] > 0 for t in torques), "no positive torque toward +1 deg"
    finally:
        proc.send_signal(2)
        out = proc.communicate(timeout=20)[0]
        ex.shutdown()
        node.destroy_node()
    assert proc.returncode == 0, out


def run_live(phase_file, runs_dir):
    # as a user runs it: its own process (not this one, which carries every earlier test)
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.bench", str(phase_file),
                        "--json",
                        "--domain-id", str(next_domain_id()), "--runs", str(runs_dir)],
                       capture_output=True, text=True, timeout=180, cwd=str(ROOT))
    assert r.returncode in (0, 1), r.stderr[-3000:]
    return r.returncode, json.loads(r.stdout)


def test_docking_phase_over_dds_meets_the_acceptance_and_agrees_with_offline(tmp_path):
    """One recorded live run, as ``scripts/run.sh`` makes it, must pass: no retry. The loop
    statistics (the controller's worst period, the CPU of every process) are printed with
    the scores, so a failure says what the machine was doing.

    Tolerance on settling time: 0.1 s against the offline run with ideal timing (the NTD
    profile sets settling, 2.8 s for 1 deg at r = 0.5, and both runs share it), and against
    the offline replay of this run's own timing (``simulate --timing BAG``)."""
    from adrc_attitude.recording.read import read_bag
    from adrc_attitude.sim.timing import timeline_from_wire
    rc, live = run_live(PHASE3, tmp_path / "runs")
    summary = [(s["axis"], s["settling_time_s"], s["overshoot_deg"], s["steady_state_error_deg"])
               for s in live["steps"]]
    print("live:", summary, live["loop"])
    assert rc == 0 and live["passed"], (summary, live["loop"])
    phase = load_phase(PHASE3)
    wire, _, _ = read_bag(os.path.join(live["run_dir"], "bag"))
    replay = score_run(phase, run_phase(phase, timeline=timeline_from_wire(phase, wire)))
    for offline in (score_run(phase, run_phase(phase)), replay):
        offline = {(s.axis, round(s.t_start_s, 1)): s for s in offline}
        assert len(live["steps"]) == len(offline)
        for s in live["steps"]:
            off = offline[(s["axis"], round(s["t_start_s"], 1))]
            assert s["passed"] and off.passed, (s, off)
            assert abs(s["settling_time_s"] - off.settling_time_s) <= 0.1, (s, off)
            assert s["overshoot_deg"] <= 0.01 and s["steady_state_error_deg"] <= 0.01
    # the timing tool on this recording: its statistics, and a model simulate draws from
    model = tmp_path / "timing.json"
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.timing",
                        os.path.join(live["run_dir"], "bag"), "--out", str(model), "--json"],
                       capture_output=True, text=True, timeout=120, cwd=str(ROOT))
    assert r.returncode == 0, r.stderr[-2000:]
    stats = json.loads(r.stdout)["runs"][0]
    assert stats["controller"]["ticks"] > 0.9 * 500 * phase.schedule.duration_s
    lead = json.loads(model.read_text())["lead_samples_s"]
    assert len(lead) == 1 and 0.0 < lead[0] < 10.0      # the plant started before the schedule
    # ... and simulate draws from that model: a verdict per draw and a count. Whether the
    # phase holds its acceptance under drawn timing is the live acceptance's offline count
    # (results/LIVE.md, 20 draws per phase of 30 recordings pooled), not this pipeline
    # check's on one recording: exit 1 (a draw failed) is a verdict, exit 2 a refused
    # model; the count and the exit status must agree
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.simulate", str(PHASE3),
                        "--timing", str(model), "--repeat", "2"], capture_output=True,
                       text=True, timeout=120, cwd=str(ROOT))
    assert r.returncode in (0, 1), r.stdout + r.stderr[-2000:]
    verdicts = [ln for ln in r.stdout.splitlines() if ln.startswith("timing seed ")]
    assert len(verdicts) == 2 and all(": PASS (" in v or ": FAIL (" in v for v in verdicts)
    passed = sum(": PASS (" in v for v in verdicts)
    assert f"{passed} of 2 draws pass" in r.stdout and (r.returncode == 0) == (passed == 2)

    # the recording: the report computed from the bag alone equals the live scores
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.report",
                        os.path.join(live["run_dir"], "bag"), "--json"], capture_output=True,
                       text=True, timeout=120, cwd=str(ROOT))
    assert r.returncode == 0, r.stderr[-2000:]
    rec = json.loads(r.stdout)
    assert rec["steps"] == live["steps"]
    for topic in ("/plant/truth", "/controller/state", "/attitude/setpoint",
                  "/turntable/joint_states", "/turntable/effort_command", "/diagnostics"):
        assert rec["topics"].get(topic, 0) > 0, (topic, rec["topics"])
    # counted streams: nothing reliable lost, best effort nearly all there, and an
    # independent reader counts what report counts
    for t in RELIABLE:
        assert rec["sequence"][t]["lost"] == 0, (t, rec["sequence"][t])
    for t in BEST_EFFORT:
        q = rec["sequence"][t]
        assert q["recorded"] >= 0.999 * q["published"], (t, q)
    assert rosbags_counts(os.path.join(live["run_dir"], "bag")) == \
        {t: n for t, n in rec["topics"].items() if n}

    # the Foxglove layout in config/ names only topics and fields this recording holds
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from adrc_attitude.recording.paths import resolve, split
    layout = json.loads((ROOT / "config" / "foxglove_layout.json").read_text())
    paths = [p["value"] for c in layout["configById"].values() for p in c.get("paths", [])]
    topics = [c[k] for c in layout["configById"].values() for k in ("topicToRender", "topicPath")
              if k in c]
    last = {}
    bag = os.path.join(live["run_dir"], "bag", "bag_0.mcap")
    # stopped with SIGINT: a complete file, with its summary and chunk indexes
    with open(bag, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.chunk_indexes and summary.statistics
    assert summary.statistics.message_count == sum(rec["topics"].values())
    with open(bag, "rb") as f:
        for _, ch, _, dec in make_reader(f, decoder_factories=[DecoderFactory()]) \
                .iter_decoded_messages():
            last[ch.topic] = dec
    for t in topics:
        assert t in last, t
    for path in paths:
        topic, steps = split(path)
        assert topic in last, path
        value = resolve(last[topic], steps)
        assert isinstance(value, (int, float)), (path, value)

    # the recording fed through the core again: identical commands on every tick, and a
    # what-if with other parameters runs and differs
    bagdir = os.path.join(live["run_dir"], "bag")
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.rerun", bagdir, "--json"],
                       capture_output=True, text=True, timeout=120, cwd=str(ROOT))
    assert r.returncode == 0, r.stdout + r.stderr[-2000:]
    same = json.loads(r.stdout)
    assert same["identical"] and all(a["ticks"] > 1000 for a in same["axes"].values())
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.rerun", bagdir, "--json",
                        "--set", "neso_omega_o_rad_s=25"], capture_output=True, text=True,
                       timeout=120, cwd=str(ROOT))
    assert r.returncode == 0 and not json.loads(r.stdout)["identical"]


RELIABLE = ("/controller/state", "/plant/truth", "/attitude/setpoint")
# (turntable/relay_command goes out only to a node other than a recorder: not here)
BEST_EFFORT = ("/turntable/joint_states", "/turntable/effort_command")


def rosbags_counts(bag):
    """Messages per topic as an independent reader (rosbags) counts them."""
    from rosbags.rosbag2 import Reader
    n = {}
    with Reader(bag) as r:
        for conn, _, _ in r.messages():
            n[conn.topic] = n.get(conn.topic, 0) + 1
    return n


def _rmem_max():
    with open("/proc/sys/net/core/rmem_max") as f:
        return int(f.read())


def test_recorder_stopped_for_a_second_loses_nothing_reliable(tmp_path):
    """SIGSTOP the recorder for 1 s in the middle of a docking run, then SIGCONT. Every
    reliable numbered stream is complete in the bag (the publishers keep 2 s of history);
    on the best-effort ones the sequence numbers count exactly what is missing, which with
    the project's transport profile is nothing where the kernel grants its buffers (below:
    skipped where it does not); rosbags
    reads the same number of messages as the report."""
    import signal as sig
    from adrc_attitude.recording.read import read_bag
    domain = next_domain_id()
    env = processes.ros_env(domain)
    args = ["--ros-args", "--params-file", str(PHASE3)]
    procs = processes.start_graph(env, args, bag_dir=tmp_path / "bag")
    env = processes.loop_env(env)           # the graph's own domain
    try:
        bench.wait_until_controlling(int(env["ROS_DOMAIN_ID"]), procs, 30.0)
        seq = procs["sequencer"] = processes.start(
            "sequencer", args + ["-p", "wait_for_nodes:=[controller, recorder_reader]"], env)
        time.sleep(4.0)
        os.kill(procs["recorder"].pid, sig.SIGSTOP)
        time.sleep(1.0)
        os.kill(procs["recorder"].pid, sig.SIGCONT)
        assert seq.wait(timeout=60) == 0, seq.stderr.read()[-2000:]
        time.sleep(1.0)
    finally:
        os.kill(procs["recorder"].pid, sig.SIGCONT)
        processes.stop_graph(procs)
    _, counts, gaps = read_bag(tmp_path / "bag")
    seqs = {t: gaps[t]["sequence"] for t in RELIABLE + BEST_EFFORT if t in gaps}
    print("sequence counts with the recorder stopped for 1 s:", seqs)
    assert set(seqs) == set(RELIABLE + BEST_EFFORT), sorted(gaps)
    for t in RELIABLE:
        assert seqs[t]["lost"] == 0 and seqs[t]["published"] > 10, (t, seqs[t])
    for t in BEST_EFFORT:
        q = seqs[t]
        assert q["recorded"] + q["lost"] == q["published"], (t, q)
        assert q["recorded"] + q["duplicates"] == counts[t], (t, q, counts[t])
        # and the project's Fast DDS profile (config/dds/loopback_udp.xml) asks for 8 MB
        # receive sockets: with net.core.rmem_max at 4 MB, about 2 s of what the recorder
        # reads, a 1 s stop loses none (with the kernel's default 208 KB: most of it)
        assert q["lost"] == 0 or _rmem_max() < 4 * 2 ** 20, (t, q, _rmem_max())
    # the 1 s pause itself: the reliable state stream spans it without a gap in numbers,
    # while its receive times show the pause
    assert gaps["/controller/state"]["longest_gap_ms"] > 500
    assert rosbags_counts(tmp_path / "bag") == {t: n for t, n in counts.items() if n}


COPIES = 500


def test_the_loop_talks_on_its_own_domain_and_the_mirror_copies_it_out(tmp_path, ros_context):
    """The recorded graph as the bench starts it: the plant, the controller and the recorder
    on the loop's domain, where the plant and the controller exchange their messages on
    ``/_loop/...`` (adrc_attitude/base/topics.py). On the public domain an operator finds
    the mirror alone: a plain subscriber to the public names (``ros2 topic echo``) gets the
    mirror's copies, every one numbered in turn, and /diagnostics; a setpoint it publishes
    reaches the loop's domain. The bag holds the loop's own messages under the public names
    and no copy."""
    from diagnostic_msgs.msg import DiagnosticArray
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, qos_profile_sensor_data
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64MultiArray
    from adrc_attitude.base.topics import LOOP_NS, MIRROR_NODE, loop_domain_id
    from adrc_attitude.recording.read import read_bag
    from adrc_attitude.recording.seq import parse_label
    ctx = ros_context()
    domain = ctx.get_domain_id()
    env = processes.ros_env(domain)
    args = ["--ros-args", "--params-file", str(PHASE3)]
    node = Node("operator", context=ctx)
    got = {"js": [], "cmd": [], "state": [], "diag": []}
    # best effort as the sensor-data profile, deep enough that this process's own pauses
    # lose nothing: every copy is counted
    deep = QoSProfile(depth=2000, reliability=qos_profile_sensor_data.reliability)
    node.create_subscription(JointState, "turntable/joint_states",
                             lambda m: got["js"].append(parse_label(m.header.frame_id)), deep)
    node.create_subscription(Float64MultiArray, "turntable/effort_command",
                             lambda m: got["cmd"].append(parse_label(m.layout.dim[-1].label)),
                             deep)
    node.create_subscription(Float64MultiArray, "controller/state",
                             lambda m: got["state"].append(parse_label(m.layout.dim[-1].label)),
                             QoSProfile(depth=2000))
    node.create_subscription(DiagnosticArray, "/diagnostics",
                             lambda m: got["diag"].append(len(m.status)), QoSProfile(depth=10))
    setpoint = node.create_publisher(JointState, "attitude/setpoint", QoSProfile(depth=10))
    lctx = Context()
    rclpy.init(context=lctx, domain_id=loop_domain_id(domain))
    watcher = Node("watcher", context=lctx)
    seen = []
    watcher.create_subscription(JointState, "attitude/setpoint",
                                lambda m: seen.append(list(m.name)), QoSProfile(depth=10))
    ex, lex = SingleThreadedExecutor(context=ctx), SingleThreadedExecutor(context=lctx)
    ex.add_node(node)
    lex.add_node(watcher)
    procs = processes.start_graph(env, args, bag_dir=tmp_path / "bag")
    try:
        assert set(procs) == {"recorder", "mirror", "plant", "controller"}
        bench.wait_until_controlling(loop_domain_id(domain), procs, 30.0)
        # the mirror looks for readers of its copies and for inbound publishers every 0.5 s
        t_end = time.monotonic() + 20.0
        while not (all(got.values()) and seen) and time.monotonic() < t_end:
            setpoint.publish(JointState(name=["operator"], position=[0.0]))
            for _ in range(10):
                ex.spin_once(timeout_sec=0.005)
                lex.spin_once(timeout_sec=0.005)
        # 2 s (the recorder finds the copied setpoints), and until this process has taken
        # more than COPIES of each stream (at 500 Hz 1 s; on a busy machine this process
        # takes its callbacks slower than the loop sends, and what it has not taken yet
        # stays queued in its readers)
        t_min, t_end = time.monotonic() + 2.0, time.monotonic() + 20.0
        while time.monotonic() < t_min or (
                min(len(got[k]) for k in ("js", "cmd", "state")) <= COPIES
                and time.monotonic() < t_end):
            setpoint.publish(JointState(name=["operator"], position=[0.0]))
            for _ in range(10):
                ex.spin_once(timeout_sec=0.01)
        who = {t: sorted({i.node_name for i in node.get_publishers_info_by_topic(t)})
               for t in ("/turntable/joint_states", "/turntable/effort_command")}
        who.update({t: sorted({i.node_name for i in watcher.get_publishers_info_by_topic(t)})
                    for t in (LOOP_NS + "/turntable/joint_states",
                              LOOP_NS + "/turntable/effort_command",
                              LOOP_NS + "/controller/state", "/attitude/setpoint")})
        readers = sorted({i.node_name for i in watcher.get_subscriptions_info_by_topic(
            LOOP_NS + "/turntable/effort_command")})
        public_nodes = sorted(set(node.get_node_names()))
        public_topics = [t for t, _ in node.get_topic_names_and_types()]
    finally:
        ex.shutdown()
        lex.shutdown()
        node.destroy_node()
        watcher.destroy_node()
        rclpy.try_shutdown(context=lctx)
        processes.stop_graph(procs)
    print("publishers:", who, "; readers of the loop's commands:", readers,
          "; nodes on the public domain:", public_nodes)
    assert public_nodes == sorted(["operator", MIRROR_NODE])
    assert not [t for t in public_topics if t.startswith(LOOP_NS)], public_topics
    assert who["/turntable/joint_states"] == [MIRROR_NODE]
    assert who["/turntable/effort_command"] == [MIRROR_NODE]
    assert who[LOOP_NS + "/turntable/joint_states"] == ["plant"]
    assert who[LOOP_NS + "/turntable/effort_command"] == ["controller"]
    assert who[LOOP_NS + "/controller/state"] == ["controller"]
    assert who["/attitude/setpoint"] == [MIRROR_NODE]
    assert ["operator"] in seen
    assert readers == sorted(["plant", "recorder_reader", MIRROR_NODE + "_reader"])
    # more than 1 s at 500 Hz of copies, every message of the loop's from the first, in order
    for k in ("js", "cmd", "state"):
        n = got[k]
        assert len(n) > COPIES and n == list(range(n[0], n[0] + len(n))), (k, len(n), n[:3])
    _, counts, gaps = read_bag(tmp_path / "bag")
    assert not [t for t in counts if t.startswith(LOOP_NS)], sorted(counts)
    for t in ("/turntable/joint_states", "/turntable/effort_command", "/controller/state"):
        q = gaps[t]["sequence"]
        assert counts[t] > 500 and q["duplicates"] == 0, (t, counts[t], q)
    # the operator's setpoints, which only the mirror publishes on the loop's domain, are
    # what the controller was given: recorded
    assert counts.get("/attitude/setpoint", 0) > 0, sorted(counts)


def children(pid):
    """The pids whose parent is ``pid`` (Linux /proc)."""
    out = []
    for d in os.listdir("/proc"):
        try:
            with open(f"/proc/{d}/stat") as f:
                if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                    out.append(int(d))
        except (OSError, ValueError, IndexError):
            pass
    return out


def test_a_bench_stopped_with_sigterm_stops_its_nodes(tmp_path):
    """``kill PID`` of a running bench (a CI job cancelled, a supervisor's stop, a kill from
    another terminal) stops the recorder, mirror, plant and controller it started, while its
    own sequencer plays the schedule."""
    env = processes.ros_env(next_domain_id())
    bench_proc = subprocess.Popen([sys.executable, "-m", "adrc_attitude.tools.bench",
                                   str(PHASE3), "--runs", str(tmp_path / "runs")],
                                  env=env, cwd=str(ROOT), stdout=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, text=True)
    kids = []
    try:
        seen, t_end = "", time.monotonic() + 90
        while "running" not in seen and time.monotonic() < t_end:
            line = bench_proc.stderr.readline()
            assert line or bench_proc.poll() is None, "bench ended before it ran the phase"
            seen = line
        assert "running" in seen, "bench did not start the phase in 90 s"
        time.sleep(1.5)                     # the schedule plays just after that line
        kids = children(bench_proc.pid)
        assert len(kids) >= 4, kids         # recorder, mirror, plant, controller
        bench_proc.terminate()
        assert bench_proc.wait(timeout=60) == 143
        time.sleep(0.5)
        alive = [k for k in kids if os.path.exists(f"/proc/{k}")
                 and open(f"/proc/{k}/stat").read().rsplit(")", 1)[1].split()[0] != "Z"]
        assert alive == [], f"left running after bench's SIGTERM: {alive}"
    finally:
        if bench_proc.poll() is None:
            bench_proc.kill()
        for k in kids:                      # a failure here must not leave nodes running on
            try:                            # the domain for the tests that follow
                os.kill(k, signal.SIGKILL)
            except ProcessLookupError:
                pass
