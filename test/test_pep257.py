# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The docstring linter every ament_python package carries (as ``ros2 pkg create`` writes
it), on the package's own sources, with the ament convention less six layout rules this
package's docstrings do not follow: a summary that may wrap onto a second line and need not
end the first line with a period (D205, D209, D213, D400, D415), nor be in the imperative
(D401). Every other rule of the convention holds."""
import pytest
from ament_pep257.main import main

from support import ROOT

pytestmark = pytest.mark.unit

LAYOUT = ["D205", "D209", "D213", "D400", "D401", "D415"]


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    paths = [str(ROOT / p) for p in ("adrc_attitude", "sim_plant", "test")]
    rc = main(argv=["--add-ignore", *LAYOUT, "--", *paths])
    assert rc == 0, "Found code style errors / warnings"
