# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Actuator of one axis: torque saturation and optional first-order lag, or an on/off
(relay) actuator with a minimum on-time. ``gain`` is the delivered torque per commanded
torque (1: the model is right; the robustness campaign varies it as authority mismatch);
saturation applies to the delivered torque."""
import math


class Actuator:
    def __init__(self, mode, limit_nm, lag_s, relay_torque_nm, min_on_s, dt_s, gain=1.0):
        self.mode = mode
        self.gain = gain
        self.limit = limit_nm
        self.alpha = 1.0 - math.exp(-dt_s / lag_s) if lag_s > 0.0 else 1.0
        self.relay_torque = relay_torque_nm
        self.min_on = min_on_s
        self.dt = dt_s
        self.reset()

    def reset(self):
        self.torque = 0.0        # torque delivered now [N m]
        self.command = 0.0       # torque (or relay state) asked for
        self.state = 0           # relay mode: state being held
        self.held = 0.0          # relay mode: time the state has been held [s]

    def step(self) -> float:
        """Advance one substep; returns the delivered torque."""
        if self.mode == "relay":
            want = 1 if self.command > 0.5 else (-1 if self.command < -0.5 else 0)
            self.held += self.dt
            if want != self.state and (self.state == 0 or self.held >= self.min_on):
                self.state = want
                self.held = 0.0
            target = self.state * self.relay_torque
        else:
            target = self.command
        target = self.gain * target
        target = max(-self.limit, min(self.limit, target))
        self.torque += self.alpha * (target - self.torque)
        return self.torque
