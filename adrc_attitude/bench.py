"""``bench``: one whole test phase over DDS, scored from what crossed the wire.

    bench config/phase3_docking_initial.yaml [--json] [--domain-id N]

Starts ``plant`` and ``controller`` as separate processes with the phase file, waits until
commands flow, starts ``sequencer``, waits for the schedule to end, stops the nodes with
SIGINT, then scores the run from the received ``plant/truth`` (true angle, disturbance),
``controller/state`` and ``attitude/setpoint`` messages, exactly as the offline simulator
scores its log, and prints the loop's achieved rate and period jitter from the
controller's ``/diagnostics``. DDS stays on this host (``ROS_AUTOMATIC_DISCOVERY_RANGE=
LOCALHOST``) on a domain of its own.
"""
import argparse
import gc
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time


from .cli import run_main
from .phase import load_phase
from .scoring import format_table
from .wire import WireData, score_wire

EXECUTABLES = {"plant": "sim_plant.plant_node", "controller": "adrc_attitude.controller_node",
               "sequencer": "adrc_attitude.sequencer_node",
               "recorder": "adrc_attitude.recorder_node"}


def command_for(exe):
    """How ``ros2 run adrc_attitude <exe>`` would start it: ``<prefix>/lib/adrc_attitude/exe``
    found through the ament index; outside a colcon install, the module itself."""
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_prefix
        path = os.path.join(get_package_prefix("adrc_attitude"), "lib", "adrc_attitude", exe)
        if os.access(path, os.X_OK):
            return [path]
    except (ImportError, LookupError, ValueError, OSError):   # no colcon install in sight
        pass
    return [sys.executable, "-m", EXECUTABLES[exe]]


def ros_env(domain_id):
    env = dict(os.environ)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    return env


