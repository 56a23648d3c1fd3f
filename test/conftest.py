# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Shared fixtures. Every process a test starts keeps DDS on this host, on a domain id of
its own (see ``ros_env``)."""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
CONFIG = ROOT / "config"
PHASE_FILES = sorted(CONFIG.glob("phase*.yaml"))
TUNED_ENHANCED = sorted((CONFIG / "tuned" / "enhanced").glob("phase*.yaml"))
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
# this process is a DDS participant too (probes, injectors): it takes the project's Fast DDS
# profile (config/dds/), as the processes it starts do
from adrc_attitude.base.dds import use_dds_profile  # noqa: E402
use_dds_profile()


@pytest.fixture
def phase_files():
    return PHASE_FILES


_domain = [0]


def next_domain_id():
    """A ROS_DOMAIN_ID of this test process's own: pytest-xdist workers or parallel runs of
    the suite do not hear each other (base from the pid, then one per call). The
    shared-memory ports a killed participant left on it go first (as ``ros_env`` does)."""
    from adrc_attitude.base.dds import remove_stale_shm
    _domain[0] += 1
    domain = 10 + (os.getpid() * 7 + _domain[0]) % 80
    remove_stale_shm(domain)
    return domain


@pytest.fixture
def ros_context():
    """A private rclpy context on a domain of its own; yields a function that makes one
    with given command-line args (e.g. --params-file)."""
    import rclpy
    from rclpy.context import Context
    made = []

    def make(args=None):
        ctx = Context()
        rclpy.init(args=args, context=ctx, domain_id=next_domain_id())
        made.append(ctx)
        return ctx
    yield make
    for ctx in made:
        rclpy.try_shutdown(context=ctx)


def params_args(path):
    return ["--ros-args", "--params-file", str(path)]


# Tiers: `unit` (pure cores and tools), `node` (nodes in-process on a private context),
# `live` (processes over DDS on this host). CI runs them all; `pytest -m unit` is the fast
# loop. The tier follows the module (and one benchmark smoke test that starts processes).
NODE_MODULES = {"test_controller_node", "test_fuzz", "test_plant_node"}
LIVE_MODULES = {"test_graph", "test_faults", "test_recorder", "test_replay", "test_lifecycle",
                "test_relay_live"}
LIVE_TESTS = {"test_loop_benchmark_reports_every_figure",
              "test_with_the_profile_a_participant_opens_no_shared_memory_port"}


def pytest_configure(config):
    for name, what in (("unit", "pure cores and tools, no ROS graph"),
                       ("node", "a node in-process on a private rclpy context"),
                       ("live", "processes over DDS on this host"),
                       ("linter", "the ament linters"), ("flake8", "ament_flake8"),
                       ("pep257", "ament_pep257")):
        config.addinivalue_line("markers", f"{name}: {what}")


def pytest_collection_modifyitems(config, items):
    for item in items:
        mod = item.module.__name__.rsplit(".", 1)[-1]
        if mod in LIVE_MODULES or item.originalname in LIVE_TESTS:
            item.add_marker(pytest.mark.live)
        elif mod in NODE_MODULES:
            item.add_marker(pytest.mark.node)
        else:
            item.add_marker(pytest.mark.unit)
