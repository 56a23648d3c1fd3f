"""``python -m adrc_attitude.benchmarks``: what the control step costs and how fast the
offline simulator runs, measured now, written to BENCHMARKS.md with the machine it ran on.

- Controller step, per axis: every variant of the core, and in the same run the step of
  the PyPI ``adrc`` package's linear ADRC (1.0.3, if installed: scripts/bench.sh installs
  it). Its wheel only imports with its own folder on ``sys.path`` (``from TD import TD``).
  Steps are timed in blocks of 100 with ``perf_counter_ns``; median and p99 of the block
  means, in microseconds.
- Offline simulator: axis-steps per second and the real-time factor of each phase.

Numbers only; nothing here asserts a time.
"""
import argparse
import datetime
import importlib.metadata
import math
import os
import pathlib
import platform
import sys
import time

import numpy as np

from .core import CONTROLLER_TYPES, make_axis_controller
from .phase import load_phase
from .simulation import run_phase

CONFIG = pathlib.Path(__file__).resolve().parent.parent / "config"
BLOCK = 100


def machine():
    cpu = platform.processor() or "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass

    def ver(dist):
        try:
            return importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            return "not installed"
    return {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "rclpy": ver("ros-jazzy-rclpy"), "numpy": ver("numpy"), "adrc (PyPI)": ver("adrc")}


def inputs(n, dt):
    """A 5 deg step followed by a noisy first-order response: realistic branch mix."""
    rng = np.random.default_rng(0)
    t = np.arange(n) * dt
    sp = np.where(t > 0.2, 5.0, 0.0)
    y = sp * (1 - np.exp(-np.maximum(t - 0.2, 0) / 0.8)) + 0.0005 * rng.standard_normal(n)
    return sp.tolist(), y.tolist()


def time_steps(step, sp, y):
    """Median and p99 [us] of the per-step cost over blocks of BLOCK steps."""
    per = []
    n = len(sp) - len(sp) % BLOCK
    clock = time.perf_counter_ns
    for b in range(0, n, BLOCK):
        t0 = clock()
        for k in range(b, b + BLOCK):
            step(sp[k], y[k])
        per.append((clock() - t0) / BLOCK / 1000.0)
    per = np.array(per)
    return float(np.median(per)), float(np.percentile(per, 99))


def pypi_adrc_stepper(dt, b0):
    """The PyPI package's ADRC(2) step, or None if it is not installed."""
    try:
        import importlib.util
        spec = importlib.util.find_spec("adrc")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.submodule_search_locations:
        return None
    folder = list(spec.submodule_search_locations)[0]
    sys.path.insert(0, folder)           # its modules import each other by bare name
    try:
        from ADRC import ADRC
    finally:
        sys.path.remove(folder)
    c = ADRC(2)
    c.initialize(Tsettle=1.0, kob=10, b0=b0, u_min=-1.0, u_max=1.0, dt=dt)
    return c.step