class Collector:
    """In-process listener: fills a :class:`WireData` with what the scores need."""

    def __init__(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.qos import QoSProfile
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64MultiArray
        self.data = WireData()
        self.diag = {}
        node.create_subscription(JointState, "plant/truth", self.data.add_truth,
                                 QoSProfile(depth=1000))
        node.create_subscription(Float64MultiArray, "controller/state", self.data.add_state,
                                 QoSProfile(depth=1000))
        node.create_subscription(JointState, "attitude/setpoint", self.data.add_setpoint,
                                 QoSProfile(depth=100))
        node.create_subscription(DiagnosticArray, "/diagnostics", self.on_diag, QoSProfile(depth=50))

    def on_diag(self, m):
        for st in m.status:
            self.diag[st.name] = {kv.key: kv.value for kv in st.values}


def cpu_seconds(pid):
    """User + system CPU time of a process [s], from /proc (Linux); None elsewhere."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def stop(proc, timeout=10.0):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode


def close_graph(procs, ex, node, ctx):
    """Stop the processes (the recorder last, so it has everything the others sent), then
    the in-process listener and its context."""
    import rclpy
    for name in sorted(procs, key=lambda n: n == "recorder"):
        stop(procs[name])
    ex.shutdown()
    node.destroy_node()
    rclpy.try_shutdown(context=ctx)


def run_bench(phase_file, domain_id, log=sys.stderr, ready_timeout_s=30.0, run_dir=None):
    """Run the phase over DDS; returns ``(phase, scores, loop_stats)``. With ``run_dir``,
    a recorder writes every topic to ``run_dir/bag`` and the phase file is kept beside it."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    phase = load_phase(phase_file)         # refuse a bad file before starting anything
    env = ros_env(domain_id)
    os.environ.update({k: env[k] for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "ROS_DOMAIN_ID")})
    args = ["--ros-args", "--params-file", str(phase_file)]
    procs = {}
    # The listener keeps ~10^5 small objects: a full cyclic-GC pass over them in the middle
    # of the run stalls this process, and its reliable publishers' peers with it. Freeze
    # what exists, pause the collector for the run (reference counting still frees).
    gc.collect()
    gc.freeze()
    gc_was_enabled = gc.isenabled()
    gc.disable()
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    node = Node("bench", context=ctx)
    # the bench only listens (~300 messages/s): the plain executor is enough, and unlike
    # the EventsExecutor it runs where stderr has no file descriptor (pytest's capture)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    col = Collector(node)
    try:
        waits = ["controller", "bench"]
        if run_dir is not None:
            run_dir = pathlib.Path(run_dir)
            run_dir.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(phase_file, run_dir / "phase.yaml")
            procs["recorder"] = subprocess.Popen(
                command_for("recorder") + ["--ros-args", "-p", f"output_dir:={run_dir / 'bag'}"],
                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            waits.append("recorder")
        for name in ("plant", "controller"):
            procs[name] = subprocess.Popen(command_for(name) + args, env=env,
                                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                           text=True)
        t_end = time.monotonic() + ready_timeout_s
        while not col.data.state and time.monotonic() < t_end:
            ex.spin_once(timeout_sec=0.05)
            for name, p in procs.items():
                if p.poll() is not None:
                    raise RuntimeError(f"{name} exited with {p.returncode}: "
                                       f"{p.stderr.read().strip()[-2000:]}")
        if not col.data.state:
            raise RuntimeError(f"no controller state within {ready_timeout_s} s")
        print(f"bench: plant and controller up on domain {domain_id}; running "
              f"{phase.name} ({phase.schedule.duration_s} s)", file=log, flush=True)
        cpu0 = {n: cpu_seconds(p.pid) for n, p in procs.items()}
        wall0 = time.monotonic()
        seq_args = args + ["-p", f"wait_for_nodes:=[{', '.join(waits)}]"]
        procs["sequencer"] = subprocess.Popen(command_for("sequencer") + seq_args, env=env,
                                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                              text=True)
        t_end = time.monotonic() + phase.schedule.duration_s + ready_timeout_s
        while procs["sequencer"].poll() is None and time.monotonic() < t_end:
            ex.spin_once(timeout_sec=0.01)
        if procs["sequencer"].poll() is None:
            raise RuntimeError("sequencer did not finish in time")
        if procs["sequencer"].returncode != 0:
            raise RuntimeError(f"sequencer failed: {procs['sequencer'].stderr.read()[-2000:]}")
        wall = time.monotonic() - wall0
        cpu = {}
        for n, c0 in cpu0.items():
            c1 = cpu_seconds(procs[n].pid)
            cpu[n] = None if c0 is None or c1 is None else round(100.0 * (c1 - c0) / wall, 1)
        t_drain = time.monotonic() + 1.0      # the last diagnostics and messages
        while time.monotonic() < t_drain:
            ex.spin_once(timeout_sec=0.01)
    finally:
        if gc_was_enabled:
            gc.enable()
        gc.unfreeze()
        close_graph(procs, ex, node, ctx)
    scores = score_wire(phase, col.data)
    loop = dict(col.diag.get("adrc_attitude: controller", {}))
    loop.update({f"cpu_{n}_pct": v for n, v in cpu.items()})
    return phase, scores, loop


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench", description=__doc__.split("\n\n")[0])
    p.add_argument("phase_file")
    p.add_argument("--json", action="store_true", help="print the scores as JSON")
    p.add_argument("--runs", default="runs", metavar="DIR",
                   help="record the run to DIR/<phase>-<time>/ (bag, phase.yaml, report.md, "
                        "figures); default: runs")
    p.add_argument("--no-record", action="store_true", help="do not record the run")
    p.add_argument("--domain-id", type=int, default=None,
                   help="ROS_DOMAIN_ID for this run (default: 40 + pid %% 50)")
    args = p.parse_args(argv)
    domain = args.domain_id if args.domain_id is not None else 40 + os.getpid() % 50
    if not 0 <= domain <= 101:
        p.error("--domain-id must be in 0..101")
    run_dir = None
    if not args.no_record:
        stem = pathlib.Path(args.phase_file).stem
        run_dir = pathlib.Path(args.runs) / f"{stem}-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}"
    phase, scores, loop = run_bench(args.phase_file, domain, run_dir=run_dir)
    if run_dir is not None:
        from .report import report
        _, rec_scores, counts, md = report(run_dir / "bag")
        loop["recorded_messages"] = sum(counts.values())
    ok = all(s.passed for s in scores)
    keys = ("rate_hz", "period_err_p50_us", "period_err_p99_us", "period_err_max_us", "overruns",
            "missed_cycles", "ticks", "cpu_plant_pct", "cpu_controller_pct")
    stats = {k: loop.get(k) for k in keys}
    if args.json:
        print(json.dumps({"phase": phase.name, "controller": phase.controller.core.controller_type,
                          "passed": ok, "loop": stats, "run_dir": str(run_dir) if run_dir else None,
                          "steps": [s.as_dict() for s in scores]}, indent=1))
    else:
        print(format_table(scores, f"phase {phase.name}, controller "
                                   f"{phase.controller.core.controller_type}, live graph over DDS"))
        print(f"loop: target {phase.controller.core.rate_hz:.0f} Hz, achieved "
              f"{stats['rate_hz']} Hz; period error p50 {stats['period_err_p50_us']} us, p99 "
              f"{stats['period_err_p99_us']} us, max {stats['period_err_max_us']} us; "
              f"late ticks {stats['overruns']} of {stats['ticks']}, control periods caught up "
              f"{stats['missed_cycles']}; CPU of one core: controller "
              f"{stats['cpu_controller_pct']} %, plant {stats['cpu_plant_pct']} %")
        print(f"acceptance: {'PASS' if ok else 'FAIL'}")
        if run_dir is not None:
            print(f"recorded: {run_dir} ({loop['recorded_messages']} messages; report {md})")
    return 0 if ok else 1


def entry():
    sys.exit(run_main(main))


if __name__ == "__main__":
    entry()
