# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Every control law, written once: compiled kernels over a flat per-axis state.

One axis of any controller is two float64 vectors: its parameters ``p`` (``P_*`` indices,
built once from a :class:`ControllerConfig` by :func:`adrc_attitude.core.controllers.params`)
and its state ``s`` (``S_*`` indices). The law is :func:`step`; :func:`reset` and
:func:`hold` are the bumpless start and the held command of docs/MATH.md section 7. The
node and the scalar simulator call them for one axis (:class:`AxisController`); the batch
simulator's loop (:mod:`adrc_attitude.sim.batch_kernel`) calls :func:`step` on a
``(rows, P)`` and a ``(rows, S)`` array, one row per run and axis, in parallel over the
runs. The blocks (``fhan``, ``ntd``, ``neso``, ``relay``,
``shape``, ``rate_filter``) are plain functions of numbers, tested one by one.

numba compiles the kernels (``cache=True``: the machine code is kept beside this file, so
a process after the first loads it in well under a second). Without numba the same
functions run as Python, slower and identical in result.
"""
import math

from adrc_attitude.base.compiled import HAVE_NUMBA, jit as _jit  # noqa: F401 (HAVE_NUMBA: said)

# --- the controller kinds, as the kernel's numbers ---------------------------------------
KINDS = ("enhanced", "literal", "relay", "relay_rate", "ladrc", "pid")
ENHANCED, LITERAL, RELAY, RELAY_RATE, LADRC, PID = range(6)

# --- parameters ---------------------------------------------------------------------------
# one axis's parameter vector, written by adrc_attitude.core.controllers.params
(P_KIND, P_DT, P_UMAX, P_AC, P_INV_AC, P_R, P_NTD_SIGN,  # law, step, authority, NTD
 P_BETA1, P_BETA2, P_BETA3, P_DELTA,                     # NESO gains and fal's linear zone
 P_FAL_ALPHA1, P_FAL_ALPHA2, P_FAL_ALPHA3,               # fal exponents
 P_FAL_SLOPE1, P_FAL_SLOPE2, P_FAL_SLOPE3,               # fal's slope in the zone, d^(a-1)
 P_THETA_D0, P_K_D, P_THETA_D_MAX, P_H0, P_EMAX, P_TAU,  # adaptive deadband, hysteresis, s
 P_RELAY_OUTPUT, P_COMPENSATE,                           # on/off output; -z3/a_c on
 P_RATE_FILTER_A, P_RELAY_THETA_D, P_RELAY_H,            # the baseline relays
 P_KP, P_KD, P_KI, P_LESO_L1, P_LESO_L2, P_LESO_L3,      # PID and LADRC gains
 P_PULSE_BAND, P_PULSE_FILTER_A,                         # designed pulses
 P_FINE_KP, P_FINE_KD, P_FINE_FF) = range(39)            # the fine stage (docs/MATH.md 5c)
NP = 39

# --- state --------------------------------------------------------------------------------
(S_STARTED, S_U, S_RELAY, S_X1, S_X2, S_Z1, S_Z2, S_Z3, S_THETA_D, S_H, S_SWITCH,
 S_RATE_PREV_Y, S_RATE, S_INTEGRAL, S_LESO_Z1, S_LESO_Z2, S_LESO_Z3, S_Z3F) = range(18)
NS = 18

STATE_FIELDS = ("x1_deg", "x2_deg_s", "z1_deg", "z2_deg_s", "z3_deg_s2", "theta_d_deg", "h",
                "s_deg", "relay", "u", "z3f_deg_s2")
(F_X1, F_X2, F_Z1, F_Z2, F_Z3, F_THETA_D, F_H, F_S, F_RELAY, F_U,
 F_Z3F) = range(len(STATE_FIELDS))                       # their places in state_fields' out


# --- blocks -------------------------------------------------------------------------------
@_jit()
def fhan(x1, x2, r, h):
    """Han's discrete time-optimal synthesis function (docs/MATH.md section 3).

    ``x1`` is the position error (profile minus target), ``x2`` the rate, ``r`` the
    acceleration limit and ``h`` the step. Returns the acceleration to apply.
    """
    d = r * h
    d0 = h * d
    y = x1 + h * x2
    if abs(y) > d0:
        a0 = math.sqrt(d * d + 8.0 * r * abs(y))
        a = x2 + 0.5 * (a0 - d) * (1.0 if y > 0.0 else -1.0)
    else:
        a = x2 + y / h
    if abs(a) > d:
        return -r if a > 0.0 else r
    return -r * a / d


@_jit()
def ntd(x1, x2, v, r, h, sign_mode):
    """One step of the tracking differentiator towards ``v``: ``(x1, x2)`` after it.
    ``sign_mode``: the paper's continuous law ``-r sign(x1 - v + x2|x2|/(2r))``, Euler."""
    if sign_mode:
        sw = (x1 - v) + x2 * abs(x2) / (2.0 * r)
        acc = -r if sw > 0.0 else (r if sw < 0.0 else 0.0)
    else:
        acc = fhan(x1 - v, x2, r, h)
    return x1 + h * x2, x2 + h * acc


