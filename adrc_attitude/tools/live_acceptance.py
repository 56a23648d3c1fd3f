# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``live-acceptance`` (``scripts/live_acceptance.sh``): the product's main job, repeated.

    live-acceptance [--runs N] [--seeds M] [--out LIVE.md] [--dir runs/live]
    live-acceptance --stress {kill,term,busy} [--runs N] [--out LIVE.md]
    live-acceptance --actuator relay [--runs N] [--out LIVE.md]

Runs every phase ``N`` times as ``scripts/run.sh`` does (recorded, scored from the
recording), pools their timing into a model (``timing.json``) and simulates every phase
under ``M`` draws of it; writes every verdict, settling against offline, late ticks and CPU
to a Markdown report. Exit 1 unless every run and draw passes. ``--stress KIND`` shares the
machine with bystanders or busy processes (:mod:`adrc_attitude.tools.stress`) and fails a
run whose longest interval between sent commands exceeds the plant's hold time;
``--actuator relay`` runs the on/off actuator with its own gains. Those two write sections
of their own ("Under stress", "On the on/off actuator"), kept when the rest is rewritten."""
import argparse
import json
import math
import os
import pathlib
import subprocess
import sys
import threading
import time

from adrc_attitude.sim.phase import config_dir, for_actuator, load_phase
from adrc_attitude.sim.simulation import run_phase, score_run, with_actuator

PHASES = ("phase1_attitude_setting", "phase2_separation_hold", "phase3_docking_initial")
RELIABLE = ("/controller/state", "/plant/truth", "/attitude/setpoint")
STRESS_HEADING = "## Under stress"
ONOFF_HEADING = "## On the on/off actuator"
KEPT_HEADINGS = (ONOFF_HEADING, STRESS_HEADING)     # in this order, after the plain runs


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


def bench_once(phase_file, runs_dir, stress=None, domain_id=None, actuator=None):
    """One run as a user starts it (its own process); the bench's JSON. ``stress``: a
    :class:`~adrc_attitude.tools.stress.Stress` started when the bench says the phase runs
    and stopped when the bench ends (then ``domain_id`` must be the stress's)."""
    cmd = [sys.executable, "-m", "adrc_attitude.tools.bench", str(phase_file), "--json",
           "--runs", str(runs_dir)]
    if domain_id is not None:
        cmd += ["--domain-id", str(domain_id)]
    if actuator:
        cmd += ["--actuator", actuator]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    err = []

    def watch():
        for line in p.stderr:
            err.append(line)
            if stress is not None and "running" in line and line.startswith("bench:"):
                stress.start()

    reader = threading.Thread(target=watch, daemon=True)
    reader.start()
    guard = threading.Timer(300.0, p.kill)      # a hung bench is killed, and fails
    guard.start()
    try:
        out = p.stdout.read()
        p.wait()
    finally:
        guard.cancel()
        if stress is not None:
            stress.stop()
    reader.join(timeout=10)
    if p.returncode in (0, 1):
        try:
            return json.loads(out)
        except ValueError:                 # exit 1 from a crash, not from a failing run
            pass
    return {"passed": False, "error": f"bench exited {p.returncode}: " +
            ("".join(err).strip()[-500:] or "no output")}


def send_intervals(live, phase):
    """The run's longest intervals between sent messages (:data:`stress.SENT_TOPICS`) over
    the schedule, from the recording; the schedule's start from it too."""
    from adrc_attitude.recording.read import read_bag
    from adrc_attitude.sim.wire import schedule_t0
    from adrc_attitude.tools.stress import longest_send_intervals
    bag = pathlib.Path(live["run_dir"]) / "bag"
    wire, _, _ = read_bag(bag)
    t0 = schedule_t0(phase, wire)
    return longest_send_intervals(bag, t0, t0 + phase.schedule.duration_s)


def run_phase_live(f, runs, runs_dir, stress_kind=None, actuator=None):
    """``(phase name, (file, rows))``: ``runs`` recorded runs of the phase file ``f``, each
    row ``(bench JSON, settling against offline)``, under ``stress_kind`` if given, on
    ``actuator`` if given (its gains: :func:`adrc_attitude.sim.phase.for_actuator`)."""
    from adrc_attitude.tools.stress import Stress
    phase = load_phase(f, for_actuator(f, actuator))
    if actuator:
        phase = with_actuator(phase, actuator)
    offline = {(s.axis, round(s.t_start_s, 1)): s
               for s in score_run(phase, run_phase(phase))}
    rows = []
    for i in range(runs):
        stress = domain = None
        if stress_kind:
            domain = 40 + (os.getpid() + i) % 50
            stress = Stress(stress_kind, domain, phase.schedule.duration_s)
        live = bench_once(f, runs_dir, stress, domain, actuator)
        d_settle = max((abs(s["settling_time_s"] -
                            offline[(s["axis"], round(s["t_start_s"], 1))].settling_time_s)
                        for s in live.get("steps", []) if s["settling_time_s"] is not None
                        and s["kind"] == "step"), default=None)
        if live.get("run_dir"):
            live["recording"] = recording_check(live)
            live["worst_late_ms"] = worst_stall_ms(live, phase)
            live["longest_sent_ms"] = send_intervals(live, phase)
        if stress is not None:
            wall = max(phase.schedule.duration_s, 1e-3)
            live["stress"] = {"kind": stress_kind, "events": stress.events,
                              "cpu_pct": round(100.0 * stress.cpu_s / wall, 1)}
        rows.append((live, d_settle))
        lp = live.get("loop", {})
        sent = live.get("longest_sent_ms", {})
        print(f"{phase.name} run {i + 1}/{runs}{' under ' + stress_kind if stress_kind else ''}"
              f"{' on the ' + actuator + ' actuator' if actuator else ''}"
              f": {'PASS' if live.get('passed') else 'FAIL'}; late ticks "
              f"{lp.get('overruns')}, latest tick {live.get('worst_late_ms', 0):.1f} ms "
              f"late, longest command interval {sent.get('/turntable/effort_command')} ms, "
              f"CPU {lp.get('cpu_total_pct')} %", file=sys.stderr, flush=True)
    return phase.name, (f, rows)


def command_held(live):
    """Whether the run's longest interval between sent commands is within the plant's
    hold time (the drive's loss action sets in beyond it)."""
    from sim_plant.plant import COMMAND_TIMEOUT_S
    ms = live.get("longest_sent_ms", {}).get("/turntable/effort_command")
    return ms is not None and ms <= COMMAND_TIMEOUT_S * 1e3


def main(argv=None):
    from adrc_attitude.tools.stress import KINDS
    p = argparse.ArgumentParser(prog="live-acceptance", description=__doc__.split("\n\n")[0])
    p.add_argument("--runs", type=int, default=10, help="recorded runs per phase (10)")
    p.add_argument("--seeds", type=int, default=20, help="offline draws per phase (20)")
    p.add_argument("--phase", action="append", help="phase file (default: the three)")
    p.add_argument("--stress", choices=sorted(KINDS),
                   help="run under this stress (no offline draws): " +
                   "; ".join(f"{k}: {v}" for k, v in KINDS.items()))
    p.add_argument("--actuator", choices=("relay",),
                   help="relay: every run on the on/off actuator with its own gains "
                        "(config/onoff/), no offline draws; its own section of the report")
    p.add_argument("--dir", default="runs/live", help="where the runs are recorded")
    p.add_argument("--out", default="results/LIVE.md", help="the report to write")
    args = p.parse_args(argv)
    if args.runs < 1 or args.seeds < 0:
        p.error("--runs must be >= 1 and --seeds >= 0")
    files = [pathlib.Path(f) for f in args.phase] if args.phase else \
        [config_dir() / f"{n}.yaml" for n in PHASES]
    runs_dir = pathlib.Path(args.dir) / time.strftime("%Y%m%d-%H%M%S")
    t_start = time.time()
    if args.stress and args.actuator:
        p.error("--stress and --actuator are separate sets of runs: give one")
    results = dict(run_phase_live(f, args.runs, runs_dir, args.stress, args.actuator)
                   for f in files)
    lives = [live for _, rows in results.values() for live, _ in rows]
    ok = all(live.get("passed") for live in lives)
    ok = ok and all(live.get("recording", (1,))[0] == 0 for live in lives)
    if args.stress:
        write_stress(args, results, time.time() - t_start)
        return 0 if ok and all(command_held(live) for live in lives) else 1
    if args.actuator:
        write_onoff(args, results, time.time() - t_start)
        return 0 if ok else 1
    # the timing of every recording, pooled, and each phase offline under draws of it
    bags = [str(pathlib.Path(live["run_dir"]) / "bag") for live in lives
            if live.get("run_dir")]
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
    ok = ok and all(d["passed"] == args.seeds for d in draws.values())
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
           "late ticks | latest tick [ms late] | longest interval between sent commands / "
           "states [ms] | CPU: controller / plant / recorder / mirror / sequencer [%] | "
           "reliable lost | best effort recorded | rosbags agrees | recording |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (_, rows) in results.items():
        for i, (live, _) in enumerate(rows):
            lp = live.get("loop", {})
            st = live.get("steps", [])
            ov = max((s["overshoot_deg"] for s in st), default=float("nan"))
            ss = max((s["steady_state_error_deg"] or 0.0 for s in st), default=float("nan"))
            lost, share, same = live.get("recording", ("-", float("nan"), "-"))
            md.append(f"| {name} | {i + 1} | {'PASS' if live.get('passed') else 'FAIL'} | "
                      f"{ov:.4f} | {ss:.4f} | {lp.get('overruns')} | "
                      f"{live.get('worst_late_ms', float('nan')):.1f} | {_sent(live)} | "
                      f"{lp.get('cpu_controller_pct')} / {lp.get('cpu_plant_pct')} / "
                      f"{lp.get('cpu_recorder_pct')} / {lp.get('cpu_mirror_pct')} / "
                      f"{lp.get('cpu_sequencer_pct')} | "
                      f"{lost} | {100 * share:.2f} % | {same} | "
                      f"`{live.get('run_dir', live.get('error', ''))}` |")
    out = pathlib.Path(args.out)
    _write_sections(out, "\n".join(md), _sections(out)[1])
    _kept_model(out).write_bytes(pathlib.Path(model).read_bytes())
    print(f"wrote {out}", file=sys.stderr)


def _sent(live):
    sent = live.get("longest_sent_ms", {})
    return (f"{sent.get('/turntable/effort_command', '-')} / "
            f"{sent.get('/controller/state', '-')}")


def _sections(out):
    """``(the report before its kept sections, {heading: section})`` of an existing report:
    the on/off actuator's and the stress runs' sections are each written by their own
    command and kept when another writes."""
    text = out.read_text() if out.is_file() else ""
    at = sorted((text.find(h), h) for h in KEPT_HEADINGS if text.find(h) >= 0)
    ends = [i for i, _ in at[1:]] + [len(text)]
    return (text[:at[0][0]] if at else text,
            {h: text[i:j].rstrip() + "\n" for (i, h), j in zip(at, ends)})


def _write_sections(out, head, kept):
    out.parent.mkdir(parents=True, exist_ok=True)
    tails = [kept[h] for h in KEPT_HEADINGS if h in kept]
    out.write_text("\n".join([head.rstrip() + "\n"] * bool(head.strip()) + tails))


def stress_tables(section):
    """``{kind: its table}`` of an "Under stress" section (each from its ``### kind:``)."""
    kinds = {}
    for block in section.split("\n### ")[1:]:
        kinds[block.split(":", 1)[0].strip()] = "### " + block.rstrip() + "\n"
    return kinds


def write_stress(args, results, wall_s):
    """The kind's table in the report's "Under stress" section (the rest kept)."""
    from sim_plant.plant import COMMAND_TIMEOUT_S
    from adrc_attitude.tools.stress import KINDS
    out = pathlib.Path(args.out)
    head, kept = _sections(out)
    kinds = stress_tables(kept.get(STRESS_HEADING, ""))
    md = [f"### {args.stress}: {KINDS[args.stress]}", "",
          f"Written by `scripts/live_acceptance.sh --stress {args.stress} --runs {args.runs}` "
          f"on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, in {wall_s / 60:.1f} "
          f"min. A run passes if it scores PASS, the recording lost nothing reliable, and "
          f"no two sent commands are more than {COMMAND_TIMEOUT_S * 1e3:g} ms apart (the "
          "plant's hold time).", "",
          "| phase | runs passed | longest interval between sent commands [ms] (max) | "
          "... states [ms] (max) | worst steady-state error [deg] | CPU of the graph [%] "
          "(max) | stressors' CPU seconds over the schedule's length [%] (max) |",
          "|---|---|---|---|---|---|---|"]
    for name, (_, rows) in results.items():
        lives = [live for live, _ in rows]
        n_ok = sum(bool(x.get("passed")) and command_held(x)
                   and x.get("recording", (1,))[0] == 0 for x in lives)
        cmd = [x.get("longest_sent_ms", {}).get("/turntable/effort_command") for x in lives]
        st = [x.get("longest_sent_ms", {}).get("/controller/state") for x in lives]
        ss = [s["steady_state_error_deg"] or 0.0 for x in lives for s in x.get("steps", [])]
        cpu = [x["loop"]["cpu_total_pct"] for x in lives if x.get("loop")]
        scpu = [x["stress"]["cpu_pct"] for x in lives if x.get("stress")]
        md.append(f"| {name} | {n_ok} of {len(lives)} | "
                  f"{max((c for c in cmd if c is not None), default='-')} | "
                  f"{max((c for c in st if c is not None), default='-')} | "
                  f"{max(ss, default=float('nan')):.4f} | {max(cpu, default='-')} | "
                  f"{max(scpu, default='-')} |")
    md += ["", "| phase | run | result | longest interval between sent commands / states "
           "[ms] | late ticks | CPU: controller / plant / recorder / mirror / sequencer [%] | "
           "recording |", "|---|---|---|---|---|---|---|"]
    for name, (_, rows) in results.items():
        for i, (live, _) in enumerate(rows):
            lp = live.get("loop", {})
            ok = live.get("passed") and command_held(live)
            md.append(f"| {name} | {i + 1} | {'PASS' if ok else 'FAIL'} | {_sent(live)} | "
                      f"{lp.get('overruns')} | {lp.get('cpu_controller_pct')} / "
                      f"{lp.get('cpu_plant_pct')} / {lp.get('cpu_recorder_pct')} / "
                      f"{lp.get('cpu_mirror_pct')} / {lp.get('cpu_sequencer_pct')} | "
                      f"`{live.get('run_dir', live.get('error', ''))}` |")
    kinds[args.stress] = "\n".join(md) + "\n"
    body = "\n".join(kinds[k] for k in KINDS if k in kinds)
    kept[STRESS_HEADING] = STRESS_HEADING + "\n\n" + body
    _write_sections(out, head, kept)
    print(f"wrote {out}", file=sys.stderr)


def write_onoff(args, results, wall_s):
    """The on/off actuator's section of the report (the rest kept): per phase the runs
    passed, the worst steady-state error, and each settled segment's switching against the
    floor of docs/CHATTER.md, from the bench's JSON of each recording."""
    out = pathlib.Path(args.out)
    head, kept = _sections(out)
    md = [ONOFF_HEADING, "",
          f"Written by `scripts/live_acceptance.sh --actuator relay --runs {args.runs}` on "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, in {wall_s / 60:.1f} min. "
          "Each run is `scripts/run.sh PHASE --actuator relay`: the plant's on/off actuator, "
          "`turntable/relay_command` over DDS, the gains of `config/onoff/PHASE` (tuned for "
          "it), recorded and scored from the recording. Switching: transitions per second "
          "once settled over the floor of an ideal limit cycle for the segment's disturbance "
          "(docs/CHATTER.md).", "",
          "| phase | runs passed | worst steady-state error [deg] | worst overshoot [deg] | "
          "switching over the floor, per settled segment (max) | median | transitions/s "
          "(max) |", "|---|---|---|---|---|---|---|"]
    for name, (_, rows) in results.items():
        lives = [live for live, _ in rows]
        n_ok = sum(bool(x.get("passed")) and x.get("recording", (1,))[0] == 0 for x in lives)
        st = [s for x in lives for s in x.get("steps", [])]
        sw = [r for x in lives for r in x.get("switching", [])]
        ratios = sorted(r["over_floor"] for r in sw if r.get("over_floor") is not None)
        md.append(f"| {name} | {n_ok} of {len(lives)} | "
                  f"{max((s['steady_state_error_deg'] or 0.0 for s in st), default=math.nan):.4f}"
                  f" | {max((s.get('overshoot_deg') or 0.0 for s in st), default=math.nan):.4f} | "
                  f"{max(ratios, default=math.nan):.2f} | "
                  f"{ratios[len(ratios) // 2] if ratios else math.nan:.2f} | "
                  f"{max((r['transitions_per_s'] for r in sw), default=math.nan):.1f} |")
    md += ["", "| phase | run | result | steady-state error [deg] (worst) | over the floor "
           "per segment | late ticks | recording |", "|---|---|---|---|---|---|---|"]
    for name, (_, rows) in results.items():
        for i, (live, _) in enumerate(rows):
            ss = max((s["steady_state_error_deg"] or 0.0 for s in live.get("steps", [])),
                     default=math.nan)
            ratio = ", ".join(f"{r['axis']} {r['over_floor']:.2f}"
                              for r in live.get("switching", []))
            md.append(f"| {name} | {i + 1} | {'PASS' if live.get('passed') else 'FAIL'} | "
                      f"{ss:.4f} | {ratio or '-'} | {live.get('loop', {}).get('overruns')} | "
                      f"`{live.get('run_dir', live.get('error', ''))}` |")
    kept[ONOFF_HEADING] = "\n".join(md) + "\n"
    _write_sections(out, head, kept)
    print(f"wrote {out} ({ONOFF_HEADING[3:]})", file=sys.stderr)


def entry():
    from adrc_attitude.cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
