# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The recorded graph at the cost of rclpy itself: the baseline the graph's CPU is held to.

Four bare rclpy processes, one per node of a bench run (plant, controller, recorder,
sequencer), with the same topics, QoS, rates and message sizes and the same executor
(:func:`adrc_attitude.base.ros.make_executor`), and no computation: each publisher sends, at its
topic's rate in the recording, one message of that recording (deserialized once, so each
send serialises as the node's does); each subscription's callback returns at once; the
bare recorder subscribes to everything, raw, as the recorder does, and writes nothing.

    python -m adrc_attitude.tools.bare_graph BAG [--seconds S]

prints each bare process's CPU (share of one core) over ``S`` seconds; the ``graph``
section of :mod:`adrc_attitude.tools.benchmarks` runs the recorded graph and this beside
it in the same run. Numbers only.
"""
import argparse
import json
import pathlib
import sys
import time

# who publishes what in a bench run, and who reads it besides the recorder
PUBLISHER = {"/turntable/joint_states": "plant", "/plant/truth": "plant",
             "/turntable/effort_command": "controller", "/turntable/effort_plan": "controller",
             "/controller/state": "controller", "/attitude/setpoint": "sequencer",
             "/schedule/start": "sequencer"}
READERS = {"/turntable/joint_states": ("controller",),
           "/turntable/effort_command": ("plant",), "/turntable/effort_plan": ("plant",),
           "/attitude/setpoint": ("controller",), "/schedule/start": ("plant",)}
ROLES = ("plant", "controller", "recorder", "sequencer")
DIAGNOSTICS_HZ = 2.0        # the plant's and the controller's /diagnostics


def spec_from_bag(bag_dir):
    """``{topic: {type, data (hex CDR), rate_hz, reliable, depth, latched}}`` of a bench
    recording: one message per topic (its median size), its mean rate, its QoS."""
    import yaml
    from mcap.reader import NonSeekingReader
    from adrc_attitude.recording.read import mcap_file
    seen = {}
    with open(mcap_file(bag_dir), "rb") as f:
        reader = NonSeekingReader(f)
        for schema, channel, message in reader.iter_messages():
            if channel.topic not in PUBLISHER:
                continue
            s = seen.setdefault(channel.topic, {"type": schema.name, "msgs": [], "times": [],
                                                "qos": channel.metadata.get(
                                                    "offered_qos_profiles", "")})
            s["msgs"].append(message.data)
            s["times"].append(message.log_time)
    spec = {}
    for topic, s in seen.items():
        qos = (yaml.safe_load(s["qos"]) or [{}])[0]
        span = (max(s["times"]) - min(s["times"])) * 1e-9
        msgs = sorted(s["msgs"], key=len)
        spec[topic] = {"type": s["type"], "data": msgs[len(msgs) // 2].hex(),
                       "rate_hz": (len(msgs) - 1) / span if span > 0 and len(msgs) > 50
                       else 0.0,
                       "reliable": qos.get("reliability") == 1,
                       "depth": int(qos.get("depth") or 10),
                       "latched": qos.get("durability") == 1}
    return spec


def _qos(s):
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=max(1, s["depth"]),
                      reliability=ReliabilityPolicy.RELIABLE if s["reliable"]
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if s["latched"]
                      else DurabilityPolicy.VOLATILE)


def _bare_node(role, spec):
    """The bare process of ``role``: publishers at their rates, empty subscriptions."""
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import QoSProfile
    from rclpy.serialization import deserialize_message
    from adrc_attitude.nodes.recorder import message_class
    import rclpy
    node = rclpy.create_node(role if role != "recorder" else "recorder_reader")
    by_rate = {}
    for topic, s in spec.items():
        cls = message_class(s["type"])
        if PUBLISHER[topic] == role:
            pub = node.create_publisher(cls, topic, _qos(s))
            msg = deserialize_message(bytes.fromhex(s["data"]), cls)
            if s["rate_hz"] > 0:
                by_rate.setdefault(round(s["rate_hz"], 1), []).append((pub, msg))
            else:
                pub.publish(msg)           # a handful a run: once
        if role == "recorder":
            node.create_subscription(cls, topic, lambda m: None, _qos(s), raw=True)
        elif role in READERS.get(topic, ()):
            node.create_subscription(cls, topic, lambda m: None, _qos(s))
    if role in ("plant", "controller"):
        diag = node.create_publisher(DiagnosticArray, "/diagnostics", QoSProfile(depth=10))
        node.create_timer(1.0 / DIAGNOSTICS_HZ, lambda: diag.publish(DiagnosticArray()))
    for rate, pubs in by_rate.items():
        def tick(pubs=pubs):
            for pub, msg in pubs:
                pub.publish(msg)
        node.create_timer(1.0 / rate, tick)
    return node


def bare_main(role, spec_path):
    import rclpy
    from adrc_attitude.base.ros import make_executor
    spec = json.loads(pathlib.Path(spec_path).read_text())
    rclpy.init()
    node = _bare_node(role, spec)
    ex = make_executor()
    ex.add_node(node)
    try:
        while rclpy.ok():
            ex.spin_once(timeout_sec=0.1)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def measure(spec, seconds, domain_id, settle_s=3.0):
    """``{role: CPU % of one core}`` of the bare graph over ``seconds`` (after
    ``settle_s`` for discovery), each process started with the project's environment."""
    import subprocess
    import tempfile
    from adrc_attitude.nodes.processes import cpu_seconds, ros_env, stop
    env = ros_env(domain_id)
    with tempfile.TemporaryDirectory(prefix="bare-") as tmp:
        path = pathlib.Path(tmp) / "spec.json"
        path.write_text(json.dumps(spec))
        procs = {r: subprocess.Popen([sys.executable, "-m", "adrc_attitude.tools.bare_graph",
                                      "--role", r, str(path)], env=env,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                     text=True) for r in ROLES}
        try:
            time.sleep(settle_s)
            for r, p in procs.items():
                if p.poll() is not None:
                    raise RuntimeError(f"bare {r} exited {p.returncode}: "
                                       f"{p.stderr.read()[-1000:]}")
            c0 = {r: cpu_seconds(p.pid) for r, p in procs.items()}
            t0 = time.monotonic()
            time.sleep(seconds)
            wall = time.monotonic() - t0
            c1 = {r: cpu_seconds(p.pid) for r, p in procs.items()}
        finally:
            for p in procs.values():
                stop(p)
    out = {r: round(100.0 * (c1[r] - c0[r]) / wall, 1) for r in ROLES}
    out["total"] = round(sum(out.values()), 1)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(prog="bare_graph", description=__doc__.split("\n\n")[0])
    p.add_argument("source", help="a bench recording (bag folder), or with --role the spec")
    p.add_argument("--role", choices=ROLES, help=argparse.SUPPRESS)
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--domain-id", type=int, default=None)
    args = p.parse_args(argv)
    if args.role:
        return bare_main(args.role, args.source)
    import os
    spec = spec_from_bag(args.source)
    cpu = measure(spec, args.seconds, args.domain_id if args.domain_id is not None
                  else 40 + os.getpid() % 50)
    print(json.dumps({"spec": {t: {k: v for k, v in s.items() if k != "data"}
                               for t, s in spec.items()}, "cpu_pct": cpu}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