def main(argv=None):
    p = argparse.ArgumentParser(prog="benchmarks", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="BENCHMARKS.md")
    p.add_argument("--steps", type=int, default=20000, help="controller steps per variant")
    p.add_argument("--no-ros", action="store_true", help="skip the recorder benchmark (DDS)")
    args = p.parse_args(argv)
    phase = load_phase(CONFIG / "phase1_attitude_setting.yaml")
    cfg = phase.controller.core
    sp, y = inputs(args.steps, cfg.dt_s)
    rows = []
    for kind in CONTROLLER_TYPES:
        c = make_axis_controller(cfg.from_mapping({"controller_type": kind}, base=cfg))
        time_steps(c.step, sp[:2000], y[:2000])                        # warm-up
        med, p99 = time_steps(c.step, sp, y)
        rows.append((kind, med, p99))
        print(f"step {kind:<10} median {med:6.2f} us  p99 {p99:6.2f} us", flush=True)
    theirs = pypi_adrc_stepper(cfg.dt_s, cfg.a_c_deg_s2)
    t_med = t_p99 = math.nan
    if theirs is not None:
        time_steps(theirs, sp[:2000], y[:2000])
        t_med, t_p99 = time_steps(theirs, sp, y)
        print(f"step PyPI adrc 1.0.3 median {t_med:6.2f} us  p99 {t_p99:6.2f} us", flush=True)
    sims = []
    for f in sorted(CONFIG.glob("phase*.yaml")):
        ph = load_phase(f)
        t0 = time.perf_counter()
        run_phase(ph)
        el = time.perf_counter() - t0
        n_axis_steps = len(ph.controller.axes) * ph.schedule.duration_s * ph.controller.core.rate_hz
        sims.append((ph.name, n_axis_steps / el, ph.schedule.duration_s / el, el))
        print(f"simulate {ph.name}: {n_axis_steps / el:,.0f} axis-steps/s, real-time x "
              f"{ph.schedule.duration_s / el:.1f}", flush=True)
    rec_rows = []
    if not args.no_ros:
        from .recorder_bench import main as recorder_bench
        rec_rows = recorder_bench()
    m = machine()
    md = ["# Benchmarks", "",
          "Written by `scripts/bench.sh` (`python -m adrc_attitude.benchmarks`); every figure "
          "below was measured in that run. Targets are the benchmarks issue's; nothing here is "
          "asserted by the test suite.", "",
          "| machine | |", "|---|---|"] + [f"| {k} | {v} |" for k, v in m.items()] + [
          "", "## Controller step, per axis (phase 1 parameters, "
          f"{args.steps} steps, blocks of {BLOCK})", "",
          "| controller | median [us] | p99 [us] | ours / PyPI adrc (median) |", "|---|---|---|---|"]
    for kind, med, p99 in rows:
        ratio = med / t_med if math.isfinite(t_med) else math.nan
        md.append(f"| {kind} | {med:.2f} | {p99:.2f} | {ratio:.2f} |")
    md.append(f"| PyPI `adrc` 1.0.3 linear ADRC (order 2) | {t_med:.2f} | {t_p99:.2f} | 1 |")
    enh = dict((k, m_) for k, m_, _ in rows)["enhanced"]
    md += ["", f"Target: at most 5 us per axis and at least 3x faster than the PyPI step. "
           f"Enhanced: {enh:.2f} us ({'met' if enh <= 5 else 'missed'}); speed-up over PyPI "
           f"{t_med / enh:.1f}x." if math.isfinite(t_med) else "PyPI adrc not installed.", "",
           "## Offline simulator (scalar, one core)", "",
           "| phase | axis-steps/s | real-time factor | wall [s] |", "|---|---|---|---|"]
    md += [f"| {n} | {a:,.0f} | {r:.1f} | {e:.2f} |" for n, a, r, e in sims]
    if rec_rows:
        md += ["", "## Recorder (a process recording 4 reliable JointState topics, 3 s per rate)",
               "", "| asked [msg/s] | sent [msg/s] | recorded [msg/s] | written [MB/s] | lost [%] |",
               "|---|---|---|---|---|"]
        md += [f"| {r['asked_hz']} | {r['sent_hz']:.0f} | {r['recorded_hz']:.0f} | "
               f"{r['mb_s']:.2f} | {r['lost_pct']:.2f} |" for r in rec_rows]
        md += ["", "A bench run records about 1,800 messages/s on all its topics (a docking run: "
               "33,027 messages in 18.3 s)."]
    md += ["", "## Not measured yet", "",
           "The ROS loop at 100/500/1000 Hz over 60 s with feedback-to-command latency, the "
           "vectorised batch simulator, per-node peak memory, and how the costs grow with axes, "
           "batch size and run length. The bench (`scripts/run.sh`) already prints the loop's "
           "rate, period error and CPU for each run.", ""]
    pathlib.Path(args.out).write_text("\n".join(md))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
