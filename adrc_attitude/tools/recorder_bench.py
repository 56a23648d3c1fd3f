# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Recorder throughput and loss as the message rate rises (part of scripts/bench.sh).

A publisher in this process sends JointState messages (the size of the bench's
``turntable/joint_states``) on 4 reliable topics at a rising total rate, a ``recorder``
process records them, and the bag is counted afterwards: messages/s and MB/s written, and
the share lost, for each rate. DDS stays on this host on a domain of its own.
"""
import os
import subprocess
import tempfile
import time

from adrc_attitude.nodes.processes import command_for, cpu_seconds, ros_env, stop

TOPICS = [f"/load/t{i}" for i in range(4)]


def run_rate(total_hz, seconds, domain, take_period_s=None):
    from rclpy.node import Node
    from rclpy.qos import QoSProfile
    from sensor_msgs.msg import JointState
    from adrc_attitude.recording.read import read_bag
    from adrc_attitude.tools.bench import in_process_node
    out = os.path.join(tempfile.mkdtemp(prefix="recbench-"), "bag")
    env = ros_env(domain)
    with in_process_node(domain, lambda ctx: Node("load", context=ctx)) as (node, _ex):
        rec = subprocess.Popen(command_for("recorder") + [
            "--ros-args", "-p", f"output_dir:={out}", "-p",
            "topics:=[" + ", ".join(TOPICS) + "]"] + (
            [] if take_period_s is None else ["-p", f"take_period_s:={float(take_period_s)}"]),
            env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        try:
            pubs = [node.create_publisher(JointState, t, QoSProfile(depth=1000))
                    for t in TOPICS]
            t_end = time.monotonic() + 30
            while (min(p.get_subscription_count() for p in pubs) == 0
                   and time.monotonic() < t_end):
                time.sleep(0.05)
            time.sleep(0.5)
            msg = JointState(name=["rx", "ry", "rz"], position=[0.1] * 3, velocity=[0.0] * 3)
            period = len(pubs) / total_hz
            sent = 0
            cpu0 = cpu_seconds(rec.pid)
            t0 = time.monotonic()
            nxt = t0
            while time.monotonic() - t0 < seconds:
                for p in pubs:
                    p.publish(msg)
                    sent += 1
                nxt += period
                delay = nxt - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            wall = time.monotonic() - t0
            cpu1 = cpu_seconds(rec.pid)
            for p in pubs:
                from rclpy.duration import Duration
                p.wait_for_all_acked(Duration(seconds=2.0))
            time.sleep(0.5)
            from adrc_attitude.tools.loop_bench import peak_rss_mb
            mem = peak_rss_mb(rec.pid)
        finally:        # an error on the way leaves no recorder behind (nor, by then, the node)
            stop(rec, timeout=30.0)             # SIGINT: the recorder closes its bag
    _, counts, _ = read_bag(out)
    got = sum(counts.get(t, 0) for t in TOPICS)
    size = os.path.getsize(os.path.join(out, "bag_0.mcap"))
    return {"asked_hz": total_hz, "sent_hz": sent / wall, "recorded_hz": got / wall,
            "mb_s": size / wall / 1e6, "lost_pct": 100.0 * (sent - got) / sent if sent else 0.0,
            "peak_rss_mb": mem,
            "cpu_pct": None if cpu0 is None or cpu1 is None else 100.0 * (cpu1 - cpu0) / wall}


BENCH_RATE_HZ = 2200      # a bench run's message rate: 4 topics at 500 Hz, truth at 250


def cpu_at_bench_rate(seconds=10.0, domain=None):
    """The recorder's CPU at a bench run's rate, taking on a timer (the default) and with
    a callback per message (``take_period_s: 0``), measured one after the other."""
    domain = domain if domain is not None else 20 + os.getpid() % 60
    rows = []
    for mode, period in (("callback per message", 0.0), ("timer (default)", None)):
        r = run_rate(BENCH_RATE_HZ, seconds, domain, take_period_s=period)
        r["mode"] = mode
        rows.append(r)
        print(f"recorder at {BENCH_RATE_HZ} msg/s, {mode}: {r['cpu_pct']:.1f} % of a core, "
              f"recorded {r['recorded_hz']:.0f}/s of {r['sent_hz']:.0f}/s, lost "
              f"{r['lost_pct']:.2f} %", flush=True)
    if rows[0]["cpu_pct"] and rows[1]["cpu_pct"] is not None:
        print(f"timer / callback CPU: {rows[1]['cpu_pct'] / rows[0]['cpu_pct']:.2f}", flush=True)
    return rows


def main(rates=(1000, 2000, 5000, 10000, 20000, 40000), seconds=3.0):
    rows = []
    domain = 20 + os.getpid() % 60
    for hz in rates:
        r = run_rate(hz, seconds, domain)
        rows.append(r)
        print(f"recorder at {hz} msg/s asked: sent {r['sent_hz']:.0f}/s, recorded "
              f"{r['recorded_hz']:.0f}/s, {r['mb_s']:.2f} MB/s, lost {r['lost_pct']:.2f} %, "
              f"peak memory {r['peak_rss_mb']} MB",
              flush=True)
    return rows


if __name__ == "__main__":
    cpu_at_bench_rate()
    main()
