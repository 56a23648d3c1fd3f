# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""NESO and fal (docs/MATH.md section 4): z3 converges to a constant disturbance, the
Routh-Hurwitz rule refuses bad gains, and the closed-form checks agree with numpy."""
import math

import numpy as np
import pytest

from adrc_attitude.core.errors import ParameterError
from adrc_attitude.core.neso import NESO, euler_stable, fal, hurwitz, linear_error_poly

pytestmark = pytest.mark.unit


def test_fal_values_and_continuity():
    # by the definition: linear slope delta**(alpha-1) inside, |e|**alpha outside
    assert fal(0.005, 0.5, 0.01) == pytest.approx(0.005 / 0.01 ** 0.5)
    assert fal(-0.04, 0.5, 0.01) == pytest.approx(-0.2)
    d = 0.01
    for a in (0.25, 0.5, 1.0):
        assert fal(d, a, d) == pytest.approx(fal(d * (1 + 1e-12), a, d), rel=1e-9)


@pytest.mark.parametrize("beta,a_d", [((-20.0, -300.0, -20.0), 0.3),
                                      ((-60.0, -1000.0, -60.0), -0.5),
                                      ((-40.0, -1000.0, -40.0), 0.1)])
def test_z3_converges_to_a_constant_disturbance(beta, a_d):
    # exact double integrator y_dd = a_c u + a_d with a known u; the observer must find a_d
    dt, a_c = 1e-3, 5.0
    obs = NESO(*beta, delta=0.005, a_c=a_c, dt_s=dt)
    obs.reset(0.0)
    y = v = 0.0
    for k in range(40000):
        u = 0.2 * math.sin(0.5 * k * dt)
        obs.step(y, u)
        acc = a_c * u + a_d
        y += v * dt + 0.5 * acc * dt * dt
        v += acc * dt
    assert obs.z3 == pytest.approx(a_d, abs=0.01 * abs(a_d) + 1e-4)
    assert obs.z2 == pytest.approx(v, abs=1e-3)


def test_hurwitz_agrees_with_numpy_roots():
    rng = np.random.default_rng(0)
    for _ in range(300):
        c = rng.uniform(-5, 50, size=3)
        roots = np.roots([1.0, *c])
        assert hurwitz(*c) == bool(np.all(roots.real < 0)), c


def test_euler_stability_agrees_with_numpy():
    for dt in (1e-3, 5e-3, 2e-2):
        c = linear_error_poly(-60.0, -1000.0, -60.0, 0.005)
        roots = np.roots([1.0, *c])
        assert euler_stable(*c, dt) == bool(np.all(np.abs(1 + roots * dt) < 1)), dt


def test_gains_failing_routh_hurwitz_are_refused():
    # b1 k1 * b2 k2 = 1*1*(1*10) = 10 < b3 k3 = 100 * 0.01**-0.75 -> unstable
    with pytest.raises(ParameterError, match="Routh-Hurwitz"):
        NESO(-1.0, -1.0, -100.0, delta=0.01, a_c=5.0, dt_s=1e-3)


def test_positive_gain_is_refused_with_its_name():
    with pytest.raises(ParameterError, match="beta02"):
        NESO(-20.0, 300.0, -20.0, delta=0.01, a_c=5.0, dt_s=1e-3)


def test_reset_is_bumpless():
    obs = NESO(-20.0, -300.0, -20.0, delta=0.005, a_c=5.0, dt_s=1e-3)
    obs.reset(3.0)
    z = obs.step(3.0, 0.0)
    assert z == (3.0, 0.0, 0.0)


def _t90_triple_pole():
    """``w t`` at which the step response of a triple real pole, ``1 - e^-x (1 + x +
    x^2/2)``, reaches 0.9 (bisection)."""
    lo, hi = 0.0, 20.0
    for _ in range(100):
        x = 0.5 * (lo + hi)
        lo, hi = (x, hi) if 1.0 - math.exp(-x) * (1.0 + x + 0.5 * x * x) < 0.9 else (lo, x)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("phase_file", ["phase1_attitude_setting.yaml",
                                        "phase2_separation_hold.yaml",
                                        "phase3_docking_initial.yaml"])
def test_the_shipped_observers_find_a_disturbance_step_within_a_second(phase_file):
    """The shipped observers are set by one bandwidth (``neso_omega_o_rad_s``: all three
    linear-zone poles at ``-w_o``). A disturbance step of 0.3 deg/s^2 on a resting axis
    keeps the observer's error inside ``delta`` (linear), so z3 reaches 90 % of it when a
    triple pole does, at ``x90 / w_o`` (x90 = 5.32): 0.36, 0.18 and 0.48 s for the three
    phases, within a second. Exact double integrator, no command, forward Euler at the
    loop's step."""
    from support import CONFIG
    from adrc_attitude.sim.phase import load_phase
    cfg = load_phase(CONFIG / phase_file).controller.core
    assert cfg.neso_omega_o_rad_s > 0.0
    dt, a_d = cfg.dt_s, 0.3
    obs = NESO(*cfg.neso_gains, delta=cfg.delta_deg, a_c=cfg.a_c_deg_s2, dt_s=dt,
               alpha1=cfg.fal_alpha1, alpha2=cfg.fal_alpha2, alpha3=cfg.fal_alpha3)
    obs.reset(0.0)
    y = v = 0.0
    t90 = None
    worst_e = 0.0
    for k in range(int(2.0 / dt)):
        worst_e = max(worst_e, abs(obs.z1 - y))      # the innovation this step sees
        obs.step(y, 0.0)
        if t90 is None and obs.z3 >= 0.9 * a_d:
            t90 = (k + 1) * dt
        y += v * dt + 0.5 * a_d * dt * dt
        v += a_d * dt
    expected = _t90_triple_pole() / cfg.neso_omega_o_rad_s
    assert worst_e < cfg.delta_deg                  # it stayed in the linear zone
    assert t90 is not None and t90 <= 1.0
    print(phase_file, "t90", t90, "triple pole", expected, "worst |e1|", worst_e)
    assert t90 == pytest.approx(expected, rel=0.15, abs=2 * dt), (t90, expected)
    assert obs.z3 == pytest.approx(a_d, rel=0.01)