@_jit()
def fal(e, alpha, delta):
    """Han's ``fal``: slope ``delta**(alpha-1)`` inside ``|e| <= delta``, ``|e|**alpha
    sign(e)`` outside (docs/MATH.md section 4)."""
    if abs(e) <= delta:
        return e * delta ** (alpha - 1.0)
    return math.copysign(abs(e) ** alpha, e)


@_jit()
def neso(z1, z2, z3, y, u, b1, b2, b3, delta, a1, a2, a3, k1, k2, k3, a_c, h):
    """One forward-Euler step of the third-order NESO (docs/MATH.md section 4); ``k_i`` is
    ``delta**(a_i - 1)``, the slope of ``fal`` in its linear zone. Returns ``(z1, z2, z3)``."""
    e = z1 - y
    ae = abs(e)
    if ae <= delta:
        f1 = e * k1
        f2 = e * k2
        f3 = e * k3
    else:
        f1 = math.copysign(ae ** a1, e)
        f2 = math.copysign(ae ** a2, e)
        f3 = math.copysign(ae ** a3, e)
    return (z1 + h * (z2 + b1 * f1), z2 + h * (z3 + b2 * f2 + a_c * u), z3 + h * (b3 * f3))


@_jit()
def relay(state, e, theta_d, hyst):
    """The next state (-1, 0, +1) of the three-level Schmitt trigger of docs/MATH.md
    section 2, on ``e`` with deadband ``theta_d`` and hysteresis ``hyst``."""
    off = (1.0 - hyst) * theta_d
    if e >= theta_d:
        return 1.0
    if e <= -theta_d:
        return -1.0
    if state == 1.0 and e <= off:
        return 0.0
    if state == -1.0 and e >= -off:
        return 0.0
    return state


