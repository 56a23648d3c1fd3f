# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``report``: the scores of docs/SCENARIOS.md, figures and a Markdown summary, from a bag alone.

    report runs/<phase>-<time>/bag [--phase FILE] [--out DIR] [--json]

Reads the bag with ``mcap`` and ``mcap-ros2-support`` (no rclpy), takes ``plant/truth``,
``controller/state`` and ``attitude/setpoint`` (topics it does not know are counted and
left alone), and scores them with the same code as the live bench. The phase file is the
one the bench saved beside the bag (``../phase.yaml``) unless ``--phase`` names another.
"""
import argparse
import json
import pathlib
import sys

import numpy as np

from adrc_attitude.recording.bag import BagError
from adrc_attitude.recording.read import phase_for, read_bag
from adrc_attitude.sim.scoring import format_table, verdict
from adrc_attitude.sim.wire import score_wire, series


def switching_rows(phase, ser):
    """Per settled segment of every axis of a recording's series: transitions per second,
    the floor (docs/CHATTER.md), their ratio and the pulse widths
    (:func:`adrc_attitude.sim.scoring.switching`)."""
    from adrc_attitude.sim.scoring import switching
    return [r for a, d in ser.items()
            for r in switching(phase, a, d["t"], d["relay"], d["dist_deg_s2"], d["times_s"])]


def write_report(out_dir, phase, scores, ser, counts, gaps):
    from adrc_attitude.sim.plots import plot_axis, plot_error_phase_plane
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    figs = []
    for a, d in ser.items():
        target = np.array([_target_at(d["times_s"], d["targets_deg"], float(d["angle_deg"][0]), x)
                           for x in d["t"]])
        figs.append(plot_axis(out / f"{phase.name}_{a}.png", a, d["t"], target, d["angle_deg"],
                              d["dist_deg_s2"], d["z3_deg_s2"], d["u"],
                              title=f"{phase.name} / {a} (from the bag)"))
        err = target - d["angle_deg"]
        rate = np.gradient(err, d["t"]) if len(d["t"]) > 1 else np.zeros_like(err)
        figs.append(plot_error_phase_plane(out / f"{phase.name}_{a}_phase_plane.png", a,
                                           err, rate))
    ok, why = verdict(scores)
    md = [f"# {phase.name}: {'PASS' if ok else 'FAIL'}", ""] + [f"- {w}" for w in why] + [
          "",
          f"Controller `{phase.controller.core.controller_type}`, acceptance: settling < "
          f"{phase.scoring.settle_limit_s} s, overshoot <= {phase.scoring.overshoot_limit_deg} "
          f"deg, steady-state error within ±{phase.scoring.tolerance_deg} deg.", "", "```",
          format_table(scores), "```", "",
          "Numbered topics carry their publisher's sequence number (docs/ros_contract.md, "
          "\"Counted streams\"): published is the span of numbers seen, lost the numbers "
          "missing.", "",
          "| topic | messages | published | lost | duplicates | median period [ms] | "
          "gaps in time (> 3x median) | longest interval [ms] |",
          "|---|---|---|---|---|---|---|---|"]
    for t, n in sorted(counts.items()):
        g = gaps.get(t, {})
        q = g.get("sequence")
        pub, lost, dup = (q["published"], q["lost"], q["duplicates"]) if q else ("-",) * 3
        md.append(f"| `{t}` | {n} | {pub} | {lost} | {dup} | {g.get('median_period_ms')} | "
                  f"{g.get('gaps')} | {g.get('longest_gap_ms')} |")
    from adrc_attitude.sim.scoring import switching_table
    rows = switching_rows(phase, ser)
    if rows:
        md += ["", "Relay switching once settled (from each step plus the settling limit to "
               "the next; the floor is the ideal one-sided limit cycle for the segment's "
               "mean |disturbance| on the tolerance band, docs/CHATTER.md; pulse widths on "
               "the recording's truth time base):", ""] + switching_table(rows)
    md += [""] + [f"![{f.name}]({f.name})" for f in figs]
    (out / "report.md").write_text("\n".join(md) + "\n")
    return out / "report.md"


def _target_at(times, targets, initial, t):
    v = initial
    for tk, x in zip(times, targets):
        if t >= tk:
            v = x
    return v


def report(bag_dir, phase_file=None, out_dir=None):
    phase = phase_for(bag_dir, phase_file)
    data, counts, gaps = read_bag(bag_dir)
    try:
        scores = score_wire(phase, data)
        ser = series(phase, data)
    except ValueError as exc:
        raise BagError(f"{bag_dir}: {exc}") from None
    md = write_report(out_dir or pathlib.Path(bag_dir).resolve().parent, phase, scores, ser,
                      counts, gaps)
    return phase, scores, counts, md, gaps


def main(argv=None):
    p = argparse.ArgumentParser(prog="report", description=__doc__.split("\n\n")[0])
    p.add_argument("bag", help="bag directory (or its .mcap file)")
    p.add_argument("--phase", help="phase file (default: phase.yaml beside the bag)")
    p.add_argument("--out", help="folder for report.md and figures (default: beside the bag)")
    p.add_argument("--json", action="store_true", help="print the scores as JSON")
    args = p.parse_args(argv)
    phase, scores, counts, md, gaps = report(args.bag, args.phase, args.out)
    ok, why = verdict(scores)
    if args.json:
        print(json.dumps({"phase": phase.name, "passed": ok, "reasons": why, "topics": counts,
                          "sequence": {t: g["sequence"] for t, g in gaps.items()
                                       if "sequence" in g},
                          "steps": [s.as_dict() for s in scores]}, indent=1))
    else:
        print(format_table(scores, f"phase {phase.name}, from {args.bag}"))
        print(f"acceptance: {'PASS' if ok else 'FAIL: ' + '; '.join(why)}; report: {md}")
    return 0 if ok else 1


def entry():
    from adrc_attitude.cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
