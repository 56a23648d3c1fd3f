# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Counter-based Gaussian streams: draw ``k`` of stream ``key`` is a pure function of
``(key, k)``.

The plant kernel (:mod:`sim_plant.kernel`) computes draw ``k`` of a stream where it needs
it. Because a draw depends on nothing but its key and its index, a run of a batch sees the
numbers it would see alone, so it can be replayed alone in the scalar simulator from its
seed.

Draw ``k``: the splitmix64 finaliser of ``hash(key) + k`` (mod 2^64) gives 64 bits; the
high 32 make ``u1`` in (0, 1), the low 32 ``u2`` in [0, 1), then Box-Muller (cosine
branch); 32-bit uniforms cut the tail at 6.7 sigma, which a noise model does not miss.
:func:`normal` is the plain-Python statement of the formula: the reference the tests check
the kernel's compiled draw against, and the draw itself where numba is absent.
"""
import math


_M = (1 << 64) - 1
_GOLDEN = 0x9E3779B97F4A7C15
_C1 = 0xBF58476D1CE4E5B9
_C2 = 0x94D049BB133111EB
TWO32 = _TWO32 = 2.0 ** -32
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
