# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The ROS loop under load: plant, controller and recorder as processes over DDS, the
controller at a given rate, holding its axes; measured from ``controller/state`` (every
tick, all of it received here):

- achieved rate and period error (p50, p99, max); late ticks (over 1.5 periods) and the
  control periods they caught up;
- feedback-to-command latency (p50, p99, ``feedback_age_s``) and its DDS part
  (``feedback_transport_s``); the rest is the wait for the next tick;
- CPU of each node over the window and its peak resident memory (``VmHWM``).

The plant's sensor runs at the control rate and its substep at five times it, so every
tick has a fresh sample. Numbers only: nothing here asserts a time."""
import gc
import os
import pathlib
import tempfile
import time

import numpy as np

from adrc_attitude.base.topics import loop_name
from adrc_attitude.nodes.processes import (command_for, cpu_seconds, loop_env, ros_env,
                                           start_graph, stop, stop_graph)
from adrc_attitude.tools.bench import in_process_node, spin_watching
from adrc_attitude.sim.phase import config_dir

PHASE = config_dir() / "phase3_docking_initial.yaml"


def peak_rss_mb(pid):
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError):
        pass
    return None


# The phase-3 observer gains are refused at low rates (forward Euler unstable below about
# 250 Hz); there the loop runs with beta02 lowered to this, the only change (same cost).
SLOW_RATE_OVERRIDES = {"beta02": -200.0}


def needs_slow_overrides(rate_hz, phase_file=PHASE):
    """True when the phase's controller gains are refused at ``rate_hz``."""
    from adrc_attitude.core.errors import ParameterError
    from adrc_attitude.sim.phase import load_phase
    core = load_phase(phase_file).controller.core
    try:
        core.from_mapping({"rate_hz": float(rate_hz)}, base=core)
        return False
    except ParameterError:
        return True


def controller_args(rate_hz, phase_file=PHASE):
    args = ["--ros-args", "--params-file", str(phase_file), "-p", f"rate_hz:={float(rate_hz)}"]
    if needs_slow_overrides(rate_hz, phase_file):
        args += [a for k, v in SLOW_RATE_OVERRIDES.items() for a in ("-p", f"{k}:={v}")]
    return args


def plant_args(rate_hz, phase_file=PHASE):
    return ["--ros-args", "--params-file", str(phase_file), "-p",
            f"sensor_rate_hz:={float(rate_hz)}", "-p", f"plant_rate_hz:={5.0 * rate_hz}"]


