# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Encoder model: transport delay, Gaussian noise, then quantisation (in that order, as
a digital encoder read over a bus would add them)."""
import collections
import math

from .noise import NormalStream


class Sensor:
    def __init__(self, noise_rad, quant_rad, rate_noise_rad_s, delay_steps, seed, rate_seed):
        self.noise = noise_rad
        self.quant = quant_rad
        self.rate_noise = rate_noise_rad_s
        self.buf = collections.deque(maxlen=delay_steps + 1)
        self.rng = NormalStream(seed)
        self.rate_rng = NormalStream(rate_seed)

    def reset(self, angle, rate):
        self.buf.clear()
        self.buf.append((angle, rate))

    def push(self, angle, rate):
        """Record the true state of one substep (the delay line runs at the substep)."""
        self.buf.append((angle, rate))

    def read(self):
        """``(angle, rate)`` as the sensor reports them now."""
        angle, rate = self.buf[0]
        if self.noise:
            angle += self.noise * self.rng.next()
        if self.quant:
            angle = self.quant * math.floor(angle / self.quant + 0.5)
        if self.rate_noise:
            rate += self.rate_noise * self.rate_rng.next()
        return angle, rate
