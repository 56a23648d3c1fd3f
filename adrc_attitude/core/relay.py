# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Deadband-hysteresis relay as a stateful Schmitt trigger (docs/MATH.md section 2).

The paper writes the relay's memory with the sign of the error rate; a Schmitt trigger
keeps the memory in its own state instead, so no noisy signal is differentiated.

    state 0:  e >= theta_D -> +1 ;  e <= -theta_D -> -1
    state +1: e <= (1-h) theta_D -> 0 (or -1 if e <= -theta_D)
    state -1: e >= -(1-h) theta_D -> 0 (or +1 if e >= theta_D)

>>> r = SchmittRelay()
>>> [r.step(e, 1.0, 0.2) for e in (0.5, 1.0, 0.9, 0.8, 0.79, -1.0)]
[0, 1, 1, 0, 0, -1]
"""
from .kernel import relay


class SchmittRelay:
    """Three-level relay with deadband ``theta_D`` (on level) and hysteresis ``h``.

    Thresholds are passed on every step so the adaptive controller can move them; the
    relay itself only keeps its state (-1, 0, +1).
    """

    __slots__ = ("state",)

    def __init__(self, state: int = 0):
        self.state = state

    def reset(self, state: int = 0) -> None:
        self.state = state

    def step(self, e: float, theta_d: float, h: float) -> int:
        self.state = int(relay(float(self.state), float(e), float(theta_d), float(h)))
        return self.state
