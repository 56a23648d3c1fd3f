# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant's substep, written once: a compiled kernel over flat per-run arrays.

One run of the plant (all its axes) is a row of: parameters ``PP[run, axis, Q_*]``, state
``SS[run, axis, X_*]``, disturbance events ``EV[run, axis, event, (t0, duration,
magnitude)]``, noise bases ``BASES[run, axis, (disturbance, angle, rate)]`` and the sensor's
delay line ``HIST[run, slot, axis, (angle, rate)]``. :func:`run_rows` advances every row by
whole substeps, in parallel; the scalar plant (one row) and the batch plant (many) are views
of these arrays. Substep ``k`` is at ``t = k h`` and every noise draw is a pure function of
its stream and ``k`` (:mod:`sim_plant.noise`), so a run of a batch is the same run alone.

Per axis and substep (docs/MATH.md section 1): the disturbance, the actuator (saturated
torque with a first-order lag, or an on/off relay with a minimum on-time), the dynamics
(decoupled, or Euler's equation with the gyroscopic term), Coulomb friction with stiction,
and every ``sensor_every``-th substep the sensor (delay, noise, quantisation) with the
drive's report of the torque it held over the sample's interval (``X_APPLIED``)."""
import math

import numpy as np

from . import noise
from adrc_attitude.base.compiled import HAVE_NUMBA, jit, prange
from .noise import R as ZIG_R, TWO53, ZIG_F, ZIG_X, normal as _normal_py


def _jit(parallel=False, inline=False):
    """Every kernel here reads the ziggurat's tables (:mod:`sim_plant.noise`)."""
    return jit(parallel, inline, depends=(noise.__file__,))


# one axis's plant parameters, written by sim_plant.plant
(Q_INERTIA, Q_LIMIT, Q_RELAY_TORQUE, Q_TORQUE_GAIN,      # the actuator
 Q_BIAS, Q_SINE_AMP, Q_SINE_W,                           # the disturbance's bias and sine
 Q_NOISE_RMS, Q_NOISE_A, Q_NOISE_B, Q_COULOMB,           # its Gauss-Markov noise, friction
 Q_SENSOR_NOISE, Q_SENSOR_QUANT, Q_RATE_NOISE,           # the sensor
 Q_LAG_ALPHA, Q_MIN_ON_S, Q_DELAY_SUBSTEPS,              # actuator lag, relay, sensor delay
 Q_SINE_STEP_SIN, Q_SINE_STEP_COS) = range(19)           # sin, cos of the phase step w h
NQ = 19
(X_ANGLE, X_RATE, X_DACC, X_TORQUE, X_INJ, X_CMD, X_ASTATE, X_AHELD, X_NOISE, X_MANGLE,
 X_MRATE, X_SETSUM, X_APPLIED, X_SLOT, X_PHASE, X_SAMPLE, X_SIN, X_COS, X_BRAKE) = range(19)
NX = 19
# X_BRAKE: 1 while the drive, having lost its commands, brakes the axis (loss_action brake)
BRAKE_TAU_S = 0.01      # the braking drive's rate loop: torque -I w / tau, at its limit
# X_SIN, X_COS: sin and cos of the sine disturbance's phase w k h at the coming substep k,
# advanced by a rotation each substep and computed afresh every SINE_RESYNC substeps (a
# sine per substep was a fifth of the plant's time); a pure function of k still, so
# however the substeps are grouped into calls the value is the same
# X_SLOT, X_PHASE, X_SAMPLE: after substep k, k mod slots (the delay line's slot), k mod
# sensor_every and the samples taken, k // sensor_every: counted, not divided (an integer
# division per substep and sample cost the batch's period a quarter of its time)

_C1 = np.uint64(0xBF58476D1CE4E5B9)
_C2 = np.uint64(0x94D049BB133111EB)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_S30, _S27, _S31 = np.uint64(30), np.uint64(27), np.uint64(31)
_S8, _S11, _LAYER, _ONE = np.uint64(8), np.uint64(11), np.uint64(0xFF), np.uint64(1)
SINE_RESYNC = 4096       # substeps between exact sines of the disturbance's phase
SINE_RESYNC_MASK = SINE_RESYNC - 1
_ZX = np.array(ZIG_X)
_ZF = np.array(ZIG_F)


if HAVE_NUMBA:
    @_jit()
    def _mix(z):
        z = (z ^ (z >> _S30)) * _C1
        z = (z ^ (z >> _S27)) * _C2
        return z ^ (z >> _S31)

    @_jit()
    def normal(base, k):
        """Draw ``k`` of the stream whose hash is ``base``: :func:`sim_plant.noise.normal`
        (the ziggurat), compiled, step for step."""
        z = _mix(base + np.uint64(k))
        while True:
            i = int(z & _LAYER)
            neg = (z >> _S8) & _ONE
            x = float(z >> _S11) * TWO53 * _ZX[i]
            if x < _ZX[i + 1]:
                return -x if neg else x
            if i == 0:
                while True:
                    z = _mix(z + _GOLDEN)
                    a = -math.log((float(z >> _S11) + 0.5) * TWO53) / ZIG_R
                    z = _mix(z + _GOLDEN)
                    b = -math.log((float(z >> _S11) + 0.5) * TWO53)
                    if b + b > a * a:
                        return -(ZIG_R + a) if neg else ZIG_R + a
            z = _mix(z + _GOLDEN)
            y = _ZF[i + 1] + float(z >> _S11) * TWO53 * (_ZF[i] - _ZF[i + 1])
            if y < math.exp(-0.5 * x * x):
                return -x if neg else x
            z = _mix(z + _GOLDEN)
else:                                             # pragma: no cover
    def normal(base, k):
        return _normal_py(int(base), int(k))


@_jit(inline=True)
def read_sensor(q, x, bases, hist, i, j, m):
    """Axis ``i``'s sensor reading (sample number ``m``) from the delay line's slot ``j``
    (the one ``delay`` substeps ago): the angle and rate plus noise, the angle quantised."""
    a = hist[j, i, 0]
    r = hist[j, i, 1]
    if q[Q_SENSOR_NOISE] != 0.0:
        a += q[Q_SENSOR_NOISE] * normal(bases[1], m)
    if q[Q_SENSOR_QUANT] != 0.0:
        a = q[Q_SENSOR_QUANT] * math.floor(a / q[Q_SENSOR_QUANT] + 0.5)
    if q[Q_RATE_NOISE] != 0.0:
        r += q[Q_RATE_NOISE] * normal(bases[2], m)
    x[X_MANGLE] = a
    x[X_MRATE] = r


@_jit()
def sample(PP, SS, BASES, HIST, k, slots, m):
    """The sensor's reading of one row after substep ``k`` (sample number ``m``)."""
    for i in range(PP.shape[0]):
        back = k - int(PP[i, Q_DELAY_SUBSTEPS])
        read_sensor(PP[i], SS[i], BASES[i], HIST, i, (back if back > 0 else 0) % slots, m)


@_jit(inline=True)
def disturbance(q, gm, sn, cs, ev, base, t, k):
    """Axis disturbance acceleration over substep ``k`` (at ``t``), the injected torque
    aside: bias, sine (``sn``, ``cs``: its phase's sine and cosine), the Gauss-Markov noise
    ``gm`` and the events. Returns the acceleration, and the noise and the phase advanced
    to the next substep."""
    a = q[Q_BIAS]
    if q[Q_SINE_AMP] != 0.0:
        if (k & SINE_RESYNC_MASK) == 0:
            sn = math.sin(q[Q_SINE_W] * t)
            cs = math.cos(q[Q_SINE_W] * t)
        a += q[Q_SINE_AMP] * sn
        ds, dc = q[Q_SINE_STEP_SIN], q[Q_SINE_STEP_COS]
        sn, cs = sn * dc + cs * ds, cs * dc - sn * ds
    if q[Q_NOISE_RMS] != 0.0:
        a += gm
        gm = q[Q_NOISE_A] * gm + q[Q_NOISE_B] * q[Q_NOISE_RMS] * normal(base, k + 1)
    for e in range(ev.shape[0]):
        t0, d = ev[e, 0], ev[e, 1]
        if t >= t0 and (d <= 0.0 or t < t0 + d):
            a += ev[e, 2]
    return a, gm, sn, cs


@_jit(inline=True)
def actuator(q, cmd, state, held, torque, setsum, h, relay_mode):
    """One substep of one axis's actuator on the command ``cmd``: ``(torque, state, held,
    setsum)`` after it (the delivered torque, the relay's state and how long it has held
    it, the sum of the drive's setpoint over the sample)."""
    if relay_mode:
        want = 1.0 if cmd > 0.5 else (-1.0 if cmd < -0.5 else 0.0)
        held += h
        if want != state and (state == 0.0 or held >= q[Q_MIN_ON_S]):
            state = want
            held = 0.0
        target = state * q[Q_RELAY_TORQUE]
    else:
        target = cmd
    lim = q[Q_LIMIT]
    # what the drive reports: its setpoint after its limit (it cannot see its gain error)
    setsum += (lim if target > lim else (-lim if target < -lim else target)) * h
    target = q[Q_TORQUE_GAIN] * target
    target = lim if target > lim else (-lim if target < -lim else target)
    torque += q[Q_LAG_ALPHA] * (target - torque)
    return torque, state, held, setsum


@_jit(inline=True)
def brake(q, rate, setsum, h):
    """One substep of a drive that brakes the axis (no command): its rate loop's torque
    ``-I w / BRAKE_TAU_S`` at its limit, relay and lag bypassed; ``(torque, setsum)``."""
    lim = q[Q_LIMIT]
    target = -q[Q_INERTIA] * rate / BRAKE_TAU_S
    torque = lim if target > lim else (-lim if target < -lim else target)
    return torque, setsum + torque * h


@_jit(inline=True)
def move(c, angle, w0, acc, h):
    """One substep of one axis under the acceleration ``acc`` (friction aside), Coulomb
    friction ``c`` with stiction, the axis stopping inside the substep where its rate
    crosses zero: ``(angle, rate, friction's acceleration)`` after it."""
    fr = 0.0
    if c > 0.0:
        if w0 == 0.0 and abs(acc) <= c:
            fr = -acc                        # stiction holds the axis
        elif w0 > 0.0 or (w0 == 0.0 and acc > 0.0):
            fr = -c
        else:
            fr = c
    a_tot = acc + fr
    w1 = w0 + a_tot * h
    if c > 0.0 and w0 != 0.0 and (w1 > 0.0) != (w0 > 0.0):
        # the rate crosses zero inside the substep: friction stops it there
        ts = -w0 / a_tot
        return angle + (w0 * ts + 0.5 * a_tot * ts * ts), 0.0, fr
    return angle + (w0 * h + 0.5 * a_tot * h * h), w1, fr


@_jit()
def substep(PP, SS, EV, BASES, HIST, k, h, coupled, relay_mode, body, slots, work):
    """Substep ``k`` (from ``t = k h`` to ``(k+1) h``) of one row (``work``: 3 x axes),
    every axis at once (the coupled rigid body needs all rates)."""
    n = PP.shape[0]
    t = k * h
    ext = work[0]
    tq = work[1]
    extra = work[2]
    for i in range(n):
        q = PP[i]
        x = SS[i]
        d, x[X_NOISE], x[X_SIN], x[X_COS] = disturbance(q, x[X_NOISE], x[X_SIN], x[X_COS],
                                                        EV[i], BASES[i, 0], t, k)
        ext[i] = d + x[X_INJ] / q[Q_INERTIA]
        if x[X_BRAKE] != 0.0:
            x[X_TORQUE], x[X_SETSUM] = brake(q, x[X_RATE], x[X_SETSUM], h)
            x[X_ASTATE] = 0.0
        else:
            x[X_TORQUE], x[X_ASTATE], x[X_AHELD], x[X_SETSUM] = actuator(
                q, x[X_CMD], x[X_ASTATE], x[X_AHELD], x[X_TORQUE], x[X_SETSUM], h, relay_mode)
        tq[i] = x[X_TORQUE]
    for i in range(n):
        extra[i] = 0.0
    if coupled:
        ix, iy, iz = body[0], body[1], body[2]
        ii = PP[:, Q_INERTIA]
        wx, wy, wz = SS[ix, X_RATE], SS[iy, X_RATE], SS[iz, X_RATE]
        extra[ix] = (ii[iy] - ii[iz]) * wy * wz / ii[ix]
        extra[iy] = (ii[iz] - ii[ix]) * wz * wx / ii[iy]
        extra[iz] = (ii[ix] - ii[iy]) * wx * wy / ii[iz]
    for i in range(n):
        q = PP[i]
        x = SS[i]
        x[X_ANGLE], x[X_RATE], fr = move(q[Q_COULOMB], x[X_ANGLE], x[X_RATE],
                                         tq[i] / q[Q_INERTIA] + extra[i] + ext[i], h)
        x[X_DACC] = ext[i] + extra[i] + fr
        j = (k + 1) % slots
        HIST[j, i, 0] = x[X_ANGLE]
        HIST[j, i, 1] = x[X_RATE]


@_jit(inline=True)
def axis_run(q, x, ev, bases, hist, i, k0, steps, h, relay_mode, every):
    """Axis ``i`` of a decoupled row alone through ``steps`` substeps: the blocks of
    :func:`substep` and :func:`sample` in the same order, on one axis's state kept in
    local variables meanwhile (the axes do not interact). Twice as fast per substep."""
    slots = hist.shape[0]
    inertia, coul, base = q[Q_INERTIA], q[Q_COULOMB], bases[0]
    angle, rate, noise, torque = x[X_ANGLE], x[X_RATE], x[X_NOISE], x[X_TORQUE]
    state, held, setsum, dacc = x[X_ASTATE], x[X_AHELD], x[X_SETSUM], x[X_DACC]
    cmd, inj, sn, cs = x[X_CMD], x[X_INJ], x[X_SIN], x[X_COS]
    jj, phase, m = int(x[X_SLOT]), int(x[X_PHASE]), int(x[X_SAMPLE])
    delay = int(q[Q_DELAY_SUBSTEPS])
    inj_acc = inj / inertia
    braking = x[X_BRAKE] != 0.0
    for j in range(steps):
        k = k0 + j
        d, noise, sn, cs = disturbance(q, noise, sn, cs, ev, base, k * h, k)
        ext = d + inj_acc
        if braking:
            torque, setsum = brake(q, rate, setsum, h)
            state = 0.0
        else:
            torque, state, held, setsum = actuator(q, cmd, state, held, torque, setsum, h,
                                                   relay_mode)
        angle, rate, fr = move(coul, angle, rate, torque / inertia + 0.0 + ext, h)
        dacc = ext + 0.0 + fr
        jj += 1                     # (k + 1) % slots
        if jj == slots:
            jj = 0
        hist[jj, i, 0] = angle
        hist[jj, i, 1] = rate
        phase += 1                  # (k + 1) % every, as every
        if phase == every:
            phase = 0
            m += 1
            # the slot of substep k + 1 - delay; until the line has run that long, a slot
            # not yet written, which holds the start's angle as slot 0 does (sample())
            back = jj - delay
            read_sensor(q, x, bases, hist, i, back if back >= 0 else back + slots, m)
            x[X_APPLIED] = setsum / (every * h)
            setsum = 0.0
    x[X_ANGLE], x[X_RATE], x[X_NOISE], x[X_TORQUE] = angle, rate, noise, torque
    x[X_ASTATE], x[X_AHELD], x[X_SETSUM], x[X_DACC] = state, held, setsum, dacc
    x[X_SLOT], x[X_PHASE], x[X_SAMPLE] = jj, phase, m
    x[X_SIN], x[X_COS] = sn, cs


@_jit()
def advance_row(pp, ss, ev, bases, hist, k0, steps, h, coupled, relay_mode, body, every):
    """Advance one row from substep ``k0`` by ``steps`` substeps, sampling the sensor after
    each ``every``-th: axis by axis where the dynamics are decoupled."""
    if not coupled:
        for i in range(pp.shape[0]):
            axis_run(pp[i], ss[i], ev[i], bases[i], hist, i, k0, steps, h, relay_mode, every)
        return
    slots = hist.shape[0]
    work = np.empty((3, pp.shape[0]))
    for j in range(steps):
        k = k0 + j
        substep(pp, ss, ev, bases, hist, k, h, coupled, relay_mode, body, slots, work)
        if (k + 1) % every == 0:
            sample(pp, ss, bases, hist, k + 1, slots, (k + 1) // every)
            for i in range(pp.shape[0]):
                ss[i, X_APPLIED] = ss[i, X_SETSUM] / (every * h)
                ss[i, X_SETSUM] = 0.0
    k = k0 + steps
    for i in range(pp.shape[0]):
        ss[i, X_SLOT], ss[i, X_PHASE], ss[i, X_SAMPLE] = k % slots, k % every, k // every


@_jit(parallel=True)
def run_rows(PP, SS, EV, BASES, HIST, k0, steps, h, coupled, relay_mode, body, every):
    """:func:`advance_row` for every row, in parallel (a batch). One run goes through
    :func:`advance_row` directly: waking the thread pool for one row costs more than the
    row (the live plant at 500 ticks a second spent a core on it)."""
    for b in prange(PP.shape[0]):
        advance_row(PP[b], SS[b], EV[b], BASES[b], HIST[b], k0, steps, h, coupled, relay_mode,
                    body, every)


@_jit()
def start_rows(PP, SS, BASES, HIST):
    """Every row at rest on its initial angle (already in ``SS``): the delay line filled
    with it, the disturbance noise drawn stationary (draw 0), the sensor's first sample."""
    slots = HIST.shape[1]
    for b in range(PP.shape[0]):
        for i in range(PP.shape[1]):
            x = SS[b, i]
            for j in range(slots):
                HIST[b, j, i, 0] = x[X_ANGLE]
                HIST[b, j, i, 1] = 0.0
            x[X_NOISE] = (PP[b, i, Q_NOISE_RMS] * normal(BASES[b, i, 0], 0)
                          if PP[b, i, Q_NOISE_RMS] != 0.0 else 0.0)
            x[X_SLOT] = x[X_PHASE] = x[X_SAMPLE] = 0.0
            x[X_SIN], x[X_COS] = 0.0, 1.0
        sample(PP[b], SS[b], BASES[b], HIST[b], 0, slots, 0)


def warm():
    """Compile (or load) every kernel now, the drive's rule (:mod:`sim_plant.drive`) with
    them; the seconds it took."""
    import time
    from . import drive
    t0 = time.perf_counter()
    d = drive.Drive(0.02)
    d.take([0.0], 0.0, [[0.0], [0.0]], 0.002)
    d.segments(0, 10, 0.0, 0.001)
    PP = np.zeros((1, 1, NQ))
    PP[0, 0, Q_INERTIA] = PP[0, 0, Q_TORQUE_GAIN] = PP[0, 0, Q_LAG_ALPHA] = PP[0, 0, Q_LIMIT] = 1.0
    SS = np.zeros((1, 1, NX))
    EV = np.zeros((1, 1, 0, 3))
    BASES = np.zeros((1, 1, 3), dtype=np.uint64)
    HIST = np.zeros((1, 1, 1, 2))
    body = np.zeros(3, dtype=np.int64)
    start_rows(PP, SS, BASES, HIST)
    run_rows(PP, SS, EV, BASES, HIST, 0, 1, 0.001, False, False, body, 1)
    advance_row(PP[0], SS[0], EV[0], BASES[0], HIST[0], 1, 1, 0.001, False, False, body, 1)
    return time.perf_counter() - t0
