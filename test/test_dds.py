# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The project's Fast DDS profile (config/dds/localhost_udp.xml): every process the
project starts picks it up unless told otherwise, and with it a participant opens no
shared-memory port (a SIGKILLed reader's port blocked its writers for 1 s)."""
import ast
import os
import subprocess
import sys

import pytest

from sim_plant.dds import DDS_PROFILE_ENV, dds_profile, use_dds_profile


def test_a_process_gets_the_profile_when_it_opts_in_and_chose_none():
    assert DDS_PROFILE_ENV not in use_dds_profile({})                          # off by default
    env = use_dds_profile({"ADRC_DDS_UDP": "1"})
    assert env[DDS_PROFILE_ENV] == dds_profile() and os.path.isfile(env[DDS_PROFILE_ENV])
    chosen = {"ADRC_DDS_UDP": "1", DDS_PROFILE_ENV: "/x.xml"}
    assert use_dds_profile(chosen)[DDS_PROFILE_ENV] == "/x.xml"


def test_the_tools_start_processes_with_it_when_asked(monkeypatch):
    from adrc_attitude.nodes.processes import ros_env
    monkeypatch.delenv(DDS_PROFILE_ENV, raising=False)
    monkeypatch.setenv("ADRC_DDS_UDP", "1")
    env = ros_env(33)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert env[DDS_PROFILE_ENV] == dds_profile()


PARTICIPANT = """
import os, time, rclpy
from rclpy.node import Node
before = set(os.listdir('/dev/shm'))
rclpy.init()
n = Node('shm_probe')
time.sleep(0.5)
print(sorted(f for f in set(os.listdir('/dev/shm')) - before if 'port' in f))
n.destroy_node()
rclpy.shutdown()
"""


@pytest.mark.skipif(not os.path.isdir("/dev/shm"), reason="no /dev/shm here")
@pytest.mark.parametrize("profile", ["project", "fast-dds defaults"])
def test_with_the_profile_a_participant_opens_no_shared_memory_port(profile):
    from conftest import next_domain_id
    from adrc_attitude.nodes.processes import ros_env
    env = ros_env(next_domain_id())
    env[DDS_PROFILE_ENV] = dds_profile() if profile == "project" else ""
    r = subprocess.run([sys.executable, "-c", PARTICIPANT], env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr[-2000:]
    ports = ast.literal_eval(r.stdout.strip().splitlines()[-1])
    if profile == "project":
        assert ports == [], ports
    else:                       # the control: without it the same participant opens ports
        assert ports, r.stdout
