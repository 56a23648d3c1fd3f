# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What the drive applies between commands (sim_plant/drive.py), on hand-made cases: the
substep counts follow from the times (substep k starts at t0 + k h)."""
import pytest

from sim_plant.drive import Drive

pytestmark = pytest.mark.unit

H = 0.001


def test_a_command_holds_for_the_timeout_then_zero():
    d = Drive(0.020)
    assert d.segments(0, 5, 0.0, H) == [(5, None)]          # nothing yet: zero
    d.take([1.0], 0.0)
    assert d.segments(0, 50, 0.0, H) == [(20, [1.0]), (30, None)]
    assert d.timed_out


def test_a_plan_is_followed_step_by_step_from_its_arrival_then_zero():
    d = Drive(0.020)
    d.take([1.0], 0.0045, [[1.0], [2.0], [3.0]], 0.002)      # arrives inside substep 4
    assert d.segments(0, 20, 0.0, H) == [(6, [1.0]), (2, [2.0]), (2, [3.0]), (10, None)]
    # in pieces (the node integrates up to each callback), the same
    d.take([1.0], 0.0045, [[1.0], [2.0], [3.0]], 0.002)
    parts = d.segments(0, 7, 0.0, H) + d.segments(7, 20, 0.0, H)
    assert parts == [(6, [1.0]), (1, [2.0]), (1, [2.0]), (2, [3.0]), (10, None)]


def test_a_new_command_restarts_the_hold():
    d = Drive(0.010)
    d.take([1.0], 0.0, [[1.0], [2.0]], 0.002)
    assert d.segments(0, 3, 0.0, H) == [(2, [1.0]), (1, [2.0])]
    d.take([-1.0], 0.003)
    assert d.segments(3, 20, 0.0, H) == [(10, [-1.0]), (7, None)]
    assert d.plan is None


@pytest.mark.parametrize("t0", [0.0, 12.345, -0.4])
def test_segments_cover_the_interval_exactly(t0):
    d = Drive(0.020)
    d.take([1.0], t0 + 0.0031, [[float(i)] for i in range(7)], 0.002)
    segs = d.segments(0, 100, t0, H)
    assert sum(n for n, _ in segs) == 100
    assert [v for _, v in segs][-1] is None
