# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Schmitt relay against a truth table (docs/MATH.md section 2), Basilisk-style: thresholds
probed on both sides, a sweep up and back down through the hysteresis band, reset mid-run."""
import pytest

from adrc_attitude.core.relay import SchmittRelay

pytestmark = pytest.mark.unit

TH, H = 0.15, 0.2          # off level (1-h) theta_D = 0.12


@pytest.mark.parametrize("e,expected", [(0.14, 0), (0.16, 1), (-0.14, 0), (-0.16, -1),
                                        (0.15, 1), (-0.15, -1)])
def test_on_threshold_both_sides_from_rest(e, expected):
    assert SchmittRelay().step(e, TH, H) == expected


def test_sweep_up_and_back_down_through_the_band():
    # truth table written from the state rules of docs/MATH.md section 2
    sweep = [0.0, 0.10, 0.14, 0.16, 0.14, 0.13, 0.121, 0.119, 0.0, -0.14, -0.16, -0.13,
             -0.121, -0.119, 0.0, 0.16, -0.16]
    truth = [0, 0, 0, 1, 1, 1, 1, 0, 0, 0, -1, -1, -1, 0, 0, 1, -1]
    r = SchmittRelay()
    assert [r.step(e, TH, H) for e in sweep] == truth


def test_reset_mid_run_returns_to_off():
    r = SchmittRelay()
    assert r.step(0.2, TH, H) == 1
    r.reset()
    assert r.state == 0
    assert r.step(0.14, TH, H) == 0   # inside the band from the off state: stays off


def test_zero_hysteresis_turns_off_at_the_deadband():
    r = SchmittRelay()
    assert r.step(0.16, TH, 0.0) == 1
    assert r.step(0.149, TH, 0.0) == 0
