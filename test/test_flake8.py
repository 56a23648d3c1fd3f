# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The linter every ament_python package carries (as ``ros2 pkg create`` writes it), on the
package's own sources: the repository root also holds .venv/, build/ and install/.

It runs in a process of its own: flake8 forks its workers, and a fork of this pytest
process, which has loaded rclpy, Fast DDS and numba for the node tests, can crash."""
import subprocess
import sys

import pytest

from support import ROOT

pytestmark = pytest.mark.tool

RUN = ("import sys; from ament_flake8.main import main_with_errors; "
       "rc, errors = main_with_errors(argv=sys.argv[1:]); "
       "print('\\n'.join(errors)); sys.exit(rc)")


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    paths = [str(ROOT / p) for p in ("adrc_attitude", "sim_plant", "test", "setup.py")]
    done = subprocess.run([sys.executable, "-c", RUN, *paths], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, (f"flake8 exited {done.returncode}:\n"
                                  f"{done.stdout[-6000:]}\n{done.stderr[-3000:]}")
