# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``bench``: one whole test phase over DDS, scored from what crossed the wire.

    bench config/phase3_docking_initial.yaml [--json] [--domain-id N]

Starts ``recorder``, ``mirror``, ``plant`` and ``controller`` as separate processes with
the phase file on the loop's domain (``loop_domain_id`` of ``--domain-id``; the mirror
copies the loop's topics to ``--domain-id``: adrc_attitude/base/topics.py), waits until
the controller reports that it is controlling, plays the schedule with the ``sequencer``
node in its own process (:func:`play_schedule`), stops the nodes with SIGINT (the recorder
last), then scores the run from the recording (``plant/truth``, ``controller/state``,
``attitude/setpoint``) with the report's code, exactly as the offline simulator scores its
log, and prints the loop's achieved rate and period jitter from the recorded
``/diagnostics`` and every process's CPU share. Nothing of the bench listens beside the
recorder. DDS stays on this host (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``), this
process's own participants included.
"""
import argparse
import contextlib
import dataclasses
import json
import os
import pathlib
import shutil
import sys
import time

from adrc_attitude.cli import add_gains_argument, run_main
from adrc_attitude.sim.phase import for_actuator, load_phase, write_layered
from adrc_attitude.sim.scoring import format_table, verdict
from adrc_attitude.nodes.processes import cpu_seconds, loop_env, ros_env, start_graph, stop_graph
from adrc_attitude.sim.wire import score_wire


@contextlib.contextmanager
def in_process_node(domain_id, make, args=()):
    """A node of this process on ``domain_id`` (a context of its own, ``args`` its ROS
    arguments), built by ``make(context)`` and added to a single-threaded executor:
    yields ``(node, executor)``; all three are gone afterwards."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    ctx = Context()
    rclpy.init(args=["bench"] + list(args), context=ctx, domain_id=domain_id)
    ex = node = None
    try:
        node = make(ctx)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        yield node, ex
    finally:
        if ex is not None:
            ex.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def spin_watching(ex, procs, done, timeout_s, during=""):
    """Spin ``ex`` until ``done()`` or ``timeout_s``; a process of ``procs`` that exits
    meanwhile raises with its stderr. Returns ``done()``."""
    t_end = time.monotonic() + timeout_s
    while not done() and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.05)
        for name, p in procs.items():
            if p.poll() is not None:
                raise RuntimeError(f"{name} exited with {p.returncode}{during}: "
                                   f"{p.stderr.read().strip()[-2000:]}")
    return done()


