# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``python -m adrc_attitude.tools.robustness`` (``scripts/robustness.sh``): the paper's open
limits, measured. Monte Carlo on the batch simulator, for each comparator and each phase,
written to ROBUSTNESS.md, ``robustness/*.png`` and ``robustness/runs.json.gz``.

Two designs per phase and controller: **sweeps**, one factor at a time at fixed levels
with ``--seeds`` runs per level, and **joint**, ``--joint`` runs with every factor drawn at
once over the ranges of :data:`JOINT`. A run *passes* when every segment of every axis
meets the phase's acceptance, scored by the same ``score_axis`` as every other tool. Every
run is listed in ``runs.json.gz`` with its factors and seed; ``--replay ID`` runs it alone
in the scalar simulator and prints both scores (the same: ``test/test_robustness.py``)."""
import argparse
import gzip
import json
import math
import pathlib
import sys
import time

import numpy as np

from adrc_attitude.sim.batch_sim import scalar_phase
from adrc_attitude.sim.campaign import (COMPARATORS, JOINT, JOINT_MILD, JOINTS, SWEEPS,
                                        design_runs, plant_for, run_group, summarise,
                                        timeline_for)
from adrc_attitude.tools.benchmarks import machine
from adrc_attitude.cli import run_main
from adrc_attitude.sim.phase import GAINS, PhaseFileError, comparator_file, config_dir, load_phase
from adrc_attitude.sim.scoring import json_safe
from adrc_attitude.sim.simulation import run_phase, score_run, with_controller

CONFIG = config_dir()


def _fmt(x, nd=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return "never" if not math.isfinite(x) else f"{x:.{nd}f}"


def _quant(xs, q):
    xs = np.asarray(xs, dtype=float)
    # nearest rank: a never-settled run (inf) counts without poisoning the interpolation
    xs = xs[~np.isnan(xs)]
    return float(np.quantile(xs, q, method="inverted_cdf")) if len(xs) else math.nan


def write_report(results, args, out_dir: pathlib.Path, elapsed_s: float, machine: str):
    """ROBUSTNESS.md and the figures, from the results of this run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    phases = sorted({r.phase for r, _ in results})
    kinds = [k for k in COMPARATORS if any(r.controller == k for r, _ in results)]
    used = getattr(args, "gains_used", {})

    def gains(ph, k):
        return used.get((ph, k), "hand-set")
    md = _report_head(results, args, elapsed_s, machine)
    for ph in phases:
        md += [f"## {ph}", ""]
        md += _joint_tables(results, ph, kinds, gains)
        sweep_md, png = _sweep_tables(results, ph, kinds, gains, out_dir, plt)
        md += sweep_md + _joint_figure(results, ph, kinds, out_dir, plt, png)
    md += _limits(results, phases)
    return md


def _report_head(results, args, elapsed_s, machine):
    md = ["# Robustness", "",
          "Written by `scripts/robustness.sh` (`python -m adrc_attitude.tools.robustness "
          + " ".join(args.argv) + "`); every figure below comes from that run "
          f"({len(results)} simulated runs in {elapsed_s:.0f} s on {machine}). A run passes "
          "when every segment of every axis meets the phase's acceptance (docs/SCENARIOS.md: "
          "settling under 3 s, overshoot and steady-state error within +-0.01 deg, hold error "
          "in the window). Every run is in `robustness/runs.json.gz` with its factors and seed; "
          "`python -m adrc_attitude.tools.robustness --replay ID` re-runs one alone in the scalar "
          "simulator. Each comparator runs from its tuned file in `config/tuned/` (written by "
          "`tune`) where one ships, else from the phase file's hand-set gains; the `gains` "
          "column says which (`--gains hand-set` runs the phase files' own).", "",
          "Factors (each sweep varies one, the rest stay at the phase file's values):", "",
          "| factor | meaning | sweep levels | joint (wide) range | joint (mild) range |",
          "|---|---|---|---|---|"]
    for f, (label, levels, unit) in SWEEPS.items():
        jr, jm = JOINT.get(f), JOINT_MILD.get(f)
        md.append(f"| {f} | {label} | {', '.join(f'{v:g}' for v in levels)} {unit} | "
                  + (f"{jr[0]:g} to {jr[1]:g}" if jr else "-") + " | "
                  + (f"{jm[0]:g} to {jm[1]:g}" if jm else "-") + " |")
    md += ["", f"Sweeps: {args.seeds} seeds per level. Joint: {args.joint} runs per phase, "
           "controller and range set, every factor drawn uniformly at once (wide: the widest "
           "ranges studied, all at their worst together; mild: what a calibrated bench "
           "should stay within). Noise multiplies the phase's "
           "sensor noise RMS; disturbance replaces the phase's bias with +-level x a_c "
           "(sign alternating with the seed); saturation scales the torque limit (1 = I a_c, "
           "the authority the controller assumes); coupled runs Euler's equation on all three "
           "axes, the axes the phase does not control left free.", ""]
    return md


def _joint_tables(results, ph, kinds, gains):
    md = []
    for design in JOINTS:
        kind = design.replace("joint_", "") if "_" in design else "wide"
        md += [f"### Joint Monte Carlo ({kind})",
               "", "| controller | gains | pass [%] | settle p50 / p95 [s] | overshoot "
               "p50 / p95 [deg] | ss error p50 / p95 [deg] |", "|---|---|---|---|---|---|"]
        for k in kinds:
            js = [s for r, s in results if r.phase == ph and r.controller == k and
                  r.design == design]
            if not js:
                continue
            st = [s["settle_s"] for s in js]
            ov = [s["overshoot_deg"] for s in js]
            ss = [s["ss_error_deg"] for s in js]
            md.append(f"| {k} | {gains(ph, k)} | "
                      f"{100 * np.mean([s['passed'] for s in js]):.0f} | "
                      f"{_fmt(_quant(st, .5))} / {_fmt(_quant(st, .95))} | "
                      f"{_quant(ov, .5):.4f} / {_quant(ov, .95):.4f} | "
                      f"{_fmt(_quant(ss, .5), 4)} / {_fmt(_quant(ss, .95), 4)} |")
        md.append("")
    return md


def _sweep_tables(results, ph, kinds, gains, out_dir, plt):
    """One table per swept factor, and their figure."""
    md = []
    md += ["### Sweeps: share of runs passing [%]", ""]
    fig, axs = plt.subplots(3, 3, figsize=(16, 10))
    for ax, (f, (label, levels, unit)) in zip(axs.flat, SWEEPS.items()):
        md += [f"**{f}** ({label})", "",
               "| controller | " + " | ".join(f"{v:g}" for v in levels) + " |",
               "|---|" + "---|" * len(levels)]
        for k in kinds:
            shares = []
            for lv in levels:
                sel = [s for r, s in results if r.phase == ph and r.controller == k and
                       r.design == f"sweep:{f}" and r.factors[f] == lv]
                shares.append(100 * np.mean([s["passed"] for s in sel]) if sel else math.nan)
            md.append(f"| {k} ({gains(ph, k)}) | " + " | ".join(f"{x:.0f}" for x in shares)
                      + " |")
            ax.plot(levels, shares, marker="o", label=k)
        md.append("")
        ax.set_title(f)
        ax.set_xlabel(f"{label} [{unit}]" if unit else label)
        ax.set_ylabel("pass [%]")
        ax.set_ylim(-5, 105)
        ax.grid(True, alpha=0.3)
    axs.flat[0].legend(fontsize=8)
    fig.suptitle(f"{ph}: share of runs meeting the acceptance")
    fig.tight_layout()
    png = out_dir / f"{ph}_sweeps.png"
    fig.savefig(png, dpi=80)
    plt.close(fig)
    return md, png


def _joint_figure(results, ph, kinds, out_dir, plt, png):
    """The wide joint design's distributions, and the links to both figures."""
    md = []
    fig, axs = plt.subplots(1, 3, figsize=(15, 4))
    for ax, key, title in zip(axs, ("settle_s", "overshoot_deg", "ss_error_deg"),
                              ("settling [s]", "overshoot [deg]", "steady-state error [deg]")):
        data = []
        for k in kinds:
            v = np.array([s[key] for r, s in results if r.phase == ph and r.controller == k
                          and r.design == "joint"], dtype=float)
            data.append(np.where(np.isfinite(v), v, np.nan))
        ax.boxplot([d[np.isfinite(d)] if np.isfinite(d).any() else [np.nan] for d in data],
                   tick_labels=kinds)
        ax.set_title(title + " (wide joint; never-settled runs left out)", fontsize=9)
        if key != "settle_s" and any((d[np.isfinite(d)] > 0).any() for d in data):
            ax.set_yscale("log")
        ax.tick_params(axis="x", rotation=30)
    fig.suptitle(f"{ph}: joint Monte Carlo distributions")
    fig.tight_layout()
    png2 = out_dir / f"{ph}_joint.png"
    fig.savefig(png2, dpi=80)
    plt.close(fig)
    md += [f"![sweeps]({png.relative_to(out_dir.parent)})",
           f"![joint]({png2.relative_to(out_dir.parent)})", ""]
    return md


def _limits(results, phases):
    """Where the enhanced controller stops: per phase and factor, the levels at which all
    its runs pass, and the first level at which one fails."""
    md = ["## Where the enhanced controller stops", "",
          "Per phase and factor: the range of sweep levels at which every enhanced run "
          "passed, and the first level (moving away from nominal) at which one failed.", "",
          "| phase | " + " | ".join(SWEEPS) + " |", "|---|" + "---|" * len(SWEEPS)]
    for ph in phases:
        cells = []
        for f, (_, levels, _) in SWEEPS.items():
            ok = {}
            for lv in levels:
                sel = [s["passed"] for r, s in results if r.phase == ph and
                       r.controller == "enhanced" and r.design == f"sweep:{f}" and
                       r.factors[f] == lv]
                if sel:
                    ok[lv] = all(sel)
            good = [lv for lv in levels if ok.get(lv)]
            bad = [lv for lv in levels if lv in ok and not ok[lv]]
            cells.append((f"all pass at {', '.join(f'{v:g}' for v in good)}" if good
                          else "none pass") + (f"; fails at {', '.join(f'{v:g}' for v in bad)}"
                                               if bad else ""))
        md.append(f"| {ph} | " + " | ".join(cells) + " |")
    return md + [""]


def _portable(path: pathlib.Path) -> str:
    """A phase file's path as runs.json.gz keeps it: ``config:<relative>`` for a shipped
    file (found again wherever the package is), else as given."""
    try:
        return "config:" + str(pathlib.Path(path).resolve().relative_to(CONFIG.resolve()))
    except ValueError:
        return str(path)


def _located(stored: str) -> pathlib.Path:
    return CONFIG / stored[len("config:"):] if stored.startswith("config:") else \
        pathlib.Path(stored)


def replay(run_id: str, runs_json: pathlib.Path):
    try:
        data = json.loads(gzip.decompress(runs_json.read_bytes()))
        rec = next((r for r in data["runs"] if r["id"] == run_id), None)
    except (OSError, ValueError, KeyError, TypeError, EOFError) as exc:
        raise PhaseFileError(f"{runs_json}: not a campaign's runs.json.gz ({exc})") from None
    if rec is None:
        raise PhaseFileError(f"{runs_json}: no run {run_id!r} (ids read PHASE/CONTROLLER/N)")
    key = f"{rec['phase']}/{rec['controller']}"
    stored, gains = data["phase_files"].get(key), data.get("gains_files", {}).get(key)
    if stored is None:
        raise PhaseFileError(f"{runs_json}: no phase file for {key}")
    phase = with_controller(load_phase(_located(stored), gains and _located(gains)),
                            rec["controller"])
    plant = plant_for(phase, rec["factors"], rec["seed"])
    scores = score_run(phase, run_phase(scalar_phase(phase, plant, phase.controller.core),
                                        timeline=timeline_for(phase, rec["factors"], rec["seed"])))
    got = summarise(scores)
    print(f"run {run_id}: {rec['design']} factors {rec['factors']} seed {rec['seed']}")
    for k in ("passed", "settle_s", "overshoot_deg", "ss_error_deg"):
        print(f"  {k:<14} batch {rec['result'][k]!s:<22} scalar {got[k]!s}")
    return got


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    p = argparse.ArgumentParser(prog="robustness", description=__doc__.split("\n\n")[0])
    p.add_argument("--phase", action="append", help="phase file (default: the three)")
    p.add_argument("--controller", action="append", choices=COMPARATORS,
                   help="comparator (default: all)")
    p.add_argument("--seeds", type=int, default=10, help="runs per sweep level")
    p.add_argument("--joint", type=int, default=200, help="joint Monte Carlo runs")
    p.add_argument("--batch", type=int, default=500, help="runs per batch")
    p.add_argument("--base-seed", type=int, default=100)
    p.add_argument("--gains", default="tuned", metavar="|".join(GAINS) + "|FILE",
                   help="tuned: each comparator from config/tuned/ where it ships (default); "
                        "hand-set: the phase files' own gains; paper: config/paper/; FILE: a "
                        "gains file laid over every phase")
    p.add_argument("--out", default="ROBUSTNESS.md")
    p.add_argument("--dir", default="robustness", help="figures and runs.json.gz")
    p.add_argument("--replay", metavar="ID", help="re-run one run of runs.json.gz in the scalar "
                   "simulator and print both scores")
    args = p.parse_args(argv)
    args.argv = argv
    out_dir = pathlib.Path(args.dir)
    if args.replay:
        replay(args.replay, out_dir / "runs.json.gz")
        return 0
    for name in ("seeds", "joint", "batch"):
        if getattr(args, name) < (1 if name == "batch" else 0):
            p.error(f"--{name} must be >= {1 if name == 'batch' else 0}")
    files = [pathlib.Path(f) for f in (args.phase or sorted(CONFIG.glob("phase*.yaml")))]
    kinds = args.controller or list(COMPARATORS)
    sources = {(f, k): comparator_file(f, k, args.gains) for f in files for k in kinds}
    plan = []
    for (f, k), (src, label) in sources.items():
        ph = load_phase(f, src)
        plan.append((ph, design_runs(ph, k, args.seeds, args.joint, args.base_seed)))
    args.gains_used = {(ph.name, k): label for ((f, k), (src, label)), (ph, _)
                       in zip(sources.items(), plan)}
    phases = sorted({ph.name for ph, _ in plan})
    total = sum(len(r) for _, r in plan)
    done = [0]
    t0 = time.perf_counter()

    def progress(n):
        done[0] += n
        el = time.perf_counter() - t0
        eta = el / done[0] * (total - done[0])
        print(f"\r{done[0]}/{total} runs, {el:.0f} s, about {eta:.0f} s left   ", end="",
              file=sys.stderr, flush=True)
    results = []
    for ph, runs in plan:
        results += run_group(ph, runs, args.batch, progress)
    print(file=sys.stderr)
    elapsed = time.perf_counter() - t0
    out_dir.mkdir(parents=True, exist_ok=True)
    m = machine()
    md = write_report(results, args, out_dir, elapsed, f"{m['cpu']}, {m['cores']} cores, "
                      f"Python {m['python']}, {m['date']}")
    (out_dir / "runs.json.gz").write_bytes(gzip.compress(json.dumps({
        "command": "python -m adrc_attitude.tools.robustness " + " ".join(argv),
        "phase_files": {f"{ph.name}/{k}": _portable(f) for ((f, k), _s), (ph, _r)
                        in zip(sources.items(), plan)},
        "gains_files": {f"{ph.name}/{k}": src and _portable(src) for ((f, k), (src, _)),
                        (ph, _r) in zip(sources.items(), plan)},
        "runs": [dict(id=r.id, phase=r.phase, controller=r.controller, design=r.design,
                      factors=r.factors, seed=r.seed,
                      result=json_safe(s)) for r, s in results]}, indent=0).encode(),
        mtime=0))
    pathlib.Path(args.out).write_text("\n".join(md))
    print(f"wrote {args.out}, {out_dir}/runs.json.gz and {len(phases) * 2} figures "
          f"({total} runs, {elapsed:.0f} s)")
    return 0


def entry():
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
