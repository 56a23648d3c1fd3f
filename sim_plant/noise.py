# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Counter-based Gaussian streams: draw ``k`` of stream ``key`` is a pure function of
``(key, k)``.

The scalar plant draws one number at a time; the batch plant (:mod:`sim_plant.batch`)
draws draw ``k`` of thousands of streams at once as numpy arrays. Because a draw depends on
nothing but its key and its index, both see the same numbers, so a run of the batch can be
replayed alone in the scalar simulator from its seed.

Draw ``k``: the splitmix64 finaliser of ``hash(key) + k`` (mod 2^64) gives 64 bits; the
high 32 make ``u1`` in (0, 1), the low 32 ``u2`` in [0, 1), then Box-Muller (cosine
branch). 32-bit uniforms cut the tail at 6.7 sigma, and the cosine is taken in single
precision (float64 ``cos`` is the slowest operation of a batch substep without it); a noise
model misses neither. Both plants compute
draws with :func:`normal_array` (the scalar stream in blocks of ``BLOCK``), so they get
the same bits; :func:`normal` is the plain-Python statement of the same formula (cosine in
double precision), the reference the tests check the numpy path against (to 1e-6).
"""
import math

import numpy as np

_M = (1 << 64) - 1
_GOLDEN = 0x9E3779B97F4A7C15
_C1 = 0xBF58476D1CE4E5B9
_C2 = 0x94D049BB133111EB
_TWO32 = 2.0 ** -32
_TWO_PI = 2.0 * math.pi


def _mix(z: int) -> int:
    z = ((z ^ (z >> 30)) * _C1) & _M
    z = ((z ^ (z >> 27)) * _C2) & _M
    return z ^ (z >> 31)


def key_hash(key: int) -> int:
    """The stream's 64-bit base, from any integer key."""
    return _mix((int(key) * _GOLDEN) & _M)


def normal(base: int, k: int) -> float:
    """Draw ``k`` (>= 0) of the stream whose :func:`key_hash` is ``base``."""
    z = _mix((base + k) & _M)
    u1 = ((z >> 32) + 0.5) * _TWO32                  # in (0, 1): log is finite
    u2 = (z & 0xFFFFFFFF) * _TWO32
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(_TWO_PI * u2)


BLOCK = 256


class NormalStream:
    """Standard normal numbers: draws 0, 1, 2, ... of stream ``key``, in order (computed
    ``BLOCK`` at a time)."""

    __slots__ = ("base", "k", "buf", "i")

    def __init__(self, key: int):
        self.base = key_hash_array([key])
        self.k = 0
        self.buf = []
        self.i = 0

    def next(self) -> float:
        if self.i == len(self.buf):
            self.buf = normal_array(self.base, np.arange(self.k, self.k + BLOCK)).tolist()
            self.k += BLOCK
            self.i = 0
        x = self.buf[self.i]
        self.i += 1
        return x


# --- numpy, many streams at once ---------------------------------------------------------

def _mix_np(z):
    z = (z ^ (z >> np.uint64(30))) * np.uint64(_C1)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(_C2)
    return z ^ (z >> np.uint64(31))


def key_hash_array(keys) -> np.ndarray:
    """:func:`key_hash` of every key (uint64 array)."""
    with np.errstate(over="ignore"):
        return _mix_np(np.asarray(keys, dtype=np.uint64) * np.uint64(_GOLDEN))


def normal_array(bases: np.ndarray, k) -> np.ndarray:
    """Draw ``k`` of every stream in ``bases`` (from :func:`key_hash_array`); ``k`` is an
    int or an integer array broadcast against ``bases``."""
    with np.errstate(over="ignore"):
        z = _mix_np(bases + np.asarray(k, dtype=np.uint64))
        u1 = ((z >> np.uint64(32)).astype(np.float64) + 0.5) * _TWO32
        u2 = (z & np.uint64(0xFFFFFFFF)).astype(np.float64) * _TWO32
    return np.sqrt(-2.0 * np.log(u1)) * np.cos((_TWO_PI * u2).astype(np.float32)).astype(
        np.float64)
