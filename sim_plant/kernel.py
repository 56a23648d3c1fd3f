# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant's substep, written once: a compiled kernel over flat per-run arrays.

One run of the plant (all its axes) is a row of: parameters ``PP[run, axis, Q_*]``, state
``SS[run, axis, X_*]``, disturbance events ``EV[run, axis, event, (t0, duration,
magnitude)]``, the noise streams' bases ``BASES[run, axis, (disturbance, angle, rate)]``
and the sensor's delay line ``HIST[run, slot, axis, (angle, rate)]``. :func:`run_rows`
advances every row by whole substeps, in parallel over the rows; the scalar plant
(:class:`sim_plant.plant.Plant`, one row) and the batch plant (:class:`sim_plant.batch.
BatchPlant`, many) are views of these arrays. Runs advance in lockstep: substep ``k`` is at
``t = k h``, and every noise draw is a pure function of its stream and an index that
follows from ``k`` (:mod:`sim_plant.noise`), so a run of a batch is the same run alone.

Per axis and substep (docs/MATH.md section 1, docs/SCENARIOS.md for the disturbance):
disturbance ``bias + amp sin(w t) + noise + events + injected / I``; actuator (saturated
torque with a first-order lag, or an on/off relay with a minimum on-time); dynamics
``I theta_dd = T_c + T_d`` (decoupled) or Euler's equation with the gyroscopic term
(coupled); Coulomb friction with stiction, stopping the axis inside a substep where the rate
crosses zero; the sensor's delay line, Gaussian noise and quantisation on every
``sensor_every``-th substep. With each sample goes the drive's report of the torque it was
set to over the sample's interval (its mean, ``X_APPLIED``): the command as it held it,
limited, timed out, and in relay mode the relay's state; not the gain error or the lag.
"""
import math

import numpy as np

from .compiled import HAVE_NUMBA, jit as _jit, prange
from .noise import TWO32, normal as _normal_py

(Q_INERTIA, Q_LIMIT, Q_RELAY_T, Q_GAIN, Q_BIAS, Q_AMP, Q_W, Q_NRMS, Q_NA, Q_NB, Q_COUL,
 Q_S_NOISE, Q_S_QUANT, Q_R_NOISE, Q_ALPHA, Q_MIN_ON, Q_DELAY) = range(17)
NQ = 17
(X_ANGLE, X_RATE, X_DACC, X_TORQUE, X_INJ, X_CMD, X_ASTATE, X_AHELD, X_NOISE, X_MANGLE,
 X_MRATE, X_SETSUM, X_APPLIED) = range(13)
NX = 13

_C1 = np.uint64(0xBF58476D1CE4E5B9)
_C2 = np.uint64(0x94D049BB133111EB)
_S30, _S27, _S31, _S32 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(32)
_LOW = np.uint64(0xFFFFFFFF)
_TWO_PI = 2.0 * math.pi


if HAVE_NUMBA:
    @_jit()
    def normal(base, k):
        """Draw ``k`` of the stream whose hash is ``base`` (:func:`sim_plant.noise.normal`,
        compiled)."""
        z = base + np.uint64(k)
        z = (z ^ (z >> _S30)) * _C1
        z = (z ^ (z >> _S27)) * _C2
        z = z ^ (z >> _S31)
        u1 = (float(z >> _S32) + 0.5) * TWO32
        u2 = float(z & _LOW) * TWO32
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(_TWO_PI * u2)
else:                                             # pragma: no cover
    def normal(base, k):
        return _normal_py(int(base), int(k))


@_jit()
def read_sensor(q, x, bases, hist, i, k, slots, m):
    """Axis ``i``'s sensor reading after substep ``k`` (sample number ``m``): the angle and
    rate ``delay`` substeps ago, plus noise, the angle quantised."""
    back = k - int(q[Q_DELAY])
    if back < 0:
        back = 0
    j = back % slots
    a = hist[j, i, 0]
    r = hist[j, i, 1]
    if q[Q_S_NOISE] != 0.0:
        a += q[Q_S_NOISE] * normal(bases[1], m)
    if q[Q_S_QUANT] != 0.0:
        a = q[Q_S_QUANT] * math.floor(a / q[Q_S_QUANT] + 0.5)
    if q[Q_R_NOISE] != 0.0:
        r += q[Q_R_NOISE] * normal(bases[2], m)
    x[X_MANGLE] = a
    x[X_MRATE] = r


@_jit()
def sample(PP, SS, BASES, HIST, k, slots, m):
    """The sensor's reading of one row after substep ``k`` (sample number ``m``)."""
    for i in range(PP.shape[0]):
        read_sensor(PP[i], SS[i], BASES[i], HIST, i, k, slots, m)