@_jit()
def pulse(state, q, w, d, a_c, band, h):
    """The next state (-1, 0, +1) of the designed-pulse relay stage (docs/MATH.md section
    5b) of authority ``a_c``. ``q`` and ``w`` are the axis's deviation from its reference
    profile and the rate of it, ``d`` the acceleration that acts with the relay off (on
    the on/off actuator the estimated disturbance, on the proportional one what its
    compensation leaves: none that the observer knows of; less the profile's own
    acceleration), ``band`` the half-width the deviation is held in, ``h`` the step.

    Off, the stage fires when the axis, braked from now at full authority, would stop at
    or past an edge of the band and is not already coming back. On, it holds the pulse
    until the axis coasting under ``d`` alone would turn short of the far edge, at
    ``0.75 band`` (or, with ``d`` pushing the same way as the pulse, until the rate has
    reversed): each pulse is sized to the band and the disturbance, and the far side need
    not fire. The pulse ends on the step after which one more would carry the turn past
    that point: a whole-sample pulse errs short, and the far side stays off."""
    outer = 1.25 * band
    far = 0.75 * band                         # where the coast should turn: short of the
    if state == 0.0:                          # far edge, so that the far side stays off
        if w >= 0.0 or q >= outer:
            brake = a_c - d
            brake = brake if brake > 0.1 * a_c else 0.1 * a_c
            if q + w * abs(w) / (2.0 * brake) >= band:
                return -1.0
        if w <= 0.0 or q <= -outer:
            brake = a_c + d
            brake = brake if brake > 0.1 * a_c else 0.1 * a_c
            if q + w * abs(w) / (2.0 * brake) <= -band:
                return 1.0
        return 0.0
    if state < 0.0:
        if w >= 0.0 or q >= outer:
            return -1.0
        w1 = w - (a_c - d) * h                # the rate after one more step on
        if d <= 0.0 or q - w1 * w1 / (2.0 * d) <= -far:
            return 0.0
        return -1.0
    if w <= 0.0 or q <= -outer:
        return 1.0
    w1 = w + (a_c + d) * h
    if d >= 0.0 or q - w1 * w1 / (2.0 * d) >= far:
        return 0.0
    return 1.0


@_jit()
def shape(z3, e, theta_d0, k_d, theta_d_max, h0, e_max):
    """The adaptive deadband and hysteresis (docs/MATH.md section 5): ``(theta_D, h)``."""
    th = theta_d0 + k_d * abs(z3)
    if th > theta_d_max:
        th = theta_d_max
    hy = h0 * (1.0 - abs(e) / e_max)
    if hy < 0.0:
        hy = 0.0
    return th, hy


@_jit()
def rate_filter(prev, rate, y, a, dt):
    """Derivative of a sampled signal through a first-order low-pass (pole ``a``):
    ``(prev, rate)`` after the sample ``y``."""
    raw = (y - prev) / dt
    return y, a * rate + (1.0 - a) * raw


@_jit()
def clip(x, lim):
    return lim if x > lim else (-lim if x < -lim else x)


