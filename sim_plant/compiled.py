# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""How the kernels (:mod:`sim_plant.kernel`, :mod:`adrc_attitude.core.kernel`) are compiled:
numba's ``njit`` with ``cache=True`` (the machine code is kept beside the source, so a
process after the first loads it), ``nogil``, and ``parallel`` where asked. Without numba
the same functions run as Python, slower and identical in what they compute."""
try:                                              # pragma: no cover - which one is installed
    import numba
except ImportError:                               # pragma: no cover
    numba = None

HAVE_NUMBA = numba is not None
prange = numba.prange if numba is not None else range


def jit(parallel=False):
    """The decorator of a kernel function."""
    def wrap(f):
        if numba is None:
            return f
        return numba.njit(cache=True, nogil=True, parallel=parallel)(f)
    return wrap


def set_threads(n: int) -> None:
    """Use ``n`` threads for the parallel kernels of this process (at most the machine's).
    Processes that share the cores each take their share: two processes spinning a thread
    per core each made ``tune --workers 2`` five times slower than one worker."""
    if numba is not None:
        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
