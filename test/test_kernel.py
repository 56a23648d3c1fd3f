# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The one kernel (``adrc_attitude.core.kernel``) and the three ways it is driven.

- (The batch simulator's rows against the scalar simulator, every controller and every
  variant of it: ``test/test_batch.py``.)
- The compiled kernel against its own Python source (numba's ``py_func``): compiling changes
  nothing.
- One step of each law from a known state against the step computed by hand from the
  equations of docs/MATH.md (sections 2-5, 7).
"""
import math
from dataclasses import replace

import numpy as np
import pytest

from adrc_attitude.core import CONTROLLER_TYPES, ControllerConfig, make_axis_controller
from adrc_attitude.core import kernel as K
from adrc_attitude.core.controllers import params

pytestmark = pytest.mark.unit


@pytest.mark.skipif(not K.HAVE_NUMBA, reason="numba is not installed: the kernel runs as Python")
@pytest.mark.parametrize("kind", CONTROLLER_TYPES)
def test_the_compiled_kernel_computes_what_its_source_says(kind):
    rng = np.random.default_rng(3)
    p = params(ControllerConfig(controller_type=kind, rate_hz=500.0))
    s1, s2 = np.zeros(K.NS), np.zeros(K.NS)
    for k in range(3000):
        sp = 0.5 if k < 1500 else -0.2
        y = rng.normal(0.0, 0.02)
        fresh = bool(rng.random() > 0.1)
        a = K.step(p, s1, sp, y, fresh)
        b = K.step.py_func(p, s2, sp, y, fresh)
        assert a == b, (k, a, b)
    assert np.array_equal(s1, s2)


def fal(e, alpha, delta):
    """docs/MATH.md section 4, from the formula."""
    return e * delta ** (alpha - 1) if abs(e) <= delta else abs(e) ** alpha * math.copysign(1, e)


def test_one_enhanced_step_is_the_equations():
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    c = make_axis_controller(cfg)
    c.reset(0.1)
    # a state inside the run: the observer off the measurement, the relay on
    x1, x2, z1, z2, z3, rel, u = 0.12, 0.3, 0.105, 0.2, 0.15, 1.0, 0.4
    c.s[[K.S_X1, K.S_X2, K.S_Z1, K.S_Z2, K.S_Z3, K.S_RELAY, K.S_U]] = [x1, x2, z1, z2, z3, rel, u]
    v, y, h = 0.5, 0.1, cfg.dt_s
    out = c.step(v, y)
    # section 3: x1 += h x2; x2 += h fhan(x1 - v, x2, r, h)
    r = cfg.r_deg_s2
    d, yy = r * h, (x1 - v) + h * x2
    a0 = math.sqrt(d * d + 8 * r * abs(yy))
    a = x2 + 0.5 * (a0 - d) * math.copysign(1, yy) if abs(yy) > h * d else x2 + yy / h
    acc = -r * math.copysign(1, a) if abs(a) > d else -r * a / d
    X1, X2 = x1 + h * x2, x2 + h * acc
    # section 4: forward Euler of the NESO with e1 = z1 - y and the applied u
    b1, b2, b3 = cfg.neso_gains
    e1 = z1 - y
    Z1 = z1 + h * (z2 + b1 * fal(e1, cfg.fal_alpha1, cfg.delta_deg))
    Z2 = z2 + h * (z3 + b2 * fal(e1, cfg.fal_alpha2, cfg.delta_deg) + cfg.a_c_deg_s2 * u)
    Z3 = z3 + h * b3 * fal(e1, cfg.fal_alpha3, cfg.delta_deg)
    # section 5: the adaptive shape, the switching function, the relay and compensation
    e = X1 - Z1
    th = min(cfg.theta_d0_deg + cfg.k_d_deg_per_deg_s2 * abs(Z3), cfg.theta_d_max_deg)
    hy = max(cfg.h0 * (1 - abs(e) / cfg.e_max_deg), 0.0)
    sw = e + cfg.switching_tau_s * (X2 - Z2)
    on = 1.0 if sw >= th else (-1.0 if sw <= -th else (0.0 if sw <= (1 - hy) * th else 1.0))
    U = max(-cfg.u_max, min(cfg.u_max, on - Z3 / cfg.a_c_deg_s2))
    assert c.state() == pytest.approx((X1, X2, Z1, Z2, Z3, th, hy, sw, on, U, Z3), rel=1e-12)
    assert out == pytest.approx(U, rel=1e-12)


def test_one_ladrc_step_is_the_current_estimator():
    cfg = ControllerConfig(controller_type="ladrc", rate_hz=500.0)
    c = make_axis_controller(cfg)
    c.reset(0.0)
    z1, z2, z3 = 0.01, 0.1, 0.2
    c.s[[K.S_Z1, K.S_Z2, K.S_Z3]] = [z1, z2, z3]
    y, T, b0 = 0.02, cfg.dt_s, cfg.a_c_deg_s2
    c.step(0.0, y)
    l1, l2, l3 = c.p[[K.P_LESO_L1, K.P_LESO_L2, K.P_LESO_L3]]
    c1, c2, c3 = z1 + l1 * (y - z1), z2 + l2 * (y - z1), z3 + l3 * (y - z1)
    x1, x2 = c.s[K.S_X1], c.s[K.S_X2]
    wc = cfg.ladrc_omega_c_rad_s
    u = max(-cfg.u_max, min(cfg.u_max, (wc * wc * (x1 - c1) + 2 * wc * (x2 - c2) - c3) / b0))
    assert c.u == pytest.approx(u, rel=1e-12)
    # the prediction x(k+1|k) = Ad x(k|k) + Bd b0 u (ZOH of the extended double integrator)
    assert c.s[K.S_Z1] == pytest.approx(c1 + T * c2 + 0.5 * T * T * (c3 + b0 * u), rel=1e-12)
    assert c.s[K.S_Z2] == pytest.approx(c2 + T * (c3 + b0 * u), rel=1e-12)


def test_pid_integrates_only_while_unsaturated_or_unwinding():
    """Conditional integration (docs/MATH.md section 6): saturated and pushing the way the
    error points, the integral stands still; unsaturated, it grows by e*dt."""
    cfg = ControllerConfig(controller_type="pid", rate_hz=500.0)
    c = make_axis_controller(cfg)
    c.reset(0.0)
    for _ in range(500):                 # a far target: the profile runs away from y = 0
        c.step(50.0, 0.0)
    assert c.u == cfg.u_max
    frozen = c.s[K.S_INTEGRAL]
    for _ in range(100):
        c.step(50.0, 0.0)
    assert c.u == cfg.u_max and c.s[K.S_INTEGRAL] == frozen
    c.reset(0.0)
    c.step(0.0, -0.001)                  # small error: unsaturated
    e = c.s[K.S_X1] - (-0.001)
    assert abs(c.u) < cfg.u_max
    assert c.s[K.S_INTEGRAL] == pytest.approx(e * cfg.dt_s, rel=1e-12)


def test_a_relay_step_is_the_schmitt_trigger_on_the_rate_corrected_error():
    cfg = ControllerConfig(controller_type="relay_rate", rate_hz=500.0)
    c = make_axis_controller(cfg)
    c.reset(0.0)
    c.step(0.0, -0.02)
    a = math.exp(-2 * math.pi * cfg.rate_filter_hz * cfg.dt_s)
    yd = (1 - a) * (-0.02 - 0.0) / cfg.dt_s
    sw = (0.0 + 0.02) - cfg.relay_tau_s * yd
    assert c.state()[7] == pytest.approx(sw, rel=1e-12)
    th = cfg.relay_theta_d_deg
    assert c.relay_state == (1 if sw >= th else (-1 if sw <= -th else 0))


def test_restore_is_refused_where_the_record_is_not_the_whole_state():
    for kind in CONTROLLER_TYPES:
        c = make_axis_controller(ControllerConfig(controller_type=kind, rate_hz=500.0))
        c.reset(0.0)
        c.step(0.1, 0.0)
        if kind in ("enhanced", "literal"):
            d = make_axis_controller(ControllerConfig(controller_type=kind, rate_hz=500.0))
            d.restore(c.state())
            assert d.step(0.1, 0.01) == c.step(0.1, 0.01)
        else:
            with pytest.raises(ValueError, match=kind):
                c.restore(c.state())


# --- the on/off actuator's designed pulses (docs/MATH.md section 5b) -----------------------
@pytest.mark.parametrize("state,q,w,d,want", [
    # off: fires at the edge the braked stop point reaches, not while coming back
    (0.0, 0.0059, 0.0, 0.5, 0.0),          # inside the band, at rest
    (0.0, 0.0060, 0.0, 0.5, -1.0),         # at the upper edge
    (0.0, -0.0060, 0.0, 0.5, 1.0),         # at the lower edge
    (0.0, 0.0050, 0.1, 0.5, -1.0),         # stop point 0.005 + 0.01/9 = 0.0061 >= E
    (0.0, 0.0050, 0.09, 0.5, 0.0),         # stop point 0.005 + 0.0081/9 = 0.0059 < E
    (0.0, 0.0065, -0.01, 0.5, 0.0),        # past E but already coming back
    (0.0, 0.0076, -0.01, 0.5, -1.0),       # past E_out = 1.25 E: fire anyway
    (0.0, -0.0050, -0.1, 0.5, 0.0),        # braked with a_c + d = 5.5: stop -0.0059 ...
    (0.0, -0.0050, -0.1, -0.5, 1.0),       # ... with a_c + d = 4.5: -0.0061
    # on (-1): hold while moving out or outside E_out; end where the coast under d turns
    # at or past -0.75 E = -0.0045
    (-1.0, 0.0061, 0.01, 0.5, -1.0),
    (-1.0, 0.0080, -0.5, 0.5, -1.0),       # outside E_out: held
    (-1.0, 0.0061, -0.10, 0.5, -1.0),      # coast turns at 0.0061 - 0.01 = -0.0039
    (-1.0, 0.0061, -0.11, 0.5, 0.0),       # ... at 0.0061 - 0.0121 = -0.0060
    (-1.0, 0.0061, -0.001, -0.5, 0.0),     # d pushes down too: off once reversed
    # on (+1): the mirror image
    (1.0, -0.0061, 0.11, -0.5, 0.0),
    (1.0, -0.0061, 0.10, -0.5, 1.0),
    (1.0, -0.0061, 0.001, 0.5, 0.0),
    (1.0, -0.0080, 0.5, -0.5, 1.0),
])
def test_pulse_stage_truth_table(state, q, w, d, want):
    """Each case by hand from the rules of docs/MATH.md 5b, a_c = 5, E = 0.006 deg (a step
    short enough that the one-step look-ahead of the pulse's end does not enter)."""
    assert K.pulse(state, q, w, d, 5.0, 0.006, 1e-9) == want
    assert K.pulse.py_func(state, q, w, d, 5.0, 0.006, 1e-9) == want


def test_pulse_stage_holds_a_constant_disturbance_with_a_one_sided_cycle_near_the_floor():
    """The stage alone on ``q'' = a_c u + a_d`` with exact ``q``, ``w`` and ``d`` at 500 Hz:
    only the edge the disturbance pushes to ever fires, the axis stays in the band (plus
    what one sample of rate adds), and the rate of transitions is the floor of
    docs/CHATTER.md's ideal cycle (its formula, :func:`switching_floor_per_s`) on the band
    the stage uses, ``E + 0.75 E``, within what whole-sample pulses cost."""
    from adrc_attitude.sim.scoring import switching_floor_per_s
    a_c, E, h, sub = 5.0, 0.006, 0.002, 20
    for a_d in (0.1, 0.5):
        q, w, state, t = 0.0, 0.0, 0.0, 0.0
        levels, trans, qs = set(), [], []
        while t < 30.0:
            new = K.pulse(state, q, w, a_d, a_c, E, h)
            if new != state:
                trans.append(t)
                levels.add(new)
            state = new
            for _ in range(sub):                   # the plant between samples
                w += (a_c * state + a_d) * h / sub
                q += w * h / sub
            t += h
            if t > 5.0:
                qs.append(q)
        assert levels == {-1.0, 0.0}, levels       # the far side never fired
        assert max(abs(x) for x in qs) <= E + 2 * h * a_c * h + 1e-4
        rate = sum(1 for x in trans if x > 5.0) / 25.0
        floor = switching_floor_per_s(1.75 * E, a_c, a_d)
        assert floor <= rate * 1.05 and rate <= 1.35 * floor, (a_d, rate, floor)


def test_pulse_stage_runs_only_for_the_enhanced_law_on_the_on_off_actuator():
    base = dict(controller_type="enhanced", output_mode="relay", pulse_band_deg=0.006)
    assert params(ControllerConfig(**base))[K.P_PULSE_BAND] == 0.006
    assert params(ControllerConfig(**{**base, "output_mode": "torque"}))[K.P_PULSE_BAND] == 0.0
    literal = params(ControllerConfig(**{**base, "controller_type": "literal"}))
    assert literal[K.P_PULSE_BAND] == 0.0
    assert params(ControllerConfig(**{**base, "pulse_band_deg": 0.0}))[K.P_PULSE_BAND] == 0.0
    # the on/off actuator's own observer bandwidth, where one is given
    both = ControllerConfig(neso_omega_o_rad_s=20.0, pulse_omega_o_rad_s=40.0)
    relay = replace(both, output_mode="relay")
    assert both.neso_gains == replace(both, pulse_omega_o_rad_s=0.0).neso_gains
    assert relay.neso_gains == replace(both, neso_omega_o_rad_s=40.0).neso_gains


def _inside_the_deadband(cfg):
    """An enhanced axis a little off its profile, the relay off, the observer settled on a
    disturbance: one step from there towards 0.1005 deg with the measurement ``y`` = 0.1001."""
    c = make_axis_controller(cfg)
    c.reset(0.1)
    c.s[[K.S_X1, K.S_X2, K.S_Z1, K.S_Z2, K.S_Z3, K.S_RELAY, K.S_U]] = [
        0.1, 0.0, 0.1002, 0.001, 0.3, 0.0, -0.06]
    return c, c.step(0.1005, 0.1001)         # the setpoint a little ahead: the profile moves


def test_the_fine_stage_adds_the_observer_error_fed_back_linearly():
    """docs/MATH.md section 5c: ``u = relay - z3/a_c + (a_ref + w^2 e + 2 w e_dot)/a_c``
    with ``e = x1 - z1``, ``e_dot = x2 - z2`` after the step and ``a_ref`` the profile's
    acceleration over it (``(x2 - x2_before) / h``); everything else the step computes is
    the law without it (the stage only adds to the command)."""
    base = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    w = 6.0
    a, ua = _inside_the_deadband(base)
    b, ub = _inside_the_deadband(replace(base, fine_omega_c_rad_s=w))
    sa, sb = a.state(), b.state()
    assert sa[:9] == sb[:9] and sa[10] == sb[10]
    x1, x2, z1, z2 = sb[0], sb[1], sb[2], sb[3]
    a_ref = (x2 - 0.0) / base.dt_s                       # x2 was 0 before the step
    assert a_ref != 0.0                                  # the profile moves: it is fed
    assert sb[8] == 0.0 and abs(ub) < base.u_max                   # inside, unclipped
    assert ub - ua == pytest.approx((a_ref + w * w * (x1 - z1) + 2 * w * (x2 - z2))
                                    / base.a_c_deg_s2, rel=1e-9, abs=1e-15)
    assert ub != ua
    # the on/off actuator has no continuous command to add it to; the literal law none
    relay = replace(base, output_mode="relay")
    assert _inside_the_deadband(relay)[1] == \
        _inside_the_deadband(replace(relay, fine_omega_c_rad_s=w))[1]
    lit = replace(base, controller_type="literal")
    assert params(replace(lit, fine_omega_c_rad_s=w))[K.P_FINE_KP] == 0.0


def test_pulses_on_the_proportional_actuator_see_what_the_compensation_leaves():
    """``relay_stage: pulses`` with compensation on the proportional actuator: the stage is
    given no disturbance (the command takes ``z3`` off itself), less the profile's own
    acceleration; the command is the pulse less ``z3 / a_c``."""
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0, relay_stage="pulses",
                           pulse_band_deg=0.004)
    c = make_axis_controller(cfg)
    c.reset(0.0)
    h = cfg.dt_s
    # a double integrator (Euler) under a step push of 1.5 deg/s^2 the observer has to find
    y = v = 0.0
    fired = differs = False
    for _ in range(1500):
        prev_rel, prev_x2 = c.s[K.S_RELAY], c.s[K.S_X2]
        u = c.step(0.0, y)
        y, v = y + h * v, v + h * (cfg.a_c_deg_s2 * u + 1.5)
        x1, x2, z1, z2, z3 = (c.s[i] for i in (K.S_X1, K.S_X2, K.S_Z1, K.S_Z2, K.S_Z3))
        a_ref = (x2 - prev_x2) / h
        want = K.pulse(prev_rel, z1 - x1, z2 - x2, -a_ref, cfg.a_c_deg_s2, 0.004, h)
        assert c.s[K.S_RELAY] == want
        assert u == pytest.approx(max(-1.0, min(1.0, want - z3 / cfg.a_c_deg_s2)), rel=1e-12)
        fired = fired or want != 0.0
        # what the on/off actuator's rule (d = z3) would have done: not always the same
        differs = differs or want != K.pulse(prev_rel, z1 - x1, z2 - x2, z3 - a_ref,
                                             cfg.a_c_deg_s2, 0.004, h)
    assert fired and differs


def test_pulse_ends_a_step_early_rather_than_a_step_late():
    """At 500 Hz one more step of -1 adds (a_c - d) h = 0.009 deg/s: from q = 0.0061 at
    w = -0.100 the coast would turn at 0.0061 - 0.1^2/1 = -0.0039 (short of -0.75 E), after
    one more step at 0.0061 - 0.109^2/1 = -0.0058 (past it): the pulse ends now."""
    assert K.pulse(-1.0, 0.0061, -0.100, 0.5, 5.0, 0.006, 1e-9) == -1.0
    assert K.pulse(-1.0, 0.0061, -0.100, 0.5, 5.0, 0.006, 0.002) == 0.0
    assert K.pulse(1.0, -0.0061, 0.100, -0.5, 5.0, 0.006, 0.002) == 0.0
    assert K.pulse(-1.0, 0.0061, -0.080, 0.5, 5.0, 0.006, 0.002) == -1.0  # -0.0018: on