def profile_controller(rate_hz, seconds, domain_id, phase_file=PHASE):
    """The profile (pyinstrument) of the controller process at ``rate_hz`` with a plant,
    as text (None if pyinstrument is not installed)."""
    import shutil
    import signal
    import subprocess
    exe = shutil.which("pyinstrument")
    if exe is None:
        return None
    env = ros_env(domain_id)
    out = tempfile.NamedTemporaryFile(suffix=".txt", delete=False).name
    plant = subprocess.Popen(command_for("plant") + plant_args(rate_hz, phase_file), env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ctrl = subprocess.Popen([exe, "-i", "0.0005", "-r", "text", "-o", out, "-m",
                             "adrc_attitude.nodes.controller"]
                            + controller_args(rate_hz, phase_file),
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(seconds)
    finally:
        ctrl.send_signal(signal.SIGINT)
        try:
            ctrl.wait(30)
        except subprocess.TimeoutExpired:
            ctrl.kill()
        stop(plant)
    text = pathlib.Path(out).read_text() if os.path.exists(out) else ""
    os.unlink(out)
    return text or None


def _figures(rows, fields, rate_hz, wall, phase_file):
    """The loop's figures from the ``controller/state`` rows received over ``wall`` s."""
    nf = len(fields)
    S = np.array([r[:nf] for r in rows if len(r) >= nf])
    ix = {n: fields.index(n) for n in ("stamp_s", "steps", "feedback_age_s",
                                       "feedback_transport_s")}
    stamps = S[:, ix["stamp_s"]]
    per = np.diff(stamps)
    dt = 1.0 / rate_hz
    err = np.abs(per - dt)
    age = S[:, ix["feedback_age_s"]]
    tr = S[:, ix["feedback_transport_s"]]
    age, tr = age[np.isfinite(age)], tr[np.isfinite(tr)]
    steps = S[:, ix["steps"]]
    out = {"rate_hz_target": rate_hz, "seconds": round(wall, 1), "ticks": len(stamps),
           "slow_overrides": needs_slow_overrides(rate_hz, phase_file),
           "rate_hz": (len(stamps) - 1) / (stamps[-1] - stamps[0]),
           "period_err_p50_us": float(np.percentile(err, 50) * 1e6),
           "period_err_p99_us": float(np.percentile(err, 99) * 1e6),
           "period_err_max_us": float(err.max() * 1e6),
           "late_ticks": int(np.sum(per > 1.5 * dt)),
           "missed_cycles": int(np.sum(steps - 1)),
           "latency_p50_us": float(np.percentile(age, 50) * 1e6),
           "latency_p99_us": float(np.percentile(age, 99) * 1e6),
           "transport_p50_us": float(np.percentile(tr, 50) * 1e6),
           "transport_p99_us": float(np.percentile(tr, 99) * 1e6),
           "expected_ticks": int(round(wall * rate_hz))}
    return out


def run_loop(rate_hz, seconds, domain_id, phase_file=PHASE, record=True, log=None):
    from rclpy.node import Node
    from rclpy.qos import QoSProfile
    from std_msgs.msg import Float64MultiArray
    env = ros_env(domain_id)
    rows = []
    fields = []

    def on_state(m):
        if not fields:
            fields.extend(next((d.label.split(":", 1)[1].split(",") for d in m.layout.dim
                                if d.label.startswith("field:")), ()))
        rows.append(m.data[:len(fields)] if fields else m.data)
    # on the loop's domain, where the graph start_graph starts runs
    with in_process_node(int(loop_env(env)["ROS_DOMAIN_ID"]),
                         lambda ctx: Node("loop_bench", context=ctx)) as (node, ex):
        # the loop's own state (the bench's layout, adrc_attitude/base/topics.py): read as
        # the recorder reads it, not through the mirror
        node.create_subscription(Float64MultiArray, loop_name("controller/state"), on_state,
                                 QoSProfile(depth=2000))
        procs = {}
        tmp = tempfile.TemporaryDirectory(prefix="loop_bench_")
        gc.collect()
        gc.freeze()
        gc.disable()
        try:
            procs.update(start_graph(env, [], pathlib.Path(tmp.name) / "bag" if record else None,
                                     plant_args(rate_hz, phase_file),
                                     controller_args(rate_hz, phase_file), recorder_wait_s=1.0))
            if not spin_watching(ex, procs, lambda: len(rows) >= 100, 30.0):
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
            stop_graph(procs)       # before the listener goes
            tmp.cleanup()
    out = _figures(rows, fields, rate_hz, wall, phase_file)
    out.update({f"cpu_{n}_pct": round(v, 1) for n, v in cpu.items()})
    out.update({f"peak_rss_{n}_mb": v for n, v in mem.items()})
    if log:
        print(f"loop {rate_hz:.0f} Hz x {wall:.0f} s: {out['rate_hz']:.1f} Hz, period error "
              f"p50 {out['period_err_p50_us']:.0f} / p99 {out['period_err_p99_us']:.0f} / max "
              f"{out['period_err_max_us']:.0f} us, missed {out['missed_cycles']}, latency p50 "
              f"{out['latency_p50_us']:.0f} / p99 {out['latency_p99_us']:.0f} us (transport p50 "
              f"{out['transport_p50_us']:.0f} / p99 {out['transport_p99_us']:.0f}), CPU "
              + ", ".join(f"{n} {v:.0f} %" for n, v in cpu.items()), file=log, flush=True)
    return out
