# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The controller node's control period, written once: compiled kernels over flat arrays.

One loop (all the axes of one controller) is four arrays: its configuration ``c``
(``C_*``), its run-level state ``g`` (``G_*``; NaN where a time is not known yet), a row of
``A_*`` per axis (the last sample, the command sent, the input match), and the plans ``pl``
(one row per axis). :func:`tick` is one timer tick (stale feedback, resume, catch-up, the
sample on its step, the plan, the finite check); :func:`step_axis` the steps of one axis in
it. The node and the timed simulator call them through :class:`adrc_attitude.core.loop.
ControlLoop`, the timed batch (:mod:`adrc_attitude.sim.timed_kernel`) directly, and the
ideal simulators step each period through :func:`step_axis`. Without numba they run as
Python, identical in result.
"""
import math

from adrc_attitude.base.compiled import jit
from adrc_attitude.core import kernel as K

MAX_CATCH_UP = 100         # control periods a late tick may catch up; beyond: restart the clock
RESUME_KEEP_RATE_S = 0.5   # feedback back within this: resume from the estimated rate
MATCH_LIMIT = 2.0          # |u| the matched input of one step may take (normalised)
MATCH_GAP_S = 0.1          # samples further apart than this restart the match
DRIVE_BRAKE_TAU_S = 0.01   # the braking drive's rate loop (the plant's BRAKE_TAU_S)
# the laws' file, whose kernels and slot numbers every kernel here is built of
DEPENDS = (K.__file__,)

# --- configuration of one loop ------------------------------------------------------------
(C_DT, C_MAX_CATCH_UP, C_TIMEOUT, C_HOLD_STEPS,  # period, catch-up, feedback timeout, hold
 C_PLAN_STEPS, C_BRAKE, C_MATCH,                 # plan length, loss action, input match on
 C_LAZY_PLAN) = range(8)                         # plans made where they are used (below)
NC = 8

# --- its state ------------------------------------------------------------------------------
(G_CLOCK,                                  # the time the clock stands at (NaN: restart)
 G_FEEDBACK_AT, G_TAKEN_AT, G_SAMPLE_T,    # the last sample's arrival, stamp; one unused
 G_HAS_APPLIED, G_HAS_MEASURED,            # the unused sample has a report; any sample came
 G_STALE, G_STALE_SINCE,                   # feedback stale; arrival of the last before it
 G_EPOCH, G_MISSED, G_STEPS, G_SAMPLE_STEP,  # resets; periods caught up; the last tick's
 G_RESUMED, G_FAULTED, G_NON_FINITE,       # the last tick resumed, faulted; faults
 G_LAST_TICK, G_HAS_PLANS,                 # when the last tick ran; plans were sent
 G_PLAN_PENDING) = range(18)               # ... not made yet (their seeds: ``ps``)
NG = 18

# --- per axis -------------------------------------------------------------------------------
(A_USES_APPLIED, A_MEASURED, A_APPLIED,    # observer integrates the report; the sample
 A_USED, A_SENT,                           # what the sample step integrated; command sent
 A_M_REPORTED, A_M_INTEGRATED,             # the input match: the drive's impulse, the
 A_M_SYNCED, A_M_STAMP, A_M_TAKEN) = range(10)   # observer's; counting; last stamp; input
NA = 10

PLAN_NONE, PLAN_HELD, PLAN_ROWS = 0, 1, 2  # what a catch-up's steps integrate (step_axis)


@jit(depends=DEPENDS)
def clock_advance(g, c, now):
    """The control periods due at ``now``: ``(n, t_prev)``, step ``i`` (0-based) standing for
    ``t_prev + (i + 1) dt``. A tick more than ``C_MAX_CATCH_UP`` periods late restarts the
    count (a stall that long is a fault the feedback timeout handles, not a backlog)."""
    dt = c[C_DT]
    t = g[G_CLOCK]
    if math.isnan(t) or now - t > c[C_MAX_CATCH_UP] * dt:
        t = now - dt
    n = int((now - t) / dt + 1e-9)               # not lost to rounding
    if n < 1:
        n = 1
    g[G_CLOCK] = t + n * dt
    return n, t


@jit(depends=DEPENDS)
def sample_step(n, t_prev, dt, sample_t):
    """The step (of ``n``) that takes a sample taken at ``sample_t``: the first at or after
    it, clamped to ``0 .. n-1``; NaN (no new sample): -1, every step predicts."""
    if math.isnan(sample_t):
        return -1
    j = int(math.ceil((sample_t - t_prev) / dt - 1e-9)) - 1
    return min(n - 1, max(0, j))


@jit(depends=DEPENDS)
def match_report(a, applied, sample_t):
    """The input match of axis row ``a``: a sample reporting the drive's mean command
    ``applied`` over its interval, taken at ``sample_t``. Samples more than
    :data:`MATCH_GAP_S` apart (or the first) restart the count."""
    stamp = a[A_M_STAMP]
    gap = sample_t - stamp
    if math.isnan(stamp) or not (0.0 < gap <= MATCH_GAP_S):
        a[A_M_SYNCED] = 0.0
    else:
        a[A_M_REPORTED] += applied * gap
    a[A_M_STAMP] = sample_t


@jit(depends=DEPENDS)
def match_input(a, applied, dt):
    """The input of the step that takes the sample: the reported impulse not yet integrated,
    over one period (``applied`` itself where the count starts), within MATCH_LIMIT."""
    if a[A_M_SYNCED] == 0.0:
        a[A_M_INTEGRATED] = a[A_M_REPORTED] - applied * dt
        a[A_M_SYNCED] = 1.0
        return applied
    u = (a[A_M_REPORTED] - a[A_M_INTEGRATED]) / dt
    return MATCH_LIMIT if u > MATCH_LIMIT else (-MATCH_LIMIT if u < -MATCH_LIMIT else u)


@jit(depends=DEPENDS)
def braked_u(p, s):
    """The input a drive braking the axis applies, as the observer estimates it: its rate
    loop ``-rate / (a_c tau)`` at full authority; 0 for a law with no observer."""
    kind = int(p[K.P_KIND])
    if kind != K.ENHANCED and kind != K.LITERAL and kind != K.LADRC:
        return 0.0
    u = -s[K.S_Z2] / (p[K.P_AC] * DRIVE_BRAKE_TAU_S)
    return 1.0 if u > 1.0 else (-1.0 if u < -1.0 else u)


@jit(depends=DEPENDS)
def step_axis(p, s, sp, y, n, j, mode, held, plan, hold_steps, has_applied, applied, a,
              use_match, brake):
    """Step one axis ``n`` times towards ``sp``; step ``j`` takes the measurement ``y``, the
    others predict. The commands of all but the last step are never sent: the observer
    integrates what the actuator applies meanwhile, by ``mode``: ``PLAN_HELD``: ``held``
    for the first ``hold_steps`` periods (< 0: all), then zero, as an actuator that times a
    command out; ``PLAN_ROWS``: the plan the last tick sent (``plan[i + 1]`` at step ``i +
    1``, zero after its end); with ``brake`` the braking drive's input where either runs
    out. ``has_applied``: the drive reported ``applied`` with the sample, and the step that
    takes it integrates that instead (where the axis row ``a`` says the observer uses it;
    with ``use_match`` the impulse the input match leaves). Returns the last command."""
    if s[K.S_STARTED] == 0.0:
        K.reset(p, s, y, False, False)
    if a[A_USES_APPLIED] == 0.0:
        has_applied = False
        use_match = False
    dt = p[K.P_DT]
    u = 0.0
    for i in range(n):
        if i == j and has_applied:
            u_in = match_input(a, applied, dt) if use_match else applied
            K.hold(p, s, u_in)
            a[A_M_TAKEN] = u_in
        if use_match:
            a[A_M_INTEGRATED] += s[K.S_U] * dt
        u = K.step(p, s, sp, y if i == j else 0.0, i == j)
        if i == n - 1 or mode == PLAN_NONE:
            continue
        if mode == PLAN_ROWS and i + 1 < plan.shape[0]:
            K.hold(p, s, plan[i + 1])
        elif mode == PLAN_HELD and (hold_steps < 0 or i + 1 < hold_steps):
            K.hold(p, s, held)
        else:
            K.hold(p, s, braked_u(p, s) if brake else 0.0)
    return u


@jit(depends=DEPENDS)
def feedback(g, A, measured, arrival_t, sample_t, applied, has_applied):
    """A good sample (per-axis degrees), arriving at ``arrival_t``, taken at ``sample_t``;
    ``applied``: the drive's mean command over its interval, per axis (normalised)."""
    for j in range(A.shape[0]):
        A[j, A_MEASURED] = measured[j]
    g[G_HAS_MEASURED] = 1.0
    g[G_FEEDBACK_AT] = arrival_t
    g[G_SAMPLE_T] = sample_t
    g[G_TAKEN_AT] = sample_t
    g[G_HAS_APPLIED] = 1.0 if has_applied else 0.0
    if has_applied:
        for j in range(A.shape[0]):
            A[j, A_APPLIED] = applied[j]
            if A[j, A_USES_APPLIED] != 0.0:
                match_report(A[j], applied[j], sample_t)


