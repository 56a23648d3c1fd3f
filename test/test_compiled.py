# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""How the kernels are compiled (:mod:`adrc_attitude.base.compiled`): a cached kernel that calls a
kernel of another file is rebuilt when that file changes.

Reference: what a fresh process computes after the edit (the callee's new value), against
numba's own behaviour for a kernel that does not name the file (it keeps the old machine
code, the hazard ``depends`` exists for).
"""
import os
import subprocess
import sys
import textwrap

import pytest

from adrc_attitude.base.compiled import HAVE_NUMBA, source_stamp

from support import ROOT

pytestmark = [pytest.mark.tool,
              pytest.mark.skipif(not HAVE_NUMBA, reason="numba is what caches")]

CALLEE = """
from adrc_attitude.base.compiled import jit

@jit()
def g():
    return {value}
"""

CALLERS = """
import callee
from adrc_attitude.base.compiled import jit

@jit(depends=(callee.__file__,))
def follows():
    return callee.g()

@jit()
def stale():
    return callee.g()

print(follows(), stale())
"""


def run(folder, cache_dir=None):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(folder), str(ROOT)]))
    env.pop("NUMBA_CACHE_DIR", None)                 # the caches beside the two files,
    if cache_dir is not None:                        # or in the folder numba is told of
        env["NUMBA_CACHE_DIR"] = str(cache_dir)
    out = subprocess.run([sys.executable, str(folder / "callers.py")], env=env,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout.split()


@pytest.mark.parametrize("where", ["beside the source", "NUMBA_CACHE_DIR"])
def test_a_kernel_naming_its_callees_file_is_rebuilt_when_that_file_changes(tmp_path, where):
    src = tmp_path / "src"
    src.mkdir()
    cache = tmp_path / "cache" if where == "NUMBA_CACHE_DIR" else None
    (src / "callee.py").write_text(textwrap.dedent(CALLEE.format(value="1.0")))
    (src / "callers.py").write_text(textwrap.dedent(CALLERS))
    assert run(src, cache) == ["1.0", "1.0"]
    assert run(src, cache) == ["1.0", "1.0"]         # from the cache
    assert cache is None or any(cache.rglob("*.nbi"))
    (src / "callee.py").write_text(textwrap.dedent(CALLEE.format(value="2.0")))
    # numba checks the caller's own file only: the kernel that does not name the callee's
    # keeps the machine code built with the old callee
    assert run(src, cache) == ["2.0", "1.0"]


def test_the_stamp_follows_the_content_not_the_time(tmp_path):
    f = tmp_path / "k.py"
    f.write_text("a = 1\n")
    first = source_stamp([f])
    os.utime(f, (1.0, 1.0))
    assert source_stamp([f]) == first
    f.write_text("a = 2\n")
    assert source_stamp([f]) != first


def test_a_borrowed_view_is_the_array_it_borrows():
    """Reference: the owner itself, by numpy (each write through a borrowed row must land in
    it, and nothing else); the timed batch's bit-for-bit tests cover the kernels that use
    borrowed views."""
    import numpy as np
    from numba import njit
    from adrc_attitude.base.compiled import borrowed

    @njit
    def write_rows(a, n):
        for i in range(n):
            v = borrowed(a[i % a.shape[0]])
            v[1] += 1.0
        return borrowed(a).shape[0]

    a = np.zeros((3, 4))
    assert write_rows(a, 9) == 3
    np.testing.assert_array_equal(a[:, 1], [3.0, 3.0, 3.0])
    assert not a[:, [0, 2, 3]].any()
