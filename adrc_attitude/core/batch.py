# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Every controller of :mod:`adrc_attitude.core.controllers`, for many runs at once.

One :class:`BatchController` steps ``runs x axes`` controllers of one type as numpy arrays
of shape ``(runs, axes)``. Each run has its own :class:`ControllerConfig` (so a tuning tool
can vary gains across the batch); the runs must share the type, the NTD mode, the output
mode, ``compensate`` and ``rate_hz``. The arithmetic follows the scalar classes operation
for operation, and the first step is bumpless in the same way (:meth:`reset` on the first
measurement), so run ``i`` matches the scalar controller built from ``cfgs[i]`` to rounding
(``test/test_batch.py``).
"""
import math

import numpy as np

from .config import ControllerConfig
from .controllers import _current_estimator_gain

SHARED = ("controller_type", "ntd_mode", "output_mode", "compensate", "rate_hz")


def _col(cfgs, f):
    return np.array([f(c) for c in cfgs], dtype=float)[:, None]


def _power_of(alpha):
    """``ae -> ae ** alpha`` per run; the exponents 1 and 1/2 as
    the exact operations, chosen once."""
    if np.all(alpha == 1.0):
        return lambda ae: ae
    if np.all(alpha == 0.5):
        return np.sqrt
    return lambda ae: np.power(ae, alpha)


class _Fhan:
    """The NTD (fhan or sign) of every run."""

    def __init__(self, cfgs, dt):
        self.r = _col(cfgs, lambda c: c.r_deg_s2)
        self.h = dt
        self.d = self.r * dt
        self.d0 = dt * self.d
        self.sign_mode = cfgs[0].ntd_mode == "sign"

    def reset(self, x1):
        self.x1 = np.array(x1, dtype=float)
        self.x2 = np.zeros_like(self.x1)

    def step(self, v):
        x1, x2, r, h = self.x1, self.x2, self.r, self.h
        if self.sign_mode:
            sw = (x1 - v) + x2 * np.abs(x2) / (2.0 * r)
            acc = np.where(sw > 0.0, -r, np.where(sw < 0.0, r, 0.0))
        else:
            d, y = self.d, (x1 - v) + h * x2
            big = np.abs(y) > self.d0
            a0 = np.sqrt(d * d + 8.0 * r * np.abs(y))
            a = np.where(big, x2 + 0.5 * (a0 - d) * np.where(y > 0.0, 1.0, -1.0), x2 + y / h)
            acc = np.where(np.abs(a) > d, np.where(a > 0.0, -r, r), -r * a / d)
        self.x1 = x1 + h * x2
        self.x2 = x2 + h * acc
        return self.x1, self.x2


def _relay(state, e, th, hyst):
    """SchmittRelay.step for every run."""
    off = (1.0 - hyst) * th
    return np.where(e >= th, 1.0, np.where(e <= -th, -1.0, np.where(
        ((state == 1.0) & (e <= off)) | ((state == -1.0) & (e >= -off)), 0.0, state)))


class BatchController:
    def __init__(self, cfgs):
        cfgs = list(cfgs)
        if not cfgs or not all(isinstance(c, ControllerConfig) for c in cfgs):
            raise ValueError("batch controller: needs a non-empty list of ControllerConfig")
        for name in SHARED:
            v = getattr(cfgs[0], name)
            for i, c in enumerate(cfgs):
                if getattr(c, name) != v:
                    raise ValueError(f"batch controller: run {i} has {name}="
                                     f"{getattr(c, name)!r}, run 0 {v!r}; every run of a "
                                     f"batch must share {', '.join(SHARED)}")
        c0 = cfgs[0]
        self.kind = c0.controller_type
        self.dt = dt = c0.dt_s
        col = lambda f: _col(cfgs, f)  # noqa: E731
        self.u_max = col(lambda c: c.u_max)
        self.inv_ac = col(lambda c: 1.0 / c.a_c_deg_s2)
        self.a_c = col(lambda c: c.a_c_deg_s2)
        if self.kind in ("enhanced", "literal", "ladrc", "pid"):
            self.ntd = _Fhan(cfgs, dt)
        if self.kind in ("enhanced", "literal"):
            self.b01, self.b02, self.b03 = (col(lambda c, i=i: c.neso_gains[i])
                                            for i in range(3))
            self.delta = col(lambda c: c.delta_deg)
            self.powers = [_power_of(col(lambda c, k=k: getattr(c, k)))
                           for k in ("fal_alpha1", "fal_alpha2", "fal_alpha3")]
            self.k_lin = [col(lambda c, k=k: c.delta_deg ** (getattr(c, k) - 1.0))
                          for k in ("fal_alpha1", "fal_alpha2", "fal_alpha3")]
            self.theta_d0 = col(lambda c: c.theta_d0_deg)
            self.k_d = col(lambda c: c.k_d_deg_per_deg_s2)
            self.theta_d_max = col(lambda c: c.theta_d_max_deg)
            self.h0 = col(lambda c: c.h0)
            self.e_max = col(lambda c: c.e_max_deg)
            self.tau = 0.0 if self.kind == "literal" else col(lambda c: c.switching_tau_s)
            self.relay_out = c0.output_mode == "relay"
            self.compensate = c0.compensate
        if self.kind in ("relay", "relay_rate", "pid"):
            self.rf_a = col(lambda c: math.exp(-2.0 * math.pi * c.rate_filter_hz * c.dt_s))
        if self.kind in ("relay", "relay_rate"):
            self.tau = col(lambda c: c.relay_tau_s) if self.kind == "relay_rate" else 0.0
            self.theta_d = col(lambda c: c.relay_theta_d_deg)
            self.h = col(lambda c: c.relay_h)
        if self.kind == "ladrc":
            self.kp = col(lambda c: c.ladrc_omega_c_rad_s ** 2)
            self.kd = col(lambda c: 2.0 * c.ladrc_omega_c_rad_s)
            lc = [_current_estimator_gain(c.dt_s, math.exp(-c.ladrc_omega_o_rad_s * c.dt_s))
                  for c in cfgs]
            self.l1, self.l2, self.l3 = (np.array([g[i] for g in lc])[:, None] for i in range(3))
        if self.kind == "pid":
            w = col(lambda c: c.pid_omega_rad_s)
            self.kp, self.ki, self.kd = 3.0 * w * w, w ** 3, 3.0 * w

    def reset(self, y):
        """Bumpless start on the measurement ``y`` (shape ``(runs, axes)``) [deg]."""
        y = np.array(y, dtype=float)
        z = np.zeros_like(y)
        self.u = z.copy()
        self.relay_state = z.copy()
        self.z3 = z.copy()
        if hasattr(self, "ntd"):
            self.ntd.reset(y)
        if self.kind in ("enhanced", "literal"):
            self.z1, self.z2 = y.copy(), z.copy()
        elif self.kind in ("relay", "relay_rate", "pid"):
            self.prev, self.rate = y.copy(), z.copy()
            self.integral = z.copy()
        elif self.kind == "ladrc":
            self.z1, self.z2 = y.copy(), z.copy()
            self.c = (y.copy(), z.copy(), z.copy())

    # the state of each kind, for a step that only some runs take (step_masked)
    STATE = {"adrc": ("z1", "z2", "z3", "u", "relay_state"),
             "relay": ("prev", "rate", "u", "relay_state"),
             "ladrc": ("z1", "z2", "z3", "u", "c"),
             "pid": ("prev", "rate", "integral", "u")}

    def _family(self):
        return ("adrc" if self.kind in ("enhanced", "literal")
                else "relay" if self.kind.startswith("relay") else self.kind)

    def step_masked(self, sp, y, active, fresh):
        """One step of the runs where ``active`` (shape ``(runs, 1)``); where ``fresh`` is
        false the step takes no measurement and only predicts (the scalar controllers'
        ``step(sp, None)``). The other runs keep their state."""
        fam = self._family()
        if fam in ("adrc", "ladrc"):
            y = np.where(fresh, y, self.z1)
        else:
            y = np.where(fresh, y, self.prev + self.rate * self.dt)
        keep = [(n, getattr(self, n)) for n in self.STATE[fam]]
        if hasattr(self, "ntd"):
            keep += [("ntd.x1", self.ntd.x1), ("ntd.x2", self.ntd.x2)]
        self.step(sp, y)
        for n, old in keep:
            obj, attr = (self.ntd, n[4:]) if n.startswith("ntd.") else (self, n)
            setattr(obj, attr, np.where(active, getattr(obj, attr), old))
        return self.u

    def hold_masked(self, mask, held):
        """Where ``mask``: the actuator holds ``held`` through the next step instead of
        the command just computed (the scalar controllers' ``hold``)."""
        if self.kind == "ladrc":
            c1, c2, c3 = self.c
            T, bu = self.dt, self.a_c * held
            self.z1 = np.where(mask, c1 + T * c2 + 0.5 * T * T * (c3 + bu), self.z1)
            self.z2 = np.where(mask, c2 + T * (c3 + bu), self.z2)
        self.u = np.where(mask, held, self.u)

    def _rate(self, y):
        raw = (y - self.prev) / self.dt
        self.prev = y
        self.rate = self.rf_a * self.rate + (1.0 - self.rf_a) * raw
        return self.rate

    def step(self, sp, y):
        """One control step of every run; returns ``u`` (shape ``(runs, axes)``)."""
        return getattr(self, "_step_" + self._family())(sp, y)

    def _step_adrc(self, sp, y):
        x1, x2 = self.ntd.step(sp)
        h, d = self.dt, self.delta
        z1, z2, z3 = self.z1, self.z2, self.z3
        e1 = z1 - y
        ae = np.abs(e1)
        inside = ae <= d
        f1, f2, f3 = (np.where(inside, e1 * k, np.copysign(pw(ae), e1))
                      for k, pw in zip(self.k_lin, self.powers))
        self.z1 = z1 + h * (z2 + self.b01 * f1)
        self.z2 = z2 + h * (z3 + self.b02 * f2 + self.a_c * self.u)
        self.z3 = z3 = z3 + h * (self.b03 * f3)
        e = x1 - self.z1
        th = np.minimum(self.theta_d0 + self.k_d * np.abs(z3), self.theta_d_max)
        hy = np.maximum(self.h0 * (1.0 - np.abs(e) / self.e_max), 0.0)
        s = e + self.tau * (x2 - self.z2)
        rel = self.relay_state = _relay(self.relay_state, s, th, hy)
        if self.relay_out:
            u = rel * self.u_max
        else:
            u = rel - z3 * self.inv_ac if self.compensate else rel
            u = np.clip(u, -self.u_max, self.u_max)
        self.u = u
        return u

    def _step_relay(self, sp, y):
        yd = self._rate(y)
        s = (sp - y) - self.tau * yd
        rel = self.relay_state = _relay(self.relay_state, s, self.theta_d, self.h)
        self.u = rel * self.u_max
        return self.u

    def _step_ladrc(self, sp, y):
        x1, x2 = self.ntd.step(sp)
        r = y - self.z1
        c1, c2, c3 = self.z1 + self.l1 * r, self.z2 + self.l2 * r, self.z3 + self.l3 * r
        u = (self.kp * (x1 - c1) + self.kd * (x2 - c2) - c3) / self.a_c
        u = np.clip(u, -self.u_max, self.u_max)
        T = self.dt
        bu = self.a_c * u
        self.z1 = c1 + T * c2 + 0.5 * T * T * (c3 + bu)
        self.z2 = c2 + T * (c3 + bu)
        self.z3 = c3
        self.c = (c1, c2, c3)
        self.u = u
        return u

    def _step_pid(self, sp, y):
        x1, x2 = self.ntd.step(sp)
        yd = self._rate(y)
        e = x1 - y
        dt = self.dt
        raw = self.kp * e + self.ki * (self.integral + e * dt) + self.kd * (x2 - yd)
        u = raw * self.inv_ac
        run = (np.abs(u) < self.u_max) | ((u > 0.0) != (e > 0.0))
        self.integral = np.where(run, self.integral + e * dt, self.integral)
        u = np.clip((self.kp * e + self.ki * self.integral + self.kd * (x2 - yd)) * self.inv_ac,
                    -self.u_max, self.u_max)
        self.u = u
        return u
