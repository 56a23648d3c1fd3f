# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Every controller of :mod:`adrc_attitude.core.controllers`, for many runs at once.

One :class:`BatchController` steps ``runs x axes`` controllers with the same kernel the node
and the scalar simulator call (:mod:`adrc_attitude.core.kernel`): one parameter row and one
state row per run and axis, stepped in parallel. Each run has its own
:class:`ControllerConfig` (so a tuning tool can vary gains, even the controller type, across
the batch); the runs must share ``rate_hz``, the batch's clock. Run ``i`` is the scalar
controller built from ``cfgs[i]``, bit for bit (``test/test_batch.py``).
"""
import numpy as np

from . import kernel as K
from .config import ControllerConfig
from .controllers import params


class BatchController:
    def __init__(self, cfgs):
        cfgs = list(cfgs)
        if not cfgs or not all(isinstance(c, ControllerConfig) for c in cfgs):
            raise ValueError("batch controller: needs a non-empty list of ControllerConfig")
        for i, c in enumerate(cfgs):
            if c.rate_hz != cfgs[0].rate_hz:
                raise ValueError(f"batch controller: run {i} has rate_hz={c.rate_hz!r}, run 0 "
                                 f"{cfgs[0].rate_hz!r}; every run of a batch must share rate_hz")
        self.kind = cfgs[0].controller_type
        self.dt = cfgs[0].dt_s
        self._p_runs = np.array([params(c) for c in cfgs])
        self.B = len(cfgs)

    def reset(self, y):
        """Bumpless start on the measurement ``y`` (shape ``(runs, axes)``) [deg]."""
        y = np.array(y, dtype=float)
        self.shape = y.shape
        self.P = np.ascontiguousarray(np.repeat(self._p_runs, y.shape[1], axis=0))
        self.S = np.zeros((self.P.shape[0], K.NS))
        self._out = np.zeros(self.P.shape[0])
        K.reset_rows(self.P, self.S, y.ravel())

    def _rows(self, a, dtype=float):
        return np.ascontiguousarray(np.broadcast_to(a, self.shape), dtype=dtype).ravel()

    @property
    def u(self):
        return self.S[:, K.S_U].reshape(self.shape).copy()

    @property
    def relay_state(self):
        return self.S[:, K.S_REL].reshape(self.shape).copy()

    def step_masked(self, sp, y, active, fresh, hold_mask=None, held=None):
        """One step of the runs where ``active`` (shape ``(runs, 1)`` or ``(runs, axes)``);
        where ``fresh`` is false the step takes no measurement and only predicts (the
        scalar controllers' ``step(sp, None)``). The other runs keep their state. With
        ``hold_mask``, :meth:`hold_masked` of ``held`` first, in the same kernel pass."""
        args = (self._rows(sp), self._rows(y), self._rows(active, bool),
                self._rows(fresh, bool), self._out)
        if hold_mask is None:
            K.step_rows(self.P, self.S, *args)
        else:
            K.hold_step_rows(self.P, self.S, self._rows(hold_mask, bool), self._rows(held),
                             *args)
        return self._out.reshape(self.shape).copy()

    def hold_masked(self, mask, held):
        """Where ``mask``: the actuator holds ``held`` through the next step instead of
        the command just computed (the scalar controllers' ``hold``)."""
        K.hold_rows(self.P, self.S, self._rows(mask, bool), self._rows(held))

    def step(self, sp, y, hold_mask=None, held=None):
        """One control step of every run; returns ``u`` (shape ``(runs, axes)``)."""
        return self.step_masked(sp, y, True, True, hold_mask, held)
