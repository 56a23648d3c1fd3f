# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``python -m adrc_attitude.tools.benchmarks``: what the control step costs and how fast the
offline simulator runs, measured now, written to BENCHMARKS.md with the machine it ran on.

- the controller step per axis, every variant, beside the PyPI ``adrc`` package's LADRC
  (if installed), timed in blocks of 100 (median and p99 of the block means, us);
- the offline simulator, scalar and batch: axis-steps per second and the batch/scalar ratio,
  at ideal periods and under the live timing model (the node's loop, ``timed``);
- the ROS loop at 100, 500 and 1000 Hz (:mod:`adrc_attitude.tools.loop_bench`), the
  recorder's limit (:mod:`adrc_attitude.tools.recorder_bench`), peak memory;
- growth with axes, batch size and run length; a profile of the batch step (pyinstrument);
- the recorded graph's CPU against bare rclpy nodes with its topics
  (:mod:`adrc_attitude.tools.bare_graph`); ``tune``'s wall time with one and two workers.

``--only SECTION`` measures one section and prints it (``--json``). Numbers only; nothing
here asserts a time."""
import argparse
import datetime
import importlib.metadata
import math
import os
import pathlib
import platform
import sys
import time
import types
import resource
from dataclasses import replace

import numpy as np

from adrc_attitude.core import CONTROLLER_TYPES, make_axis_controller
from adrc_attitude.sim.phase import config_dir, load_phase
from adrc_attitude.sim.batch_sim import run_batch
from adrc_attitude.sim.simulation import run_phase, with_controller

CONFIG = config_dir()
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
            "rclpy": ver("ros-jazzy-rclpy"), "numpy": ver("numpy"), "numba": ver("numba"),
            "adrc (PyPI)": ver("adrc")}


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


def _mb(x):
    return "?" if x is None else f"{x:.1f}"


def _shorter(phase, seconds):
    return replace(phase, schedule=replace(phase.schedule, duration_s=seconds))


def batch_rate(phase, runs, kind=None):
    """Axis-steps per second of the batch simulator on ``runs`` seeds of ``phase``."""
    ph = with_controller(phase, kind) if kind else phase
    cfgs = [replace(ph.plant, seed=i) for i in range(runs)]
    t0 = time.perf_counter()
    run_batch(ph, cfgs, dtype=np.float32)
    el = time.perf_counter() - t0
    n = runs * len(ph.controller.axes) * ph.schedule.duration_s * ph.controller.core.rate_hz
    return n / el, el


LIVE_TIMING = "timing_live_tails.json"     # the timed rows' model (config/)


def _timelines(phase, runs):
    from adrc_attitude.sim.timing import TimingModel, draw_timeline
    model = TimingModel.from_json(CONFIG / LIVE_TIMING)
    dt = phase.controller.core.dt_s
    return [draw_timeline(model, phase.schedule.duration_s, dt, 1.0 / phase.plant.sensor_rate_hz,
                          seed=s) for s in range(runs)]


def timed_rates(phase, tls, kind=None):
    """Axis-steps per second of the timed scalar simulator (one run, ``tls[0]``) and of
    the timed batch (``len(tls)`` runs, a seed each), the node's loop under live timing.
    A run simulates its timeline's lead (the graph's start before schedule time 0) and the
    schedule: its axis-steps count both, so a long or a short lead of ``tls[0]`` does not
    tilt the ratio."""
    from adrc_attitude.sim.timed_batch import run_batch_timed
    ph = with_controller(phase, kind) if kind else phase
    per_s = len(ph.controller.axes) * ph.controller.core.rate_hz
    n = [per_s * (float(tl.lead_s) + ph.schedule.duration_s) for tl in tls]
    t0 = time.perf_counter()
    run_phase(ph, timeline=tls[0])
    scalar = n[0] / (time.perf_counter() - t0)
    cfgs = [replace(ph.plant, seed=i) for i in range(len(tls))]
    t0 = time.perf_counter()
    run_batch_timed(ph, tls, cfgs, dtype=np.float32)
    return scalar, sum(n) / (time.perf_counter() - t0)


def scalar_rate(phase, kind=None):
    ph = with_controller(phase, kind) if kind else phase
    t0 = time.perf_counter()
    run_phase(ph)
    el = time.perf_counter() - t0
    n = len(ph.controller.axes) * ph.schedule.duration_s * ph.controller.core.rate_hz
    return n / el, el


def tick_cost(cfg, n_axes, sp, y):
    """[us] one controller tick over ``n_axes`` enhanced axes (the node's inner loop)."""
    cs = [make_axis_controller(cfg) for _ in range(n_axes)]
    clock = time.perf_counter_ns
    per = []
    for b in range(0, len(sp) - BLOCK, BLOCK):
        t0 = clock()
        for k in range(b, b + BLOCK):
            for c in cs:
                c.step(sp[k], y[k])
        per.append((clock() - t0) / BLOCK / 1000.0)
    return float(np.median(per))


def profile_batch(phase, runs):
    """The text profile (pyinstrument) of a short batch run, or None without pyinstrument."""
    try:
        from pyinstrument import Profiler
    except ImportError:
        return None
    cfgs = [replace(phase.plant, seed=i) for i in range(runs)]
    prof = Profiler(interval=0.001)
    prof.start()
    run_batch(phase, cfgs, dtype=np.float32)
    prof.stop()
    return prof.output_text(unicode=False, color=False, show_all=False)


REPEAT = 3       # rounds of the per-variant timings; each figure is its best round


def batch_section(phase, runs):
    """Per variant: scalar and batch axis-steps/s on ``phase`` (and the batch on one
    thread), measured in this process and their ratio. The variants are timed in turn,
    :data:`REPEAT` rounds, each figure its best: a slow spell of the shared machine then
    slows one round of every variant, not every round of one."""
    from adrc_attitude.base.compiled import set_threads
    # the first run of a process pays for loading the kernels, the thread pool's start
    # and the first touch of its arrays: a scalar run and a small batch first, so that no
    # variant carries that
    scalar_rate(phase, CONTROLLER_TYPES[0])
    batch_rate(phase, 16, CONTROLLER_TYPES[0])
    tls = _timelines(phase, runs)
    timed_rates(phase, tls[:16], CONTROLLER_TYPES[0])
    best = {k: [0.0] * 5 for k in CONTROLLER_TYPES}
    for _ in range(REPEAT):
        for kind in CONTROLLER_TYPES:
            s_rate, _ = scalar_rate(phase, kind)
            b_rate, _el = batch_rate(phase, runs, kind)
            set_threads(1)          # the same batch on one core: what a thread does
            try:
                one, _el = batch_rate(phase, runs, kind)
            finally:
                set_threads(os.cpu_count() or 1)
            rates = (s_rate, b_rate, one) + timed_rates(phase, tls, kind)
            best[kind] = [max(x, y) for x, y in zip(best[kind], rates)]
    return [{"controller": k, "scalar_axis_steps_s": s, "batch_axis_steps_s": b,
             "batch_over_scalar": b / s, "batch_one_thread_axis_steps_s": one,
             "timed_scalar_axis_steps_s": ts, "timed_batch_axis_steps_s": tb,
             "timed_batch_over_timed_scalar": tb / ts}
            for k, (s, b, one, ts, tb) in best.items()]


def tune_section(quick=False, trials=40):
    """Wall time of ``tune`` on phase 1 (enhanced, the default design) with one worker and
    with two sharing one SQLite study, each a fresh study in a temporary folder."""
    import json
    import subprocess
    import tempfile
    phase = str(CONFIG / "phase1_attitude_setting.yaml")
    small = ["--population", "2", "--nominal", "1", "--mild", "1", "--held-out", "2"] \
        if quick else []
    n = 4 if quick else trials
    out = []
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.tune", phase,
                                "--controller", "enhanced", "--trials", str(n), "--quiet",
                                "--workers", str(workers), "--run-dir", d, *small],
                               capture_output=True, text=True)
            wall = time.perf_counter() - t0
            if r.returncode != 0:
                raise RuntimeError(f"tune failed: {r.stderr.strip()}")
            summary = json.loads(r.stdout)
            out.append({"workers": workers, "trials": n, "wall_s": wall,
                        "search_s": summary["wall_s"]})
    return out