@jit(depends=DEPENDS)
def restart(g, A, P, S, keep_disturbance, keep_rate):
    """Every axis restarts on the last sample (bumpless); the input match restarts; a new
    epoch."""
    if g[G_HAS_MEASURED] != 0.0:
        for j in range(A.shape[0]):
            K.reset(P[j], S[j], A[j, A_MEASURED], keep_disturbance, keep_rate)
    for j in range(A.shape[0]):
        A[j, A_M_SYNCED] = 0.0
    g[G_EPOCH] += 1.0


@jit(depends=DEPENDS)
def fresh(g, c, now):
    """The last good sample was taken (its stamp) within the feedback timeout of ``now``."""
    return not math.isnan(g[G_TAKEN_AT]) and now - g[G_TAKEN_AT] <= c[C_TIMEOUT]


@jit(depends=DEPENDS)
def plans_ready(g, P, PL, ps):
    """Make the plans a lazy tick left as seeds (``ps[j]``: the state, then the setpoint)."""
    if g[G_PLAN_PENDING] != 0.0:
        ns = ps.shape[1] - 1
        for j in range(PL.shape[0]):
            K.predict(P[j], ps[j, :ns], ps[j, ns], PL[j])
        g[G_PLAN_PENDING] = 0.0


@jit(depends=DEPENDS)
def coast(g, c, A, P, S, PL, ps, now, sps):
    """Feedback stale: the output is zero; the observers predict on with what the actuator
    holds (the last command, then zero, or the plan), so that a resume after a short loss
    starts from an up-to-date rate estimate."""
    if g[G_HAS_MEASURED] == 0.0:
        return
    for j in range(A.shape[0]):
        if S[j, K.S_STARTED] == 0.0:
            return
    n, _ = clock_advance(g, c, now)
    mode = PLAN_ROWS if g[G_HAS_PLANS] != 0.0 else PLAN_HELD
    if mode == PLAN_ROWS and n > 1:
        plans_ready(g, P, PL, ps)
    for j in range(A.shape[0]):
        K.hold(P[j], S[j], A[j, A_SENT])
        step_axis(P[j], S[j], sps[j], 0.0, n, -1, mode, 0.0, PL[j], -1, False, 0.0, A[j],
                  False, c[C_BRAKE] != 0.0)
        K.hold(P[j], S[j], 0.0)
        A[j, A_SENT] = 0.0
    g[G_HAS_PLANS] = 0.0


