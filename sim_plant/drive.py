# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What the drive applies between commands: the rule of the plant node and of the offline
simulator's timing model, written once (pure, no ROS, no clock of its own).

A command acts from when it arrives. With no newer one the drive holds it for
``timeout_s`` and then gives zero torque. A command that comes with a plan (the torques
the controller predicts for its next periods, the command itself first) is followed period
by period instead, to the plan's end, then zero: a stall of the controller's process, or of
the plant's, no longer leaves the axis coasting through a braking manoeuvre 20 ms into it.
"""


class Drive:
    """The held command of one plant (all its axes), and how long it holds."""

    __slots__ = ("timeout_s", "values", "since", "plan", "period_s", "timed_out")

    def __init__(self, timeout_s: float):
        self.timeout_s = float(timeout_s)
        self.values = None          # the command held (one value per plant axis)
        self.since = None           # when it arrived (the plant's steady clock) [s]
        self.plan = None            # rows of the plan (row 0: the command), or None
        self.period_s = None        # the plan's period [s]
        self.timed_out = True       # nothing holds: zero torque

    def take(self, values, now, plan=None, period_s=None):
        """A command (``values``, one per plant axis) arriving at ``now``; with ``plan``
        (rows like ``values``, row 0 the command itself) and its ``period_s``."""
        self.values = list(values)
        self.since = float(now)
        self.plan = plan
        self.period_s = None if plan is None else float(period_s)
        self.timed_out = False

    def segments(self, k0, k1, t0, h):
        """The substeps ``k0 .. k1`` (substep ``k`` starts at ``t0 + k h``) as
        ``(substeps, values)`` runs: what the drive applies in each. ``values`` None: zero
        torque (and from there on ``timed_out``)."""
        out = []
        k = k0
        while k < k1:
            if self.timed_out:
                out.append((k1 - k, None))
                break
            if self.plan is None:
                end = int((self.since + self.timeout_s - t0) / h + 1e-9)
                vals = self.values
            else:
                m = max(0, int((t0 + k * h - self.since) / self.period_s + 1e-9))
                end = k
                while m < len(self.plan):
                    end = int((self.since + (m + 1) * self.period_s - t0) / h + 1e-9)
                    if end > k:
                        vals = self.plan[m]
                        break
                    m += 1
            if end <= k:
                self.timed_out = True
                continue
            n = min(end, k1) - k
            out.append((n, vals))
            k += n
        return out