def _warm():
    """Every kernel compiled or loaded before anything is timed (the cold and warm start
    are measured on their own: :func:`kernel_section`)."""
    from sim_plant import kernel as plant_kernel
    from adrc_attitude.core import kernel
    from adrc_attitude.sim import batch_kernel
    kernel.warm()
    plant_kernel.warm()
    batch_kernel.warm()


def kernel_section():
    """The control-law kernels' compile time: a fresh process on an empty numba cache
    (cold), then a second process on the cache the first left (warm), each the wall time
    from the interpreter's start to every kernel ready."""
    import subprocess
    import tempfile
    code = ("import time; t0 = time.perf_counter(); from adrc_attitude.core import kernel; "
            "w = kernel.warm(); print(time.perf_counter() - t0, w, kernel.HAVE_NUMBA)")
    loop = ("from adrc_attitude.sim import batch_kernel as b; from sim_plant import kernel as k;"
            " print(k.warm() + b.warm())")
    out = {}
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d)
        for name in ("cold", "warm"):
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                               text=True, check=True)
            total, warm, have = r.stdout.split()
            out[name] = {"process_s": time.perf_counter() - t0, "import_and_warm_s": float(total),
                         "warm_s": float(warm)}
            # the plant's kernels and the batch simulator's loop (tools, not the node)
            r = subprocess.run([sys.executable, "-c", loop], env=env, capture_output=True,
                               text=True, check=True)
            out[name]["plant_and_batch_s"] = float(r.stdout.split()[-1])
        out["numba"] = have == "True"
    return out


