# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The project's Fast DDS profiles (config/dds/): every process the project starts picks
one up unless told otherwise. The default puts user data on UDP 127.0.0.1 and opens no
shared-memory port (a SIGKILLed reader's port blocked its writers for 1-3 s), with receive
buffers deep enough for a stalled recorder; the opt-in shared-memory one deepens Fast
DDS's port (a stalled recorder lost best-effort messages past 512 queued)."""
import ast
import os
import subprocess
import sys
import time

import pytest

from adrc_attitude.base.dds import (DDS_PROFILE, DDS_PROFILE_ENV, SHM_PROFILE, dds_profile,
                                    use_dds_profile)

pytestmark = pytest.mark.live


def test_a_process_gets_the_default_profile_unless_it_opts_in_or_chose_one():
    env = use_dds_profile({})
    assert env[DDS_PROFILE_ENV] == dds_profile() and env[DDS_PROFILE_ENV].endswith(DDS_PROFILE)
    env = use_dds_profile({"ADRC_DDS_SHM": "1"})
    assert env[DDS_PROFILE_ENV] == dds_profile(SHM_PROFILE)
    assert os.path.isfile(env[DDS_PROFILE_ENV]) and env[DDS_PROFILE_ENV].endswith(SHM_PROFILE)
    for chosen in ("/x.xml", ""):                   # "" keeps Fast DDS's own defaults
        assert use_dds_profile({DDS_PROFILE_ENV: chosen})[DDS_PROFILE_ENV] == chosen


def test_the_tools_start_processes_with_it(monkeypatch):
    from adrc_attitude.nodes.processes import ros_env
    monkeypatch.delenv(DDS_PROFILE_ENV, raising=False)
    monkeypatch.delenv("ADRC_DDS_SHM", raising=False)
    env = ros_env(33)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert env[DDS_PROFILE_ENV] == dds_profile()
    monkeypatch.setenv("ADRC_DDS_SHM", "1")
    assert ros_env(33)[DDS_PROFILE_ENV] == dds_profile(SHM_PROFILE)


def test_env_sh_exports_the_same_choice():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for opt, name in (("0", DDS_PROFILE), ("1", SHM_PROFILE)):
        env = {k: v for k, v in os.environ.items() if k != DDS_PROFILE_ENV}
        env["ADRC_DDS_SHM"] = opt
        r = subprocess.run(["bash", "-c", ". scripts/env.sh; echo \"$" + DDS_PROFILE_ENV + "\""],
                           cwd=root, env=env, capture_output=True, text=True, timeout=30)
        assert r.stdout.strip() == os.path.join(root, name), (opt, r.stdout, r.stderr)


# the shared-memory listening ports a participant has mapped, with their sizes: those of its
# domain's range (RTPS: port 7400 + 250 * domain + offset; Fast DDS maps one more, of its
# own, outside it). Mapped, not new in /dev/shm: a port file of the same number may be left
# from an earlier process.
PARTICIPANT = """
import os, re, sys, time, rclpy
from rclpy.node import Node
rclpy.init()
n = Node('shm_probe')
time.sleep(0.5)
low = 7400 + 250 * int(os.environ['ROS_DOMAIN_ID'])
with open('/proc/self/maps') as f:
    ports = set(int(p) for p in re.findall(r'/dev/shm/fastrtps_port(\\d+)$', f.read(), re.M))
print({p: os.path.getsize(f'/dev/shm/fastrtps_port{p}') for p in sorted(ports)
       if low <= p < low + 250})
n.destroy_node()
rclpy.shutdown()
"""


def participant_ports(profile):
    from support import next_domain_id
    from adrc_attitude.nodes.processes import ros_env
    env = ros_env(next_domain_id())
    env[DDS_PROFILE_ENV] = profile
    r = subprocess.run([sys.executable, "-c", PARTICIPANT], env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr[-2000:]
    return ast.literal_eval(r.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(not os.path.isdir("/dev/shm"), reason="no /dev/shm here")
def test_the_default_profile_opens_no_shared_memory_port_and_the_shm_one_deepens_it():
    defaults = participant_ports("")    # the control: Fast DDS's own (it logs that "" is no file)
    deep = participant_ports(dds_profile(SHM_PROFILE))
    assert defaults and deep, (defaults, deep)
    # the port file grows with its queue, 4,096 cells against the default 512 (deep_shm.xml):
    # here 124,080 bytes against 52,400, a header of about 42 KB and 20 bytes a cell
    assert min(deep.values()) > 2 * max(defaults.values()), (deep, defaults)
    assert participant_ports(dds_profile()) == {}


SOCKETS = """
import os, socket, time, rclpy
from rclpy.node import Node
rclpy.init()
n = Node('socket_probe')
time.sleep(0.5)
sizes = []
for fd in os.listdir('/proc/self/fd'):
    try:
        if not os.readlink(f'/proc/self/fd/{fd}').startswith('socket:'):
            continue
        s = socket.socket(fileno=os.dup(int(fd)))
        if s.type == socket.SOCK_DGRAM:
            sizes.append(s.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF))
        s.close()
    except OSError:
        pass
print(sorted(sizes))
n.destroy_node()
rclpy.shutdown()
"""


def test_the_default_profile_deepens_the_receive_sockets():
    """A stalled reader's best-effort data waits in its UDP receive socket: the profile asks
    for 8 MB, the kernel grants up to net.core.rmem_max and reports twice that (socket(7))."""
    from support import next_domain_id
    from adrc_attitude.nodes.processes import ros_env
    with open("/proc/sys/net/core/rmem_max") as f:
        rmem_max = int(f.read())
    env = ros_env(next_domain_id())
    for profile, expect in ((dds_profile(), 2 * min(8388608, rmem_max)), ("", None)):
        env[DDS_PROFILE_ENV] = profile
        r = subprocess.run([sys.executable, "-c", SOCKETS], env=env, capture_output=True,
                           text=True, timeout=60)
        assert r.returncode == 0, r.stderr[-2000:]
        sizes = ast.literal_eval(r.stdout.strip().splitlines()[-1])
        if expect is None:                  # Fast DDS's defaults: the kernel's default
            with open("/proc/sys/net/core/rmem_default") as f:
                assert max(sizes) <= 2 * max(int(f.read()), 212992), sizes
        else:
            assert max(sizes) == expect, (sizes, rmem_max)


KILLED = """
import os, signal, time, rclpy
from rclpy.node import Node
rclpy.init()
n = Node('killed_probe')
time.sleep(0.5)
os.kill(os.getpid(), signal.SIGKILL)
"""


@pytest.mark.skipif(not os.path.isdir("/dev/shm"), reason="no /dev/shm here")
def test_a_killed_participants_port_goes_before_the_next_graph_on_its_domain():
    """A SIGKILLed participant leaves its port file; Fast DDS would open it again, with the
    default 512-message queue it was made with, for the next participant of that number."""
    from support import next_domain_id
    from adrc_attitude.base.dds import domain_ports, remove_stale_shm
    from adrc_attitude.nodes.processes import ros_env
    domain = next_domain_id()
    env = ros_env(domain)
    env[DDS_PROFILE_ENV] = ""
    r = subprocess.run([sys.executable, "-c", KILLED], env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == -9, r.stderr[-2000:]
    left = [f"fastrtps_port{p}" for p in domain_ports(domain)
            if os.path.exists(f"/dev/shm/fastrtps_port{p}")]
    assert left                                     # what the kill left behind
    stale_size = max(os.path.getsize(f"/dev/shm/{f}") for f in left)   # 512 messages
    assert [n for n in remove_stale_shm(domain, min_age_s=0.0, segments=False)] == sorted(left)
    assert not any(os.path.exists(f"/dev/shm/{f}") for f in left)
    # a live participant's port is mapped, and stays
    env[DDS_PROFILE_ENV] = dds_profile(SHM_PROFILE)
    longer = PARTICIPANT.replace("time.sleep(0.5)", "time.sleep(3.0)")
    p = subprocess.Popen([sys.executable, "-c", longer], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and not any(
                os.path.exists(f"/dev/shm/fastrtps_port{q}") for q in domain_ports(domain)):
            time.sleep(0.1)
        time.sleep(0.5)
        assert not [n for n in remove_stale_shm(domain, min_age_s=0.0, segments=False)]
    finally:
        out, err = p.communicate(timeout=60)
    ports = ast.literal_eval(out.strip().splitlines()[-1])
    # ... and the next participant of that number made its port anew, with the deep queue
    assert ports and min(ports.values()) > 2 * stale_size, (ports, stale_size, err[-2000:])


def test_a_port_whose_lock_someone_holds_stays_though_no_process_here_maps_it(tmp_path):
    """The lock is what a participant in another container (sharing /dev/shm, invisible in
    this /proc) would hold: its port is kept. Released, the port is stale and goes."""
    import fcntl
    from adrc_attitude.base.dds import domain_ports, remove_stale_shm
    port = f"fastrtps_port{domain_ports(7)[11]}"
    for f in (port, port + "_el", f"sem.{port}_mutex"):
        (tmp_path / f).write_bytes(b"\0" * 64)
    fd = os.open(tmp_path / (port + "_el"), os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        assert remove_stale_shm(7, shm_dir=str(tmp_path), min_age_s=0.0) == []
        assert (tmp_path / port).exists()
    finally:
        os.close(fd)                                # the lock goes with the descriptor
    assert remove_stale_shm(7, shm_dir=str(tmp_path)) == []      # too young to judge
    assert remove_stale_shm(7, shm_dir=str(tmp_path), min_age_s=0.0) == [port]
    assert sorted(os.listdir(tmp_path)) == []


def test_a_dead_readers_port_goes_even_while_a_writer_maps_it(tmp_path):
    """The mirror's janitor (remove_dead_ports): a port whose reader held its ``_el`` lock
    and died goes once 1 s old, though a writer here may map it (every process that wrote
    to the reader does); a held one, a young one, one a writer made that no reader has
    opened (no ``_el``) and another domain's stay."""
    import fcntl
    from adrc_attitude.base.dds import domain_ports, remove_dead_ports
    dead, held, young, unread = (f"fastrtps_port{domain_ports(7)[k]}" for k in (11, 13, 15, 17))
    other = f"fastrtps_port{domain_ports(8)[11]}"
    for name in (dead, held, young, other):
        for f in (name, name + "_el", f"sem.{name}_mutex"):
            (tmp_path / f).write_bytes(b"\0" * 64)
    (tmp_path / unread).write_bytes(b"\0" * 64)
    past = time.time() - 5.0
    for name in (dead, held, unread, other):
        os.utime(tmp_path / name, (past, past))
    fd = os.open(tmp_path / (held + "_el"), os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        assert remove_dead_ports(7, shm_dir=str(tmp_path)) == [dead]
    finally:
        os.close(fd)
    left = set(os.listdir(tmp_path))
    assert not {dead, dead + "_el", f"sem.{dead}_mutex"} & left
    assert {held, young, young + "_el", unread, other, other + "_el"} <= left
    assert remove_dead_ports(7, shm_dir=str(tmp_path)) == [held]      # its lock is gone now


def test_stale_segments_go_and_held_or_young_ones_stay(tmp_path):
    """A SIGKILLed participant's segment (``fastrtps_<16 hex>``, 4 MB under the deep
    profile) goes once it is old enough and nobody holds its lock; a held one and a young
    one stay, and so does anything else in the folder."""
    import fcntl
    from adrc_attitude.base.dds import remove_stale_shm
    old, held, young = "fastrtps_0123456789abcdef", "fastrtps_fedcba9876543210", \
        "fastrtps_00000000000000aa"
    for name in (old, held, young):
        (tmp_path / name).write_bytes(b"\0" * 64)
        (tmp_path / (name + "_el")).write_bytes(b"")
    (tmp_path / "other_file").write_bytes(b"x")
    past = time.time() - 60.0
    for name in (old, held):
        for f in (name, name + "_el"):
            os.utime(tmp_path / f, (past, past))
    fd = os.open(tmp_path / (held + "_el"), os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        assert remove_stale_shm(7, shm_dir=str(tmp_path)) == [old]
    finally:
        os.close(fd)
    assert sorted(os.listdir(tmp_path)) == sorted(
        [held, held + "_el", young, young + "_el", "other_file"])
    assert remove_stale_shm(7, shm_dir=str(tmp_path), segments=False) == []
