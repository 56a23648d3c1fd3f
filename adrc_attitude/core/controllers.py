# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The per-axis controllers: the paper's enhanced ADRC and the comparators of docs/SCENARIOS.md.

Each law is written once, in :mod:`adrc_attitude.core.kernel`; this module turns a
:class:`ControllerConfig` into the kernel's parameters (:func:`params`) and wraps one axis
as an :class:`AxisController`: ``step(setpoint_deg, measured_deg) -> u`` (the normalised
command applied and fed back to its own observer), ``reset(measured_deg)`` (bumpless) and
``state()`` (the signals of :data:`STATE_FIELDS`, 0.0 where a law has none).

- ``enhanced``: NTD -> NESO -> adaptive deadband/hysteresis relay on ``s = e + tau*e_dot``
  plus compensation ``-z3/a_c`` (docs/MATH.md section 5); ``literal``: the paper's switching
  on ``s = e`` alone, kept to show that it overshoots and limit-cycles.
- ``relay``, ``relay_rate``: the baseline relay of paper section 3, the second with a rate
  term.

``ladrc`` is linear ADRC (Gao's bandwidth tuning), ``pid`` PID on the NTD profile."""
import math

import numpy as np

from . import kernel as K
from .config import CONTROLLER_TYPES, OBSERVERS, ControllerConfig
from .kernel import STATE_FIELDS

assert K.KINDS == CONTROLLER_TYPES, (K.KINDS, CONTROLLER_TYPES)


def params(cfg: ControllerConfig) -> np.ndarray:
    """The kernel's parameter vector of one axis (``kernel.P_*``) for ``cfg``."""
    p = np.zeros(K.NP)
    kind = cfg.controller_type
    dt = cfg.dt_s
    p[K.P_KIND] = K.KINDS.index(kind)
    p[K.P_DT] = dt
    p[K.P_UMAX] = cfg.u_max
    p[K.P_AC] = cfg.a_c_deg_s2
    p[K.P_INV_AC] = 1.0 / cfg.a_c_deg_s2
    p[K.P_R] = cfg.r_deg_s2
    p[K.P_NTD_SIGN] = cfg.ntd_mode == "sign"
    if kind in ("enhanced", "literal"):
        p[K.P_BETA1], p[K.P_BETA2], p[K.P_BETA3] = cfg.neso_gains
        d = cfg.delta_deg
        p[K.P_DELTA] = d
        alphas = (cfg.fal_alpha1, cfg.fal_alpha2, cfg.fal_alpha3)
        p[K.P_FAL_ALPHA1], p[K.P_FAL_ALPHA2], p[K.P_FAL_ALPHA3] = alphas
        p[K.P_FAL_SLOPE1], p[K.P_FAL_SLOPE2], p[K.P_FAL_SLOPE3] = (d ** (a - 1.0) for a in alphas)
        p[K.P_THETA_D0] = cfg.theta_d0_deg
        p[K.P_K_D] = cfg.k_d_deg_per_deg_s2
        p[K.P_THETA_D_MAX] = cfg.theta_d_max_deg
        p[K.P_H0] = cfg.h0
        p[K.P_EMAX] = cfg.e_max_deg
        p[K.P_TAU] = 0.0 if kind == "literal" else cfg.switching_tau_s
        relay_out = cfg.output_mode == "relay"
        p[K.P_RELAY_OUTPUT] = relay_out
        # compensation and the fine stage act on the proportional command only: resolved
        # here, so the kernel's pulse stage reads them without asking for the actuator
        p[K.P_COMPENSATE] = bool(cfg.compensate) and not relay_out
        # the designed-pulse stage or the trigger (the literal paper: its trigger)
        p[K.P_PULSE_BAND] = cfg.pulse_band_deg if cfg.uses_pulses else 0.0
        if kind == "enhanced" and not relay_out:  # the fine stage (0: the paper's law)
            w = cfg.fine_omega_c_rad_s
            p[K.P_FINE_KP], p[K.P_FINE_KD] = w * w, 2.0 * w
            p[K.P_FINE_FF] = 1.0 if w > 0.0 else 0.0
        tf = cfg.pulse_filter_s
        p[K.P_PULSE_FILTER_A] = 1.0 - math.exp(-dt / tf) if tf > 0.0 else 1.0
    if kind in ("relay", "relay_rate", "pid"):
        p[K.P_RATE_FILTER_A] = math.exp(-2.0 * math.pi * cfg.rate_filter_hz * dt)
    if kind in ("relay", "relay_rate"):
        p[K.P_TAU] = cfg.relay_tau_s if kind == "relay_rate" else 0.0
        p[K.P_RELAY_THETA_D] = cfg.relay_theta_d_deg
        p[K.P_RELAY_H] = cfg.relay_h
    if kind == "ladrc":
        p[K.P_KP] = cfg.ladrc_omega_c_rad_s ** 2
        p[K.P_KD] = 2.0 * cfg.ladrc_omega_c_rad_s
        p[K.P_LESO_L1], p[K.P_LESO_L2], p[K.P_LESO_L3] = _current_estimator_gain(
            dt, math.exp(-cfg.ladrc_omega_o_rad_s * dt))
    if kind == "pid":
        w = cfg.pid_omega_rad_s
        p[K.P_KP], p[K.P_KI], p[K.P_KD] = 3.0 * w * w, w ** 3, 3.0 * w
    return p


def uses_applied(cfg: ControllerConfig) -> bool:
    """Whether ``cfg``'s observer integrates the applied command (``observer_input:
    applied``, and a controller with an observer: enhanced, literal, ladrc)."""
    return cfg.observer_input == "applied" and cfg.controller_type in OBSERVERS


class AxisController:
    """One axis of the controller ``cfg.controller_type`` names: its parameter and state
    vectors, stepped by the kernel. The first step resets on the measurement."""

    __slots__ = ("cfg", "kind", "p", "s", "_out", "uses_applied")

    def __init__(self, cfg: ControllerConfig):
        self.cfg = cfg
        self.kind = cfg.controller_type
        #: its observer integrates the drive's reported torque where a sample carries one
        self.uses_applied = uses_applied(cfg)
        self.p = params(cfg)
        self.s = np.zeros(K.NS)
        self._out = np.zeros(len(STATE_FIELDS))

    @property
    def started(self) -> bool:
        return self.s[K.S_STARTED] != 0.0

    @property
    def u(self) -> float:
        """The command of the last step (or the one :meth:`hold` set)."""
        return float(self.s[K.S_U])

    @property
    def relay_state(self) -> int:
        return int(self.s[K.S_RELAY])

    @property
    def restorable(self) -> bool:
        """Whether :meth:`restore` can resume it from recorded :meth:`state` rows (the
        enhanced and literal controllers record their whole state)."""
        return self.kind in ("enhanced", "literal")

    def reset(self, measured_deg: float, keep_disturbance: bool = False,
              keep_rate: bool = False) -> None:
        """Restart on ``measured_deg``. With ``keep_disturbance`` the observer keeps its
        disturbance estimate (after a short feedback loss: the disturbance did not go away,
        and relearning it through the slow z3 pole takes seconds). With ``keep_rate`` the
        rate estimate is kept too and the reference profile restarts from it, not from
        rest: after a short loss mid-manoeuvre the axis is still moving."""
        K.reset(self.p, self.s, float(measured_deg), bool(keep_disturbance), bool(keep_rate))

    def step(self, setpoint_deg: float, measured_deg) -> float:
        """One step; ``measured_deg`` None: no new sample, the step predicts."""
        if measured_deg is None:
            if not self.started:
                raise ValueError("controller: the first step needs a measurement")
            return K.step(self.p, self.s, float(setpoint_deg), 0.0, False)
        return K.step(self.p, self.s, float(setpoint_deg), float(measured_deg), True)

    def hold(self, u: float) -> None:
        """The actuator holds ``u`` through the next step instead of the command this step
        computed (a catch-up step whose command is never sent, a stall): the observer,
        where there is one, integrates what was applied."""
        K.hold(self.p, self.s, float(u))

    def plan(self, setpoint_deg: float, n: int):
        """The commands of the next ``n`` periods (the last one first) as this controller
        predicts them with no new sample: the plan a drive follows through a stall."""
        out = np.empty(int(n))
        K.predict(self.p, self.s, float(setpoint_deg), out)
        return out

    def state(self):
        K.state_fields(self.p, self.s, self._out)
        return tuple(self._out.tolist())

    def restore(self, state) -> None:
        """Resume from a tuple that :meth:`state` returned (enhanced and literal: it holds
        their whole internal state, so the next step is the one that would have followed)."""
        if not self.restorable:
            raise ValueError(f"controller: a '{self.kind}' controller cannot be resumed from "
                             "its recorded state")
        K.restore(self.p, self.s, np.asarray(state, dtype=float))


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


def make_axis_controller(cfg: ControllerConfig) -> AxisController:
    """The controller ``cfg.controller_type`` names, built from ``cfg``."""
    if not isinstance(cfg, ControllerConfig):
        raise TypeError(f"make_axis_controller: needs a ControllerConfig, got {type(cfg)}")
    return AxisController(cfg)


__all__ = ["AxisController", "params", "make_axis_controller", "STATE_FIELDS",
           "CONTROLLER_TYPES"]