def graph_section(runs=3, quick=False):
    """The recorded graph's CPU against the bare-rclpy graph's (adrc_attitude.tools.bare_graph)
    of the same topics, rates and message sizes, alternated in one run: per pair the
    bench run of phase 3 (its processes' CPU over the schedule) and the bare graph built
    from that run's recording, measured as long. Rows and the ratio of the totals."""
    import tempfile
    from adrc_attitude.tools.bare_graph import measure, spec_from_bag
    from adrc_attitude.tools.bench import run_bench
    phase_file = CONFIG / "phase3_docking_initial.yaml"
    rows = []
    for i in range(1 if quick else runs):
        domain = 20 + (os.getpid() + i) % 60
        with tempfile.TemporaryDirectory(prefix="graph-") as tmp:
            phase, _, loop, _ = run_bench(phase_file, domain, log=open(os.devnull, "w"),
                                          run_dir=pathlib.Path(tmp) / "run")
            spec = spec_from_bag(pathlib.Path(tmp) / "run" / "bag")
        bare = measure(spec, 2.0 if quick else phase.schedule.duration_s, domain)
        graph = {r: loop.get(f"cpu_{r}_pct") for r in ("plant", "controller", "recorder",
                                                       "mirror", "sequencer")}
        graph["total"] = round(sum(v for v in graph.values() if v is not None), 1)
        rows.append({"graph": graph, "bare": bare,
                     "ratio": round(graph["total"] / bare["total"], 2) if bare["total"]
                     else math.nan})
        print(f"graph {graph['total']} % of a core, bare rclpy {bare['total']} %: "
              f"x{rows[-1]['ratio']}", flush=True)
    return rows


SECTIONS = ("batch", "tune", "kernel", "recorder", "graph")


def only(section, args):
    """``--only SECTION``: that section's figures alone, printed (JSON with ``--json``)."""
    import json
    _warm()
    phase = load_phase(CONFIG / "phase1_attitude_setting.yaml")
    if section == "batch":
        short = _shorter(phase, 0.5 if args.quick else 3.0)
        figs = {"phase": phase.name, "simulated_s": short.schedule.duration_s,
                "runs": 20 if args.quick else args.batch,
                "rows": batch_section(short, 20 if args.quick else args.batch)}
    elif section == "recorder":
        from adrc_attitude.tools.recorder_bench import cpu_at_bench_rate
        figs = {"rows": cpu_at_bench_rate(3.0 if args.quick else 10.0)}
    elif section == "graph":
        figs = {"rows": graph_section(quick=args.quick)}
    elif section == "kernel":
        k = kernel_section()
        figs = {"numba": k.pop("numba"), "rows": [{"cache": n, **v} for n, v in k.items()]}
    else:
        figs = {"rows": tune_section(args.quick)}
    figs["machine"] = machine()
    if args.json:
        print(json.dumps(figs, indent=1))
    else:
        for row in figs["rows"]:
            print("  ".join(f"{k} {v:,.2f}" if isinstance(v, float) else f"{k} {v}"
                            for k, v in row.items()))
    return 0


def _parser():
    p = argparse.ArgumentParser(prog="benchmarks", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="BENCHMARKS.md")
    p.add_argument("--steps", type=int, default=20000, help="controller steps per variant")
    p.add_argument("--batch", type=int, default=2000, help="runs per batch in the "
                   "simulator throughput rows")
    p.add_argument("--loop-seconds", type=float, default=60.0, help="length of each ROS "
                   "loop run")
    p.add_argument("--loop-rates", default="100,500,1000", help="ROS loop rates [Hz]")
    p.add_argument("--no-ros", action="store_true", help="skip everything that needs DDS")
    p.add_argument("--quick", action="store_true", help="small sizes (the test suite's smoke "
                   "run): the figures are not worth quoting")
    p.add_argument("--only", choices=SECTIONS, help="measure one section and print it "
                   "(BENCHMARKS.md is not written)")
    p.add_argument("--json", action="store_true", help="with --only: print JSON")
    return p


