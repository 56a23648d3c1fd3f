# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``live-acceptance`` (``scripts/live_acceptance.sh``): the product's main job, repeated.

    live-acceptance [--runs N] [--seeds M] [--out LIVE.md] [--dir runs/live]

Runs every phase ``N`` times in a row as ``scripts/run.sh`` does (the bench: plant,
controller, sequencer and recorder as processes over DDS, scored from the recording),
then pools the timing of all those recordings into a timing model (``timing.json``) and
simulates every phase offline under ``M`` draws of it. Writes a Markdown report with
every run's verdict, settling against offline, the loop's late ticks and every process's
CPU, and the offline pass counts. Exit 1 unless every run and every draw passes.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import time

from adrc_attitude.sim.phase import config_dir, load_phase
from adrc_attitude.sim.simulation import run_phase, score_run

PHASES = ("phase1_attitude_setting", "phase2_separation_hold", "phase3_docking_initial")
RELIABLE = ("/controller/state", "/plant/truth", "/attitude/setpoint")


def worst_stall_ms(live, phase):
    """The controller's latest tick [ms] over the whole schedule, from the recording (its
    /diagnostics only keep the last few thousand periods)."""
    from adrc_attitude.recording.read import read_bag
    from adrc_attitude.sim.timing import _lateness, _schedule_only, timeline_from_wire
    wire, _, _ = read_bag(pathlib.Path(live["run_dir"]) / "bag")
    tl = _schedule_only(timeline_from_wire(phase, wire))
    late = _lateness(tl.tick_s, phase.controller.core.dt_s)
    return float(late.max() * 1e3) if len(late) else float("nan")


def recording_check(live):
    """Per run: lost on reliable topics (sum), the smallest recorded share of a best-effort
    topic, and whether rosbags (an independent reader) counts what the report counted."""
    seq = live.get("sequence", {})
    lost = sum(q["lost"] for t, q in seq.items() if t in RELIABLE)
    share = min((q["recorded"] / q["published"] for t, q in seq.items()
                 if t not in RELIABLE and q["published"]), default=float("nan"))
    try:
        from rosbags.rosbag2 import Reader
        n = {}
        with Reader(pathlib.Path(live["run_dir"]) / "bag") as r:
            for conn, _, _ in r.messages():
                n[conn.topic] = n.get(conn.topic, 0) + 1
        same = n == {t: c for t, c in live["topics"].items() if c}
    except (ImportError, KeyError, OSError, ValueError) as exc:
        same = f"not checked ({type(exc).__name__})"
    return lost, share, same


def bench_once(phase_file, runs_dir):
    """One run as a user starts it (its own process); the bench's JSON."""
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.bench", str(phase_file),
                        "--json",
                        "--runs", str(runs_dir)], capture_output=True, text=True, timeout=300)
    if r.returncode in (0, 1):
        try:
            return json.loads(r.stdout)
        except ValueError:                 # exit 1 from a crash, not from a failing run
            pass
    return {"passed": False, "error": f"bench exited {r.returncode}: " +
            (r.stderr.strip()[-500:] or "no output")}


def main(argv=None):
    p = argparse.ArgumentParser(prog="live-acceptance", description=__doc__.split("\n\n")[0])
    p.add_argument("--runs", type=int, default=10, help="recorded runs per phase (10)")
    p.add_argument("--seeds", type=int, default=20, help="offline draws per phase (20)")
    p.add_argument("--phase", action="append", help="phase file (default: the three)")
    p.add_argument("--dir", default="runs/live", help="where the runs are recorded")
    p.add_argument("--out", default="results/LIVE.md", help="the report to write")
    args = p.parse_args(argv)
    if args.runs < 1 or args.seeds < 0:
        p.error("--runs must be >= 1 and --seeds >= 0")
    files = [pathlib.Path(f) for f in args.phase] if args.phase else \
        [config_dir() / f"{n}.yaml" for n in PHASES]
    runs_dir = pathlib.Path(args.dir) / time.strftime("%Y%m%d-%H%M%S")
    results = {}
    t_start = time.time()
    for f in files:
        phase = load_phase(f)
        offline = {(s.axis, round(s.t_start_s, 1)): s
                   for s in score_run(phase, run_phase(phase))}
        rows = []
        for i in range(args.runs):
            live = bench_once(f, runs_dir)
            d_settle = max((abs(s["settling_time_s"] -
                                offline[(s["axis"], round(s["t_start_s"], 1))].settling_time_s)
                            for s in live.get("steps", []) if s["settling_time_s"] is not None
                            and s["kind"] == "step"), default=None)
            if live.get("run_dir"):
                live["recording"] = recording_check(live)
                live["worst_late_ms"] = worst_stall_ms(live, phase)
            rows.append((live, d_settle))
            lp = live.get("loop", {})
            print(f"{phase.name} run {i + 1}/{args.runs}: "
                  f"{'PASS' if live.get('passed') else 'FAIL'}; late ticks "
                  f"{lp.get('overruns')}, latest tick {live.get('worst_late_ms', 0):.1f} ms "
                  f"late, CPU {lp.get('cpu_total_pct')} %", file=sys.stderr, flush=True)
        results[phase.name] = (f, rows)
    # the timing of every recording, pooled, and each phase offline under draws of it
    bags = [str(pathlib.Path(live["run_dir"]) / "bag") for _, rows in results.values()
            for live, _ in rows if live.get("run_dir")]
    model = runs_dir / "timing.json"
    subprocess.run([sys.executable, "-m", "adrc_attitude.tools.timing", *bags,
                    "--out", str(model)],
                   check=True, capture_output=True, text=True)
    draws = {}
    for name, (f, _) in results.items():
        if args.seeds == 0:
            break
        r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.simulate", str(f),
                            "--timing",
                            str(model), "--repeat", str(args.seeds), "--json"],
                           capture_output=True, text=True)
        draws[name] = json.loads(r.stdout)
    write(args, results, draws, model, time.time() - t_start)
    ok = all(live.get("passed") for _, rows in results.values() for live, _ in rows)
    ok = ok and all(d["passed"] == args.seeds for d in draws.values())
    ok = ok and all(live.get("recording", (1,))[0] == 0 for _, rows in results.values()
                    for live, _ in rows)
    return 0 if ok else 1


