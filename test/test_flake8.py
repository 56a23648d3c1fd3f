# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The linter every ament_python package carries (as ``ros2 pkg create`` writes it), on the
package's own sources: the repository root also holds .venv/, build/ and install/."""
import os

import pytest
from ament_flake8.main import main_with_errors

from conftest import ROOT


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    paths = [str(ROOT / p) for p in ("adrc_attitude", "sim_plant", "test", "setup.py")]
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        rc, errors = main_with_errors(argv=paths)
    finally:
        os.chdir(cwd)
    assert rc == 0, f"Found {len(errors)} code style errors / warnings:\n" + "\n".join(errors)
