# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Nonlinear tracking differentiator (docs/MATH.md section 3).

``x1`` follows the command ``v`` with a minimum-time profile under ``|x2_dot| <= r``; ``x2``
is its rate. Han's discrete ``fhan`` is the default: no chattering and no overshoot. The
paper's continuous law ``-r sign(x1 - v + x2|x2|/(2r))`` integrated with Euler steps is kept
as the ``"sign"`` variant to show why it is not used: it chatters at the target.
"""
from .errors import require
from .kernel import fhan, ntd

__all__ = ["fhan", "TrackingDifferentiator"]


class TrackingDifferentiator:
    """Discrete NTD. ``step(v)`` returns ``(x1, x2)`` after one step of ``dt_s``.

    Parameters: ``r`` [deg/s^2] acceleration limit of the profile, ``dt_s`` [s] step,
    ``mode`` ``"fhan"`` (default) or ``"sign"`` (the paper's continuous form, Euler).
    """

    __slots__ = ("r", "dt_s", "mode", "x1", "x2")

    def __init__(self, r: float, dt_s: float, mode: str = "fhan"):
        require(r > 0.0, "r_deg_s2", "must be > 0", r)
        require(dt_s > 0.0, "dt_s", "must be > 0", dt_s)
        require(mode in ("fhan", "sign"), "ntd_mode", "must be 'fhan' or 'sign'", mode)
        self.r = float(r)
        self.dt_s = float(dt_s)
        self.mode = mode
        self.x1 = 0.0
        self.x2 = 0.0

    def reset(self, x1: float = 0.0, x2: float = 0.0) -> None:
        self.x1 = float(x1)
        self.x2 = float(x2)

    def step(self, v: float):
        self.x1, self.x2 = ntd(self.x1, self.x2, float(v), self.r, self.dt_s,
                               self.mode == "sign")
        return self.x1, self.x2
