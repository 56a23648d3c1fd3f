# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The project's Fast DDS profile and how a process picks it up (no ROS import: the tools
call it for the processes they start, the nodes before their first participant)."""
import os

DDS_PROFILE_ENV = "FASTRTPS_DEFAULT_PROFILES_FILE"
DDS_PROFILE = "config/dds/localhost_udp.xml"


def dds_profile():
    """The project's Fast DDS profile (user data over UDP on 127.0.0.1, no shared-memory
    port: ``config/dds/localhost_udp.xml`` says why): the installed copy, else the source
    tree's; None if neither is there."""
    candidates = []
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(os.path.join(get_package_share_directory("adrc_attitude"),
                                       DDS_PROFILE))
    except (ImportError, LookupError, ValueError, OSError):
        pass
    candidates.append(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(
        __file__))), DDS_PROFILE))
    return next((c for c in candidates if os.path.isfile(c)), None)


def use_dds_profile(env=None):
    """Point ``env`` (default: this process's environment, before its first participant)
    at :func:`dds_profile` unless the variable is already set (empty: Fast DDS defaults)."""
    env = os.environ if env is None else env
    if DDS_PROFILE_ENV not in env:
        path = dds_profile()
        if path:
            env[DDS_PROFILE_ENV] = path
    return env
