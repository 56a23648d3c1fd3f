# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``rerun``: feed a recorded run's controller inputs through the controller core again.

    rerun BAG [--phase FILE] [--set NAME=VALUE ...] [--json]

Every ``controller/state`` row carries the setpoint and measurement the core was stepped
on, how many times (``steps``), which step took the measurement (``sample_step``; the
others predicted) and the reset ``epoch``. A fresh core built from the phase
file (plus ``--set`` overrides) resumes from the recorded state where the epoch changes
(a reset) and is stepped the same way.
The recorder joins a running controller, so the first recorded row's full internal state
(enhanced and literal controllers record all of it) is where the re-run resumes. With the
recorded parameters every later command must come out identical: a determinism check.
With new ones it is a what-if, and the differences are reported. Runtime parameter changes
made during the recording (``ros2 param set``) are not replayed.
"""
import argparse
import json
import math
import sys

from adrc_attitude.cli import parse_overrides, run_main
from adrc_attitude.core import STATE_FIELDS, make_axis_controller
from adrc_attitude.core.loop import hold_periods, step_axis
from adrc_attitude.recording.bag import BagError
from adrc_attitude.recording.read import phase_for, read_bag
from adrc_attitude.sim.simulation import with_controller


def recorded_state(bag):
    """``(axes, fields, rows)`` of controller/state, in the order it was received (read
    with the report's reader, so a bad or truncated bag is handled the same way)."""
    data, _, _ = read_bag(bag)
    if data.state_layout is None:
        raise BagError(f"{bag}: no /controller/state messages")
    axes, fields = data.state_layout
    for need in ("steps", "sample_step", "epoch", "setpoint_deg", "measured_deg", "u"):
        if need not in fields:
            raise BagError(f"{bag}: controller/state has no '{need}' column (an older recording)")
    return axes, fields, data.state


def rerun(bag, phase, overrides=None):
    """Per axis: ``dict(ticks, identical, max_abs_du)`` of the re-run against the record."""
    axes, fields, rows = recorded_state(bag)
    phase = with_controller(phase, **(overrides or {}))
    nf = len(fields)
    ix = {n: fields.index(n) for n in ("steps", "sample_step", "epoch", "setpoint_deg",
                                       "measured_deg", "u")}
    # the drive's report the sample step was given (a recording before it had none)
    ia = fields.index("applied_u") if "applied_u" in fields else None
    out = {}
    # a recording without the filtered estimate: the stage was fed z3 itself
    state_cols = [fields.index(n if n in fields or n != "z3f_deg_s2" else "z3_deg_s2")
                  for n in STATE_FIELDS]
    for j, a in enumerate(axes):
        c = make_axis_controller(phase.controller.core)
        # what the node's loop assumes the actuator held through a late tick (ControlLoop)
        hold_steps = hold_periods(phase.controller.actuator_hold_s, phase.controller.core.dt_s)
        # ... or the plan each tick sent, which the drive follows (command_plan_s)
        plan_steps = phase.controller.plan_steps
        plan = None
        epoch, same, worst, n = None, 0, 0.0, 0
        sent = 0.0                  # the command of the previous tick: what the plant held
        for k, row in enumerate(rows):
            r = row[j * nf:(j + 1) * nf]
            sp, y = r[ix["setpoint_deg"]], r[ix["measured_deg"]]
            if k == 0:
                # the recorder joins a running controller: resume from its recorded state
                if not c.restorable:
                    raise BagError(f"{bag}: the recording starts mid-run and a "
                                   f"'{phase.controller.core.controller_type}' controller "
                                   "cannot be resumed from its recorded state")
                c.restore(tuple(r[i] for i in state_cols))
                epoch = r[ix["epoch"]]
            elif r[ix["epoch"]] != epoch:
                # the controller was reset on this tick (how depends on why: a stale-feedback
                # restart keeps the disturbance estimate): resume from the recorded state
                epoch = r[ix["epoch"]]
                c.restore(tuple(r[i] for i in state_cols))
            else:
                applied = None if ia is None or math.isnan(r[ia]) else r[ia]
                u = step_axis(c, sp, y, int(r[ix["steps"]]), int(r[ix["sample_step"]]),
                              sent if plan is None else plan, hold_steps, applied)
                du = abs(u - r[ix["u"]])
                same += du == 0.0
                worst = max(worst, du)
                n += 1
            # what the plant held through the next tick: this one's command, or its plan
            sent = r[ix["u"]]
            plan = c.plan(sp, plan_steps) if plan_steps else None
        out[a] = {"ticks": n, "identical": same, "max_abs_du": worst}
    return out


def main(argv=None):
    p = argparse.ArgumentParser(prog="rerun", description=__doc__.split("\n\n")[0])
    p.add_argument("bag")
    p.add_argument("--phase", help="phase file (default: phase.yaml beside the bag)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a controller core parameter for a what-if (repeatable)")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    phase = phase_for(args.bag, args.phase)
    overrides = parse_overrides(args.set)
    res = rerun(args.bag, phase, overrides)
    all_same = all(r["identical"] == r["ticks"] for r in res.values())
    if args.json:
        print(json.dumps({"overrides": overrides, "identical": all_same, "axes": res}, indent=1))
    else:
        for a, r in res.items():
            print(f"{a}: {r['identical']} of {r['ticks']} ticks identical, max |du| "
                  f"{r['max_abs_du']:.3g}")
        print(("determinism check: " if not overrides else "what-if: ") +
              ("identical" if all_same else "differs"))
    return 0 if (all_same or overrides) else 1


def entry():
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