def _measure_steps(res, args):
    """Every controller's step and the PyPI package's, timed (``res.rows``, ``res.t_med``)."""
    _warm()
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
    res.phase, res.cfg, res.sp, res.y = phase, cfg, sp, y
    res.rows, res.t_med, res.t_p99 = rows, t_med, t_p99


def _measure_sims(res, args):
    """The scalar simulator per phase, the batch against it, the kernels' start, tune."""
    quick, phase = args.quick, res.phase
    sims = []
    for f in sorted(CONFIG.glob("phase*.yaml")):
        ph = load_phase(f)
        rate, el = scalar_rate(_shorter(ph, 2.0) if quick else ph)
        sims.append((ph.name, rate, rate / len(ph.controller.axes) / ph.controller.core.rate_hz,
                     el))
        print(f"simulate {ph.name}: {rate:,.0f} axis-steps/s", flush=True)
    B = 20 if quick else args.batch
    short = _shorter(phase, 0.5 if quick else 3.0)
    batch_rows = batch_section(short, B)
    per_kind = [(r["controller"], r["scalar_axis_steps_s"], r["batch_axis_steps_s"],
                 r["batch_over_scalar"]) for r in batch_rows]
    one_thread = {r["controller"]: r["batch_one_thread_axis_steps_s"] for r in batch_rows}
    for r in batch_rows:
        print(f"batch {r['controller']:<10} {B} runs: {r['batch_axis_steps_s']:,.0f} "
              f"axis-steps/s, scalar {r['scalar_axis_steps_s']:,.0f}: "
              f"x{r['batch_over_scalar']:.0f}; timed {r['timed_batch_axis_steps_s']:,.0f}, "
              f"timed scalar "
              f"{r['timed_scalar_axis_steps_s']:,.0f}: x{r['timed_batch_over_timed_scalar']:.0f}",
              flush=True)
    res.timed = batch_rows
    kern = kernel_section()
    for name in ("cold", "warm"):
        print(f"kernels {name}: ready {kern[name]['import_and_warm_s']:.2f} s after the "
              f"interpreter started", flush=True)
    tune_rows = tune_section(quick)
    for r in tune_rows:
        print(f"tune {r['trials']} trials, {r['workers']} worker(s): {r['wall_s']:.1f} s",
              flush=True)
    res.sims, res.B, res.short, res.batch_rows = sims, B, short, batch_rows
    res.per_kind, res.one_thread = per_kind, one_thread
    res.kern, res.tune_rows = kern, tune_rows


def _measure_growth(res, args):
    """The tick with the number of axes, the batch with its size, both with the run's length."""
    quick, phase, cfg, sp, y, B = args.quick, res.phase, res.cfg, res.sp, res.y, res.B
    axes_rows = [(n, tick_cost(cfg, n, sp[:5000], y[:5000])) for n in (1, 2, 3)]
    sizes = (1, 10, 100) if quick else (1, 10, 100, 1000, 4000)
    size_rows = []
    for b in sizes:
        r, el = batch_rate(_shorter(phase, 0.3 if quick else 2.0), b)
        size_rows.append((b, r, el))
        print(f"batch size {b}: {r:,.0f} axis-steps/s", flush=True)
    lengths = (0.5, 1.0) if quick else (2.5, 5.0, 10.0, 20.0)
    len_rows = []
    for L in lengths:
        ph = _shorter(phase, L)
        s_rate, s_el = scalar_rate(ph)
        b_rate, b_el = batch_rate(ph, 10 if quick else 500)
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        len_rows.append((L, s_el, b_el, peak))
        print(f"run length {L} s: scalar {s_el:.2f} s, batch of "
              f"{10 if quick else 500} {b_el:.2f} s, peak {peak:.0f} MB", flush=True)
    prof = None if quick else profile_batch(_shorter(phase, 1.0), B)
    res.axes_rows, res.size_rows, res.len_rows, res.prof = axes_rows, size_rows, len_rows, prof


