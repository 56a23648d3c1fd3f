# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The per-axis controllers: the paper's enhanced ADRC and the comparators of docs/SCENARIOS.md.

Each has ``step(setpoint_deg, measured_deg) -> u`` (normalised command in [-u_max, u_max],
the one actually applied and fed back to its own observer) and ``reset(measured_deg)``
(bumpless: references and observers start on the measurement). After a step, ``state()``
gives the internal signals in the order of :data:`STATE_FIELDS`; a signal a controller
does not have reads 0.0.

- ``enhanced``: NTD -> NESO -> adaptive deadband/hysteresis relay on ``s = e + tau*e_dot``,
  ``e = x1 - z1``, ``e_dot = x2 - z2``, plus compensation ``-z3/a_c`` (docs/MATH.md section 5).
- ``literal``: the same blocks with the paper's switching on the position error alone
  (``s = e``), kept to show that it overshoots and limit-cycles.
- ``relay``, ``relay_rate``: the baseline relay of paper section 3 on ``e = v - y``, the
  second with a rate term from a filtered derivative of ``y``.
- ``ladrc``: linear ADRC, Gao's bandwidth tuning, ZOH-discretised current-estimator ESO.
- ``pid``: PID on the NTD profile, poles at a triple ``-omega``, conditional-integration
  anti-windup, filtered derivative.
