# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Counter-based Gaussian streams: draw ``k`` of stream ``key`` is a pure function of
``(key, k)``.

The plant kernel (:mod:`sim_plant.kernel`) computes draw ``k`` of a stream where it needs
it, so a run of a batch sees the numbers it would see alone and can be replayed alone from
its seed. Draw ``k``: the splitmix64 finaliser of ``hash(key) + k`` gives 64 bits, from
which Marsaglia and Tsang's ziggurat (256 layers) makes one standard normal: the low 8 bits
choose the layer, bit 8 the sign, the top 53 the abscissa. The rare wedge or tail draws
take further words from the same finaliser, so a draw stays a pure function of ``(key,
k)``; Box-Muller cost the plant's substep most of its time. :func:`normal` is the
plain-Python statement of the method: the reference the tests check the compiled draw
against, and the draw itself where numba is absent."""
import math


_M = (1 << 64) - 1
_GOLDEN = 0x9E3779B97F4A7C15
_C1 = 0xBF58476D1CE4E5B9
_C2 = 0x94D049BB133111EB


def _mix(z: int) -> int:
    z = ((z ^ (z >> 30)) * _C1) & _M
    z = ((z ^ (z >> 27)) * _C2) & _M
    return z ^ (z >> 31)


def key_hash(key: int) -> int:
    """The stream's 64-bit base, from any integer key."""
    return _mix((int(key) * _GOLDEN) & _M)


def _layers():
    """The ziggurat's abscissae ``X[0..256]`` (``X[0] = V / f(R)`` the base strip's width,
    ``X[1] = R``, ``X[256] = 0``) and ``F = f(X)``, ``f(x) = exp(-x^2/2)``: layer ``i`` is the
    box ``[0, X[i]] x [F[i], F[i+1]]`` (the base, layer 0, the box below ``f(R)`` and the
    tail)."""
    def f(x):
        return math.exp(-0.5 * x * x)
    xs = [V / f(R), R]
    for _ in range(2, N_LAYERS):
        xs.append(math.sqrt(-2.0 * math.log(V / xs[-1] + f(xs[-1]))))
    xs.append(0.0)
    return tuple(xs), tuple(f(x) for x in xs)


N_LAYERS = 256
R = 3.6541528853610088           # where the tail starts, for 256 layers
V = 0.00492867323399             # each layer's area
ZIG_X, ZIG_F = _layers()
TWO53 = 2.0 ** -53


def normal(base: int, k: int) -> float:
    """Draw ``k`` (>= 0) of the stream whose :func:`key_hash` is ``base``."""
    z = _mix((base + k) & _M)
    while True:
        i = z & 0xFF
        neg = (z >> 8) & 1
        x = (z >> 11) * TWO53 * ZIG_X[i]
        if x < ZIG_X[i + 1]:                          # inside the box under the curve
            return -x if neg else x
        if i == 0:                                    # the tail beyond R
            while True:
                z = _mix((z + _GOLDEN) & _M)
                a = -math.log(((z >> 11) + 0.5) * TWO53) / R
                z = _mix((z + _GOLDEN) & _M)
                b = -math.log(((z >> 11) + 0.5) * TWO53)
                if b + b > a * a:
                    return -(R + a) if neg else R + a
        z = _mix((z + _GOLDEN) & _M)                  # the wedge: under the curve?
        y = ZIG_F[i + 1] + (z >> 11) * TWO53 * (ZIG_F[i] - ZIG_F[i + 1])
        if y < math.exp(-0.5 * x * x):
            return -x if neg else x
        z = _mix((z + _GOLDEN) & _M)                  # no: a new draw
