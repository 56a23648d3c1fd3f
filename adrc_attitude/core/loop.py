# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""How a fixed-step controller core meets a live graph's timing (pure, no clock of its own).

The core is fixed-step: its tracking differentiator and observer advance by ``dt_s`` per
step. A live timer is late now and then, so the loop steps the core once per control
period that has elapsed (:class:`StepClock`), and keeps its time locked to the plant's.

A measurement corrects the observer once, on the step nearest the time it was taken
(:func:`sample_step`); the other steps of a catch-up, and a tick that finds no new sample
(two free-running clocks), only predict. Feeding one sample to several steps would read
the motion since it was taken as observer error and kick the disturbance estimate.

The node and the offline simulator's timing model both run :class:`ControlLoop`, so the
simulator's late ticks are the node's late ticks.
"""
import math

import numpy as np

from adrc_attitude.core import kernel as K


class StepClock:
    """Counts the control periods due at each tick.

    ``advance(now)`` returns ``(n, t_prev)``: step the core ``n >= 1`` times, step ``i``
    (0-based) standing for the time ``t_prev + (i + 1) * dt_s``. A tick more than
    ``max_catch_up`` periods late restarts the count (a stall that long is a fault the
    feedback timeout handles, not a backlog to replay)."""

    __slots__ = ("dt_s", "max_catch_up", "t")

    def __init__(self, dt_s: float, max_catch_up: int):
        self.dt_s = float(dt_s)
        self.max_catch_up = int(max_catch_up)
        self.t = None

    def restart(self) -> None:
        self.t = None

    def advance(self, now: float):
        dt = self.dt_s
        if self.t is None or now - self.t > self.max_catch_up * dt:
            self.t = now - dt
        n = max(1, int((now - self.t) / dt + 1e-9))     # not lost to rounding
        t_prev = self.t
        self.t = t_prev + n * dt
        return n, t_prev


def sample_step(n: int, t_prev: float, dt_s: float, sample_t) -> int:
    """Index of the step (of ``n`` standing for ``t_prev + (i+1) dt_s``) that takes a new
    sample taken at ``sample_t``: the first step at or after it, clamped to ``0..n-1``.
    ``sample_t`` None (no new sample since the last tick): -1, every step predicts."""
    if sample_t is None:
        return -1
    j = math.ceil((sample_t - t_prev) / dt_s - 1e-9) - 1
    return min(n - 1, max(0, j))


def hold_periods(hold_s, dt_s):
    """Control periods an actuator holding a command for ``hold_s`` covers (None: for ever)."""
    return None if hold_s is None else max(1, int(round(hold_s / dt_s)))


MATCH_LIMIT = 2.0          # |u| the matched input of one step may take (normalised)
MATCH_GAP_S = 0.1          # samples further apart than this restart the match


class InputMatch:
    """Keeps the input an observer integrates equal, at each sample it takes, to the
    impulse the drive reports it applied up to that sample (normalised ``u`` times
    seconds, summed from each sample's mean over its interval).

    Two free-running timers (the plant's sensor, the controller's tick) slip: some ticks
    find no new sample, and the step integrates the command it sent; some find two, and
    the older one's report is never used. At a full-authority relay pulse each slip books
    ``a_c`` times a period of rate the drive never gave, as disturbance. Integrating the
    difference of the two impulses at the step that takes a sample cancels every slip at
    the next sample (``|u|`` limited to :data:`MATCH_LIMIT`, the rest carried on)."""

    __slots__ = ("dt", "reported", "integrated", "synced", "stamp", "taken")

    def __init__(self, dt_s: float):
        self.dt = float(dt_s)
        self.reported = 0.0       # the drive's impulse up to the last sample
        self.integrated = 0.0     # the observer's, up to its last step
        self.synced = False       # False: the next sample starts the count
        self.stamp = None         # when the last sample was taken
        self.taken = None         # the input the last sample step integrated

    def restart(self) -> None:
        self.synced = False

    def report(self, applied: float, sample_t: float) -> None:
        """A sample with the drive's mean command ``applied`` over its interval, taken at
        ``sample_t``: the interval since the last sample's."""
        gap = None if self.stamp is None else sample_t - self.stamp
        if gap is None or not 0.0 < gap <= MATCH_GAP_S:
            self.synced = False
        else:
            self.reported += applied * gap
        self.stamp = sample_t

    def input_for(self, applied: float) -> float:
        """The input of the step that takes the sample: the impulse not yet integrated, over
        one period (``applied`` itself when the count starts here)."""
        if not self.synced:
            self.integrated = self.reported - applied * self.dt
            self.synced = True
            return applied
        u = (self.reported - self.integrated) / self.dt
        return MATCH_LIMIT if u > MATCH_LIMIT else (-MATCH_LIMIT if u < -MATCH_LIMIT else u)


NO_PLAN = np.zeros(0)      # what the finite check reads where a tick sends no plan
DRIVE_BRAKE_TAU_S = 0.01   # the braking drive's rate loop (the plant's BRAKE_TAU_S)


def step_axis(controller, setpoint_deg: float, measured_deg, n: int, j: int,
              held=None, hold_steps=None, applied=None, match=None, brake=False) -> float:
    """Step ``controller`` ``n`` times; step ``j`` takes ``measured_deg``, the others only
    predict (``None``). The commands of all but the last step are never sent: with
    ``held`` (the command the actuator holds meanwhile) the observer integrates that one
    instead, for the first ``hold_steps`` periods (None: all of them), then zero, as an
    actuator that times out a command does; ``held`` a sequence (the plan the last tick
    sent, its command first): the drive follows it, so step ``i + 1`` integrates
    ``held[i + 1]``, zero after its end. ``applied``: the command the drive reports it
    applied over the sample's interval (normalised, as ``u``); the step that takes the
    sample integrates that instead of the command it sent, where the controller
    :attr:`uses_applied`; with an :class:`InputMatch`, the impulse that input leaves to
    match instead. ``brake``: where the held command or the plan runs out the drive brakes
    the axis (its ``loss_action``), and the observer integrates that instead of zero. A
    controller not started yet starts on ``measured_deg``. Returns the last command."""
    if not controller.started:
        controller.reset(measured_deg)
    if (applied is not None or match is not None) and not controller.uses_applied:
        applied = match = None
    plan = held if isinstance(held, (list, tuple)) or hasattr(held, "shape") else None
    u = 0.0
    for i in range(n):
        if i == j and applied is not None:
            u_in = applied if match is None else match.input_for(applied)
            controller.hold(u_in)
            if match is not None:
                match.taken = u_in
        if match is not None:
            match.integrated += controller.u * match.dt
        u = controller.step(setpoint_deg, measured_deg if i == j else None)
        if i == n - 1 or (plan is None and held is None):
            continue
        if plan is not None and i + 1 < len(plan):
            controller.hold(float(plan[i + 1]))
        elif plan is None and (hold_steps is None or i + 1 < hold_steps):
            controller.hold(held)
        else:
            controller.hold(controller.braked_u(DRIVE_BRAKE_TAU_S) if brake else 0.0)
    return u


MAX_CATCH_UP = 100         # control periods a late tick may catch up; beyond: restart the clock
RESUME_KEEP_RATE_S = 0.5   # feedback back within this: resume from the estimated rate


class ControlLoop:
    """The controller node's tick without ROS, so that the node and the simulator's timing
    model run the same code: stale feedback gives zero output, its return restarts the
    controllers bumplessly (keeping the disturbance estimate, and after a short loss the
    rate), late ticks catch up, and each new sample corrects the observers once.

    Times are on one steady clock [s]. ``feedback(measured, arrival_t, sample_t)`` takes a
    good sample (per-axis degrees, in the order of ``controllers``); ``tick(now,
    setpoints)`` returns the per-axis commands, or None while feedback is stale.
    ``hold_s``: how long the actuator holds the last command sent before it gives zero
    (the plant node's ``command_timeout_s``); the steps a late tick catches up integrate
    that, not the command held for the whole stall (None: held throughout). A 74 ms stall
    with a relay pulse held in the observer for all of it, where the plant had dropped it
    after 20 ms, put 0.7 deg/s of rate into the estimate and the axis out of the band."""

    def __init__(self, controllers, dt_s, feedback_timeout_s, hold_s=None, plan_steps=0,
                 brake=False):
        self.controllers = list(controllers)
        self.clock = StepClock(dt_s, MAX_CATCH_UP)
        self.timeout = float(feedback_timeout_s)
        self.hold_steps = hold_periods(hold_s, dt_s)
        self.brake = bool(brake)    # the drive brakes where its command runs out
        self.measured = None        # the last good sample, degrees per axis
        self.feedback_at = None     # when it arrived
        self.taken_at = None        # when it was taken (its stamp; else its arrival)
        self.sample_t = None        # when the sample not yet used was taken
        self.applied = None         # what the drive reports it applied, with that sample
        self.applied_used = [None] * len(self.controllers)   # ... as the last tick took it
        # the reported impulse each observer matches (where it integrates the report)
        self.match = [InputMatch(dt_s) if c.uses_applied else None for c in self.controllers]
        self.stale = True
        self.stale_since = None     # arrival of the last sample before a loss
        self.epoch = 0              # incremented on every reset
        self.missed = 0             # control periods stepped late (caught up)
        self.steps = 0              # of the last tick
        self.sample_step = -1       # of the last tick
        self.resumed = False        # the last tick restarted after stale feedback
        self.sent = [0.0] * len(self.controllers)   # the commands the actuator holds
        self.plan_steps = int(plan_steps)   # > 0: each tick also predicts that many periods
        self.plans = None                   # ... per axis (normalised, the command first)
        self.last_tick = None       # when the last tick ran
        self.non_finite = 0         # ticks whose output or state was not finite
        self.faulted = False        # the last tick was one of them

    def feedback(self, measured, arrival_t, sample_t=None, applied=None):
        """A good sample; ``applied``: per axis, the command the drive reports it applied
        over the sample's interval (normalised), or None."""
        self.measured = list(measured)
        self.feedback_at = arrival_t
        self.sample_t = arrival_t if sample_t is None else sample_t
        self.taken_at = self.sample_t
        self.applied = None if applied is None else list(applied)
        for m, a in zip(self.match, applied or ()):
            if m is not None:
                m.report(a, self.sample_t)

    def reset(self, keep_disturbance=False, keep_rate=False):
        """Every axis restarts on the last sample (bumpless); a new epoch."""
        if self.measured is not None:
            for c, y in zip(self.controllers, self.measured):
                c.reset(y, keep_disturbance, keep_rate)
        for m in self.match:
            if m is not None:
                m.restart()
        self.epoch += 1

    def fresh(self, now):
        """The last good sample was taken (its stamp, where it has one) within the
        timeout of ``now``, whatever made it old: a loss of feedback, a stall of the plant,
        or a stall of this loop's own process (a sample that waited in the queue through
        it is as old as its stamp says)."""
        return self.taken_at is not None and now - self.taken_at <= self.timeout

    def tick(self, now, setpoints):
        self.resumed = self.faulted = False
        self.last_tick = now
        if not self.fresh(now):
            self.applied_used = [None] * len(self.controllers)
            if not self.stale:
                self.stale_since = self.feedback_at
            self.stale = True
            self._coast(now, setpoints)
            return None
        if self.stale:
            self.clock.restart()
            short = (self.stale_since is not None
                     and self.feedback_at - self.stale_since <= RESUME_KEEP_RATE_S)
            self.reset(keep_disturbance=True, keep_rate=short)
            self.stale = False
            self.resumed = True
        n, t_prev = self.clock.advance(now)
        j = sample_step(n, t_prev, self.clock.dt_s, self.sample_t)
        applied = self.applied if j >= 0 and self.applied is not None else \
            [None] * len(self.controllers)
        self.sample_t = self.applied = None
        self.missed += n - 1
        self.steps, self.sample_step = n, j
        helds = self.plans or self.sent
        us = [step_axis(c, sp, y, n, j, held, self.hold_steps, a, m, self.brake)
              for c, sp, y, held, a, m in zip(self.controllers, setpoints, self.measured,
                                              helds, applied, self.match)]
        # what each sample step integrated (rerun holds it again)
        self.applied_used = [a if m is None or a is None else m.taken
                             for a, m in zip(applied, self.match)]
        self.sent = us
        self.plans = ([c.plan(sp, self.plan_steps) for c, sp in zip(self.controllers, setpoints)]
                      if self.plan_steps > 0 else None)
        if not self._finite(us):
            return self._fault()
        return us

    def _finite(self, us):
        """Every command, plan and controller state a finite number."""
        if not all(map(math.isfinite, us)):
            return False
        plans = self.plans or (NO_PLAN,) * len(self.controllers)
        return all(K.finite(c.s, p) for c, p in zip(self.controllers, plans))

    def _fault(self):
        """A non-finite output or state: zero output (relay off), every controller
        re-initialised on the last sample with nothing kept, counted in :attr:`non_finite`
        and flagged in :attr:`faulted` for the node's diagnostics (ERROR)."""
        self.non_finite += 1
        self.faulted = True
        self.reset()
        self.sent = [0.0] * len(self.controllers)
        self.plans = None
        return [0.0] * len(self.controllers)

    def _coast(self, now, setpoints):
        """While feedback is stale the output is zero: the observers go on predicting with
        what the actuator holds (the last command, then zero), so that a resume after a
        short loss starts from a rate estimate that is up to date, not from the last one."""
        if self.measured is None or not all(c.started for c in self.controllers):
            return
        n, _ = self.clock.advance(now)
        helds = self.plans or [None] * len(self.controllers)
        for c, sp, held, plan in zip(self.controllers, setpoints, self.sent, helds):
            c.hold(held)
            step_axis(c, sp, None, n, -1, 0.0 if plan is None else plan, brake=self.brake)
            c.hold(0.0)
        self.sent = [0.0] * len(self.controllers)
        self.plans = None
