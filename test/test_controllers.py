# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Controller-level properties: bumpless start, reset, saturation, the LADRC observer's
poles (checked against numpy), and relay output mode."""
import math

import numpy as np
import pytest

from adrc_attitude.core import ControllerConfig, make_axis_controller, CONTROLLER_TYPES
from adrc_attitude.core.controllers import _current_estimator_gain

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("kind", CONTROLLER_TYPES)
def test_bumpless_start_and_reset(kind):
    cfg = ControllerConfig(controller_type=kind)
    c = make_axis_controller(cfg)
    # setpoint = measurement: nothing to do, so no command
    assert c.step(2.0, 2.0) == 0.0
    for _ in range(200):
        c.step(5.0, 2.0)
    c.reset(3.0)
    assert c.step(3.0, 3.0) == 0.0
    assert all(math.isfinite(x) for x in c.state())


@pytest.mark.parametrize("kind", CONTROLLER_TYPES)
def test_output_stays_within_u_max(kind):
    c = make_axis_controller(ControllerConfig(controller_type=kind, u_max=0.8, r_deg_s2=3.0))
    us = [c.step(20.0 * math.sin(0.01 * k), 0.0) for k in range(2000)]
    assert max(abs(u) for u in us) <= 0.8


@pytest.mark.parametrize("wo,dt", [(60.0, 1e-3), (200.0, 1e-3), (30.0, 1e-2)])
def test_ladrc_current_estimator_poles(wo, dt):
    p = math.exp(-wo * dt)
    lc = np.array(_current_estimator_gain(dt, p))
    Ad = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])
    C = np.array([[1.0, 0, 0]])
    eig = np.linalg.eigvals(Ad - Ad @ lc.reshape(3, 1) @ C)
    # a triple root is ill-conditioned numerically: compare the characteristic polynomial
    assert np.allclose(np.poly(eig).real, np.poly([p, p, p]), atol=1e-9)


def test_enhanced_feeds_its_observer_the_saturated_command():
    cfg = ControllerConfig(u_max=0.5, r_deg_s2=2.0)
    c = make_axis_controller(cfg)
    c.step(0.0, 0.0)
    u = c.step(10.0, -5.0)
    assert abs(u) <= 0.5 and c.u == u      # the u the NESO will see on the next step


def test_relay_output_mode_gives_relay_levels_only():
    c = make_axis_controller(ControllerConfig(output_mode="relay"))
    us = {c.step(1.0, 0.0) for _ in range(500)}
    assert us <= {-1.0, 0.0, 1.0}


@pytest.mark.parametrize("kind", ["enhanced", "literal"])
def test_restore_resumes_exactly_where_state_left_off(kind):
    cfg = ControllerConfig(controller_type=kind)
    a, b = make_axis_controller(cfg), make_axis_controller(cfg)
    for k in range(300):
        a.step(2.0, 0.004 * k)
    b.restore(a.state())
    for k in range(300, 600):
        y = 0.004 * k
        assert b.step(2.0, y) == a.step(2.0, y)


@pytest.mark.parametrize("kind", ["enhanced", "literal", "ladrc"])
def test_reset_can_keep_the_disturbance_estimate(kind):
    """After a feedback loss the node restarts the core on the measurement but keeps z3:
    the disturbance is still there. A plain reset starts from z3 = 0 (a fresh core)."""
    from adrc_attitude.core import ControllerConfig, make_axis_controller
    cfg = ControllerConfig().from_mapping({"controller_type": kind}, base=ControllerConfig())
    c = make_axis_controller(cfg)
    for _ in range(3000):                       # hold 0 against a constant push: z3 learns it
        c.step(0.0, 0.002)
    z3 = c.state()[4]
    assert abs(z3) > 0.0
    c.reset(0.5, keep_disturbance=True)
    assert c.state()[4] == z3 and c.state()[2] == 0.5
    c.reset(0.5)
    fresh = make_axis_controller(cfg)
    fresh.reset(0.5)
    assert c.state() == fresh.state()