"""
import math

from .adaptive import AdaptiveRelayShape
from .config import CONTROLLER_TYPES, ControllerConfig
from .neso import NESO
from .ntd import TrackingDifferentiator
from .relay import SchmittRelay

STATE_FIELDS = ("x1_deg", "x2_deg_s", "z1_deg", "z2_deg_s", "z3_deg_s2", "theta_d_deg", "h",
                "s_deg", "relay", "u")


def _clip(x: float, lim: float) -> float:
    return lim if x > lim else (-lim if x < -lim else x)


class _RateFilter:
    """Derivative of a sampled signal through a first-order low-pass at ``f_hz``."""

    __slots__ = ("a", "dt_s", "prev", "rate")

    def __init__(self, f_hz: float, dt_s: float):
        self.a = math.exp(-2.0 * math.pi * f_hz * dt_s)
        self.dt_s = dt_s
        self.prev = 0.0
        self.rate = 0.0

    def reset(self, y: float) -> None:
        self.prev = y
        self.rate = 0.0

    def predict(self) -> float:
        """The signal one step on at the filtered rate (a step with no new sample)."""
        return self.prev + self.rate * self.dt_s

    def step(self, y: float) -> float:
        raw = (y - self.prev) / self.dt_s
        self.prev = y
        self.rate = self.a * self.rate + (1.0 - self.a) * raw
        return self.rate


class _AxisController:
    """Shared shape: the first step resets on the measurement (bumpless start)."""

    def __init__(self, cfg: ControllerConfig):
        self.cfg = cfg
        self.started = False
        self.u = 0.0
        self.relay_state = 0

    def reset(self, measured_deg: float, keep_disturbance: bool = False,
              keep_rate: bool = False) -> None:
        """Restart on ``measured_deg``. With ``keep_disturbance`` the observer keeps its
        disturbance estimate (after a short feedback loss: the disturbance did not go away,
        and relearning it through the slow z3 pole takes seconds). With ``keep_rate`` the
        rate estimate is kept too and the reference profile restarts from it, not from
        rest: after a short loss mid-manoeuvre the axis is still moving."""
        z3 = self._disturbance() if keep_disturbance and self.started else None
        rate = self._rate() if keep_rate and self.started else None
        self.started = True
        self.u = 0.0
        self.relay_state = 0
        self._reset(float(measured_deg))
        if z3 is not None:
            self._set_disturbance(z3)
        if rate is not None:
            self._set_rate(rate)

    def _disturbance(self):
        return None                         # no disturbance estimate to keep

    def _set_disturbance(self, z3):
        pass

    def _rate(self):
        return None                         # no rate estimate to keep

    def hold(self, u: float) -> None:
        """The actuator holds ``u`` through the next step instead of the command this step
        computed (a catch-up step whose command is never sent, a stall): the observer,
        where there is one, integrates what was applied."""
        self.u = float(u)

    def _set_rate(self, rate):
        pass

    def state(self):
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, float(self.relay_state), self.u)


class EnhancedADRC(_AxisController):
    """The paper's controller (``literal=False``: this project's switching function)."""

    def __init__(self, cfg: ControllerConfig, literal: bool = False):
        super().__init__(cfg)
        self.literal = literal
        dt = cfg.dt_s
        self.ntd = TrackingDifferentiator(cfg.r_deg_s2, dt, cfg.ntd_mode)
        self.neso = NESO(*cfg.neso_gains, cfg.delta_deg, cfg.a_c_deg_s2, dt,
                         cfg.fal_alpha1, cfg.fal_alpha2, cfg.fal_alpha3)
        self.shape = AdaptiveRelayShape(cfg.theta_d0_deg, cfg.k_d_deg_per_deg_s2,
                                        cfg.theta_d_max_deg, cfg.h0, cfg.e_max_deg)
        self.relay = SchmittRelay()
        self.tau = 0.0 if literal else cfg.switching_tau_s
        self.inv_ac = 1.0 / cfg.a_c_deg_s2
        self.u_max = cfg.u_max
        self.relay_out = cfg.output_mode == "relay"
        self.compensate = cfg.compensate
        self.theta_d = cfg.theta_d0_deg
        self.h = cfg.h0
        self.s = 0.0

    def _disturbance(self):
        return self.neso.z3

    def _set_disturbance(self, z3):
        self.neso.z3 = z3

    def _rate(self):
        return self.neso.z2

    def _set_rate(self, rate):
        self.neso.z2 = rate
        self.ntd.x2 = rate

    def _reset(self, y: float) -> None:
        self.ntd.reset(y, 0.0)
        self.neso.reset(y)
        self.relay.reset()
        self.theta_d = self.cfg.theta_d0_deg
        self.h = self.cfg.h0
        self.s = 0.0

    def step(self, setpoint_deg: float, measured_deg) -> float:
        if not self.started:
            self.reset(measured_deg)
        x1, x2 = self.ntd.step(setpoint_deg)
        # no new sample: the observer predicts (innovation zero)
        y = self.neso.z1 if measured_deg is None else measured_deg
        z1, z2, z3 = self.neso.step(y, self.u)
        e = x1 - z1
        th, h = self.shape.step(z3, e)
        s = e + self.tau * (x2 - z2)
        rel = self.relay.step(s, th, h)
        if self.relay_out:
            u = rel * self.u_max
        else:
            u = rel - z3 * self.inv_ac if self.compensate else float(rel)
            u = _clip(u, self.u_max)
        self.theta_d, self.h, self.s, self.relay_state, self.u = th, h, s, rel, u
        return u

    def state(self):
        n = self.ntd
        o = self.neso
        return (n.x1, n.x2, o.z1, o.z2, o.z3, self.theta_d, self.h, self.s,
                float(self.relay_state), self.u)

    def restore(self, state) -> None:
        """Resume from a tuple that :meth:`state` returned: it holds the whole internal
        state of this controller, so the next step is the one that would have followed."""
        x1, x2, z1, z2, z3, th, h, s, rel, u = state
        self.ntd.reset(x1, x2)
        self.neso.reset(z1, z2, z3)
        self.relay.reset(int(rel))
        self.theta_d, self.h, self.s, self.relay_state, self.u = th, h, s, int(rel), u
        self.started = True


class BaselineRelay(_AxisController):
    """Deadband-hysteresis relay of paper section 3 on ``e = v - y`` (``rate=True`` adds
    ``-tau * y_dot`` from a filtered derivative: the stronger classical baseline)."""

    def __init__(self, cfg: ControllerConfig, rate: bool = False):
        super().__init__(cfg)
        self.relay = SchmittRelay()
        self.tau = cfg.relay_tau_s if rate else 0.0
        self.rate = _RateFilter(cfg.rate_filter_hz, cfg.dt_s)
        self.theta_d = cfg.relay_theta_d_deg
        self.h = cfg.relay_h
        self.u_max = cfg.u_max
        self.s = 0.0

    def _reset(self, y: float) -> None:
        self.relay.reset()
        self.rate.reset(y)
        self.s = 0.0

    def _rate(self):
        return self.rate.rate

    def _set_rate(self, rate):
        self.rate.rate = rate

    def step(self, setpoint_deg: float, measured_deg) -> float:
        if not self.started:
            self.reset(measured_deg)
        if measured_deg is None:                  # no new sample: extrapolate
            measured_deg = self.rate.predict()
        yd = self.rate.step(measured_deg)
        s = (setpoint_deg - measured_deg) - self.tau * yd
        rel = self.relay.step(s, self.theta_d, self.h)
        self.s, self.relay_state, self.u = s, rel, rel * self.u_max
        return self.u

    def state(self):
        return (0.0, 0.0, 0.0, self.rate.rate, 0.0, self.theta_d, self.h, self.s,
                float(self.relay_state), self.u)


class LinearADRC(_AxisController):
    """Linear ADRC: ``u = (w_c^2 (x1 - z1) + 2 w_c (x2 - z2) - z3) / b0``, ``b0 = a_c``,
    on the NTD profile. The ESO is the ZOH discretisation of the extended double
    integrator in current-estimator form with its three poles at ``exp(-w_o dt)``."""

    def __init__(self, cfg: ControllerConfig):
        super().__init__(cfg)
        self.ntd = TrackingDifferentiator(cfg.r_deg_s2, cfg.dt_s, cfg.ntd_mode)
        T = cfg.dt_s
        b0 = cfg.a_c_deg_s2
        self.b0 = b0
        self.T = T
        self.kp = cfg.ladrc_omega_c_rad_s ** 2
        self.kd = 2.0 * cfg.ladrc_omega_c_rad_s
        self.u_max = cfg.u_max
        self.lc = _current_estimator_gain(T, math.exp(-cfg.ladrc_omega_o_rad_s * T))
        self.z1 = self.z2 = self.z3 = 0.0   # predicted estimate x(k|k-1)
        self.c = (0.0, 0.0, 0.0)            # corrected estimate x(k|k)

    def _reset(self, y: float) -> None:
        self.ntd.reset(y, 0.0)
        self.z1, self.z2, self.z3 = y, 0.0, 0.0
        self.c = (y, 0.0, 0.0)

    def _disturbance(self):
        return self.z3

    def _set_disturbance(self, z3):
        self.z3 = z3
        self.c = (self.c[0], self.c[1], z3)

    def _rate(self):
        return self.z2

    def _set_rate(self, rate):
        self.z2 = rate
        self.c = (self.c[0], rate, self.c[2])
        self.ntd.x2 = rate

    def hold(self, u: float) -> None:
        # the prediction x(k+1|k) made with the computed command, made again with the held
        u = float(u)
        c1, c2, c3 = self.c
        T, bu = self.T, self.b0 * u
        self.z1 = c1 + T * c2 + 0.5 * T * T * (c3 + bu)
        self.z2 = c2 + T * (c3 + bu)
        self.u = u

    def step(self, setpoint_deg: float, measured_deg) -> float:
        if not self.started:
            self.reset(measured_deg)
        x1, x2 = self.ntd.step(setpoint_deg)
        l1, l2, l3 = self.lc
        # no new sample: the prediction stands (innovation zero)
        r = 0.0 if measured_deg is None else measured_deg - self.z1
        c1, c2, c3 = self.z1 + l1 * r, self.z2 + l2 * r, self.z3 + l3 * r
        u = (self.kp * (x1 - c1) + self.kd * (x2 - c2) - c3) / self.b0
        u = _clip(u, self.u_max)
        T, bu = self.T, self.b0 * u
        self.z1 = c1 + T * c2 + 0.5 * T * T * (c3 + bu)
        self.z2 = c2 + T * (c3 + bu)
        self.z3 = c3
        self.c = (c1, c2, c3)
        self.u = u
        return u

    def state(self):
        n = self.ntd
        c1, c2, c3 = self.c
        return (n.x1, n.x2, c1, c2, c3, 0.0, 0.0, 0.0, 0.0, self.u)


def _current_estimator_gain(T: float, p: float):
    """Gain ``Lc`` of ``x(k|k) = x(k|k-1) + Lc (y - C x(k|k-1))`` placing all three poles of
    ``Ad - Ad Lc C`` at ``p``, for ``Ad = [[1,T,T^2/2],[0,1,T],[0,0,1]]``, ``C = [1,0,0]``.

    Derivation: the predictor gain is ``L = Ad Lc``; matching the coefficients of
    ``det(zI - Ad + L C)`` with ``(z - p)^3`` gives three linear equations in ``L``, solved
    below (checked against numpy's eigenvalues in the tests)."""
    # det(zI - (Ad - L C)) for L = (l1, l2, l3):
    #   z^3 + (l1 - 3) z^2 + (3 - 2 l1 + T l2 + T^2/2 l3) z + (l1 - 1 - T l2 + T^2/2 l3)
    # equate with z^3 - 3p z^2 + 3p^2 z - p^3
    l1 = 3.0 - 3.0 * p
    # a1 := 3 - 2 l1 + T l2 + T^2/2 l3 = 3 p^2 ; a0 := l1 - 1 - T l2 + T^2/2 l3 = -p^3
    s = 3.0 * p * p - 3.0 + 2.0 * l1            # T l2 + T^2/2 l3
    d = -p ** 3 - l1 + 1.0                        # -T l2 + T^2/2 l3
    l3 = (s + d) / (T * T)
    l2 = (s - d) / (2.0 * T)
    # Lc = Ad^-1 L ; Ad^-1 = [[1,-T,T^2/2],[0,1,-T],[0,0,1]]
    return (l1 - T * l2 + 0.5 * T * T * l3, l2 - T * l3, l3)


class PIDController(_AxisController):
    """PID on the NTD profile with the measured rate from a filtered derivative.

    ``u = (3w^2 e + w^3 int(e) + 3w (x2 - y_dot)) / a_c`` places the nominal closed loop's
    poles at a triple ``-w``. The integrator only runs while the output is not saturated
    in the direction the error pushes (conditional integration)."""

    def __init__(self, cfg: ControllerConfig):
        super().__init__(cfg)
        w = cfg.pid_omega_rad_s
        self.kp, self.ki, self.kd = 3.0 * w * w, w ** 3, 3.0 * w
        self.ntd = TrackingDifferentiator(cfg.r_deg_s2, cfg.dt_s, cfg.ntd_mode)
        self.rate = _RateFilter(cfg.rate_filter_hz, cfg.dt_s)
        self.inv_ac = 1.0 / cfg.a_c_deg_s2
        self.u_max = cfg.u_max
        self.dt = cfg.dt_s
        self.integral = 0.0

    def _reset(self, y: float) -> None:
        self.ntd.reset(y, 0.0)
        self.rate.reset(y)
        self.integral = 0.0

    def _rate(self):
        return self.rate.rate

    def _set_rate(self, rate):
        self.rate.rate = rate
        self.ntd.x2 = rate

    def step(self, setpoint_deg: float, measured_deg) -> float:
        if not self.started:
            self.reset(measured_deg)
        x1, x2 = self.ntd.step(setpoint_deg)
        if measured_deg is None:                  # no new sample: extrapolate
            measured_deg = self.rate.predict()
        yd = self.rate.step(measured_deg)
        e = x1 - measured_deg
        raw = (self.kp * e + self.ki * (self.integral + e * self.dt) + self.kd * (x2 - yd))
        u = raw * self.inv_ac
        if abs(u) < self.u_max or (u > 0.0) != (e > 0.0):
            self.integral += e * self.dt
        u = _clip((self.kp * e + self.ki * self.integral + self.kd * (x2 - yd)) * self.inv_ac,
                  self.u_max)
        self.u = u
        return u

    def state(self):
        n = self.ntd
        return (n.x1, n.x2, 0.0, self.rate.rate, 0.0, 0.0, 0.0, 0.0, 0.0, self.u)


def make_axis_controller(cfg: ControllerConfig):
    """The controller ``cfg.controller_type`` names, built from ``cfg``."""
    t = cfg.controller_type
    if t == "enhanced":
        return EnhancedADRC(cfg)
    if t == "literal":
        return EnhancedADRC(cfg, literal=True)
    if t == "relay":
        return BaselineRelay(cfg)
    if t == "relay_rate":
        return BaselineRelay(cfg, rate=True)
    if t == "ladrc":
        return LinearADRC(cfg)
    if t == "pid":
        return PIDController(cfg)
    raise AssertionError(f"unreachable: {t} passed validation")  # pragma: no cover


__all__ = ["EnhancedADRC", "BaselineRelay", "LinearADRC", "PIDController",
           "make_axis_controller", "STATE_FIELDS", "CONTROLLER_TYPES"]