# --- the laws -------------------------------------------------------------------------------
@_jit()
def step(p, s, sp, y, fresh):
    """One control step of one axis towards setpoint ``sp`` [deg] on the measurement ``y``
    [deg]; where ``fresh`` is false no sample came and the step only predicts. Returns the
    normalised command ``u``. The first step resets on the measurement (bumpless)."""
    kind = int(p[P_KIND])
    if s[S_STARTED] == 0.0:
        reset(p, s, y, False, False)
    h = p[P_DT]
    if kind == ENHANCED or kind == LITERAL:
        x1, x2 = ntd(s[S_X1], s[S_X2], sp, p[P_R], h, p[P_NTD_SIGN] != 0.0)
        if not fresh:
            y = s[S_Z1]                            # innovation zero
        z1, z2, z3 = neso(s[S_Z1], s[S_Z2], s[S_Z3], y, s[S_U],
                          p[P_BETA1], p[P_BETA2], p[P_BETA3], p[P_DELTA],
                          p[P_FAL_ALPHA1], p[P_FAL_ALPHA2], p[P_FAL_ALPHA3],
                          p[P_FAL_SLOPE1], p[P_FAL_SLOPE2], p[P_FAL_SLOPE3], p[P_AC], h)
        e = x1 - z1
        th, hy = shape(z3, e, p[P_THETA_D0], p[P_K_D], p[P_THETA_D_MAX], p[P_H0], p[P_EMAX])
        z3f = s[S_Z3F] + p[P_PULSE_FILTER_A] * (z3 - s[S_Z3F])
        a_ref = (x2 - s[S_X2]) / h                # the profile's acceleration this step
        if p[P_PULSE_BAND] > 0.0:                     # the designed pulses
            th, sw = p[P_PULSE_BAND], e
            # what acts on the deviation with the relay off: the estimate, unless the
            # proportional command already takes it off (then nothing the observer knows
            # of), less the profile's acceleration, unless the fine stage feeds it forward
            d_off = 0.0 if p[P_COMPENSATE] != 0.0 else z3f
            a_left = 0.0 if p[P_FINE_FF] != 0.0 else a_ref
            rel = pulse(s[S_RELAY], -e, z2 - x2, d_off - a_left, p[P_AC] * p[P_UMAX], th, h)
        else:
            sw = e + p[P_TAU] * (x2 - z2)
            rel = relay(s[S_RELAY], sw, th, hy)
        if p[P_RELAY_OUTPUT] != 0.0:
            u = rel * p[P_UMAX]
        else:
            u = rel - z3 * p[P_INV_AC] if p[P_COMPENSATE] != 0.0 else rel
            # the fine stage: the profile's acceleration fed forward and the observer's
            # error fed back linearly (all 0 without it)
            u += (p[P_FINE_FF] * a_ref + p[P_FINE_KP] * e + p[P_FINE_KD] * (x2 - z2)) * p[P_INV_AC]
            u = clip(u, p[P_UMAX])
        s[S_X1], s[S_X2], s[S_Z1], s[S_Z2], s[S_Z3] = x1, x2, z1, z2, z3
        s[S_THETA_D], s[S_H], s[S_SWITCH], s[S_RELAY], s[S_U] = th, hy, sw, rel, u
        s[S_Z3F] = z3f
        return u
    if kind == RELAY or kind == RELAY_RATE:
        if not fresh:
            y = s[S_RATE_PREV_Y] + s[S_RATE] * h          # extrapolate
        prev, yd = rate_filter(s[S_RATE_PREV_Y], s[S_RATE], y, p[P_RATE_FILTER_A], h)
        sw = (sp - y) - p[P_TAU] * yd
        rel = relay(s[S_RELAY], sw, p[P_RELAY_THETA_D], p[P_RELAY_H])
        u = rel * p[P_UMAX]
        s[S_RATE_PREV_Y], s[S_RATE], s[S_SWITCH], s[S_RELAY], s[S_U] = prev, yd, sw, rel, u
        return u
    if kind == LADRC:
        x1, x2 = ntd(s[S_X1], s[S_X2], sp, p[P_R], h, p[P_NTD_SIGN] != 0.0)
        r = y - s[S_Z1] if fresh else 0.0         # no sample: the prediction stands
        c1 = s[S_Z1] + p[P_LESO_L1] * r
        c2 = s[S_Z2] + p[P_LESO_L2] * r
        c3 = s[S_Z3] + p[P_LESO_L3] * r
        u = clip((p[P_KP] * (x1 - c1) + p[P_KD] * (x2 - c2) - c3) / p[P_AC], p[P_UMAX])
        bu = p[P_AC] * u
        s[S_Z1] = c1 + h * c2 + 0.5 * h * h * (c3 + bu)
        s[S_Z2] = c2 + h * (c3 + bu)
        s[S_Z3] = c3
        s[S_LESO_Z1], s[S_LESO_Z2], s[S_LESO_Z3] = c1, c2, c3
        s[S_X1], s[S_X2], s[S_U] = x1, x2, u
        return u
    # PID on the NTD profile, conditional integration
    x1, x2 = ntd(s[S_X1], s[S_X2], sp, p[P_R], h, p[P_NTD_SIGN] != 0.0)
    if not fresh:
        y = s[S_RATE_PREV_Y] + s[S_RATE] * h
    prev, yd = rate_filter(s[S_RATE_PREV_Y], s[S_RATE], y, p[P_RATE_FILTER_A], h)
    e = x1 - y
    kp, ki, kd = p[P_KP], p[P_KI], p[P_KD]
    u = (kp * e + ki * (s[S_INTEGRAL] + e * h) + kd * (x2 - yd)) * p[P_INV_AC]
    if abs(u) < p[P_UMAX] or (u > 0.0) != (e > 0.0):
        s[S_INTEGRAL] += e * h
    u = clip((kp * e + ki * s[S_INTEGRAL] + kd * (x2 - yd)) * p[P_INV_AC], p[P_UMAX])
    s[S_X1], s[S_X2], s[S_RATE_PREV_Y], s[S_RATE], s[S_U] = x1, x2, prev, yd, u
    return u