def _measure_ros(res, args):
    """The ROS loop at each rate, its controller's profile, the recorder, the graph's CPU."""
    quick = args.quick
    loop_rows, rec_rows, rec_cpu, ctrl_prof, graph_rows = [], [], [], None, []
    if not args.no_ros:
        from adrc_attitude.tools.loop_bench import run_loop
        domain = 20 + os.getpid() % 60
        for hz in (float(x) for x in args.loop_rates.split(",")):
            loop_rows.append(run_loop(hz, args.loop_seconds, domain, log=sys.stdout))
        from adrc_attitude.tools.loop_bench import profile_controller
        ctrl_prof = profile_controller(max(float(x) for x in args.loop_rates.split(",")),
                                       10.0, domain)
        from adrc_attitude.tools.recorder_bench import cpu_at_bench_rate, main as recorder_bench
        rec_cpu = cpu_at_bench_rate()
        rec_rows = recorder_bench()
        graph_rows = graph_section(quick=quick)
    res.loop_rows, res.rec_rows, res.rec_cpu = loop_rows, rec_rows, rec_cpu
    res.ctrl_prof, res.graph_rows = ctrl_prof, graph_rows


def _md_steps(res, args, argv):
    rows, t_med, t_p99 = res.rows, res.t_med, res.t_p99
    m = machine()
    md = ["# Benchmarks", "",
          "Written by `scripts/bench.sh` (`python -m adrc_attitude.tools.benchmarks"
          + (" " + " ".join(argv) if argv else "") + "`); every figure below was measured in "
          "that run. Targets are the project's; nothing here is asserted by the test "
          "suite.", "",
          "| machine | |", "|---|---|"] + [f"| {k} | {v} |" for k, v in m.items()] + [
          "", "## Controller step, per axis (phase 1 parameters, "
          f"{args.steps} steps, blocks of {BLOCK})", "",
          "| controller | median [us] | p99 [us] | ours / PyPI adrc (median) |",
          "|---|---|---|---|"]
    for kind, med, p99 in rows:
        ratio = med / t_med if math.isfinite(t_med) else math.nan
        md.append(f"| {kind} | {med:.2f} | {p99:.2f} | {ratio:.2f} |")
    md.append(f"| PyPI `adrc` 1.0.3 linear ADRC (order 2) | {t_med:.2f} | {t_p99:.2f} | 1 |")
    enh = dict((k, m_) for k, m_, _ in rows)["enhanced"]
    md += ["", (f"Target: at most 5 us per axis and at least 3x faster than the PyPI step. "
           f"Enhanced: {enh:.2f} us ({'met' if enh <= 5 else 'missed'}); speed-up over PyPI "
                f"{t_med / enh:.1f}x ({'met' if t_med / enh >= 3 else 'missed'}). The PyPI wheel "
                "only imports with its own folder on `sys.path` (its modules import each other by "
                "bare name); the benchmark puts it there.") if math.isfinite(t_med)
           else "PyPI adrc not installed.", "",
           ]
    return md