def _kept_model(out):
    """Where the pooled timing model is kept with the report: ``timing_live.json``."""
    return pathlib.Path(out).with_name("timing_live.json")


def write(args, results, draws, model, wall_s):
    from adrc_attitude.tools.benchmarks import machine
    m = machine()
    where = (f"{m.get('cpu')}, {m.get('cores')} cores, Python {m.get('python')}, "
             f"rclpy {m.get('rclpy')}")
    md = ["# Live acceptance", "",
          f"Written by `scripts/live_acceptance.sh --runs {args.runs} --seeds {args.seeds}` on "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} ({where}), in "
          f"{wall_s / 60:.1f} min. Each run is `scripts/run.sh PHASE` (recorded, scored from "
          "the recording); the offline draws simulate the phase under the timing of all these "
          f"recordings pooled (`{model}`, written by the `timing` tool, kept beside this "
          f"report as `{_kept_model(args.out).name}`: `tune --timing` draws from it).", "",
          "| phase | live runs passed | settling vs offline, worst [s] | late ticks per run "
          "(min-max) | latest tick [ms late] | CPU of the graph [% of a core] (max) | offline "
          "draws passed | stalls over 30 ms in the draws (controller / plant) |",
          "|---|---|---|---|---|---|---|---|"]
    for name, (_, rows) in results.items():
        lives = [live for live, _ in rows]
        n_ok = sum(bool(x.get("passed")) for x in lives)
        ds = [d for _, d in rows if d is not None]
        late = [int(x["loop"]["overruns"]) for x in lives if x.get("loop", {}).get("overruns")]
        worst = [x["worst_late_ms"] for x in lives if "worst_late_ms" in x]
        cpu = [x["loop"]["cpu_total_pct"] for x in lives if x.get("loop")]
        dr = draws.get(name)
        worst_d = f"{max(ds):.3f}" if ds else "-"       # a hold phase has no step
        md.append(f"| {name} | {n_ok} of {len(lives)} | {worst_d} | "
                  f"{min(late, default=0)}-{max(late, default=0)} | "
                  f"{max(worst, default=float('nan')):.1f} | {max(cpu, default=float('nan'))} | "
                  f"{dr['passed'] if dr else '-'} of {args.seeds} | "
                  f"{dr.get('controller_stalls', '-') if dr else '-'} / "
                  f"{dr.get('plant_stalls', '-') if dr else '-'} |")
    md += ["", "Every run (recording: messages lost on the reliable numbered topics, the "
           "smallest share recorded of a best-effort one, and whether rosbags, an independent "
           "reader, counts what the report counts):", "",
           "| phase | run | result | worst overshoot [deg] | worst steady-state error [deg] | "
           "late ticks | latest tick [ms late] | CPU: controller / plant / recorder / "
           "sequencer [%] | "
           "reliable lost | best effort recorded | rosbags agrees | recording |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (_, rows) in results.items():
        for i, (live, _) in enumerate(rows):
            lp = live.get("loop", {})
            st = live.get("steps", [])
            ov = max((s["overshoot_deg"] for s in st), default=float("nan"))
            ss = max((s["steady_state_error_deg"] or 0.0 for s in st), default=float("nan"))
            lost, share, same = live.get("recording", ("-", float("nan"), "-"))
            md.append(f"| {name} | {i + 1} | {'PASS' if live.get('passed') else 'FAIL'} | "
                      f"{ov:.4f} | {ss:.4f} | {lp.get('overruns')} | "
                      f"{live.get('worst_late_ms', float('nan')):.1f} | "
                      f"{lp.get('cpu_controller_pct')} / {lp.get('cpu_plant_pct')} / "
                      f"{lp.get('cpu_recorder_pct')} / {lp.get('cpu_sequencer_pct')} | "
                      f"{lost} | {100 * share:.2f} % | {same} | "
                      f"`{live.get('run_dir', live.get('error', ''))}` |")
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(md) + "\n")
    _kept_model(out).write_bytes(pathlib.Path(model).read_bytes())
    print(f"wrote {out}", file=sys.stderr)


def entry():
    from adrc_attitude.cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