@jit(depends=DEPENDS)
def tick(g, c, A, P, S, PL, ps, now, sps, out):
    """One tick of the node's timer at ``now`` towards the setpoints ``sps``: the commands
    in ``out``. Returns 1; 0 while feedback is stale (``out`` zero, nothing to send as a
    command of the law); 2 where a command, plan or state was not finite (``out`` zero,
    every axis restarted with nothing kept, counted in ``G_NON_FINITE``).

    ``C_LAZY_PLAN`` (the batch, which sends no plan on a wire): the plans are left as
    seeds in ``ps`` (the state after the tick, the setpoint) and made where they are used:
    by the next tick's catch-up, the coast, or a drive that follows one. The values are
    the same; only the finite check cannot see a plan not made (it sees the state the
    plan is predicted from)."""
    na = A.shape[0]
    g[G_RESUMED] = 0.0
    g[G_FAULTED] = 0.0
    g[G_LAST_TICK] = now
    if not fresh(g, c, now):
        for j in range(na):
            A[j, A_USED] = math.nan
            out[j] = 0.0
        if g[G_STALE] == 0.0:
            g[G_STALE_SINCE] = g[G_FEEDBACK_AT]
        g[G_STALE] = 1.0
        coast(g, c, A, P, S, PL, ps, now, sps)
        return 0
    if g[G_STALE] != 0.0:
        g[G_CLOCK] = math.nan
        since = g[G_STALE_SINCE]
        short = not math.isnan(since) and g[G_FEEDBACK_AT] - since <= RESUME_KEEP_RATE_S
        restart(g, A, P, S, True, short)
        g[G_STALE] = 0.0
        g[G_RESUMED] = 1.0
    n, t_prev = clock_advance(g, c, now)
    jj = sample_step(n, t_prev, c[C_DT], g[G_SAMPLE_T])
    has_applied = jj >= 0 and g[G_HAS_APPLIED] != 0.0
    g[G_SAMPLE_T] = math.nan
    g[G_HAS_APPLIED] = 0.0
    g[G_MISSED] += n - 1
    g[G_STEPS] = n
    g[G_SAMPLE_STEP] = jj
    mode = PLAN_ROWS if g[G_HAS_PLANS] != 0.0 else PLAN_HELD
    if mode == PLAN_ROWS and n > 1:
        plans_ready(g, P, PL, ps)
    hold_steps = int(c[C_HOLD_STEPS])
    for j in range(na):
        out[j] = step_axis(P[j], S[j], sps[j], A[j, A_MEASURED], n, jj, mode, A[j, A_SENT],
                           PL[j], hold_steps, has_applied, A[j, A_APPLIED], A[j],
                           c[C_MATCH] != 0.0, c[C_BRAKE] != 0.0)
        A[j, A_USED] = math.nan if not has_applied else (
            A[j, A_M_TAKEN] if A[j, A_USES_APPLIED] != 0.0 else A[j, A_APPLIED])
        A[j, A_SENT] = out[j]
    ok = True
    plans = int(c[C_PLAN_STEPS]) > 0
    lazy = plans and c[C_LAZY_PLAN] != 0.0
    ns = S.shape[1]
    for j in range(na):
        if lazy:
            ps[j, :ns] = S[j]
            ps[j, ns] = sps[j]
        elif plans:
            K.predict(P[j], S[j], sps[j], PL[j])
        ok = ok and math.isfinite(out[j]) and K.finite(S[j], PL[j] if plans and not lazy
                                                       else PL[j, :0])
    g[G_HAS_PLANS] = 1.0 if plans else 0.0
    g[G_PLAN_PENDING] = 1.0 if lazy else 0.0
    if ok:
        return 1
    g[G_NON_FINITE] += 1.0
    g[G_FAULTED] = 1.0
    restart(g, A, P, S, False, False)
    g[G_HAS_PLANS] = g[G_PLAN_PENDING] = 0.0
    for j in range(na):
        A[j, A_SENT] = 0.0
        out[j] = 0.0
    return 2


