# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``ablation``: what the enhanced law's parts earn, on the batch simulator.

    ablation [--nominal 8] [--mild 16] [--wide 32] [--seed 0] [--out results/ABLATION.md]

Per phase and actuator, the same runs (common random numbers) for: the shipped gains of
that actuator; the same with the deadband and hysteresis fixed at their base values
(``k_d = 0``: theta_D = theta_D0; ``e_max`` 1e6 deg: h = h0); the paper's form of the law
(no fine stage; the proportional actuator only); and the paper's Table gains
(``config/paper/``). Nominal, mild and wide designs of the robustness campaign: pass share,
switching over the floor of docs/CHATTER.md, effort.
"""
import argparse
import json
import pathlib
import sys
import time

from adrc_attitude.sim import tuning
from adrc_attitude.sim.phase import config_dir, for_actuator, load_phase
from adrc_attitude.sim.scoring import json_safe
from adrc_attitude.sim.simulation import with_actuator

PHASES = ("phase1_attitude_setting", "phase2_separation_hold", "phase3_docking_initial")
FIXED = {"k_d_deg_per_deg_s2": 0.0, "e_max_deg": 1e6}     # theta_D = theta_D0, h = h0
VARIANTS = ("shipped", "fixed deadband and hysteresis", "paper's form (no fine stage)",
            "paper's Table gains")


def variants(phase_file, actuator):
    """``(the phase on the actuator with its shipped gains, {variant: ControllerConfig})``;
    a variant the actuator does not run (the fine stage on the on/off actuator) is absent."""
    phase = with_actuator(load_phase(phase_file, for_actuator(phase_file, actuator)), actuator)
    core = phase.controller.core
    paper = with_actuator(load_phase(phase_file, pathlib.Path(phase_file).parent / "paper"
                                     / pathlib.Path(phase_file).name), actuator)
    out = {"shipped": core,
           "fixed deadband and hysteresis": core.from_mapping(FIXED, base=core),
           "paper's Table gains": paper.controller.core}
    if actuator == "torque" and core.fine_omega_c_rad_s > 0.0:
        out["paper's form (no fine stage)"] = core.from_mapping({"fine_omega_c_rad_s": 0.0},
                                                                base=core)
    return phase, out


def ablate(phase_file, actuator, nominal, mild, wide, seed):
    """``{variant: {design: figures}}`` of one phase on one actuator."""
    phase, cands = variants(phase_file, actuator)
    names = list(cands)
    rows = {n: {} for n in names}
    # nominal with wide in one batch (Evaluation keeps them apart), mild in another
    for counts in ((nominal, 0, wide), (0, mild, 0)):
        if not (counts[0] or counts[1]):
            continue
        runs = tuning.design(counts[0], counts[1], seed, counts[2])
        for n, e in zip(names, tuning.evaluate(phase, [cands[n] for n in names], runs)):
            rows[n]["nominal" if counts[0] else "mild"] = {
                "runs": e.runs, "pass_share": e.pass_share,
                "over_floor": e.switching_over_floor, "effort_u_s": e.effort_u_s}
            if e.wide_runs:
                rows[n]["wide"] = {"runs": e.wide_runs, "pass_share": e.wide_pass_share}
    return rows


def why(files):
    """Markdown lines: per phase and actuator, what the shipped gains leave the adaptation
    to act on (the relay stage that runs, theta_D0 against its clamp, k_d, e_max)."""
    md = ["| phase | actuator | relay stage | theta_D0 [deg] | clamp theta_D_max [deg] | "
          "room above theta_D0 | k_d [deg per deg/s^2] | e_max [deg] |",
          "|---|---|---|---|---|---|---|---|"]
    for f in files:
        for actuator in ("torque", "relay"):
            phase, cands = variants(f, actuator)
            c = cands["shipped"]
            stage = ("designed pulses (no deadband, no hysteresis)" if c.uses_pulses
                     else "Schmitt trigger on s")
            room = (c.theta_d_max_deg - c.theta_d0_deg) / c.theta_d0_deg
            md.append(f"| {phase.name} | {actuator} | {stage} | {c.theta_d0_deg:g} | "
                      f"{c.theta_d_max_deg:g} | {100 * room:.0f} % | "
                      f"{c.k_d_deg_per_deg_s2:g} | {c.e_max_deg:g} |")
    return md


def table(results, designs):
    md = ["| phase | actuator | law | " + " | ".join(
        f"{d}: pass" + ("" if d == "wide" else f" | {d}: over the floor | {d}: effort")
        for d in designs) + " |"]
    md.append("|---|---|---|" + "---|" * sum(1 if d == "wide" else 3 for d in designs))
    for (name, actuator), rows in results.items():
        for law in VARIANTS:
            if law not in rows:
                continue
            cells = []
            for d in designs:
                f = rows[law].get(d)
                if f is None:
                    cells += ["-"] * (1 if d == "wide" else 3)
                    continue
                cells.append(f"{100 * f['pass_share']:.0f} % of {f['runs']}")
                if d != "wide":
                    cells += [f"{f['over_floor']:.2f}", f"{f['effort_u_s']:.2f}"]
            md.append(f"| {name} | {actuator} | {law} | " + " | ".join(cells) + " |")
    return md


def main(argv=None):
    p = argparse.ArgumentParser(prog="ablation", description=__doc__.split("\n\n")[0])
    p.add_argument("--nominal", type=int, default=8)
    p.add_argument("--mild", type=int, default=16)
    p.add_argument("--wide", type=int, default=32)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--phase", action="append", help="phase file (default: the three)")
    p.add_argument("--out", help="write the table to this Markdown file")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    if min(args.nominal, args.mild, args.wide) < 0:
        p.error("--nominal, --mild and --wide must be >= 0")
    files = [pathlib.Path(f) for f in args.phase] if args.phase else \
        [config_dir() / f"{n}.yaml" for n in PHASES]
    t0 = time.monotonic()
    results = {}
    for f in files:
        for actuator in ("torque", "relay"):
            results[(load_phase(f).name, actuator)] = ablate(f, actuator, args.nominal,
                                                             args.mild, args.wide, args.seed)
            print(f"ablation: {f.stem} on the {actuator} actuator done", file=sys.stderr)
    designs = [d for d, n in (("nominal", args.nominal), ("mild", args.mild),
                              ("wide", args.wide)) if n]
    md = table(results, designs)
    if args.json:
        print(json.dumps(json_safe({f"{k[0]} {k[1]}": v for k, v in results.items()}),
                         indent=1))
    else:
        print("\n".join(md))
    if args.out:
        head = ["# Ablation of the enhanced law", "",
                f"Written by `python -m adrc_attitude.tools.ablation --nominal {args.nominal} "
                f"--mild {args.mild} --wide {args.wide} --seed {args.seed} --out {args.out}` "
                f"on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, in "
                f"{time.monotonic() - t0:.0f} s: the batch simulator, the same runs for every "
                "law of a phase and actuator (the robustness campaign's designs). Laws: the "
                "shipped gains of the actuator (`config/PHASE`, `config/onoff/PHASE` on the "
                "on/off actuator); the same with the deadband and hysteresis fixed "
                "(`k_d_deg_per_deg_s2: 0`, `e_max_deg: 1e6`: theta_D = theta_D0, h = h0); "
                "without the fine stage (the paper's form; the proportional actuator only); the "
                "paper's Table gains (`config/paper/PHASE`). Over the floor: relay transitions "
                "per second once settled over the floor of docs/CHATTER.md (mean of the runs); "
                "effort: the integral of |u| [s].", ""]
        tail = ["", "## What the adaptation has to act on", "",
                "The deadband theta_D = theta_D0 + k_d |z3| is clamped to theta_D_max, and "
                "the hysteresis h = h0 (1 - |e| / e_max) acts only where the trigger switches; "
                "the designed-pulse stage has neither. Where a row of the table above equals "
                "the shipped row to the last digit, the adaptation changed nothing the runs "
                "measure; `test/test_ablation.py` shows the same comparison does change the "
                "law where the clamp leaves it room.", ""] + why(files)
        out = pathlib.Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text("\n".join(head + md + tail) + "\n")
        print(f"wrote {out}", file=sys.stderr)
    return 0


def entry():
    from adrc_attitude.cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
