"""The ROS loop under load: plant, controller and recorder as processes over DDS, the
controller at a given rate, holding its axes for a given time; measured from what the
controller publishes (``controller/state`` every tick, all of it received here).

- achieved rate and period error (p50, p99, max) from the state stamps;
- late ticks (period > 1.5 control periods) and missed cycles (control periods a late tick
  had to catch up: ``steps - 1`` summed);
- feedback-to-command latency (p50, p99): the ``feedback_age_s`` column, from the stamp of
  the plant sample used to the command computed from it;
- CPU of each node (share of one core over the measured window) and its peak resident
  memory (``VmHWM``).

The plant's sensor runs at the control rate and its substep at five times it, so every
tick has a fresh sample. Numbers only: nothing here asserts a time.
"""
import gc
import os
import pathlib
import tempfile
import time

import numpy as np

from .bench import command_for, cpu_seconds, ros_env, stop
from .phase import config_dir

PHASE = config_dir() / "phase3_docking_initial.yaml"


def peak_rss_mb(pid):
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError):
        pass
    return None


def run_loop(rate_hz, seconds, domain_id, phase_file=PHASE, record=True, log=None):
    import subprocess
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile
    from std_msgs.msg import Float64MultiArray
    env = ros_env(domain_id)
    base = ["--ros-args", "--params-file", str(phase_file)]
    ctrl_args = base + ["-p", f"rate_hz:={float(rate_hz)}"]
    plant_args = base + ["-p", f"sensor_rate_hz:={float(rate_hz)}",
                         "-p", f"plant_rate_hz:={5.0 * rate_hz}"]
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    node = Node("loop_bench", context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    rows = []
    fields = []

    def on_state(m):
        if not fields and len(m.layout.dim) == 2:
            fields.extend(m.layout.dim[1].label.split(":", 1)[1].split(","))
        rows.append(m.data[:len(fields)] if fields else m.data)
    node.create_subscription(Float64MultiArray, "controller/state", on_state,
                             QoSProfile(depth=2000))
    procs = {}
    tmp = tempfile.TemporaryDirectory(prefix="loop_bench_")
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        if record:
            procs["recorder"] = subprocess.Popen(
                command_for("recorder") + ["--ros-args", "-p",
                                           f"output_dir:={pathlib.Path(tmp.name) / 'bag'}"],
                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(1.0)
        procs["plant"] = subprocess.Popen(command_for("plant") + plant_args, env=env,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        procs["controller"] = subprocess.Popen(command_for("controller") + ctrl_args, env=env,
                                               stdout=subprocess.DEVNULL,
                                               stderr=subprocess.PIPE)
        t_end = time.monotonic() + 30.0
        while len(rows) < 100 and time.monotonic() < t_end:
            ex.spin_once(timeout_sec=0.05)
            for n, p in procs.items():
                if p.poll() is not None:
                    raise RuntimeError(f"{n} exited with {p.returncode}")
        if len(rows) < 100:
            raise RuntimeError("the controller did not start publishing its state")
        ex.spin_once(timeout_sec=0.5)
        rows.clear()
        cpu0 = {n: cpu_seconds(p.pid) for n, p in procs.items()}
        w0 = time.monotonic()
        while time.monotonic() - w0 < seconds:
            ex.spin_once(timeout_sec=0.01)
        wall = time.monotonic() - w0
        cpu = {n: (cpu_seconds(p.pid) - cpu0[n]) / wall * 100.0 for n, p in procs.items()}
        mem = {n: peak_rss_mb(p.pid) for n, p in procs.items()}
    finally:
        gc.enable()
        gc.unfreeze()
        for n in sorted(procs, key=lambda n: n == "recorder"):
            stop(procs[n])
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        tmp.cleanup()
    nf = len(fields)
    S = np.array([r[:nf] for r in rows if len(r) >= nf])
    ix = {n: fields.index(n) for n in ("stamp_s", "steps", "feedback_age_s")}
    stamps = S[:, ix["stamp_s"]]
    per = np.diff(stamps)
    dt = 1.0 / rate_hz
    err = np.abs(per - dt)
    age = S[:, ix["feedback_age_s"]]
    age = age[np.isfinite(age)]
    steps = S[:, ix["steps"]]
    out = {"rate_hz_target": rate_hz, "seconds": round(wall, 1), "ticks": len(stamps),
           "rate_hz": (len(stamps) - 1) / (stamps[-1] - stamps[0]),
           "period_err_p50_us": float(np.percentile(err, 50) * 1e6),
           "period_err_p99_us": float(np.percentile(err, 99) * 1e6),
           "period_err_max_us": float(err.max() * 1e6),
           "late_ticks": int(np.sum(per > 1.5 * dt)),
           "missed_cycles": int(np.sum(steps - 1)),
           "latency_p50_us": float(np.percentile(age, 50) * 1e6),
           "latency_p99_us": float(np.percentile(age, 99) * 1e6),
           "expected_ticks": int(round(wall * rate_hz))}
    out.update({f"cpu_{n}_pct": round(v, 1) for n, v in cpu.items()})
    out.update({f"peak_rss_{n}_mb": v for n, v in mem.items()})
    if log:
        print(f"loop {rate_hz:.0f} Hz x {wall:.0f} s: {out['rate_hz']:.1f} Hz, period error "
              f"p50 {out['period_err_p50_us']:.0f} / p99 {out['period_err_p99_us']:.0f} / max "
              f"{out['period_err_max_us']:.0f} us, missed {out['missed_cycles']}, latency p50 "
              f"{out['latency_p50_us']:.0f} / p99 {out['latency_p99_us']:.0f} us, CPU "
              + ", ".join(f"{n} {v:.0f} %" for n, v in cpu.items()), file=log, flush=True)
    return out