def _md_sims(res):
    sims, per_kind, B, short, phase, one_thread, cfg = (res.sims, res.per_kind, res.B, res.short,
                                                        res.phase, res.one_thread, res.cfg)
    md = ["## Offline simulator, scalar (one core, whole phases)", "",
          "| phase | axis-steps/s | real-time factor | wall [s] |", "|---|---|---|---|"]
    md += [f"| {n} | {a:,.0f} | {r:.1f} | {e:.2f} |" for n, a, r, e in sims]
    best = max(r for _, _, _, r in per_kind)
    enh_b = dict((k, (s_, b_, r_)) for k, s_, b_, r_ in per_kind)["enhanced"]
    md += ["", "## Batch simulator against scalar, per variant (phase 1, "
           f"{short.schedule.duration_s:g} s, {B} runs per batch, same run; every variant "
           f"timed in turn, {REPEAT} rounds, each figure its best round)", "",
           "| controller | scalar [axis-steps/s] | batch [axis-steps/s] | batch / scalar | "
           "batch on one thread [axis-steps/s] | "
           "batch real-time factor (runs x sim s / wall s) |", "|---|---|---|---|---|---|"]
    na = len(phase.controller.axes)
    md += [f"| {k} | {s_:,.0f} | {b_:,.0f} | {r_:.0f} | {one_thread[k]:,.0f} | "
           f"{b_ / na / cfg.rate_hz:,.0f} |" for k, s_, b_, r_ in per_kind]
    worst = min(r for _, _, _, r in per_kind)
    md += ["", f"Targets: at least 1e7 axis-steps/s on this machine ({os.cpu_count()} cores, "
           f"one thread each) and 100x the scalar simulator. Enhanced: {enh_b[1]:,.0f} "
           f"axis-steps/s ({'met' if enh_b[1] >= 1e7 else 'missed'}, "
           f"{enh_b[1] / 1e7:.2f} of the target) and {enh_b[2]:.0f}x scalar "
           f"({'met' if enh_b[2] >= 100 else 'missed'}); the variants {worst:.0f}-{best:.0f}x. "
           "The batch runs each run's control periods in one compiled loop "
           "(`adrc_attitude/sim/batch_kernel.py`) over the kernels the scalar simulator calls "
           "once per period from Python; the two agree bit for bit (test/test_batch.py)."]
    md += ["", f"## Timed: the node's loop under the live timing model (`config/{LIVE_TIMING}`, "
           f"a timeline per run; {B} runs, same rounds)", "",
           "| controller | timed scalar [axis-steps/s] | timed batch [axis-steps/s] | "
           "timed batch / timed scalar | timed batch / scalar at ideal periods |",
           "|---|---|---|---|---|"]
    md += [f"| {r['controller']} | {r['timed_scalar_axis_steps_s']:,.0f} | "
           f"{r['timed_batch_axis_steps_s']:,.0f} | {r['timed_batch_over_timed_scalar']:.0f} | "
           f"{r['timed_batch_axis_steps_s'] / r['scalar_axis_steps_s']:.1f} |" for r in res.timed]
    md += ["", "The timed batch (`adrc_attitude/sim/timed_kernel.py`) runs every event of a "
           "run (both timers' ticks, each sample and command in flight, the plant integrated "
           "to each) in one compiled loop; each run equals the timed scalar run bit for bit "
           "(test/test_timed_batch.py)."]
    return md


def _md_kernels_and_tune(res):
    kern, tune_rows = res.kern, res.tune_rows
    md = []
    md += ["", "## Control-law kernels (numba, `adrc_attitude/core/kernel.py`)", "",
           "A fresh process imports the kernels and compiles every one (`kernel.warm()`, "
           "which the controller node calls before its timer starts), first on an empty "
           "numba cache, then on the cache the first left:", "",
           "| cache | import + compile or load [s] | of which compile or load [s] | "
           "whole process [s] |", "|---|---|---|---|"]
    md += [f"| {n} | {kern[n]['import_and_warm_s']:.2f} | {kern[n]['warm_s']:.2f} | "
           f"{kern[n]['process_s']:.2f} |" for n in ("cold", "warm")]
    md += ["", f"Target: the node starts within 2 s from a warm cache: kernels ready "
           f"{kern['warm']['import_and_warm_s']:.2f} s after the interpreter started "
           f"({'met' if kern['warm']['import_and_warm_s'] <= 2.0 else 'missed'}; rclpy's "
           "own start comes on top)." + ("" if kern["numba"] else
                                         " numba is not installed: the kernels ran as Python."),
           "", "The plant's kernels and the batch simulator's loop (what the plant node, "
           "`tune`, `robustness` and the campaigns compile on top; the loop for two log types): "
           f"{kern['cold']['plant_and_batch_s']:.2f} s on the empty cache, "
           f"{kern['warm']['plant_and_batch_s']:.2f} s from it."]
    one = tune_rows[0]
    md += ["", f"## tune (phase 1, enhanced, {one['trials']} trials, the default design: 8 "
           "nominal + 16 mild-joint runs per trial, NSGA-II population 10; a fresh SQLite "
           "study each, same run)", "",
           "| workers | wall [s], whole command | search [s] | trials / min |",
           "|---|---|---|---|"]
    md += [f"| {r['workers']} | {r['wall_s']:.1f} | {r['search_s']:.1f} | "
           f"{60 * r['trials'] / r['wall_s']:.0f} |" for r in tune_rows]
    md += ["", f"Target: 40 trials on one phase within 5 minutes: {one['wall_s']:.0f} s "
           f"({'met' if one['wall_s'] <= 300 else 'missed'}). Two workers against one on "
           f"this machine: {tune_rows[0]['wall_s'] / tune_rows[1]['wall_s']:.2f}x faster "
           "(each worker evaluates its own population's batch; the machine has "
           f"{os.cpu_count()} cores)."]
    return md