def wait_until_controlling(domain_id, procs, timeout_s):
    """Block until the controller reports on /diagnostics that it is controlling (feedback
    flows, commands go out). The only subscription of the bench: /diagnostics, a few
    messages a second; its node and context are gone by the time the run starts, so nothing of
    the bench listens beside the recorder."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.node import Node
    from rclpy.qos import QoSProfile
    ok = DiagnosticStatus.OK
    ok = ok[0] if isinstance(ok, (bytes, bytearray)) else ok
    seen = []

    def on_diag(m):
        for st in m.status:
            lvl = st.level[0] if isinstance(st.level, (bytes, bytearray)) else st.level
            if st.name.endswith(": controller") and lvl == ok:
                seen.append(True)
    with in_process_node(domain_id, lambda ctx: Node("bench", context=ctx)) as (node, ex):
        node.create_subscription(DiagnosticArray, "/diagnostics", on_diag,
                                 QoSProfile(depth=10))
        if not spin_watching(ex, procs, lambda: bool(seen), timeout_s):
            raise RuntimeError(f"the controller was not controlling within {timeout_s} s")


def play_schedule(ros_args, domain_id, procs, timeout_s):
    """Play the phase's schedule with the ``sequencer`` node in this process (on the loop's
    ``domain_id``, ``ros_args`` its parameters), spun until it is done: no second
    interpreter's imports and no second process's start-up in the schedule's first seconds.
    A node of ``procs`` that exits meanwhile ends the run with its error. Returns the CPU
    seconds this process spent meanwhile (the sequencer's cost)."""
    from adrc_attitude.nodes.sequencer import SequencerNode
    cpu0 = time.process_time()
    with in_process_node(domain_id, lambda ctx: SequencerNode(context=ctx),
                         ros_args) as (node, ex):
        if not spin_watching(ex, procs, lambda: node.done, timeout_s, " during the schedule"):
            raise RuntimeError(f"the schedule did not end within {timeout_s:.0f} s")
    return time.process_time() - cpu0


def run_bench(phase_file, domain_id, log=sys.stderr, ready_timeout_s=30.0, run_dir=None,
              actuator=None, gains=None):
    """Run the phase over DDS, recorded, and score it from the recording. Returns
    ``(phase, scores, loop, bag)``: ``loop`` holds the controller's last /diagnostics values
    and every process's CPU share over the schedule; ``bag`` is ``(WireData, counts,
    gaps)`` as the report reads it. ``run_dir`` keeps the bag and the phase file; without
    it they go to a temporary folder that is removed. ``actuator`` ("torque" or "relay")
    runs the phase on that actuator (plant and controller together) and, unless ``gains``
    names a gains file, with the actuator's own gains
    (:func:`adrc_attitude.sim.phase.for_actuator`). Every node gets one file, the phase with
    its gains laid over it, kept beside the bag as ``phase.yaml``."""
    import tempfile
    from adrc_attitude.recording.read import read_bag
    if gains is None and actuator:
        gains = for_actuator(phase_file, actuator)
        if gains is not None:
            print(f"bench: the {actuator} actuator's gains from {gains}", file=log, flush=True)
    phase = load_phase(phase_file, gains)  # refuse a bad file before starting anything
    env = ros_env(domain_id)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = env["ROS_AUTOMATIC_DISCOVERY_RANGE"]
    keep = run_dir is not None
    run_dir = pathlib.Path(run_dir if keep else tempfile.mkdtemp(prefix="bench-"))
    run_dir.mkdir(parents=True, exist_ok=True)
    # the run's file is named "phase.yaml": the run keeps the phase's own name
    name = phase.name
    phase_file = write_layered(phase_file, gains, run_dir / "phase.yaml", actuator)
    phase = dataclasses.replace(load_phase(phase_file), name=name)
    args = ["--ros-args", "--params-file", str(phase_file)]
    procs = {}
    try:
        # the plant reads the controller's command arrays in the controller's axis order
        procs = start_graph(env, args, bag_dir=run_dir / "bag", plant_args=[
            "-p", f"command_axes:=[{','.join(phase.controller.axes)}]"])
        loop_domain = int(loop_env(env)["ROS_DOMAIN_ID"])   # this process's nodes' too
        wait_until_controlling(loop_domain, procs, ready_timeout_s)
        print(f"bench: plant and controller up on domain {loop_domain}, their copies on "
              f"domain {domain_id}; running {phase.name} ({phase.schedule.duration_s} s)",
              file=log, flush=True)
        cpu0 = {n: cpu_seconds(p.pid) for n, p in procs.items()}
        wall0 = time.monotonic()
        seq_args = args + ["-p", "wait_for_nodes:=[controller, recorder_reader]"]
        seq_cpu = play_schedule(seq_args, loop_domain, procs,
                                phase.schedule.duration_s + ready_timeout_s)
        wall = time.monotonic() - wall0
        cpu = {}
        for n, c0 in cpu0.items():
            c1 = cpu_seconds(procs[n].pid)
            cpu[n] = None if c0 is None or c1 is None else round(100.0 * (c1 - c0) / wall, 1)
        cpu["sequencer"] = round(100.0 * seq_cpu / wall, 1)      # this process, meanwhile
        time.sleep(1.0)                         # the last diagnostics reach the recorder
    finally:
        stop_graph(procs)
    try:
        data, counts, gaps = read_bag(run_dir / "bag")
        scores = score_wire(phase, data)
    except ValueError as exc:
        raise RuntimeError(f"the recording of the run cannot be scored: {exc}") from None
    finally:
        if not keep:
            shutil.rmtree(run_dir, ignore_errors=True)
    loop = dict(data.diagnostics.get("adrc_attitude: controller", {}))
    loop.update({f"cpu_{n}_pct": v for n, v in cpu.items()})
    loop["cpu_total_pct"] = round(sum(v for v in cpu.values() if v is not None), 1)
    return phase, scores, loop, (data, counts, gaps)


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench", description=__doc__.split("\n\n")[0])
    p.add_argument("phase_file")
    p.add_argument("--json", action="store_true", help="print the scores as JSON")
    p.add_argument("--runs", default="runs", metavar="DIR",
                   help="record the run to DIR/<phase>-<time>/ (bag, phase.yaml, report.md, "
                        "figures); default: runs")
    p.add_argument("--no-record", action="store_true",
                   help="keep no files (the run is still recorded, to a temporary folder, "
                        "and scored from it)")
    p.add_argument("--actuator", choices=("torque", "relay"),
                   help="relay: the plant's on/off actuator and the controller's relay output "
                        "together (default: the file's)")
    add_gains_argument(p)
    p.add_argument("--domain-id", type=int, default=None,
                   help="ROS_DOMAIN_ID for this run (default: 40 + pid %% 50)")
    args = p.parse_args(argv)
    domain = args.domain_id if args.domain_id is not None else 40 + os.getpid() % 50
    if not 0 <= domain <= 101:
        p.error("--domain-id must be in 0..101")
    run_dir = None
    if not args.no_record:
        stem = pathlib.Path(args.phase_file).stem
        name = f"{stem}-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}"
        run_dir = pathlib.Path(args.runs) / name
    phase, scores, loop, (data, counts, gaps) = run_bench(args.phase_file, domain,
                                                          run_dir=run_dir,
                                                          actuator=args.actuator,
                                                          gains=args.gains)
    from adrc_attitude.sim.wire import series
    from adrc_attitude.tools.report import switching_rows, write_report
    ser = series(phase, data)
    switching = switching_rows(phase, ser)
    md = write_report(run_dir, phase, scores, ser, counts, gaps) if run_dir else None
    loop["recorded_messages"] = sum(counts.values())
    ok, why = verdict(scores)
    keys = ("rate_hz", "period_err_p50_us", "period_err_p99_us", "period_err_max_us", "overruns",
            "missed_cycles", "ticks") + tuple(k for k in loop if k.startswith("cpu_"))
    stats = {k: loop.get(k) for k in keys}
    if args.json:
        from adrc_attitude.sim.scoring import json_safe
        print(json.dumps(json_safe({
            "phase": phase.name, "controller": phase.controller.core.controller_type,
            "actuator": phase.plant.actuator_mode, "passed": ok, "reasons": why,
            "loop": stats, "run_dir": str(run_dir) if run_dir else None, "topics": counts,
            "sequence": {t: g["sequence"] for t, g in gaps.items() if "sequence" in g},
            "steps": [s.as_dict() for s in scores], "switching": switching}), indent=1))
    else:
        _print_console(phase, scores, stats, gaps, switching, ok, why)
        if run_dir is not None:
            print(f"recorded: {run_dir} ({loop['recorded_messages']} messages; report {md})")
    return 0 if ok else 1


def _print_console(phase, scores, stats, gaps, switching, ok, why):
    from adrc_attitude.sim.scoring import switching_table
    print(format_table(scores, f"phase {phase.name}, controller "
                               f"{phase.controller.core.controller_type} on the "
                               f"{phase.plant.actuator_mode} actuator, live graph over DDS, "
                               "scored from the recording"))
    if switching:
        print("relay switching once settled, against the floor (docs/CHATTER.md):")
        print("\n".join(switching_table(switching)))
    cpus = ", ".join(f"{k[4:-4]} {v} %" for k, v in stats.items()
                     if k.startswith("cpu_") and k != "cpu_total_pct")
    print(f"loop: target {phase.controller.core.rate_hz:.0f} Hz, achieved "
          f"{stats['rate_hz']} Hz; period error p50 {stats['period_err_p50_us']} us, p99 "
          f"{stats['period_err_p99_us']} us, max {stats['period_err_max_us']} us; "
          f"late ticks {stats['overruns']} of {stats['ticks']}, control periods caught up "
          f"{stats['missed_cycles']}")
    print(f"CPU of one core over the schedule: {cpus}; all {stats['cpu_total_pct']} %")
    lost = ", ".join(f"{t} {g['sequence']['lost']} of {g['sequence']['published']}"
                     for t, g in sorted(gaps.items()) if "sequence" in g)
    print(f"lost in the recording (sequence numbers): {lost}")
    print(f"acceptance: {'PASS' if ok else 'FAIL: ' + '; '.join(why)}")


def entry():
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
