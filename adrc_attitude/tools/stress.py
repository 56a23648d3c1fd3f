# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What a bench shares its computer with, made repeatable: bystanders that come and go on
the turntable's topics, and busy processes. ``live-acceptance --stress KIND`` runs the
recorded phases under one of :data:`KINDS`; the suite runs one hold under ``kill``.

    python -m adrc_attitude.tools.stress bystander     # one bystander, until stopped
    python -m adrc_attitude.tools.stress freeze [--writer-profile P] [--bystander-profile P]
        [--kills 25] [--mirrored]   # a bare 500 Hz writer, bystanders killed under it: its gaps

A bystander is what a test engineer's ``ros2 topic echo`` or plotting tool is to DDS: a
plain rclpy node that reads the loop's topics (the sensor-data ones best-effort, the state
reliable, depth 10) and does nothing with them. Half the bystanders of a run get the
project's Fast DDS profile (as a tool started from ``scripts/enter.sh``), half Fast DDS's
default one (as a tool started from a plain shell). On the bench they read the mirror's
copies of the loop's topics (docs/ros_contract.md, "Isolation").
"""
import os
import signal
import subprocess
import sys
import threading
import time

BYSTANDER_TOPICS = (("turntable/joint_states", "sensor_msgs.msg", "JointState", False),
                    ("turntable/effort_command", "std_msgs.msg", "Float64MultiArray", False),
                    ("turntable/effort_plan", "std_msgs.msg", "Float64MultiArray", False),
                    ("controller/state", "std_msgs.msg", "Float64MultiArray", True))
KINDS = {
    "kill": "seven bystanders, each SIGKILLed 1.5 s after it started",
    "term": "seven bystanders, each stopped politely (SIGTERM) 1.5 s after it started",
    "busy": "two busy processes (a Python loop each) at normal priority, all run long",
}
BYSTANDERS = 7
ALIVE_S = 1.5               # [s] a bystander's life, from its start to its signal
BUSY = 2
SENT_TOPICS = ("/turntable/effort_command", "/controller/state")


def bystander_main():
    """One bystander: subscribe to :data:`BYSTANDER_TOPICS`, count, spin until stopped."""
    import importlib
    import rclpy
    from rclpy.qos import QoSProfile, qos_profile_sensor_data
    rclpy.init()
    node = rclpy.create_node(f"bystander_{os.getpid()}")
    count = [0]

    def on_message(_msg):
        count[0] += 1

    for topic, module, name, reliable in BYSTANDER_TOPICS:
        cls = getattr(importlib.import_module(module), name)
        node.create_subscription(cls, topic, on_message,
                                 QoSProfile(depth=10) if reliable else qos_profile_sensor_data)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    return 0


class Stress:
    """One stress ``kind`` of :data:`KINDS` on ``domain_id`` for a phase of ``duration_s``:
    :meth:`start` when the phase starts, :meth:`stop` after it. ``events`` says what was
    done, ``cpu_s`` the stressors' CPU seconds."""

    def __init__(self, kind, domain_id, duration_s):
        if kind not in KINDS:
            raise ValueError(f"stress must be one of {', '.join(KINDS)}, got {kind!r}")
        self.kind, self.domain, self.duration = kind, domain_id, float(duration_s)
        self.events = []
        self.cpu_s = 0.0
        self._stop = threading.Event()
        self._thread = None
        self._procs = []

    def _env(self, project_profile):
        from adrc_attitude.nodes.processes import ros_env
        env = ros_env(self.domain)
        if not project_profile:
            env["FASTRTPS_DEFAULT_PROFILES_FILE"] = ""      # Fast DDS's own defaults
        return env

    def start(self):
        if self.kind == "busy":
            for _ in range(BUSY):
                self._procs.append(subprocess.Popen(
                    [sys.executable, "-c", "while True: pass"],
                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
            self.events.append(f"{BUSY} busy processes started")
            return
        envs = {True: self._env(True), False: self._env(False)}
        self._thread = threading.Thread(target=self._bystanders, args=(envs,), daemon=True)
        self._thread.start()

    def _bystanders(self, envs):
        """Bystander ``i`` starts at ``i / 6`` of the phase less its life and is signalled
        :data:`ALIVE_S` later, so all seven come and go within the phase (they overlap
        where the phase is short)."""
        from adrc_attitude.nodes.processes import cpu_seconds
        sig = signal.SIGKILL if self.kind == "kill" else signal.SIGTERM
        span = max(self.duration - ALIVE_S - 0.5, 0.0)
        t0 = time.monotonic()
        plan = []                           # (time, what, index)
        for i in range(BYSTANDERS):
            start = 0.3 + i * span / (BYSTANDERS - 1)
            plan += [(start, "start", i), (start + ALIVE_S, "signal", i)]
        procs = {}
        for at, what, i in sorted(plan):
            if self._stop.wait(max(0.0, t0 + at - time.monotonic())):
                return
            if what == "start":
                procs[i] = subprocess.Popen(
                    [sys.executable, "-m", "adrc_attitude.tools.stress", "bystander"],
                    env=envs[i % 2 == 0], stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL)
                self._procs.append(procs[i])
                continue
            self.cpu_s += cpu_seconds(procs[i].pid) or 0.0
            procs[i].send_signal(sig)
            self.events.append(f"bystander {i + 1} ({'project' if i % 2 == 0 else 'default'}"
                               f" profile) {sig.name} at {time.monotonic() - t0:.2f} s")

    def stop(self):
        from adrc_attitude.nodes.processes import cpu_seconds
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        for p in self._procs:
            if p.poll() is None:
                if self.kind == "busy":
                    self.cpu_s += cpu_seconds(p.pid) or 0.0
                p.kill()
            p.wait()
        return self


def longest_send_intervals(bag_dir, t0_s, t1_s, topics=SENT_TOPICS):
    """``{topic: ms}``: the longest interval between two messages' send times (MCAP
    publish_time, the writer's source timestamp) within ``[t0_s, t1_s]`` (system clock)."""
    import numpy as np
    from adrc_attitude.recording.read import send_times
    out = {}
    for t, v in send_times(bag_dir, topics).items():
        v = np.sort(np.asarray(v, dtype=np.int64))
        v = v[(v >= t0_s * 1e9) & (v <= t1_s * 1e9)]
        out[t] = round(float(np.diff(v).max()) * 1e-6, 1) if len(v) > 1 else None
    return out


WRITER = """
import json, sys, time
import numpy as np
import rclpy
from rclpy.qos import QoSProfile, qos_profile_sensor_data
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
rclpy.init()
node = rclpy.create_node("freeze_writer")
js = node.create_publisher(JointState, "turntable/joint_states", qos_profile_sensor_data)
pubs = [node.create_publisher(Float64MultiArray, t, qos_profile_sensor_data)
        for t in ("turntable/effort_command", "turntable/effort_plan")]
pubs.append(node.create_publisher(Float64MultiArray, "controller/state", QoSProfile(depth=10)))
msg = Float64MultiArray(data=[0.0] * 40)
sample = JointState(name=["rx", "rz"], position=[0.0] * 2, velocity=[0.0] * 2, effort=[0.0] * 2)
sent = []
def tick():
    js.publish(sample)
    for p in pubs:
        p.publish(msg)
    sent.append(time.monotonic())
node.create_timer(0.002, tick)
t_end = time.monotonic() + float(sys.argv[1])
while time.monotonic() < t_end:
    rclpy.spin_once(node, timeout_sec=0.01)
d = np.diff(sent)
print(json.dumps({"ticks": len(sent), "longest_gap_ms": round(float(d.max()) * 1e3, 1),
                  "gaps_over_20_ms": int((d > 0.02).sum()),
                  "gaps_over_100_ms": int((d > 0.1).sum())}))
"""


def freeze(writer_profile, bystander_profile, kills, domain_id, mirrored=False):
    """A bare writer of the loop's topics at 500 Hz on ``writer_profile``, and ``kills``
    bystanders on ``bystander_profile`` ("" : Fast DDS's defaults), one after another,
    each SIGKILLed 0.3-1.5 s after its start: the writer's longest send gap (JSON).
    ``mirrored``: the writer sends on the loop's hidden names and domain and the mirror node
    (on the writer's profile) republishes them on ``domain_id``, as on the bench; the
    bystanders read the copies."""
    import json
    import random
    from adrc_attitude.base.topics import loop_remaps
    from adrc_attitude.nodes.processes import loop_env, ros_env, start, stop
    env = ros_env(domain_id)
    w_env = ros_env(int(loop_env(env, mirrored)["ROS_DOMAIN_ID"]))  # its stale ports go
    w_env["FASTRTPS_DEFAULT_PROFILES_FILE"] = writer_profile
    b_env = dict(env, FASTRTPS_DEFAULT_PROFILES_FILE=bystander_profile)
    rng = random.Random(kills)
    plan = [rng.uniform(0.3, 1.5) for _ in range(kills)]
    mirror = start("mirror", ["--ros-args", "-p", f"public_domain_id:={domain_id}"], w_env,
                   stderr=subprocess.DEVNULL) if mirrored else None
    w = subprocess.Popen([sys.executable, "-c", WRITER, str(sum(plan) + 1.3 * kills + 4.0),
                          *(loop_remaps() if mirrored else [])],
                         env=w_env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                         text=True)
    time.sleep(2.0)
    for alive in plan:
        b = subprocess.Popen([sys.executable, "-m", "adrc_attitude.tools.stress",
                              "bystander"], env=b_env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        time.sleep(alive)
        b.kill()
        b.wait()
        time.sleep(0.3)
    out = json.loads(w.communicate()[0].strip().splitlines()[-1])
    if mirror is not None:
        stop(mirror)
    out.update(writer_profile=writer_profile or "(Fast DDS defaults)",
               bystander_profile=bystander_profile or "(Fast DDS defaults)", kills=kills,
               mirrored=mirrored)
    return out


def main(argv=None):
    import argparse
    import json
    import os
    from adrc_attitude.base.dds import DDS_PROFILE, dds_profile
    p = argparse.ArgumentParser(prog="stress", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="what", required=True)
    sub.add_parser("bystander", help="one bystander, until stopped")
    f = sub.add_parser("freeze", help="a bare writer with bystanders killed under it")
    f.add_argument("--writer-profile", default=dds_profile(DDS_PROFILE) or "",
                   help="Fast DDS profile of the writer (default: the project's; '' for "
                        "Fast DDS's own)")
    f.add_argument("--bystander-profile", default="",
                   help="... of the bystanders (default: Fast DDS's own)")
    f.add_argument("--kills", type=int, default=25)
    f.add_argument("--mirrored", action="store_true",
                   help="the writer on the loop's hidden names, the mirror between it and "
                        "the bystanders (as on the bench)")
    f.add_argument("--domain-id", type=int, default=None)
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    if args.what == "bystander":
        return bystander_main()
    if args.kills < 1:
        p.error("--kills must be >= 1")
    domain = args.domain_id if args.domain_id is not None else 40 + os.getpid() % 50
    print(json.dumps(freeze(args.writer_profile, args.bystander_profile, args.kills, domain,
                            args.mirrored)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
