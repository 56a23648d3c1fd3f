# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The project's Fast DDS profiles and how a process picks one up (no ROS import: the tools
call it for the processes they start, the nodes before their first participant)."""
import os
import re
import time

DDS_PROFILE_ENV = "FASTRTPS_DEFAULT_PROFILES_FILE"
# the default: user data over UDP on 127.0.0.1 with deep socket buffers, no shared-memory
# port, so no reader that dies can stall a writer (config/dds/loopback_udp.xml says why)
DDS_PROFILE = "config/dds/loopback_udp.xml"
# opt-in (ADRC_DDS_SHM=1): Fast DDS's shared memory with a deep port (config/dds/deep_shm.xml)
SHM_PROFILE = "config/dds/deep_shm.xml"
PROFILES = (DDS_PROFILE, SHM_PROFILE)
OPT_IN_ENV = "ADRC_DDS_SHM"


def dds_profile(name=DDS_PROFILE):
    """The installed copy of one of :data:`PROFILES`, else the source tree's; None if
    neither is there."""
    candidates = []
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(os.path.join(get_package_share_directory("adrc_attitude"), name))
    except (ImportError, LookupError, ValueError, OSError):
        pass
    here = os.path.dirname(os.path.abspath(__file__))          # <tree>/adrc_attitude/base
    candidates.append(os.path.join(os.path.dirname(os.path.dirname(here)), name))
    return next((c for c in candidates if os.path.isfile(c)), None)


def use_dds_profile(env=None):
    """Point Fast DDS at the project's profile in ``env`` (default: this process's
    environment, before its first participant) unless one is already set there (an empty
    value keeps Fast DDS's defaults): :data:`DDS_PROFILE`, or :data:`SHM_PROFILE` with
    ``ADRC_DDS_SHM=1``."""
    env = os.environ if env is None else env
    if DDS_PROFILE_ENV not in env:
        path = dds_profile(SHM_PROFILE if env.get(OPT_IN_ENV) == "1" else DDS_PROFILE)
        if path:
            env[DDS_PROFILE_ENV] = path
    return env


SHM_DIR = "/dev/shm"


def domain_ports(domain_id):
    """The RTPS port numbers of a domain (7400 + 250 * domain + offsets below 250), which
    Fast DDS's shared-memory transport names its listening ports after."""
    low = 7400 + 250 * int(domain_id)
    return range(low, low + 250)


def _lock_held(path):
    """Whether some process holds the exclusive lock of ``path`` (the ``_el`` file of a port
    or a segment): Fast DDS's owner keeps an ``flock`` on it for as long as it lives, and
    the kernel drops it when the process dies, whatever namespace the process runs in.
    Absent: no."""
    import fcntl
    try:
        fd = os.open(path, os.O_RDONLY)
    except FileNotFoundError:
        return False
    except OSError:
        return True                     # cannot tell: keep it
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return True
    else:
        fcntl.flock(fd, fcntl.LOCK_UN)
        return False
    finally:
        os.close(fd)


SEGMENT = re.compile(r"fastrtps_[0-9a-f]{16}")
MIN_AGE_S = 10.0        # younger files may belong to a participant still opening them


def _mapped_here():
    """Names of the files in /dev/shm that some process of this /proc has mapped."""
    mapped = set()
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/maps") as f:
                mapped.update(ln.rsplit("/", 1)[-1].strip() for ln in f if "/fastrtps_" in ln)
        except OSError:                 # gone meanwhile, or not ours to read
            continue
    return mapped


def remove_dead_ports(domain_id, shm_dir=SHM_DIR, min_age_s=1.0):
    """Remove the listening ports of ``domain_id`` whose reader died: its ``_el`` lock file
    is there and no one holds the lock, and the port is at least ``min_age_s`` old.

    Whoever writes next to a dead reader's port number (the next participant of that number
    on Fast DDS's default profile) checks the old port's health first, for up to 1 s, twice,
    and holds every send of its participant meanwhile. Removed, the port is made anew. Other
    processes' mappings of it stay valid; a port with no ``_el`` file (made by a writer that
    no reader has opened yet) is kept. Returns the names removed."""
    if not os.path.isdir(shm_dir):
        return []
    now = time.time()
    removed = []
    for name in sorted({f"fastrtps_port{p}" for p in domain_ports(domain_id)}.intersection(
            os.listdir(shm_dir))):
        path = os.path.join(shm_dir, name)
        try:
            if now - os.stat(path).st_mtime < min_age_s or not os.path.exists(path + "_el"):
                continue
        except OSError:
            continue
        if not _lock_held(path + "_el"):
            _remove_port(shm_dir, name)
            removed.append(name)
    return removed


def _remove_port(shm_dir, name):
    for f in (name, name + "_el", f"sem.{name}_mutex"):
        try:
            os.remove(os.path.join(shm_dir, f))
        except OSError:
            pass


def remove_stale_shm(domain_id, shm_dir=SHM_DIR, min_age_s=MIN_AGE_S, segments=True):
    """Remove what SIGKILLed Fast DDS participants left in ``shm_dir``: the listening ports
    of ``domain_id`` and the segments (``fastrtps_<16 hex>``, 4 MB each under
    config/dds/deep_shm.xml) of any domain, as Fast DDS's own ``fastdds shm clean`` does.
    A stale port matters beyond its memory: Fast DDS opens it again for the next
    participant of that number with the queue it was made with, so a port of the default
    512 messages would undo the deep profile. A file is in use while a process here maps
    it, or while anyone (another container sharing /dev/shm included) holds the lock
    Fast DDS keeps on its ``_el`` file; files younger than ``min_age_s`` are left alone.
    ``segments`` false: the domain's ports only. Returns the names removed."""
    if not os.path.isdir(shm_dir):
        return []
    ports = {f"fastrtps_port{p}" for p in domain_ports(domain_id)}
    names = os.listdir(shm_dir)
    present = ports.intersection(names)
    if segments:
        present |= {n for n in names if SEGMENT.fullmatch(n)}
    if not present:
        return []
    mapped = _mapped_here()
    now = time.time()
    removed = []
    for name in sorted(present - mapped):
        path = os.path.join(shm_dir, name)
        try:
            if now - os.stat(path).st_mtime < min_age_s:
                continue
        except OSError:
            continue
        if _lock_held(path + "_el"):
            continue
        _remove_port(shm_dir, name)
        removed.append(name)
    return removed
