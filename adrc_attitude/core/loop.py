"""How a fixed-step controller core meets a live graph's timing (pure, no clock of its own).

The core is fixed-step: its tracking differentiator and observer advance by ``dt_s`` per
step. A live timer is late now and then, so the loop steps the core once per control
period that has elapsed (:class:`StepClock`), and keeps its time locked to the plant's.

A measurement corrects the observer once, on the step nearest the time it was taken
(:func:`sample_step`); the other steps of a catch-up, and a tick that finds no new sample
(two free-running clocks), only predict. Feeding one sample to several steps would read
the motion since it was taken as observer error and kick the disturbance estimate.

The node and the offline simulator's timing model both run these two functions, so the
simulator's late ticks are the node's late ticks.
"""
import math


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
        n = max(1, int((now - self.t) / dt))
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


def step_axis(controller, setpoint_deg: float, measured_deg: float, n: int, j: int) -> float:
    """Step ``controller`` ``n`` times; step ``j`` takes ``measured_deg``, the others only
    predict (``None``). A controller not started yet starts on ``measured_deg``.
    Returns the last command."""
    if not controller.started:
        controller.reset(measured_deg)
    u = 0.0
    for i in range(n):
        u = controller.step(setpoint_deg, measured_deg if i == j else None)
    return u