@_jit()
def reset(p, s, y, keep_disturbance, keep_rate):
    """Restart on the measurement ``y``. ``keep_disturbance``: the observer keeps its
    disturbance estimate (a short feedback loss: the disturbance did not go away);
    ``keep_rate``: the rate estimate is kept too, and the reference profile goes on from
    where it was (it ran on through the loss). A profile restarted from the measured angle
    and the estimated rate can ask for more braking than ``r`` allows: live, a 126 ms
    stall of the machine while braking at 3.4 deg/s left 1.32 deg to go, which ``r`` = 3.6
    deg/s^2 needs 1.6 deg for, and the restarted profile itself overshot by 0.25 deg. The
    old profile is one the axis can rejoin with ``a_c`` > ``r``."""
    kind = int(p[P_KIND])
    adrc = kind == ENHANCED or kind == LITERAL
    filt = kind == RELAY or kind == RELAY_RATE or kind == PID
    started = s[S_STARTED] != 0.0
    has_z3 = adrc or kind == LADRC
    z3 = s[S_Z3] if keep_disturbance and started and has_z3 else 0.0
    rate = 0.0
    keep_r = keep_rate and started
    x1, x2 = s[S_X1], s[S_X2]
    if keep_r:
        rate = s[S_RATE] if filt else s[S_Z2]
    for i in range(NS):
        s[i] = 0.0
    s[S_STARTED] = 1.0
    s[S_X1] = y
    s[S_Z1] = y
    s[S_RATE_PREV_Y] = y
    s[S_LESO_Z1] = y
    if adrc:
        s[S_THETA_D], s[S_H] = p[P_THETA_D0], p[P_H0]
    s[S_Z3] = z3
    s[S_Z3F] = z3
    s[S_LESO_Z3] = z3
    if keep_r:
        if filt:
            s[S_RATE] = rate
        else:
            s[S_Z2] = rate
            s[S_LESO_Z2] = rate
        if kind != RELAY and kind != RELAY_RATE:
            s[S_X1] = x1
            s[S_X2] = x2


@_jit()
def hold(p, s, u):
    """The actuator holds ``u`` through the next step instead of the command the last step
    computed (a catch-up step whose command is never sent): the observer integrates what was
    applied. LADRC's prediction ``x(k+1|k)`` is made again with it."""
    if int(p[P_KIND]) == LADRC:
        h = p[P_DT]
        bu = p[P_AC] * u
        s[S_Z1] = s[S_LESO_Z1] + h * s[S_LESO_Z2] + 0.5 * h * h * (s[S_LESO_Z3] + bu)
        s[S_Z2] = s[S_LESO_Z2] + h * (s[S_LESO_Z3] + bu)
    s[S_U] = u


@_jit()
def predict(p, s, sp, out):
    """The commands of the next ``len(out)`` periods as the controller predicts them (no
    sample comes, the setpoint stays ``sp``): ``out[0]`` the command of the last step,
    then the steps after it, on a copy of the state (``s`` is not changed). The plan the
    drive follows through a stall (:mod:`sim_plant.drive`)."""
    s2 = s.copy()
    out[0] = s2[S_U]
    for m in range(1, out.shape[0]):
        out[m] = step(p, s2, sp, 0.0, False)


