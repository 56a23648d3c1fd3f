# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant of :mod:`sim_plant.plant`, for many runs at once: every state is a numpy array
of shape ``(runs, axes)`` and one :meth:`BatchPlant.substep` advances every run.

Each run has its own :class:`PlantConfig` (inertia, torque limit and gain, noise,
quantisation, delay, disturbance, seed), so a Monte Carlo campaign is a list of configs.
The runs must agree on what shapes the arrays and the clock: axes, dynamics, plant and
sensor rates, actuator mode, disturbance axes and the number of disturbance events.

The arithmetic is the scalar plant's, operation for operation, and the noise comes from the
same counter-based streams (:mod:`sim_plant.noise`), so run ``i`` of a batch is what
``Plant(cfgs[i])`` computes; ``test/test_batch.py`` checks it.
"""
import math

import numpy as np

from .config import AXES, PlantConfig
from .disturbance import DEG
from .noise import key_hash_array, normal_array
from .plant import stream_keys

SHARED = ("axes", "dynamics", "plant_rate_hz", "sensor_rate_hz", "actuator_mode",
          "disturbance_axes")


def _shared(cfgs, name):
    v = getattr(cfgs[0], name)
    for i, c in enumerate(cfgs):
        if getattr(c, name) != v:
            raise ValueError(f"batch plant: run {i} has {name}={getattr(c, name)!r}, run 0 "
                             f"{v!r}; every run of a batch must share {', '.join(SHARED)}")
    return v


class BatchPlant:
    def __init__(self, cfgs):
        cfgs = list(cfgs)
        if not cfgs or not all(isinstance(c, PlantConfig) for c in cfgs):
            raise ValueError("batch plant: needs a non-empty list of PlantConfig")
        self.cfgs = cfgs
        for name in SHARED:
            _shared(cfgs, name)
        c0 = cfgs[0]
        self.axes = tuple(c0.axes)
        self.B, self.n = len(cfgs), len(self.axes)
        self.h = h = c0.substep_s
        self.coupled = c0.dynamics == "coupled"
        self.relay_mode = c0.actuator_mode == "relay"
        self.sensor_every = max(1, int(round(c0.plant_rate_hz / c0.sensor_rate_hz)))
        col = lambda f: np.array([f(c) for c in cfgs], dtype=float)[:, None]  # noqa: E731
        per_axis = lambda name: np.array([getattr(c, name) for c in cfgs], dtype=float)  # noqa
        active = np.array([[a in c0.disturbance_axes for a in self.axes]], dtype=float)
        self.inertia = per_axis("inertia_kgm2")
        self.limit = per_axis("torque_limit_nm")
        self.relay_torque = per_axis("relay_torque_nm")
        self.gain = col(lambda c: c.torque_gain)
        self.initial = per_axis("initial_deg") * DEG
        # disturbance (DisturbanceProfile): zero on axes outside disturbance_axes
        k = DEG * active
        self.bias = col(lambda c: c.bias_deg_s2) * k
        self.amp = col(lambda c: c.sine_amp_deg_s2) * k
        self.w = col(lambda c: 2.0 * math.pi * c.sine_freq_hz)
        self.noise_rms = col(lambda c: c.noise_rms_deg_s2) * k
        self.na = col(lambda c: math.exp(-2.0 * math.pi * c.noise_bandwidth_hz * h))
        self.nb = np.sqrt(1.0 - self.na * self.na)
        self.coulomb = col(lambda c: c.coulomb_deg_s2) * k
        ne = len(c0.event_times_s)
        if any(len(c.event_times_s) != ne for c in cfgs):
            raise ValueError("batch plant: every run must have the same number of events")
        ev = lambda name: np.array([getattr(c, name) for c in cfgs], dtype=float).reshape(  # noqa
            self.B, 1, ne)
        self.ev_t0, self.ev_d = ev("event_times_s"), ev("event_durations_s")
        self.ev_m = ev("event_magnitudes_deg_s2") * k[:, :, None]
        # sensor
        self.s_noise = col(lambda c: c.sensor_noise_deg * DEG)
        self.s_quant = col(lambda c: c.sensor_quantisation_deg * DEG)
        self.q_safe = np.where(self.s_quant > 0.0, self.s_quant, 1.0)
        self.delay = np.array([int(round(c.sensor_delay_s / h)) for c in cfgs])[:, None] \
            * np.ones((1, self.n), dtype=int)
        self.D = int(self.delay.max())
        # actuator
        lag = col(lambda c: c.actuator_lag_s)
        self.alpha = np.where(lag > 0.0, 1.0 - np.exp(-h / np.where(lag > 0, lag, 1.0)), 1.0)
        self.min_on = col(lambda c: c.min_on_time_s)
        self.no_lag = bool(np.all(self.alpha == 1.0))
        # what is absent from every run is skipped (adding an exact 0.0 changes nothing)
        self.any_sine = bool(np.any(self.amp))
        self.any_noise = bool(np.any(self.noise_rms))
        self.has_c = self.coulomb > 0.0
        self.any_c = bool(np.any(self.has_c))
        shared_ev = bool(np.all(self.ev_t0 == self.ev_t0[:1]) and np.all(
            self.ev_d == self.ev_d[:1]))
        self.shared_events = ([(float(self.ev_t0[0, 0, e]), float(self.ev_d[0, 0, e]),
                                self.ev_m[:, :, e]) for e in range(ne)] if shared_ev else None)
        keys = np.array([[stream_keys(c.seed, i) for i in range(self.n)] for c in cfgs],
                        dtype=np.int64)
        self.dist_base = key_hash_array(keys[:, :, 0])
        self.sens_base = key_hash_array(keys[:, :, 1])
        if self.coupled:
            self.body = [self.axes.index(a) for a in AXES]
        self._rows = np.arange(self.B)[:, None]
        self._cols = np.arange(self.n)[None, :]
        self.reset()

    def reset(self):
        B, n = self.B, self.n
        self.t = 0.0
        self.k = 0
        self.angle = self.initial.copy()
        self.rate = np.zeros((B, n))
        self.dist_acc = np.zeros((B, n))
        self.torque = np.zeros((B, n))
        self.injected_nm = np.zeros((B, n))
        self.any_injected = False
        self._target = None
        self.cmd = np.zeros((B, n))
        self.a_state = np.zeros((B, n))
        self.a_held = np.zeros((B, n))
        self.noise_k = 0
        self.sens_k = 0
        self.noise = (self.noise_rms * self._draw_dist()) if self.noise_rms.any() else \
            np.zeros((B, n))
        self.hist = np.empty((self.D + 1, B, n))
        self.hist[0] = self.angle
        self.pushes = 0
        self._sample()

    def _draw_dist(self):
        x = normal_array(self.dist_base, self.noise_k)
        self.noise_k += 1
        return x

    def command(self, values):
        """Torque [N m] (or relay state) per run and axis, shape ``(runs, axes)``."""
        self.cmd[...] = values
        self._target = None

    def inject(self, torques_nm):
        self.injected_nm[...] = torques_nm
        self.any_injected = bool(np.any(self.injected_nm))

    def _sample(self):
        if self.D:
            idx = np.maximum(self.pushes - self.delay, 0) % (self.D + 1)
            a = self.hist[idx, self._rows, self._cols]
        else:
            a = self.angle
        if self.s_noise.any():
            a = a + self.s_noise * normal_array(self.sens_base, self.sens_k)
            self.sens_k += 1
        if self.s_quant.any():
            a = np.where(self.s_quant > 0.0, self.s_quant * np.floor(a / self.q_safe + 0.5), a)
        self.measured = a

    def advance(self, duration_s: float) -> None:
        for _ in range(int(round(duration_s / self.h))):
            self.substep()

    def _actuator(self):
        if self.relay_mode:
            c = self.cmd
            want = np.where(c > 0.5, 1.0, np.where(c < -0.5, -1.0, 0.0))
            self.a_held += self.h
            go = (want != self.a_state) & ((self.a_state == 0.0) | (self.a_held >= self.min_on))
            self.a_state = np.where(go, want, self.a_state)
            self.a_held = np.where(go, 0.0, self.a_held)
            target = self.a_state * self.relay_torque
            target = np.clip(self.gain * target, -self.limit, self.limit)
        else:
            if self._target is None:          # the command holds until command() again
                self._target = np.clip(self.gain * self.cmd, -self.limit, self.limit)
            target = self._target
        if self.no_lag:
            self.torque = self.torque + 1.0 * (target - self.torque)
        else:
            self.torque = self.torque + self.alpha * (target - self.torque)
        return self.torque

    def substep(self):
        h, t = self.h, self.t
        ext = self.bias + self.amp * np.sin(self.w * t) if self.any_sine else self.bias
        if self.any_noise:
            ext = ext + self.noise
            self.noise = self.na * self.noise + self.nb * self.noise_rms * self._draw_dist()
        if self.shared_events is not None:
            for t0, d, m in self.shared_events:
                if t >= t0 and (d <= 0.0 or t < t0 + d):
                    ext = ext + m
        elif self.ev_m.shape[2]:
            on = (t >= self.ev_t0) & ((self.ev_d <= 0.0) | (t < self.ev_t0 + self.ev_d))
            ext = ext + np.where(on, self.ev_m, 0.0).sum(axis=2)
        if self.any_injected:
            ext = ext + self.injected_nm / self.inertia
        tq = self._actuator()
        I, w0 = self.inertia, self.rate
        if self.coupled:
            ix, iy, iz = self.body
            extra = np.empty_like(w0)
            extra[:, ix] = (I[:, iy] - I[:, iz]) * w0[:, iy] * w0[:, iz] / I[:, ix]
            extra[:, iy] = (I[:, iz] - I[:, ix]) * w0[:, iz] * w0[:, ix] / I[:, iy]
            extra[:, iz] = (I[:, ix] - I[:, iy]) * w0[:, ix] * w0[:, iy] / I[:, iz]
            acc = tq / I + extra + ext
        else:
            extra = 0.0
            acc = tq / I + ext
        if self.any_c:
            c = self.coulomb
            rest = w0 == 0.0
            stuck = rest & (np.abs(acc) <= c)
            push = (w0 > 0.0) | (rest & (acc > 0.0))
            fr = np.where(self.has_c, np.where(stuck, -acc, np.where(push, -c, c)), 0.0)
            a_tot = acc + fr
            w1 = w0 + a_tot * h
            cross = self.has_c & ~rest & ((w1 > 0.0) != (w0 > 0.0))
            if cross.any():   # the rate crosses zero inside the substep: friction stops it
                tstop = np.where(cross, -w0 / np.where(cross, a_tot, 1.0), h)
                self.angle = self.angle + (w0 * tstop + 0.5 * a_tot * tstop * tstop)
                self.rate = np.where(cross, 0.0, w1)
            else:
                self.angle = self.angle + (w0 * h + 0.5 * a_tot * h * h)
                self.rate = w1
            self.dist_acc = ext + extra + fr
        else:
            self.angle = self.angle + (w0 * h + 0.5 * acc * h * h)
            self.rate = w0 + acc * h
            self.dist_acc = ext + extra + 0.0
        self.t = t + h
        self.k += 1
        self.pushes += 1
        if self.D:
            self.hist[self.pushes % (self.D + 1)] = self.angle
        if self.k % self.sensor_every == 0:
            self._sample()