def _md_growth(res, args):
    quick, axes_rows, size_rows, len_rows = args.quick, res.axes_rows, res.size_rows, res.len_rows
    md = []
    md += ["", "## Growth", "", "Controller tick (enhanced, scalar core) with the number of axes:",
           "", "| axes | tick [us] | per axis [us] |", "|---|---|---|"]
    md += [f"| {n} | {t:.2f} | {t / n:.2f} |" for n, t in axes_rows]
    md += ["", "Batch simulator with the batch size (phase 1, 2 s; below ~100 runs numpy's "
           "per-call overhead dominates):", "", "| runs | axis-steps/s | wall [s] |",
           "|---|---|---|"]
    md += [f"| {b} | {r:,.0f} | {el:.2f} |" for b, r, el in size_rows]
    md += ["", f"Run length (phase 1 schedule cut to the length; batch of "
           f"{10 if quick else 500} runs, log stored as float32):", "",
           "| simulated [s] | scalar wall [s] | batch wall [s] | peak RSS of this process so far "
           "[MB] |",
           "|---|---|---|---|"]
    md += [f"| {L:g} | {s_el:.2f} | {b_el:.2f} | {pk:.0f} |" for L, s_el, b_el, pk in len_rows]
    md += ["", "The rows run in order of length, so the peak RSS column is the largest "
           "footprint so far; the batch's log is steps x runs x axes x 4 bytes (20 s, 500 runs, "
           "2 axes: 40 MB)."]
    return md


def _md_loop(res, args):
    from adrc_attitude.tools.loop_bench import SLOW_RATE_OVERRIDES
    loop_rows, md = res.loop_rows, []
    if loop_rows:
        md += ["", f"## The ROS loop (plant, controller and recorder processes over DDS, "
               f"holding phase 3's axes, {args.loop_seconds:g} s per rate)", "",
               "| rate [Hz] | achieved [Hz] | period error p50 / p99 / max [us] | late ticks | "
               "missed cycles | latency p50 / p99 [us] | of which transport p50 / p99 [us] | "
               "CPU controller / plant / recorder "
               "[% of a core] | peak RSS controller / plant / recorder [MB] |",
               "|---|---|---|---|---|---|---|---|---|"]
        for r in loop_rows:
            md.append(f"| {r['rate_hz_target']:.0f} | {r['rate_hz']:.1f} | "
                      f"{r['period_err_p50_us']:.0f} / {r['period_err_p99_us']:.0f} / "
                      f"{r['period_err_max_us']:.0f} | {r['late_ticks']} | {r['missed_cycles']} | "
                      f"{r['latency_p50_us']:.0f} / {r['latency_p99_us']:.0f} | "
                      f"{r['transport_p50_us']:.0f} / {r['transport_p99_us']:.0f} | "
                      f"{r.get('cpu_controller_pct')} / {r.get('cpu_plant_pct')} / "
                      f"{r.get('cpu_recorder_pct')} | {_mb(r.get('peak_rss_controller_mb'))} / "
                      f"{_mb(r.get('peak_rss_plant_mb'))} / "
                      f"{_mb(r.get('peak_rss_recorder_mb'))} |")
        slow = [f"{r['rate_hz_target']:.0f}" for r in loop_rows if r["slow_overrides"]]
        if slow:
            md += ["", f"At {', '.join(slow)} Hz the phase-3 observer gains are refused "
                   "(forward Euler unstable); those rows run with "
                   + ", ".join(f"`{k}: {v}`" for k, v in SLOW_RATE_OVERRIDES.items())
                   + ", the only change."]
        k1 = [r for r in loop_rows if r["rate_hz_target"] == 1000.0]
        if k1:
            r = k1[0]
            md += ["", "1 kHz targets: p99 period error <= 100 us (measured "
                   f"{r['period_err_p99_us']:.0f}), no missed cycles in 60 s (measured "
                   f"{r['missed_cycles']}), controller <= 20 % of a core (measured "
                   f"{r.get('cpu_controller_pct')}), latency p99 < 500 us (measured "
                   f"{r['latency_p99_us']:.0f} from the sample's stamp to the command, of "
                   f"which {r['transport_p99_us']:.0f} before it arrived: the rest is the "
                   "wait for the next tick, up to one period, since the timer and the "
                   "plant's sensor are not synchronised)."]
    return md


