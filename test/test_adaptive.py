# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The adaptive deadband and hysteresis (paper section 4.3; docs/MATH.md section 5), as truth
tables straddling each threshold. References are the formulas evaluated by hand:
theta_D = theta_D0 + k_d |z3| clamped to [theta_D0, theta_D_max], h = h0 (1 - |e|/e_max)
clamped to [0, h0]."""
import pytest

from adrc_attitude.core.adaptive import AdaptiveRelayShape
from adrc_attitude.core.errors import ParameterError
from adrc_attitude.core.relay import SchmittRelay

pytestmark = pytest.mark.unit

# the paper's phase 1 values (config/paper/): theta_D0 0.001 deg, k_d 0.01 deg per deg/s^2,
# clamp 0.004, h0 0.1, e_max 0.01 deg; the clamp binds from |z3| = (0.004 - 0.001) / 0.01 = 0.3
SHAPE = dict(theta_d0=0.001, k_d=0.01, theta_d_max=0.004, h0=0.1, e_max=0.01)


@pytest.mark.parametrize("z3,theta", [
    (0.0, 0.001), (0.1, 0.002), (-0.1, 0.002),      # grows with |z3|, either sign
    (0.2999, 0.003999), (0.3, 0.004), (0.3001, 0.004), (5.0, 0.004),   # the clamp
])
def test_deadband_grows_with_the_disturbance_up_to_its_clamp(z3, theta):
    th, _ = AdaptiveRelayShape(**SHAPE).step(z3, 0.0)
    assert th == pytest.approx(theta, abs=1e-12)


@pytest.mark.parametrize("e,h", [
    (0.0, 0.1), (0.005, 0.05), (-0.005, 0.05),       # shrinks with |e|, either sign
    (0.00999, 0.0001), (0.01, 0.0), (0.0101, 0.0), (1.0, 0.0),   # vanishes at e_max
])
def test_hysteresis_shrinks_with_the_error_and_vanishes_at_e_max(e, h):
    _, hy = AdaptiveRelayShape(**SHAPE).step(0.0, e)
    assert hy == pytest.approx(h, abs=1e-12)


def test_relay_on_the_adaptive_shape_turns_on_and_off_where_the_table_says():
    """With |z3| = 0.1 the deadband is 0.002. Near it the hysteresis is about 0.0816, so
    the relay turns off below about (1 - 0.0816) * 0.002 = 0.001837 deg: at e = 0.00185
    (h = 0.0815, off at 0.001837) it holds, at e = 0.00183 (h = 0.0817, off at 0.0018366)
    it releases."""
    shape, relay = AdaptiveRelayShape(**SHAPE), SchmittRelay()
    seq = [(0.00199, 0), (0.002, 1), (0.00185, 1), (0.00183, 0), (-0.002, -1), (0.0, 0)]
    for e, want in seq:
        th, h = shape.step(0.1, e)
        assert relay.step(e, th, h) == want, (e, th, h)


@pytest.mark.parametrize("name,kw", [
    ("theta_d0_deg", dict(theta_d0=0.0)), ("k_d_deg_per_deg_s2", dict(k_d=-1.0)),
    ("theta_d_max_deg", dict(theta_d_max=0.0005)), ("h0", dict(h0=1.0)),
    ("e_max_deg", dict(e_max=0.0)),
])
def test_a_broken_shape_is_refused_by_name(name, kw):
    with pytest.raises(ParameterError, match=name):
        AdaptiveRelayShape(**{**SHAPE, **kw})