@_jit()
def state_fields(p, s, out):
    """The internal signals in the order of :data:`STATE_FIELDS` (0.0 where a controller
    does not have one) into ``out``."""
    kind = int(p[P_KIND])
    for i in range(len(STATE_FIELDS)):
        out[i] = 0.0
    out[F_U] = s[S_U]
    if kind == ENHANCED or kind == LITERAL:
        out[F_X1], out[F_X2] = s[S_X1], s[S_X2]
        out[F_Z1], out[F_Z2], out[F_Z3] = s[S_Z1], s[S_Z2], s[S_Z3]
        out[F_THETA_D], out[F_H] = s[S_THETA_D], s[S_H]
        out[F_S], out[F_RELAY] = s[S_SWITCH], s[S_RELAY]
        out[F_Z3F] = s[S_Z3F]
    elif kind == RELAY or kind == RELAY_RATE:        # the rate estimate in the z2 column
        out[F_Z2], out[F_THETA_D], out[F_H] = s[S_RATE], p[P_RELAY_THETA_D], p[P_RELAY_H]
        out[F_S], out[F_RELAY] = s[S_SWITCH], s[S_RELAY]
    elif kind == LADRC:                              # the linear ESO in the z columns
        out[F_X1], out[F_X2] = s[S_X1], s[S_X2]
        out[F_Z1], out[F_Z2], out[F_Z3] = s[S_LESO_Z1], s[S_LESO_Z2], s[S_LESO_Z3]
    else:                                            # PID: profile and the measured rate
        out[F_X1], out[F_X2], out[F_Z2] = s[S_X1], s[S_X2], s[S_RATE]


@_jit()
def restore(p, s, f):
    """The inverse of :func:`state_fields` for the enhanced and literal controllers, whose
    recorded signals are their whole state: the next step is the one that would have
    followed."""
    s[S_STARTED] = 1.0
    s[S_X1], s[S_X2], s[S_Z1], s[S_Z2], s[S_Z3] = f[F_X1], f[F_X2], f[F_Z1], f[F_Z2], f[F_Z3]
    s[S_THETA_D], s[S_H], s[S_SWITCH] = f[F_THETA_D], f[F_H], f[F_S]
    s[S_RELAY], s[S_U] = float(int(f[F_RELAY])), f[F_U]
    s[S_Z3F] = f[F_Z3F]


@_jit()
def finite(s, plan):
    """Whether every value of the state ``s`` and of the ``plan`` is a finite number (one
    compiled pass over both: the loop checks each tick's output with it)."""
    for x in s:
        if not math.isfinite(x):
            return False
    for x in plan:
        if not math.isfinite(x):
            return False
    return True


def warm():
    """Compile (or load from the cache) every kernel now, with the types the drivers pass,
    so a process pays for it at start and not on its first control period: the laws and
    the period loop over them (:mod:`adrc_attitude.core.loop_kernel`). Returns the seconds
    it took."""
    import time

    import numpy as np
    from adrc_attitude.core import loop_kernel
    t0 = time.perf_counter()
    loop_kernel.warm()
    P = np.zeros((1, NP))
    P[0, P_DT], P[0, P_R], P[0, P_AC], P[0, P_INV_AC], P[0, P_EMAX] = 0.002, 1.0, 1.0, 1.0, 1.0
    S = np.zeros((1, NS))
    out = np.zeros(len(STATE_FIELDS))
    step(P[0], S[0], 0.0, 0.0, True)
    reset(P[0], S[0], 0.0, False, False)
    hold(P[0], S[0], 0.0)
    predict(P[0], S[0], 0.0, np.zeros(2))
    state_fields(P[0], S[0], out)
    restore(P[0], S[0], out)
    ntd(0.0, 0.0, 0.0, 1.0, 0.002, False)
    neso(0.0, 0.0, 0.0, 0.0, 0.0, -1.0, -1.0, -1.0, 0.01, 1.0, 0.5, 0.25, 1.0, 1.0, 1.0, 1.0,
         0.002)
    relay(0.0, 0.0, 1.0, 0.1)
    pulse(0.0, 0.0, 0.0, 0.0, 1.0, 0.01, 0.002)
    shape(0.0, 0.0, 1.0, 0.0, 1.0, 0.1, 1.0)
    fal(0.0, 0.5, 0.01)
    finite(S[0], out)
    return time.perf_counter() - t0
