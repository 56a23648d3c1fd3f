# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The batch simulator's ideal control periods as one compiled loop: every run in parallel,
each run through a span of periods while its state stays in the cache.

Per run and period the loop is :func:`adrc_attitude.sim.simulation.run_phase`'s: read the
latest sensor sample (and the drive's report), step each axis
(:func:`adrc_attitude.core.loop_kernel.step_axis`, the node's step of one axis), log the
true angle, command torque (or the relay state), advance the run's plant row by one
control period (:func:`sim_plant.kernel.advance_row`). It holds no law of its own, so a run
of a batch is the scalar run, bit for bit (``test/test_batch.py``). Under a live timeline
the batch is :mod:`adrc_attitude.sim.timed_kernel`'s event loop instead.
"""
import math

import numpy as np

from adrc_attitude.core import kernel as C, loop_kernel as L
from sim_plant import kernel as K, noise
from adrc_attitude.base.compiled import borrowed as B, inlined, jit, prange

RAD2DEG = 180.0 / math.pi
# the kernels this loop is built of (its cache follows their files), and the ones it calls
# every period inlined here: a call per period of the plant's row and the controller's
# step cost the loop a third of its time
DEPENDS = (C.__file__, L.__file__, K.__file__, noise.__file__)
_step_axis = inlined(L.step_axis)
_advance_row = inlined(K.advance_row)


@jit(parallel=True, depends=DEPENDS)
def run_periods(P, S, PP, SS, EV, BASES, HIST, idx, per_u, by_applied, sp0, SPK, seg,
                k0, k1, substeps, h, coupled, relay_mode, body, every, ANG, U, REL, rec_u,
                rec_rel):
    """Periods ``k0 .. k1 - 1`` of every run ``b`` (in parallel over the runs).

    ``P``/``S``: the controller rows, run ``b``'s axis ``j`` at row ``b * na + j``;
    ``PP``/``SS``/``EV``/``BASES``/``HIST``: the plant rows (:mod:`sim_plant.kernel`),
    controller axis ``j`` on plant axis ``idx[j]``. ``per_u[b, j]``: torque per unit of
    ``u``; ``by_applied[b]``: the run's observers integrate the drive's report. Setpoint of
    period ``k``: ``sp0[b]`` while ``seg[k] < 0``, else ``SPK[seg[k]]``.
    ``ANG``/``U``/``REL[k, b, j]``: the log (``U``, ``REL`` where ``rec_u``, ``rec_rel``).
    The loop works on views that count no references (:func:`adrc_attitude.base.compiled.
    borrowed`) of arrays this call owns or is given."""
    na = idx.shape[0]
    no_plan = np.zeros(0)
    rows = np.zeros((PP.shape[0], L.NA))        # the axis row step_axis reads and keeps
    P, S, idx, per_u, sp0, SPK, seg = B(P), B(S), B(idx), B(per_u), B(sp0), B(SPK), B(seg)
    ANG, U, REL = B(ANG), B(U), B(REL)
    for b in prange(PP.shape[0]):
        pp, ss, ev, bases, hist = B(PP[b]), B(SS[b]), B(EV[b]), B(BASES[b]), B(HIST[b])
        a = B(rows[b])
        a[L.A_USES_APPLIED] = 1.0 if by_applied[b] else 0.0
        for k in range(k0, k1):
            g = seg[k]
            for j in range(na):
                p, s, x = P[b * na + j], S[b * na + j], ss[idx[j]]
                y = x[K.X_MANGLE] * RAD2DEG
                if k == 0:                       # a bumpless start on the first sample
                    C.reset(p, s, y, False, False)
                sp = sp0[b, j] if g < 0 else SPK[g, j]
                _step_axis(p, s, sp, y, 1, 0, L.PLAN_NONE, 0.0, no_plan, -1, True,
                           x[K.X_APPLIED] / per_u[b, j], a, False, False)
                x[K.X_CMD] = s[C.S_RELAY] if relay_mode else s[C.S_U] * per_u[b, j]
                ANG[k, b, j] = x[K.X_ANGLE] * RAD2DEG
                if rec_u:
                    U[k, b, j] = s[C.S_U]
                if rec_rel:
                    REL[k, b, j] = s[C.S_RELAY]
            _advance_row(pp, ss, ev, bases, hist, k * substeps, substeps, h, coupled,
                         relay_mode, body, every)


def warm():
    """Compile (or load) :func:`run_periods` for the logs the simulators keep (the angle
    as float64 and as float32); the seconds it took."""
    import time
    t0 = time.perf_counter()
    P = np.zeros((1, C.NP))
    P[0, C.P_DT], P[0, C.P_R], P[0, C.P_AC], P[0, C.P_INV_AC], P[0, C.P_EMAX] = \
        0.002, 1.0, 1.0, 1.0, 1.0
    S = np.zeros((1, C.NS))
    PP = np.zeros((1, 1, K.NQ))
    for q in (K.Q_INERTIA, K.Q_TORQUE_GAIN, K.Q_LAG_ALPHA, K.Q_LIMIT):
        PP[0, 0, q] = 1.0
    SS = np.zeros((1, 1, K.NX))
    EV = np.zeros((1, 1, 0, 3))
    BASES = np.zeros((1, 1, 3), dtype=np.uint64)
    HIST = np.zeros((1, 1, 1, 2))
    idx, body = np.zeros(1, dtype=np.int64), np.zeros(3, dtype=np.int64)
    one, seg = np.ones((1, 1)), np.full(1, -1, dtype=np.int64)
    for dtype in (np.float64, np.float32):
        run_periods(P, S, PP, SS, EV, BASES, HIST, idx, one, np.zeros(1, dtype=np.bool_), one,
                    one, seg, 0, 1, 1, 0.002, False, False, body, 1,
                    np.zeros((1, 1, 1), dtype=dtype), np.zeros((1, 1, 1)),
                    np.zeros((1, 1, 1), dtype=np.int8), False, False)
    return time.perf_counter() - t0
