# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""How a fixed-step controller core meets a live graph's timing (pure, no clock of its own).

The core is fixed-step: its tracking differentiator and observer advance by ``dt_s`` per
step. A live timer is late now and then, so the loop steps the core once per control
period that has elapsed, and keeps its time locked to the plant's. A measurement corrects
the observer once, on the step nearest the time it was taken; the other steps of a
catch-up, and a tick that finds no new sample, only predict: feeding one sample to several
steps would read the motion since it was taken as observer error.

The period is written once, in :mod:`adrc_attitude.core.loop_kernel`; :class:`ControlLoop`
holds one loop's arrays for the node and the timed simulator, and :func:`step_axis` steps
one axis of the ideal simulators and of a recording's rerun through the same kernel.
"""
import math

import numpy as np

from adrc_attitude.core import loop_kernel as L
from adrc_attitude.core.loop_kernel import (DRIVE_BRAKE_TAU_S, MATCH_GAP_S,  # noqa: F401
                                            MATCH_LIMIT, MAX_CATCH_UP, RESUME_KEEP_RATE_S)

NO_PLAN = np.zeros(0)      # the plan of a step that has none


def hold_periods(hold_s, dt_s):
    """Control periods an actuator holding a command for ``hold_s`` covers (None: for ever)."""
    return None if hold_s is None else max(1, int(round(hold_s / dt_s)))


def _nan_none(x):
    return None if math.isnan(x) else float(x)


def step_axis(controller, setpoint_deg, measured_deg, n, j, held=None, hold_steps=None,
              applied=None, brake=False):
    """Step ``controller`` ``n`` times; step ``j`` takes ``measured_deg``, the others only
    predict (``None``). ``held``: the command the actuator holds meanwhile (for the first
    ``hold_steps`` periods, None: all), or a sequence (the plan the drive follows, its
    command first); ``applied``: the drive's report with the sample, integrated by the step
    that takes it where the controller :attr:`uses_applied`; ``brake``: the drive brakes
    where the held command or the plan runs out (:func:`loop_kernel.step_axis`). Returns
    the last command."""
    is_plan = isinstance(held, (list, tuple)) or hasattr(held, "shape")
    mode = L.PLAN_NONE if held is None else (L.PLAN_ROWS if is_plan else L.PLAN_HELD)
    plan = np.ascontiguousarray(held, dtype=float) if is_plan else NO_PLAN
    a = np.zeros(L.NA)
    a[L.A_USES_APPLIED] = controller.uses_applied
    y = math.nan if measured_deg is None else float(measured_deg)
    if measured_deg is None and not controller.started:
        raise ValueError("controller: the first step needs a measurement")
    return L.step_axis(controller.p, controller.s, float(setpoint_deg), y, int(n), int(j), mode,
                       0.0 if is_plan or held is None else float(held), plan,
                       -1 if hold_steps is None else int(hold_steps), applied is not None,
                       0.0 if applied is None else float(applied), a, False, bool(brake))


class ControlLoop:
    """The controller node's tick without ROS (:func:`loop_kernel.tick`), so that the node
    and the simulator's timing model run the same code: stale feedback gives zero output,
    its return restarts the controllers bumplessly (keeping the disturbance estimate, and
    after a short loss the rate), late ticks catch up, each new sample corrects the
    observers once. Times are on one steady clock [s]. ``hold_s``: how long the actuator
    holds the last command (the plant node's ``command_timeout_s``; None: for ever);
    ``plan_steps`` > 0: each tick also predicts that many periods; ``match``: the input
    match (off: the step that takes a sample integrates the sample's own report)."""

    def __init__(self, controllers, dt_s, feedback_timeout_s, hold_s=None, plan_steps=0,
                 brake=False, match=True):
        self.controllers = list(controllers)
        na = len(self.controllers)
        self.hold_steps = hold_periods(hold_s, dt_s)
        self.g, self.c, self.A = L.new_state(
            na, dt_s, feedback_timeout_s, self.hold_steps, int(plan_steps), brake, match,
            uses_applied=[c.uses_applied for c in self.controllers])
        # the controllers' vectors become rows of the loop's arrays
        self.P = np.ascontiguousarray([c.p for c in self.controllers]).reshape(na, -1)
        self.S = np.ascontiguousarray([c.s for c in self.controllers]).reshape(na, -1)
        for c, p, s in zip(self.controllers, self.P, self.S):
            c.p, c.s = p, s
        self.PL = np.zeros((na, int(plan_steps)))
        self._ps = np.zeros((na, L.K.NS + 1))   # unused: the node's plans are made at once
        self._out = np.zeros(na)
        self._buf = np.zeros(na)
        self._app = np.zeros(na)

    def _g(i, doc, kind=float):
        def get(self):
            return _nan_none(self.g[i]) if kind is float else kind(self.g[i])

        def put(self, v):
            self.g[i] = (math.nan if v is None else v) if kind is float else v
        return property(get, put, doc=doc)

    feedback_at = _g(L.G_FEEDBACK_AT, "when the last good sample arrived (None: none yet)")
    taken_at = _g(L.G_TAKEN_AT, "when it was taken (its stamp; else its arrival)")
    last_tick = _g(L.G_LAST_TICK, "when the last tick ran")
    stale = _g(L.G_STALE, "feedback is stale", bool)
    epoch = _g(L.G_EPOCH, "resets so far", int)
    missed = _g(L.G_MISSED, "control periods stepped late (caught up)", int)
    steps = _g(L.G_STEPS, "steps of the last tick", int)
    sample_step = _g(L.G_SAMPLE_STEP, "the step of the last tick that took a sample", int)
    resumed = _g(L.G_RESUMED, "the last tick restarted after stale feedback", bool)
    faulted = _g(L.G_FAULTED, "the last tick's output or state was not finite", bool)
    non_finite = _g(L.G_NON_FINITE, "ticks whose output or state was not finite", int)
    del _g

    @property
    def measured(self):
        """The last good sample, degrees per axis (None: none yet)."""
        return self.A[:, L.A_MEASURED].tolist() if self.g[L.G_HAS_MEASURED] else None

    @measured.setter
    def measured(self, values):
        self.g[L.G_HAS_MEASURED] = values is not None
        if values is not None:
            self.A[:, L.A_MEASURED] = values

    @property
    def sent(self):
        """The commands the actuator holds (normalised, per axis)."""
        return self.A[:, L.A_SENT].tolist()

    @property
    def plans(self):
        """The plans the last tick sent, per axis (the command first), or None."""
        return list(self.PL) if self.g[L.G_HAS_PLANS] else None

    @property
    def applied_used(self):
        """What each sample step of the last tick integrated (None: no report was taken)."""
        return [_nan_none(x) for x in self.A[:, L.A_USED]]

    def feedback(self, measured, arrival_t, sample_t=None, applied=None):
        """A good sample; ``applied``: per axis, the command the drive reports it applied
        over the sample's interval (normalised), or None."""
        self._buf[:] = measured
        if applied is not None:
            self._app[:] = applied
        L.feedback(self.g, self.A, self._buf, float(arrival_t),
                   float(arrival_t if sample_t is None else sample_t), self._app,
                   applied is not None)

    def reset(self, keep_disturbance=False, keep_rate=False):
        """Every axis restarts on the last sample (bumpless); a new epoch."""
        L.restart(self.g, self.A, self.P, self.S, bool(keep_disturbance), bool(keep_rate))

    def fresh(self, now):
        """The last good sample was taken (its stamp) within the timeout of ``now``,
        whatever made it old: a loss of feedback, a stall of the plant, or of this loop."""
        return bool(L.fresh(self.g, self.c, float(now)))

    def tick(self, now, setpoints):
        """The commands of the tick at ``now`` (normalised, per axis), or None while
        feedback is stale; zeros where it faulted (:attr:`faulted`)."""
        self._buf[:] = setpoints
        status = L.tick(self.g, self.c, self.A, self.P, self.S, self.PL, self._ps, float(now),
                        self._buf, self._out)
        return None if status == 0 else self._out.tolist()
