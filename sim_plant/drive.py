# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What the drive applies between commands: the rule of the plant node and of the offline
simulator's timing model, written once (pure, no ROS, no clock of its own).

A command acts from when it arrives. With no newer one the drive holds it for
``timeout_s`` and then gives zero torque. A command that comes with a plan (the torques
the controller predicts for its next periods, the command itself first) is followed period
by period instead, to the plan's end, then zero: a stall of the controller's process, or of
the plant's, no longer leaves the axis coasting through a braking manoeuvre 20 ms into it.
The rule is :func:`next_segment` (compiled; the timed batch simulator calls it directly),
:class:`Drive` its state for one plant.
"""
import numpy as np

from adrc_attitude.base.compiled import jit

# the drive's state vector
D_TIMEOUT, D_SINCE, D_PERIOD, D_TIMED_OUT, D_PLAN_LEN = range(5)
ND = 5
NOTHING, HELD = -2, -1      # next_segment's row: no command holds; the command itself


@jit()
def next_segment(d, k, k1, t0, h):
    """The run of substeps from ``k`` (before ``k1``; substep ``k`` starts at ``t0 + k h``)
    over which the drive applies one thing: ``(n, row)``, ``row`` :data:`HELD` (the
    command), a plan row, or :data:`NOTHING` (zero torque; from there on timed out)."""
    while True:
        if d[D_TIMED_OUT] != 0.0:
            return k1 - k, NOTHING
        since = d[D_SINCE]
        m = HELD
        if d[D_PLAN_LEN] == 0.0:
            end = int((since + d[D_TIMEOUT] - t0) / h + 1e-9)
        else:
            period = d[D_PERIOD]
            m = max(0, int((t0 + k * h - since) / period + 1e-9))
            end = k
            while m < d[D_PLAN_LEN]:
                end = int((since + (m + 1) * period - t0) / h + 1e-9)
                if end > k:
                    break
                m += 1
        if end <= k:
            d[D_TIMED_OUT] = 1.0
            continue
        return min(end, k1) - k, m


@jit()
def take(d, now, plan_len, period_s):
    """A command arriving at ``now``, with a plan of ``plan_len`` rows (0: none)."""
    d[D_SINCE] = now
    d[D_PLAN_LEN] = plan_len
    d[D_PERIOD] = period_s if plan_len > 0 else 0.0
    d[D_TIMED_OUT] = 0.0


class Drive:
    """The held command of one plant (all its axes), and how long it holds."""

    __slots__ = ("d", "values", "plan")

    def __init__(self, timeout_s: float):
        self.d = np.zeros(ND)
        self.d[D_TIMEOUT], self.d[D_TIMED_OUT] = float(timeout_s), 1.0
        self.values = None          # the command held (one value per plant axis)
        self.plan = None            # rows of the plan (row 0: the command), or None

    timeout_s = property(lambda self: float(self.d[D_TIMEOUT]))
    timed_out = property(lambda self: bool(self.d[D_TIMED_OUT]),
                         doc="nothing holds: zero torque")

    def take(self, values, now, plan=None, period_s=None):
        """A command (``values``, one per plant axis) arriving at ``now``; with ``plan``
        (rows like ``values``, row 0 the command itself) and its ``period_s``."""
        self.values = list(values)
        self.plan = plan
        take(self.d, float(now), 0 if plan is None else len(plan),
             0.0 if plan is None else float(period_s))

    def segments(self, k0, k1, t0, h):
        """The substeps ``k0 .. k1`` as ``(substeps, values)`` runs: what the drive applies
        in each. ``values`` None: zero torque (and from there on ``timed_out``)."""
        out = []
        k = k0
        while k < k1:
            n, m = next_segment(self.d, k, k1, float(t0), float(h))
            if m == NOTHING:
                out.append((n, None))
                break
            out.append((n, self.values if m == HELD else self.plan[m]))
            k += n
        return out
