"""Shared fixtures. Every process a test starts keeps DDS on this host, on a domain id of
its own (see ``ros_env``)."""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
CONFIG = ROOT / "config"
PHASE_FILES = sorted(CONFIG.glob("phase*.yaml"))
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


@pytest.fixture
def phase_files():
    return PHASE_FILES


_domain = [0]


def next_domain_id():
    """A ROS_DOMAIN_ID of this test process's own: pytest-xdist workers or parallel runs of
    the suite do not hear each other (base from the pid, then one per call)."""
    _domain[0] += 1
    return 10 + (os.getpid() * 7 + _domain[0]) % 80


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