@_jit()
def disturbance(q, x, ev, base, t, k):
    """Axis disturbance acceleration over substep ``k`` (at ``t``), the injected torque
    aside: bias, sine, the Gauss-Markov noise (advanced here) and the events."""
    a = q[Q_BIAS]
    if q[Q_AMP] != 0.0:
        a += q[Q_AMP] * math.sin(q[Q_W] * t)
    if q[Q_NRMS] != 0.0:
        a += x[X_NOISE]
        x[X_NOISE] = q[Q_NA] * x[X_NOISE] + q[Q_NB] * q[Q_NRMS] * normal(base, k + 1)
    for e in range(ev.shape[0]):
        t0, d = ev[e, 0], ev[e, 1]
        if t >= t0 and (d <= 0.0 or t < t0 + d):
            a += ev[e, 2]
    return a


@_jit()
def actuator(q, x, h, relay_mode):
    """Delivered torque after one substep of one axis's actuator."""
    if relay_mode:
        c = x[X_CMD]
        want = 1.0 if c > 0.5 else (-1.0 if c < -0.5 else 0.0)
        x[X_AHELD] += h
        if want != x[X_ASTATE] and (x[X_ASTATE] == 0.0 or x[X_AHELD] >= q[Q_MIN_ON]):
            x[X_ASTATE] = want
            x[X_AHELD] = 0.0
        target = x[X_ASTATE] * q[Q_RELAY_T]
    else:
        target = x[X_CMD]
    lim = q[Q_LIMIT]
    # what the drive reports: its setpoint after its limit (it cannot see its gain error)
    x[X_SETSUM] += (lim if target > lim else (-lim if target < -lim else target)) * h
    target = q[Q_GAIN] * target
    target = lim if target > lim else (-lim if target < -lim else target)
    x[X_TORQUE] += q[Q_ALPHA] * (target - x[X_TORQUE])
    return x[X_TORQUE]


@_jit()
def move(q, x, acc, h):
    """One substep of one axis under the acceleration ``acc`` (friction aside): Coulomb
    friction with stiction, the axis stopping inside the substep where its rate crosses
    zero. Returns the friction's acceleration."""
    c = q[Q_COUL]
    w0 = x[X_RATE]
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
        x[X_ANGLE] += w0 * ts + 0.5 * a_tot * ts * ts
        x[X_RATE] = 0.0
    else:
        x[X_ANGLE] += w0 * h + 0.5 * a_tot * h * h
        x[X_RATE] = w1
    return fr


@_jit()
def substep(PP, SS, EV, BASES, HIST, k, h, coupled, relay_mode, body, slots, scratch):
    """Substep ``k`` (from ``t = k h`` to ``(k+1) h``) of one row (``scratch``: 3 x axes),
    every axis at once (the coupled rigid body needs all rates)."""
    n = PP.shape[0]
    t = k * h
    ext = scratch[0]
    tq = scratch[1]
    extra = scratch[2]
    for i in range(n):
        q = PP[i]
        x = SS[i]
        ext[i] = disturbance(q, x, EV[i], BASES[i, 0], t, k) + x[X_INJ] / q[Q_INERTIA]
        tq[i] = actuator(q, x, h, relay_mode)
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
        fr = move(q, x, tq[i] / q[Q_INERTIA] + extra[i] + ext[i], h)
        x[X_DACC] = ext[i] + extra[i] + fr
        j = (k + 1) % slots
        HIST[j, i, 0] = x[X_ANGLE]
        HIST[j, i, 1] = x[X_RATE]


