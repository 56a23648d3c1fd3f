# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``timing``: the live timing of recorded runs, and the timing model ``simulate --timing``
draws from (the model itself: :mod:`adrc_attitude.sim.timing`)."""
import argparse
import json
import sys

import numpy as np

from adrc_attitude.core.errors import ParameterError
from adrc_attitude.recording.read import phase_for, read_bag
from adrc_attitude.sim.timing import (_lateness, _schedule_only, lateness_stats,
                                      model_from_wires, timeline_from_wire)


def main(argv=None):
    """``timing BAG [BAG ...] [--out FILE] [--json]``: the live timing of recorded runs (the
    lateness of the controller's and the plant's timers, transport times), and with
    ``--out`` an empirical timing model that ``simulate --timing FILE`` draws from."""
    p = argparse.ArgumentParser(prog="timing", description=main.__doc__.split("\n\n")[0])
    p.add_argument("bags", nargs="+", metavar="BAG", help="bag directories (bench runs)")
    p.add_argument("--phase", help="phase file (default: phase.yaml beside each bag)")
    p.add_argument("--out", metavar="FILE", help="write the pooled timing model (.json)")
    p.add_argument("--json", action="store_true", help="print the statistics as JSON")
    args = p.parse_args(argv)
    if args.out and not args.out.endswith(".json"):
        raise ParameterError("--out", "the timing model is a .json file", args.out)
    pairs, per_run = [], []
    for b in args.bags:
        phase = phase_for(b, args.phase)
        wire, _, _ = read_bag(b)
        pairs.append((phase, wire))
        tl = _schedule_only(timeline_from_wire(phase, wire))
        dt, sdt = phase.controller.core.dt_s, 1.0 / phase.plant.sensor_rate_hz
        per_run.append({"bag": b, "controller": lateness_stats(_lateness(tl.tick_s, dt), dt),
                        "plant": lateness_stats(_lateness(tl.plant_s, sdt), sdt),
                        "feedback_transport_p99_ms":
                            float(np.quantile(tl.feedback_transport_s, 0.99) * 1e3),
                        "command_transport_p99_ms":
                            float(np.quantile(tl.command_transport_s, 0.99) * 1e3)})
    model = model_from_wires(pairs, source=f"{len(pairs)} recorded runs")
    if args.out:
        model.to_json(args.out)
    if args.json:
        print(json.dumps({"runs": per_run, "model": model.summary()}, indent=1))
    else:
        for r in per_run:
            c, q = r["controller"], r["plant"]
            print(f"{r['bag']}: controller late {100 * c['late_share']:.2f} % of "
                  f"{c['ticks']} ticks (p99 {c['late_p99_ms']:.2f} ms, max "
                  f"{c['late_max_ms']:.1f} ms, {c['skipped_slots']} slots skipped); plant "
                  f"late {100 * q['late_share']:.2f} % (max {q['late_max_ms']:.1f} ms); "
                  f"transport p99 feedback {r['feedback_transport_p99_ms']:.2f} ms, command "
                  f"{r['command_transport_p99_ms']:.2f} ms")
        if args.out:
            print(f"wrote {args.out} ({model.source})", file=sys.stderr)
    return 0


def entry():
    from adrc_attitude.cli import run_main
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
