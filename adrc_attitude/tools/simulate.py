# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``simulate``: run a test phase offline (controller core + plant core, no ROS), score it
as docs/SCENARIOS.md defines and print a table with pass/fail against the paper's acceptance.

    simulate config/phase1_attitude_setting.yaml
    simulate PHASE --controller ladrc --json
    simulate PHASE --plot runs/figs --set delta_deg=0.01 --seed 7
    simulate PHASE --timing runs/<run>/bag            (a recorded run's timing replayed)
    simulate PHASE --timing timing.json --timing-seed 3   (drawn from a timing model)
"""
import argparse
import json
import sys

from adrc_attitude.cli import add_gains_argument, parse_overrides, run_main
from adrc_attitude.core.config import CONTROLLER_TYPES
from adrc_attitude.sim.phase import for_actuator, load_phase
from adrc_attitude.sim.scoring import (format_table, json_safe, switching, switching_table,
                                       verdict)
from adrc_attitude.sim.simulation import run_phase, score_run, with_actuator, with_controller


def build_parser():
    p = argparse.ArgumentParser(prog="simulate", description=__doc__.split("\n\n")[0])
    p.add_argument("phase_file", help="a phase parameter file (config/*.yaml)")
    p.add_argument("--controller", choices=CONTROLLER_TYPES,
                   help="controller to run instead of the file's controller_type")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", default=[],
                   help="override a controller core parameter (repeatable)")
    p.add_argument("--seed", type=int, help="plant seed instead of the file's")
    p.add_argument("--actuator", choices=("torque", "relay"),
                   help="relay: the plant's on/off actuator and the controller's relay output "
                        "together (default: the file's, proportional torque when shipped)")
    add_gains_argument(p)
    p.add_argument("--json", action="store_true", help="print the scores as JSON")
    p.add_argument("--plot", metavar="DIR", help="write PNG figures into DIR")
    p.add_argument("--timing", metavar="BAG|JSON",
                   help="live timing instead of ideal periods: a bag directory replays that "
                        "run's timer ticks and transport times; a .json timing model "
                        "(the `timing` tool writes one) is drawn from")
    p.add_argument("--timing-seed", type=int, default=0, metavar="N",
                   help="seed of the draw from a timing model (default 0)")
    p.add_argument("--repeat", type=int, default=1, metavar="N",
                   help="with a timing model: N draws (seeds timing-seed ..), one line each "
                        "and the pass count; exit 1 unless all pass")
    p.add_argument("--plant-command-timeout", type=float, metavar="S",
                   help="[s] with --timing: the plant zeroes its torque after no command for "
                        "this long (default: the plant node's)")
    p.add_argument("--plant-catch-up", type=float, metavar="S",
                   help="[s] the plant pauses after a stall longer than this (default: the "
                        "plant node's)")
    return p


def load_timeline(path, phase, seed=0):
    """A :class:`Timeline` for ``phase`` from a bag directory (replayed) or a timing-model
    JSON file (drawn with ``seed``); a path that is neither is a ParameterError."""
    import pathlib
    from adrc_attitude.sim.timing import TimingModel, draw_timeline, timeline_from_wire
    p = pathlib.Path(path)
    if p.suffix == ".json" and p.is_file():
        model = TimingModel.from_json(p)
        return draw_timeline(model, phase.schedule.duration_s, phase.controller.core.dt_s,
                             1.0 / phase.plant.sensor_rate_hz, seed)
    if p.is_dir() or p.suffix == ".mcap":
        from adrc_attitude.recording.read import read_bag
        wire, _, _ = read_bag(p)
        return timeline_from_wire(phase, wire)
    from adrc_attitude.core.errors import ParameterError
    raise ParameterError("--timing", f"{path}: neither a bag directory nor a timing .json")


def repeat(phase, plant_cfg, args):
    """``--repeat N``: the phase under N draws of a timing model, a line per draw."""
    from adrc_attitude.sim.timing import STALL_S, stall_count
    passed = stalls = plant_stalls = 0
    out = []
    for seed in range(args.timing_seed, args.timing_seed + args.repeat):
        tl = load_timeline(args.timing, phase, seed)
        n_stall = stall_count(tl.tick_s, phase.controller.core.dt_s)
        n_plant = stall_count(tl.plant_s, 1.0 / phase.plant.sensor_rate_hz)
        stalls += n_stall
        plant_stalls += n_plant
        scores = score_run(phase, run_phase(phase, plant_cfg, tl, args.plant_catch_up,
                                            command_timeout_s=args.plant_command_timeout))
        ok, why = verdict(scores)
        passed += ok
        worst = max((s.overshoot_deg for s in scores), default=float("nan"))
        ss = max((s.steady_state_error_deg for s in scores), default=float("nan"))
        settle = max((s.settling_time_s for s in scores), default=float("nan"))
        out.append({"timing_seed": seed, "passed": ok, "reasons": why,
                    "controller_stalls": n_stall, "plant_stalls": n_plant,
                    "settle_max_s": settle,
                    "overshoot_max_deg": worst, "ss_error_max_deg": ss})
        if not args.json:
            print(f"timing seed {seed}: {'PASS' if ok else 'FAIL'} (stalls over "
                  f"{STALL_S * 1e3:g} ms: controller {n_stall}, plant {n_plant}; settling <= "
                  f"{settle:.3f} s, "
                  f"overshoot <= {worst:.4f} deg, steady-state error <= {ss:.4f} deg)")
    if args.json:
        print(json.dumps({"phase": phase.name, "timing": args.timing, "runs": out,
                          "passed": passed, "controller_stalls": stalls,
                          "plant_stalls": plant_stalls}, indent=1))
    else:
        print(f"{phase.name} under {args.timing}: {passed} of {args.repeat} draws pass; "
              f"stalls over {STALL_S * 1e3:g} ms in them: controller {stalls}, plant "
              f"{plant_stalls}")
    return 0 if passed == args.repeat else 1


def main(argv=None):
    args = build_parser().parse_args(argv)
    gains = args.gains if args.gains else for_actuator(args.phase_file, args.actuator)
    phase = load_phase(args.phase_file, gains)
    phase = with_controller(phase, args.controller, **parse_overrides(args.set))
    if args.actuator:
        phase = with_actuator(phase, args.actuator)
    plant_cfg = None
    if args.seed is not None:
        plant_cfg = phase.plant.from_mapping({"seed": args.seed}, base=phase.plant)
    from adrc_attitude.core.errors import ParameterError
    if args.plant_catch_up is not None and not args.plant_catch_up >= 0:
        raise ParameterError("--plant-catch-up", "must be >= 0", args.plant_catch_up)
    if args.plant_command_timeout is not None and not args.plant_command_timeout > 0:
        raise ParameterError("--plant-command-timeout", "must be > 0",
                             args.plant_command_timeout)
    if args.repeat != 1:
        if args.repeat < 1 or not (args.timing and args.timing.endswith(".json")):
            raise ParameterError("--repeat", "needs N >= 1 and a timing model (--timing "
                                 "FILE.json)", args.repeat)
        return repeat(phase, plant_cfg, args)
    timeline = load_timeline(args.timing, phase, args.timing_seed) if args.timing else None
    logs = run_phase(phase, plant_cfg, timeline, args.plant_catch_up,
                     command_timeout_s=args.plant_command_timeout)
    scores = score_run(phase, logs)
    ok, why = verdict(scores)
    ctype = phase.controller.core.controller_type
    sw = [r for a, lg in logs.items()
          for r in switching(phase, a, lg.t, lg.col("relay"), lg.dist_deg_s2,
                             phase.schedule.times_s)]
    if args.json:
        print(json.dumps({"phase": phase.name, "controller": ctype, "passed": ok,
                          "reasons": why, "steps": [s.as_dict() for s in scores],
                          "switching": json_safe(sw)},
                         indent=1))
    else:
        how = f"timing of {args.timing}" if args.timing else "ideal timing"
        print(format_table(scores, f"phase {phase.name}, controller {ctype}, offline simulator, "
                                   f"{how}"))
        print(f"acceptance (settle < {phase.scoring.settle_limit_s} s, overshoot <= "
              f"{phase.scoring.overshoot_limit_deg} deg, |ss error| <= "
              f"{phase.scoring.tolerance_deg} deg): {'PASS' if ok else 'FAIL: ' + '; '.join(why)}")
        if any(r["pulses"] for r in sw):
            print("relay switching once settled (the floor: docs/CHATTER.md, on the "
                  "tolerance band):")
            print("\n".join(switching_table(sw)))
    if args.plot:
        from adrc_attitude.sim.plots import plot_axis
        for a, lg in logs.items():
            path = plot_axis(f"{args.plot}/{phase.name}_{ctype}_{a}.png", a, lg.t,
                             lg.setpoint_deg, lg.angle_deg, lg.dist_deg_s2,
                             lg.col("z3_deg_s2"), lg.col("u"),
                             title=f"{phase.name} / {ctype} / {a}")
            print(f"wrote {path}", file=sys.stderr)
    return 0 if ok else 1


def entry():
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
