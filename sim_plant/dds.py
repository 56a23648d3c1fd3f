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


OPT_IN_ENV = "ADRC_DDS_UDP"


def use_dds_profile(env=None):
    """With ``ADRC_DDS_UDP=1`` in ``env`` (default: this process's environment, before its
    first participant), point Fast DDS at :func:`dds_profile` unless a profile is already
    set. Off by default: on the 2-core machine the UDP transport cost timing margin (the
    docking phase's offline draws and fresh-clone CI runs failed more often with it;
    docs/ros_contract.md, "Transport")."""
    env = os.environ if env is None else env
    if env.get(OPT_IN_ENV) == "1" and DDS_PROFILE_ENV not in env:
        path = dds_profile()
        if path:
            env[DDS_PROFILE_ENV] = path
    return env
