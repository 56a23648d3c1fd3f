# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Starting the nodes as processes the way ``ros2 run`` does, with DDS on this host and
the project's Fast DDS profile, and stopping them; a process's CPU time. The tools and the
tests start every node and every recorded graph through these (:func:`start`,
:func:`start_graph`)."""
import os
import signal
import subprocess
import sys
import time

from adrc_attitude.base.topics import loop_domain_id, loop_remaps

EXECUTABLES = {"plant": "sim_plant.plant_node", "controller": "adrc_attitude.nodes.controller",
               "sequencer": "adrc_attitude.nodes.sequencer",
               "recorder": "adrc_attitude.nodes.recorder", "mirror": "adrc_attitude.nodes.mirror"}


def command_for(exe):
    """How ``ros2 run adrc_attitude <exe>`` would start it: ``<prefix>/lib/adrc_attitude/exe``
    found through the ament index; outside a colcon install, the module itself."""
    try:
        from ament_index_python.packages import get_package_prefix
        path = os.path.join(get_package_prefix("adrc_attitude"), "lib", "adrc_attitude", exe)
        if os.access(path, os.X_OK):
            return [path]
    except (ImportError, LookupError, ValueError, OSError):   # no colcon install in sight
        pass
    return [sys.executable, "-m", EXECUTABLES[exe]]


def ros_env(domain_id):
    """The environment of a process the project starts on ``domain_id``: DDS on this host,
    the project's Fast DDS profile (:func:`adrc_attitude.base.dds.use_dds_profile`); the domain's
    stale shared-memory ports (a killed participant's) are removed first."""
    env = dict(os.environ)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    from adrc_attitude.base.dds import remove_stale_shm, use_dds_profile
    remove_stale_shm(domain_id)
    return use_dds_profile(env)


def loop_env(env, isolated=True):
    """The environment of the graph's own processes when :func:`start_graph` starts them
    from ``env``: with ``isolated``, the same on the loop's domain
    (:func:`adrc_attitude.base.topics.loop_domain_id` of ``env``'s); without, ``env``
    itself."""
    if not isolated:
        return env
    return dict(env, ROS_DOMAIN_ID=str(loop_domain_id(env["ROS_DOMAIN_ID"])))


def cpu_seconds(pid):
    """User + system CPU time of a process [s], from /proc (Linux); None elsewhere."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def start(name, ros_args, env, stderr=subprocess.PIPE, **popen):
    """``ros2 run adrc_attitude NAME ROS_ARGS...`` as a process of ``env`` (from
    :func:`ros_env`); stdout discarded, stderr a text pipe unless told otherwise."""
    return subprocess.Popen(command_for(name) + list(ros_args), env=env,
                            stdout=subprocess.DEVNULL, stderr=stderr, text=True, **popen)


def start_graph(env, ros_args, bag_dir=None, plant_args=(), controller_args=(),
                recorder_wait_s=0.0, isolated=True):
    """The recorded graph: the recorder (into ``bag_dir``, where given) first, then the
    mirror, the plant and the controller, each with ``ros_args`` and its own extra
    arguments. ``isolated``: they run on the loop's domain (:func:`loop_env`, where the
    caller talks to them too), the plant and the controller exchange their messages on the
    loop's hidden topics, and the mirror republishes them on the public names on ``env``'s
    domain (adrc_attitude/base/topics.py); without it all use ``env`` and the public names,
    and no mirror runs. ``{name: Popen}``; if one fails to start, the ones already started
    are stopped."""
    procs = {}
    remaps = loop_remaps() if isolated else []
    public = env["ROS_DOMAIN_ID"]
    env = loop_env(env, isolated)
    if isolated:                    # a killed participant's ports on the loop's domain
        from adrc_attitude.base.dds import remove_stale_shm
        remove_stale_shm(int(env["ROS_DOMAIN_ID"]), segments=False)
    try:
        if bag_dir is not None:
            procs["recorder"] = start("recorder", ["--ros-args", "-p", f"output_dir:={bag_dir}"],
                                      env)
            time.sleep(recorder_wait_s)
        if isolated:
            procs["mirror"] = start("mirror", ["--ros-args", "-p",
                                               f"public_domain_id:={public}"], env)
        procs["plant"] = start("plant", [*ros_args, *plant_args, *remaps], env)
        procs["controller"] = start("controller", [*ros_args, *controller_args, *remaps], env)
    except BaseException:
        stop_graph(procs)
        raise
    return procs


def stop_graph(procs):
    """Stop the processes of :func:`start_graph`, the recorder last, so that it has
    everything the others sent."""
    for name in sorted(procs, key=lambda n: n == "recorder"):
        stop(procs[name])


def stop(proc, timeout=10.0):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode
