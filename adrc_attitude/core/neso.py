# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Nonlinear extended state observer and ``fal`` (docs/MATH.md section 4, paper section 4.2-4.3).

With ``e1 = z1 - y`` and the paper's negative gains ``beta01, beta02, beta03 < 0``::

    z1_dot = z2 + beta01 * fal(e1, alpha1, delta)        (paper: alpha1 = 1, i.e. e1)
    z2_dot = z3 + beta02 * fal(e1, alpha2, delta) + a_c * u
    z3_dot =      beta03 * fal(e1, alpha3, delta)

``u`` must be the command actually applied (after saturation), so ``z3`` does not absorb
the saturation error. Integrated with forward Euler at the controller's step. ``fal`` is
not scale-invariant: the gains only mean what they meant in the units they were tuned in
(the paper's: degrees).
"""
import cmath
import math

from .errors import require
from .kernel import fal, neso

__all__ = ["fal", "NESO", "linear_error_poly", "hurwitz", "euler_stable"]


def linear_error_poly(beta01, beta02, beta03, delta, alpha1=1.0, alpha2=0.5, alpha3=0.25):
    """Coefficients ``(c2, c1, c0)`` of ``s^3 + c2 s^2 + c1 s + c0``, the observer's error
    dynamics with every ``fal`` in its linear zone (slope ``k_i = delta**(alpha_i - 1)``)."""
    k1, k2, k3 = (delta ** (a - 1.0) for a in (alpha1, alpha2, alpha3))
    return (-beta01 * k1, -beta02 * k2, -beta03 * k3)


def hurwitz(c2: float, c1: float, c0: float) -> bool:
    """Routh-Hurwitz for a monic cubic: all coefficients positive and ``c2*c1 > c0``."""
    return c2 > 0.0 and c1 > 0.0 and c0 > 0.0 and c2 * c1 > c0


def euler_stable(c2: float, c1: float, c0: float, dt_s: float) -> bool:
    """True when forward Euler at ``dt_s`` keeps the linearised error dynamics stable:
    every continuous root ``s`` maps to ``1 + s*dt`` inside the unit circle."""
    # Roots of the cubic by numpy-free companion iteration would be overkill: use the
    # closed form through cmath (Cardano), exact enough for a stability verdict.
    roots = _cubic_roots(1.0, c2, c1, c0)
    return all(abs(1.0 + s * dt_s) < 1.0 for s in roots)


def _cubic_roots(a, b, c, d):
    b, c, d = b / a, c / a, d / a
    p = c - b * b / 3.0
    q = 2.0 * b ** 3 / 27.0 - b * c / 3.0 + d
    disc = cmath.sqrt((q / 2.0) ** 2 + (p / 3.0) ** 3)
    u = (-q / 2.0 + disc) ** (1.0 / 3.0)
    if abs(u) < 1e-300:
        u = (-q / 2.0 - disc) ** (1.0 / 3.0)
    w = complex(-0.5, math.sqrt(3.0) / 2.0)
    out = []
    for k in range(3):
        uk = u * w ** k
        vk = -p / (3.0 * uk) if abs(uk) > 1e-300 else 0.0
        out.append(uk + vk - b / 3.0)
    return out


class NESO:
    """Third-order nonlinear ESO for ``theta_dd = a_c * u + a_d``.

    ``step(y, u_applied)`` advances one step of ``dt_s`` and returns ``(z1, z2, z3)``:
    angle [deg], rate [deg/s], total disturbance [deg/s^2]. ``reset(y)`` puts the
    estimate on the measurement with zero rate and disturbance (bumpless start).
    """

    __slots__ = ("b01", "b02", "b03", "delta", "a1", "a2", "a3", "a_c", "dt_s",
                 "z1", "z2", "z3")

    def __init__(self, beta01, beta02, beta03, delta, a_c, dt_s,
                 alpha1=1.0, alpha2=0.5, alpha3=0.25):
        require(beta01 < 0.0, "beta01", "must be < 0 (the paper's sign convention)", beta01)
        require(beta02 < 0.0, "beta02", "must be < 0 (the paper's sign convention)", beta02)
        require(beta03 < 0.0, "beta03", "must be < 0 (the paper's sign convention)", beta03)
        require(delta > 0.0, "delta_deg", "must be > 0", delta)
        require(a_c > 0.0, "a_c_deg_s2", "must be > 0", a_c)
        require(dt_s > 0.0, "dt_s", "must be > 0", dt_s)
        for name, a in (("fal_alpha1", alpha1), ("fal_alpha2", alpha2), ("fal_alpha3", alpha3)):
            require(0.0 < a <= 1.0, name, "must be in (0, 1]", a)
        poly = linear_error_poly(beta01, beta02, beta03, delta, alpha1, alpha2, alpha3)
        require(hurwitz(*poly), "beta01, beta02, beta03",
                "observer gains fail Routh-Hurwitz: need b1*k1 * b2*k2 > b3*k3 with "
                "b_i = -beta0i, k_i = delta**(alpha_i - 1) (docs/MATH.md section 4)", poly)
        require(euler_stable(*poly, dt_s), "beta01, beta02, beta03",
                f"observer too fast for the loop step {dt_s} s: forward Euler is unstable "
                "(raise rate_hz or lower the gains)", poly)
        self.b01, self.b02, self.b03 = float(beta01), float(beta02), float(beta03)
        self.delta = float(delta)
        self.a1, self.a2, self.a3 = float(alpha1), float(alpha2), float(alpha3)
        self.a_c = float(a_c)
        self.dt_s = float(dt_s)
        self.z1 = self.z2 = self.z3 = 0.0

    def reset(self, y: float = 0.0, z2: float = 0.0, z3: float = 0.0) -> None:
        self.z1, self.z2, self.z3 = float(y), float(z2), float(z3)

    def step(self, y: float, u_applied: float):
        d = self.delta
        self.z1, self.z2, self.z3 = neso(
            self.z1, self.z2, self.z3, float(y), float(u_applied), self.b01, self.b02, self.b03,
            d, self.a1, self.a2, self.a3, d ** (self.a1 - 1.0), d ** (self.a2 - 1.0),
            d ** (self.a3 - 1.0), self.a_c, self.dt_s)
        return self.z1, self.z2, self.z3