@_jit()
def axis_run(q, x, ev, bases, hist, i, k0, steps, h, relay_mode, every):
    """Axis ``i`` of a decoupled row alone through ``steps`` substeps: the blocks of
    :func:`substep` and :func:`sample` in the same order, on one axis's state while it is
    in the registers (the axes do not interact). Twice as fast per substep."""
    slots = hist.shape[0]
    inertia = q[Q_INERTIA]
    for j in range(steps):
        k = k0 + j
        ext = disturbance(q, x, ev, bases[0], k * h, k) + x[X_INJ] / inertia
        tq = actuator(q, x, h, relay_mode)
        fr = move(q, x, tq / inertia + 0.0 + ext, h)
        x[X_DACC] = ext + 0.0 + fr
        jj = (k + 1) % slots
        hist[jj, i, 0] = x[X_ANGLE]
        hist[jj, i, 1] = x[X_RATE]
        if (k + 1) % every == 0:
            read_sensor(q, x, bases, hist, i, k + 1, slots, (k + 1) // every)
            x[X_APPLIED] = x[X_SETSUM] / (every * h)
            x[X_SETSUM] = 0.0


@_jit()
def advance_row(pp, ss, ev, bases, hist, k0, steps, h, coupled, relay_mode, body, every):
    """Advance one row from substep ``k0`` by ``steps`` substeps, sampling the sensor after
    each ``every``-th: axis by axis where the dynamics are decoupled."""
    if not coupled:
        for i in range(pp.shape[0]):
            axis_run(pp[i], ss[i], ev[i], bases[i], hist, i, k0, steps, h, relay_mode, every)
        return
    slots = hist.shape[0]
    scratch = np.empty((3, pp.shape[0]))
    for j in range(steps):
        k = k0 + j
        substep(pp, ss, ev, bases, hist, k, h, coupled, relay_mode, body, slots, scratch)
        if (k + 1) % every == 0:
            sample(pp, ss, bases, hist, k + 1, slots, (k + 1) // every)
            for i in range(pp.shape[0]):
                ss[i, X_APPLIED] = ss[i, X_SETSUM] / (every * h)
                ss[i, X_SETSUM] = 0.0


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
            x[X_NOISE] = (PP[b, i, Q_NRMS] * normal(BASES[b, i, 0], 0)
                          if PP[b, i, Q_NRMS] != 0.0 else 0.0)
        sample(PP[b], SS[b], BASES[b], HIST[b], 0, slots, 0)


def warm():
    """Compile (or load) every kernel now; the seconds it took."""
    import time
    t0 = time.perf_counter()
    PP = np.zeros((1, 1, NQ))
    PP[0, 0, Q_INERTIA] = PP[0, 0, Q_GAIN] = PP[0, 0, Q_ALPHA] = PP[0, 0, Q_LIMIT] = 1.0
    SS = np.zeros((1, 1, NX))
    EV = np.zeros((1, 1, 0, 3))
    BASES = np.zeros((1, 1, 3), dtype=np.uint64)
    HIST = np.zeros((1, 1, 1, 2))
    body = np.zeros(3, dtype=np.int64)
    start_rows(PP, SS, BASES, HIST)
    run_rows(PP, SS, EV, BASES, HIST, 0, 1, 0.001, False, False, body, 1)
    advance_row(PP[0], SS[0], EV[0], BASES[0], HIST[0], 1, 1, 0.001, False, False, body, 1)
    return time.perf_counter() - t0
