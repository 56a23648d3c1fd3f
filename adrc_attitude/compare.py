"""``compare``: every comparator of SCENARIOS.md on the three phases, one table.

For each phase file and controller: worst settling time, worst overshoot, worst
steady-state error, relay switches, effort, and whether every step met the paper's
acceptance. Prints Markdown (the README quotes it as printed).
"""
import argparse
import math
import pathlib
import sys

from .core.config import CONTROLLER_TYPES
from .phase import config_dir, load_phase
from .simulation import run_phase, score_run, with_controller

DEFAULT_FILES = sorted(str(p) for p in config_dir().glob("phase*.yaml"))


def _worst(vals):
    vals = [v for v in vals]
    if any(v is None or not math.isfinite(v) for v in vals):
        return math.inf
    return max(vals) if vals else math.nan


def _fmt(x, nd):
    return "never" if x == math.inf else ("-" if not math.isfinite(x) else f"{x:.{nd}f}")


def table(files, controllers, out=sys.stdout):
    print("| phase | controller | worst settle [s] | worst overshoot [deg] | worst ss error "
          "[deg] | relay switches | effort int|u|dt | all steps pass |", file=out)
    print("|---|---|---|---|---|---|---|---|", file=out)
    rows = []
    for f in files:
        base = load_phase(f)
        for c in controllers:
            ph = with_controller(base, c)
            sc = score_run(ph, run_phase(ph))
            row = (ph.name, c, _worst([s.settling_time_s for s in sc]),
                   max(s.overshoot_deg for s in sc),
                   _worst([s.steady_state_error_deg for s in sc]),
                   sum(s.relay_switches for s in sc), sum(s.effort_u_s for s in sc),
                   all(s.passed for s in sc))
            rows.append(row)
            print(f"| {row[0]} | {c} | {_fmt(row[2], 3)} | {row[3]:.4f} | {_fmt(row[4], 4)} | "
                  f"{row[5]} | {row[6]:.2f} | {'yes' if row[7] else 'no'} |", file=out, flush=True)
    return rows


def main(argv=None):
    p = argparse.ArgumentParser(prog="compare", description=__doc__.split("\n\n")[0])
    p.add_argument("phase_files", nargs="*", help="phase files (default: config/phase*.yaml)")
    p.add_argument("--controllers", default=",".join(CONTROLLER_TYPES),
                   help="comma-separated controller types")
    args = p.parse_args(argv)
    files = args.phase_files or DEFAULT_FILES
    if not files:
        print("error: no phase files given and none found in config/", file=sys.stderr)
        return 2
    table(files, [c for c in args.controllers.split(",") if c])
    return 0


def entry():
    from .cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
