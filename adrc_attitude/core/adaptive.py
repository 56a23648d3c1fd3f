# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Adaptive deadband and hysteresis (docs/MATH.md section 5, paper eq. for theta_D and h(t)).

    theta_D = theta_D0 + k_d * |z3|        clamped to [theta_D0, theta_D_max]
    h(t)    = h0 * (1 - |e| / e_max)       clamped to [0, h0]

The clamp on theta_D is this project's: unclamped, a separation impulse (|z3| ~ 5 deg/s^2)
would widen the deadband past the +-0.01 deg the test procedure holds.
"""
from .errors import require
from .kernel import shape


class AdaptiveRelayShape:
    """Maps ``(|z3|, |e|)`` to the relay's ``(theta_D, h)``. Stateless; ``reset`` is a no-op
    kept so every block has the same shape."""

    __slots__ = ("theta_d0", "k_d", "theta_d_max", "h0", "e_max")

    def __init__(self, theta_d0, k_d, theta_d_max, h0, e_max):
        require(theta_d0 > 0.0, "theta_d0_deg", "must be > 0", theta_d0)
        require(k_d >= 0.0, "k_d_deg_per_deg_s2", "must be >= 0", k_d)
        require(theta_d_max >= theta_d0, "theta_d_max_deg", "must be >= theta_d0_deg",
                theta_d_max)
        require(0.0 <= h0 < 1.0, "h0", "must be in [0, 1)", h0)
        require(e_max > 0.0, "e_max_deg", "must be > 0", e_max)
        self.theta_d0, self.k_d, self.theta_d_max = float(theta_d0), float(k_d), float(theta_d_max)
        self.h0, self.e_max = float(h0), float(e_max)

    def reset(self) -> None:
        pass

    def step(self, z3: float, e: float):
        return shape(float(z3), float(e), self.theta_d0, self.k_d, self.theta_d_max, self.h0,
                     self.e_max)
