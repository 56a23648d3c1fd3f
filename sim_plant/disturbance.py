# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""External disturbance profile of one axis, as angular acceleration [rad/s^2].

bias + sinusoid + seeded band-limited noise (first-order Gauss-Markov, exact discretisation,
started stationary; draws from :mod:`sim_plant.noise`) + scheduled steps and impulses.
Coulomb friction depends on the state, so it lives in the dynamics, not here.
"""
import math

from .noise import NormalStream

DEG = math.pi / 180.0


class DisturbanceProfile:
    def __init__(self, cfg, dt_s: float, seed: int, active: bool = True):
        k = DEG if active else 0.0
        self.bias = cfg.bias_deg_s2 * k
        self.amp = cfg.sine_amp_deg_s2 * k
        self.w = 2.0 * math.pi * cfg.sine_freq_hz
        self.noise_rms = cfg.noise_rms_deg_s2 * k
        self.a = math.exp(-2.0 * math.pi * cfg.noise_bandwidth_hz * dt_s)
        self.b = math.sqrt(1.0 - self.a * self.a)
        self.events = [(t, d, m * k) for t, d, m in zip(cfg.event_times_s, cfg.event_durations_s,
                                                        cfg.event_magnitudes_deg_s2)]
        self.rng = NormalStream(seed)
        self.noise = self.noise_rms * self.rng.next() if self.noise_rms else 0.0

    def step(self, t: float) -> float:
        """Disturbance at time ``t``; advances the noise by one substep."""
        a = self.bias
        if self.amp:
            a += self.amp * math.sin(self.w * t)
        if self.noise_rms:
            a += self.noise
            self.noise = self.a * self.noise + self.b * self.noise_rms * self.rng.next()
        for t0, d, m in self.events:
            if t >= t0 and (d <= 0.0 or t < t0 + d):
                a += m
        return a
