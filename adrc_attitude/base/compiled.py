# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""How the kernels (:mod:`sim_plant.kernel`, :mod:`adrc_attitude.core.kernel`) are compiled:
numba's ``njit`` with ``cache=True`` (the machine code is kept beside the source, so a
process after the first loads it), ``nogil``, and ``parallel`` where asked. Without numba
the same functions run as Python, slower and identical in what they compute.

A cached kernel's machine code holds the code of every kernel it calls and every table it
reads, but numba checks only the caller's own source file before loading it: after an
edit of a callee in another file the caller would run the old callee. A kernel that
calls into other files names them (``jit(depends=...)``), and its cache is valid only
while their contents are what they were when it was compiled.
"""
import functools
import hashlib
import os

try:                                              # pragma: no cover - which one is installed
    import numba
    from numba.core import caching as _caching
except ImportError:                               # pragma: no cover
    numba = None

HAVE_NUMBA = numba is not None
prange = numba.prange if numba is not None else range


_DEPENDS = {}          # a kernel's Python function -> the other source files it is built of


@functools.lru_cache(maxsize=None)
def _content(path, mtime, size):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def source_stamp(paths):
    """What a cache built from the files ``paths`` is valid for: their contents' hashes."""
    out = []
    for p in paths:
        st = os.stat(p)
        out.append((os.path.basename(p), _content(p, st.st_mtime_ns, st.st_size)))
    return tuple(out)


if numba is not None:
    def _dependent(base):
        class Locator(base):
            """numba's locator ``base`` for a kernel with ``depends``: the stamp covers them."""

            def get_source_stamp(self):
                return (super().get_source_stamp(), source_stamp(self._depends))

            @classmethod
            def from_function(cls, py_func, py_file):
                depends = _DEPENDS.get(py_func)
                if depends is None:
                    return None
                self = super().from_function(py_func, py_file)
                if self is not None:
                    self._depends = depends
                return self
        Locator.__name__ = "Dependent" + base.__name__
        return Locator

    _caching.CacheImpl._locator_classes[:0] = [
        _dependent(_caching.UserProvidedCacheLocator), _dependent(_caching.InTreeCacheLocator)]


def jit(parallel=False, inline=False, depends=()):
    """The decorator of a kernel function. ``inline``: numba inlines it into its callers;
    ``depends``: the other source files whose kernels or tables it uses."""
    def wrap(f):
        if numba is None:
            return f
        if depends:
            _DEPENDS[f] = tuple(os.path.abspath(p) for p in depends)
        return numba.njit(cache=True, nogil=True, parallel=parallel,
                          inline="always" if inline else "never")(f)
    return wrap


def inlined(kernel):
    """``kernel`` compiled again to be inlined where it is called (the same source, not a
    copy): its callers in another module then optimise across the call. Never compiled on
    its own, it has no cache of its own: the caller's ``depends`` covers its file."""
    return jit(inline=True)(getattr(kernel, "py_func", kernel))


if numba is not None:
    from numba.core.extending import intrinsic as _intrinsic

    @_intrinsic
    def borrowed(typingctx, a):
        """``a`` seen through a view that owns nothing (no reference count), for a kernel's
        inner loop over arrays a caller keeps alive. Every array a compiled function takes,
        slices or hands on counts its owner up and down, atomically, and an array that the
        parallel runs share has one count for both cores: in an event loop that costs more
        than the arithmetic (``benchmarks --only batch``). Only for the duration of a call
        that the owner outlives, and never returned from it."""
        if not isinstance(a, numba.types.Array):
            return None

        def codegen(context, builder, sig, args):
            src = context.make_array(sig.args[0])(context, builder, args[0])
            out = context.make_array(sig.return_type)(context, builder)
            context.populate_array(out, data=src.data, shape=src.shape, strides=src.strides,
                                   itemsize=src.itemsize, meminfo=None)
            return out._getvalue()
        return a(a), codegen
else:                                             # pragma: no cover
    def borrowed(a):
        """``a`` itself: Python counts no references in a kernel's loop."""
        return a


def set_threads(n: int) -> None:
    """Use ``n`` threads for the parallel kernels of this process (at most the machine's).
    Processes that share the cores each take their share: two processes spinning a thread
    per core each made ``tune --workers 2`` five times slower than one worker."""
    if numba is not None:
        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
