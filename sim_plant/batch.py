# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant of :mod:`sim_plant.plant`, for many runs at once: every state is an array of
shape ``(runs, axes)`` and one :meth:`BatchPlant.advance` advances every run, in parallel,
with the same kernel (:mod:`sim_plant.kernel`) the scalar plant runs.

Each run has its own :class:`PlantConfig` (inertia, torque limit and gain, noise,
quantisation, delay, disturbance, seed), so a Monte Carlo campaign is a list of configs.
The runs must agree on what shapes the arrays and the clock: axes, dynamics, plant and
sensor rates, actuator mode, disturbance axes and the number of disturbance events. Run
``i`` of a batch is what ``Plant(cfgs[i])`` computes, bit for bit (``test/test_batch.py``).
"""
from . import kernel as K
from .plant import SHARED, Rows

__all__ = ["BatchPlant", "SHARED"]


class BatchPlant(Rows):
    def __init__(self, cfgs):
        super().__init__(cfgs, what="batch plant")

    angle = property(lambda self: self.SS[:, :, K.X_ANGLE].copy())
    rate = property(lambda self: self.SS[:, :, K.X_RATE].copy())
    dist_acc = property(lambda self: self.SS[:, :, K.X_DACC].copy())
    torque = property(lambda self: self.SS[:, :, K.X_TORQUE].copy())
    measured = property(lambda self: self.SS[:, :, K.X_MANGLE].copy(),
                        doc="measured angle [rad], shape (runs, axes)")
    applied = property(lambda self: self.SS[:, :, K.X_APPLIED].copy(),
                       doc="the drive's mean torque setpoint over the last sample [N m]")

    def command(self, values):
        """Torque [N m] (or relay state) per run and axis, shape ``(runs, axes)``."""
        self.SS[:, :, K.X_CMD] = values

    def inject(self, torques_nm):
        self.SS[:, :, K.X_INJ] = torques_nm