def warm():
    """Compile (or load) the loop's kernels now; the seconds it took."""
    import time

    import numpy as np
    t0 = time.perf_counter()
    g, c, A = new_state(1, 0.002, 0.05, None, 2, False, True)
    P = np.zeros((1, K.NP))
    P[0, K.P_DT], P[0, K.P_R], P[0, K.P_AC], P[0, K.P_INV_AC], P[0, K.P_EMAX] = \
        0.002, 1.0, 1.0, 1.0, 1.0
    S, PL, ps, v = np.zeros((1, K.NS)), np.zeros((1, 2)), np.zeros((1, K.NS + 1)), np.zeros(1)
    feedback(g, A, v, 0.0, 0.0, v, True)
    tick(g, c, A, P, S, PL, ps, 0.0, v, v)
    tick(g, c, A, P, S, PL, ps, 1.0, v, v)
    return time.perf_counter() - t0


def new_state(na, dt_s, feedback_timeout_s, hold_steps, plan_steps, brake, match,
              lazy_plan=False, uses_applied=False):
    """Fresh ``(g, c, A)`` of a loop of ``na`` axes (``hold_steps`` None: held for ever;
    ``uses_applied``: per axis, or for all, the observer integrates the drive's report)."""
    import numpy as np
    c = np.zeros(NC)
    c[C_DT], c[C_MAX_CATCH_UP], c[C_TIMEOUT] = dt_s, MAX_CATCH_UP, feedback_timeout_s
    c[C_HOLD_STEPS] = -1 if hold_steps is None else hold_steps
    c[C_PLAN_STEPS], c[C_BRAKE], c[C_MATCH] = plan_steps, bool(brake), bool(match)
    c[C_LAZY_PLAN] = bool(lazy_plan)
    g = np.zeros(NG)
    for i in (G_CLOCK, G_FEEDBACK_AT, G_TAKEN_AT, G_SAMPLE_T, G_STALE_SINCE, G_LAST_TICK):
        g[i] = math.nan
    g[G_STALE], g[G_SAMPLE_STEP] = 1.0, -1.0
    A = np.zeros((na, NA))
    A[:, A_USED] = A[:, A_M_STAMP] = A[:, A_M_TAKEN] = math.nan
    A[:, A_USES_APPLIED] = uses_applied
    return g, c, A