def _md_recorder_and_graph(res):
    rec_rows, rec_cpu, graph_rows, md = res.rec_rows, res.rec_cpu, res.graph_rows, []
    if rec_rows:
        md += ["", "## Recorder (a process recording 4 reliable JointState topics, 3 s per rate)",
               "", "| asked [msg/s] | sent [msg/s] | recorded [msg/s] | written [MB/s] | lost [%] "
               "| recorder peak RSS [MB] |", "|---|---|---|---|---|---|"]
        md += [f"| {r['asked_hz']} | {r['sent_hz']:.0f} | {r['recorded_hz']:.0f} | "
               f"{r['mb_s']:.2f} | {r['lost_pct']:.2f} | {_mb(r['peak_rss_mb'])} |"
               for r in rec_rows]
    if rec_cpu:
        from adrc_attitude.tools.recorder_bench import BENCH_RATE_HZ
        md += ["", f"## Recorder CPU at a bench run's rate ({BENCH_RATE_HZ} msg/s on 4 reliable "
               "JointState topics, 10 s each, one after the other)", "",
               "| recorder takes | CPU [% of a core] | recorded [msg/s] | lost [%] |",
               "|---|---|---|---|"]
        md += [f"| {r['mode']} | {r['cpu_pct']:.1f} | {r['recorded_hz']:.0f} | "
               f"{r['lost_pct']:.2f} |" for r in rec_cpu]
        if rec_cpu[0]["cpu_pct"]:
            md += ["", f"Target: at most 10 % of a core. Timer / callback: "
                   f"{rec_cpu[1]['cpu_pct'] / rec_cpu[0]['cpu_pct']:.2f}."]
    if graph_rows:
        md += ["", "## The recorded graph against bare rclpy (phase 3 at 500 Hz)", "",
               "Each pair: a bench run (plant, controller, recorder, mirror over DDS, the "
               "sequencer's node in the bench's process, CPU over the schedule, the "
               "sequencer's start-up included: the bench's process's CPU from the "
               "sequencer's creation to its end; the mirror reads nothing while no one "
               "reads its copies) and the bare-rclpy "
               "graph of the same topics, QoS, rates and message sizes and the same executor, "
               "built from that run's recording, doing nothing "
               "(`python -m adrc_attitude.tools.bare_graph BAG`), measured as long.", "",
               "| pair | graph: plant / controller / recorder / mirror / sequencer = total "
               "[% of a core] | bare: plant / controller / recorder / sequencer = total | "
               "graph / "
               "bare |", "|---|---|---|---|"]
        for i, r in enumerate(graph_rows):
            g, b = r["graph"], r["bare"]
            md.append(f"| {i + 1} | {g['plant']} / {g['controller']} / {g['recorder']} / "
                      f"{g.get('mirror')} / {g['sequencer']} = {g['total']} | {b['plant']} / "
                      f"{b['controller']} / {b['recorder']} / {b['sequencer']} = {b['total']} | "
                      f"{r['ratio']} |")
        ratios = sorted(r["ratio"] for r in graph_rows)
        md += ["", f"Targets: the graph at most 1.3 times the bare graph (median here "
               f"{ratios[len(ratios) // 2]}) and at most 60 % of one core (median "
               f"{sorted(r['graph']['total'] for r in graph_rows)[len(graph_rows) // 2]} %; "
               "the bare graph alone: "
               f"{sorted(r['bare']['total'] for r in graph_rows)[len(graph_rows) // 2]} %)."]
    return md


def _md_profiles(res):
    ctrl_prof, prof, B, md = res.ctrl_prof, res.prof, res.B, []
    if ctrl_prof:
        lines = [ln for ln in ctrl_prof.splitlines() if ln.strip()]
        md += ["", "## Profile of the controller process at the highest rate (pyinstrument, "
               "10 s with a plant; wall time, idle included)", "", "```"] + lines[:60] + ["```"]
    if prof:
        md += ["", "## Profile of the batch simulator (pyinstrument, phase 1, 1 s, "
               f"{B} runs)", "", "```", prof.strip(), "```"]
    return md


def main(argv=None):
    p = _parser()
    args = p.parse_args(argv)
    if args.only:
        return only(args.only, args)
    if args.json:
        p.error("--json needs --only SECTION")
    res = types.SimpleNamespace()
    _measure_steps(res, args)
    _measure_sims(res, args)
    _measure_growth(res, args)
    _measure_ros(res, args)
    md = (_md_steps(res, args, argv) + _md_sims(res) + _md_kernels_and_tune(res)
          + _md_growth(res, args) + _md_loop(res, args) + _md_recorder_and_graph(res)
          + _md_profiles(res))
    md.append("")
    pathlib.Path(args.out).write_text("\n".join(md))
    print(f"wrote {args.out}")
    return 0


def entry():
    from adrc_attitude.cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
