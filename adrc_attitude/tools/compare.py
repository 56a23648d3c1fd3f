# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``compare``: every comparator of docs/SCENARIOS.md on the three phases, one table.

For each phase file and controller: worst settling time, worst overshoot, worst
steady-state error, relay switches, effort, and whether every step met the paper's
acceptance. Each comparator runs from its tuned file in ``config/tuned/`` (written by
``tune``) when one ships, else from the phase file's hand-set gains; the ``gains`` column
says which. ``--gains hand-set`` runs every row from the phase file. Prints Markdown.
"""
import argparse
import math
import sys

from adrc_attitude.core.config import CONTROLLER_TYPES
from adrc_attitude.sim.scoring import verdict
from adrc_attitude.sim.phase import GAINS, comparator_file, config_dir, load_phase
from adrc_attitude.sim.simulation import run_phase, score_run, with_controller

DEFAULT_FILES = sorted(str(p) for p in config_dir().glob("phase*.yaml"))


def _worst(vals):
    vals = [v for v in vals]
    if any(v is None or not math.isfinite(v) for v in vals):
        return math.inf
    return max(vals) if vals else math.nan


def _fmt(x, nd):
    return "never" if x == math.inf else ("-" if not math.isfinite(x) else f"{x:.{nd}f}")


def table(files, controllers, out=sys.stdout, gains="tuned"):
    print("| phase | controller | gains | worst settle [s] | worst overshoot [deg] | worst ss "
          "error [deg] | relay switches | effort int|u|dt | all steps pass |", file=out)
    print("|---|---|---|---|---|---|---|---|---|", file=out)
    rows = []
    for f in files:
        for c in controllers:
            src, label = comparator_file(f, c, gains)
            ph = with_controller(load_phase(f, src), c)
            sc = score_run(ph, run_phase(ph))
            row = (ph.name, c, label, _worst([s.settling_time_s for s in sc]),
                   max(s.overshoot_deg for s in sc),
                   _worst([s.steady_state_error_deg for s in sc]),
                   sum(s.relay_switches for s in sc), sum(s.effort_u_s for s in sc),
                   verdict(sc)[0])
            rows.append(row)
            print(f"| {row[0]} | {c} | {label} | {_fmt(row[3], 3)} | {row[4]:.4f} | "
                  f"{_fmt(row[5], 4)} | {row[6]} | {row[7]:.2f} | {'yes' if row[8] else 'no'} |",
                  file=out, flush=True)
    return rows


def main(argv=None):
    p = argparse.ArgumentParser(prog="compare", description=__doc__.split("\n\n")[0])
    p.add_argument("phase_files", nargs="*", help="phase files (default: config/phase*.yaml)")
    p.add_argument("--controllers", default=",".join(CONTROLLER_TYPES),
                   help="comma-separated controller types")
    p.add_argument("--gains", default="tuned", metavar="|".join(GAINS) + "|FILE",
                   help="tuned: config/tuned/ where it ships (default); hand-set: the phase "
                        "files' own gains; paper: config/paper/; FILE: a gains file")
    args = p.parse_args(argv)
    files = args.phase_files or DEFAULT_FILES
    if not files:
        print("error: no phase files given and none found in config/", file=sys.stderr)
        return 2
    table(files, [c for c in args.controllers.split(",") if c], gains=args.gains)
    return 0


def entry():
    from adrc_attitude.cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
