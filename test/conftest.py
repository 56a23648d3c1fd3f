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
