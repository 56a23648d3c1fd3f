# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Tracking differentiator: ``fhan`` against the minimum-time solution of the double
integrator (docs/MATH.md section 3: rest-to-rest time ``2*sqrt(S/r)``, no overshoot)."""
import math

import numpy as np
import pytest

from adrc_attitude.core.ntd import TrackingDifferentiator, fhan

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("S,r,dt", [(5.0, 4.0, 1e-3), (1.0, 0.5, 1e-3), (-4.0, 4.0, 1e-3),
                                    (0.8, 0.5, 2e-3), (30.0, 10.0, 1e-3)])
def test_fhan_rest_to_rest_in_minimum_time_without_overshoot(S, r, dt):
    td = TrackingDifferentiator(r, dt)
    t_min = 2.0 * math.sqrt(abs(S) / r)          # bang-bang minimum time (analytic)
    n = int(t_min / dt) + 400
    x1 = np.empty(n)
    x2 = np.empty(n)
    for k in range(n):
        x1[k], x2[k] = td.step(S)
    tol = r * dt * dt          # one step's worth of discretisation of the profile
    reached = np.flatnonzero(np.abs(x1 - S) <= tol)
    assert len(reached), "never reached the target"
    t_reach = (reached[0] + 1) * dt
    assert abs(t_reach - t_min) <= 2 * dt        # "within a step or two"
    assert np.max(np.sign(S) * (x1 - S)) <= tol                # no overshoot
    assert np.all(np.abs(np.diff(x2)) <= r * dt * (1 + 1e-9))   # |x2_dot| <= r
    assert abs(x2[-1]) < 1e-9 and abs(x1[-1] - S) <= tol


def test_fhan_is_zero_at_rest_on_target_and_saturates_far_away():
    assert fhan(0.0, 0.0, 5.0, 1e-3) == 0.0
    assert fhan(10.0, 0.0, 5.0, 1e-3) == -5.0
    assert fhan(-10.0, 0.0, 5.0, 1e-3) == 5.0


def test_paper_sign_form_chatters_at_the_target():
    # the continuous sign law integrated with Euler steps: x2 keeps flipping at the end
    td = TrackingDifferentiator(4.0, 1e-3, mode="sign")
    x2 = [td.step(5.0)[1] for _ in range(4000)]
    tail = np.array(x2[-500:])
    flips = np.sum(np.sign(tail[1:]) != np.sign(tail[:-1]))
    assert flips > 100
    td2 = TrackingDifferentiator(4.0, 1e-3)
    tail2 = np.array([td2.step(5.0)[1] for _ in range(4000)][-500:])
    assert np.all(np.abs(tail2) < 1e-12)          # fhan: at rest to rounding error


def test_reset_mid_run():
    td = TrackingDifferentiator(4.0, 1e-3)
    for _ in range(300):
        td.step(5.0)
    td.reset(2.0, 0.0)
    assert (td.x1, td.x2) == (2.0, 0.0)
    assert td.step(2.0) == (2.0, 0.0)
