# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The timed simulator's events as one compiled loop, every run of a batch in parallel.

Per run, the events of :class:`adrc_attitude.sim.simulation._TimedRun` in time order, each
doing what that class's handler does: the plant's tick (integrate to it with what the drive
holds, :func:`sim_plant.drive.next_segment`; pause past a stall longer than the plant
catches up; publish a sample), a command's arrival (it acts from then; deferred while the
plant is stalled), a sample's arrival (:func:`adrc_attitude.core.loop_kernel.feedback`) and
the controller's tick (:func:`adrc_attitude.core.loop_kernel.tick`, the node's period, its
plans made where they are used). It holds no rule of its own, so a run is the scalar timed
run, bit for bit (``test/test_timed_batch.py``). The ticks of both timers are merged here
as they come (each timer's in order); only the messages in flight wait in a heap.
"""
import math

import numpy as np

from adrc_attitude.base.compiled import borrowed as B, inlined, jit, prange
from adrc_attitude.core import kernel as C, loop_kernel as L
from sim_plant import drive as D, kernel as K, noise

RAD2DEG = 180.0 / math.pi
DEPENDS = (C.__file__, L.__file__, D.__file__, K.__file__, noise.__file__)
# the kernels each event calls, inlined here (the same source): the compiler then optimises
# the event loop across them, as the batch's period loop (batch_kernel.py) does
_advance_row = inlined(K.advance_row)
_tick = inlined(L.tick)
_feedback = inlined(L.feedback)
_next_segment = inlined(D.next_segment)
PLANT_TICK, COMMAND, SAMPLE, TICK = 0, 1, 2, 3      # event kinds, in their order at a tie
# per run, from the driver: the loop's lead, the plant node's rules, and the range of each
# timer's ticks that falls in the run (timeline indices ``lo .. hi - 1``)
R_LEAD, R_CAP, R_STALL, R_TIMEOUT, R_BRAKE, R_P_LO, R_P_HI, R_T_LO, R_T_HI = range(9)
NR = 9
# per run, in the loop: integers (I_DPL_READY: the rows of the drive's plan made) and times
(I_PK, I_DEFERRED, I_SEG, I_LOGGED, I_DPL_READY) = range(5)
F_T0, F_LAST_PLANT = range(2)


@jit(inline=True)
def _before(ht, hk, hi, a, b):
    """Event ``a`` comes before event ``b``: by time, then kind, then index."""
    if ht[a] != ht[b]:
        return ht[a] < ht[b]
    if hk[a] != hk[b]:
        return hk[a] < hk[b]
    return hi[a] < hi[b]


@jit(inline=True)
def _swap(ht, hk, hi, a, b):
    ht[a], ht[b] = ht[b], ht[a]
    hk[a], hk[b] = hk[b], hk[a]
    hi[a], hi[b] = hi[b], hi[a]


@jit(inline=True)
def _push(ht, hk, hi, n, t, kind, k):
    """Add an event to the heap of ``n``; returns the new size."""
    ht[n], hk[n], hi[n] = t, kind, k
    i = n
    while i > 0:
        up = (i - 1) // 2
        if not _before(ht, hk, hi, i, up):
            break
        _swap(ht, hk, hi, i, up)
        i = up
    return n + 1


@jit(inline=True)
def _pop(ht, hk, hi, n):
    """Remove the first event of the heap of ``n`` (its place ``n - 1`` holds it after)."""
    n -= 1
    _swap(ht, hk, hi, 0, n)
    i = 0
    while True:
        a, b, m = 2 * i + 1, 2 * i + 2, i
        if a < n and _before(ht, hk, hi, a, m):
            m = a
        if b < n and _before(ht, hk, hi, b, m):
            m = b
        if m == i:
            return n
        _swap(ht, hk, hi, i, m)
        i = m


@jit(inline=True)
def _in_flight(times, transport, lo, hi, lead):
    """The most messages a timer's ticks ``lo .. hi - 1`` (schedule time ``times - lead``)
    have on their way at once: per tick, the ticks sent by its message's arrival, less
    those before it."""
    most = 0
    for i in range(lo, hi):
        arrive = (times[i] - lead) + transport[i]
        a, b = lo, hi                   # the first tick sent after ``arrive``
        while a < b:
            m = (a + b) // 2
            if times[m] - lead <= arrive:
                a = m + 1
            else:
                b = m
        most = max(most, a - i)
    return most


@jit(inline=True)
def _earlier(t, kind, k, t2, kind2, k2):
    return t < t2 or (t == t2 and (kind < kind2 or (kind == kind2 and k < k2)))


@jit(inline=True)
def _drive_plan(dv, dseed, dpl, lp, idx, per_u, rows):
    """Rows ``0 .. rows - 1`` of the plan the drive follows, made from its seeds (the state
    and setpoint of the tick that sent it): the command's values, each axis's prediction on
    its own. A prediction's first rows do not depend on how many follow, so the drive makes
    only the rows it has reached."""
    ns = dseed.shape[1] - 1
    tmp = np.empty(rows)
    for m in range(rows):
        dpl[m, :] = dv
    for j in range(idx.shape[0]):
        C.predict(lp[j], dseed[j, :ns], dseed[j, ns], tmp)
        for m in range(rows):
            dpl[m, idx[j]] = tmp[m] * per_u[j]


@jit(inline=True)
def _run_to(w, iv, d, dv, dseed, dpl, lp, idx, per_u, k1, t0, h, coupled, relay_mode, body,
            every, brake):
    """The plant (``w``: its row's arrays) from its substep up to ``k1`` with what the drive
    applies."""
    pp, ss, ev, bases, hist = w
    k = iv[I_PK]
    while k < k1:
        n, m = _next_segment(d, k, k1, t0, h)
        if m >= 1 and m >= iv[I_DPL_READY]:      # row 0 is the command itself
            rows = min(dpl.shape[0], max(m + 1, 2 * iv[I_DPL_READY]))
            _drive_plan(dv, dseed, dpl, lp, idx, per_u, rows)
            iv[I_DPL_READY] = rows
        for i in range(ss.shape[0]):
            if m == D.NOTHING:
                ss[i, K.X_CMD] = 0.0
                ss[i, K.X_BRAKE] = 1.0 if brake else 0.0
            else:
                ss[i, K.X_BRAKE] = 0.0
                ss[i, K.X_CMD] = dv[i] if m <= 0 else dpl[m, i]
        _advance_row(pp, ss, ev, bases, hist, k, n, h, coupled, relay_mode, body, every)
        k += n
    iv[I_PK] = k


@jit(inline=True)
def _take(iv, d, dv, dseed, dpl, cmd, seed, has_plan, now, dt):
    """A command (``cmd``, with the seeds of its plan where ``has_plan``) arrives at the
    drive at ``now``."""
    dv[:] = cmd
    dseed[:, :] = seed
    iv[I_DPL_READY] = 0
    D.take(d, now, dpl.shape[0] if has_plan else 0, dt)


@jit(inline=True)
def _shift(ev, ev_t0, t0):
    """The disturbance events on the schedule's clock of a plant whose time 0 is ``t0``."""
    for i in range(ev.shape[0]):
        for e in range(ev.shape[1]):
            ev[i, e, 0] = ev_t0[i, e] + (-t0)


@jit(inline=True)
def _plant_tick(t, k, w, run, iv, fv, d, dv, dseed, dpl, dfr, lp, idx, per_u, ev_t0, h,
                coupled, relay_mode, body, every, smp, dt):
    """Integrate to ``t`` (pausing past a stall longer than the plant catches up), take a
    command deferred through a stall, and publish sample ``k`` (its ring slot)."""
    pp, ss, ev, bases, hist = w
    due = int((t - fv[F_T0]) / h + 1e-9) - iv[I_PK]
    if due * h > run[R_CAP]:
        fv[F_T0] += due * h - run[R_CAP]
        _shift(ev, ev_t0, fv[F_T0])
    _run_to(w, iv, d, dv, dseed, dpl, lp, idx, per_u, int((t - fv[F_T0]) / h + 1e-9),
            fv[F_T0], h, coupled, relay_mode, body, every, run[R_BRAKE] != 0.0)
    fv[F_LAST_PLANT] = t
    if iv[I_DEFERRED] != 0:
        cmd, seed, has_plan = dfr
        _take(iv, d, dv, dseed, dpl, cmd, seed, has_plan[0], t, dt)
        iv[I_DEFERRED] = 0
    na = idx.shape[0]
    smp[0] = t
    for j in range(na):
        x = ss[idx[j]]
        smp[1 + j] = x[K.X_MANGLE] * RAD2DEG
        smp[1 + na + j] = x[K.X_APPLIED] / per_u[j]


@jit(inline=True)
def _controller_tick(t, k, g, c, a, lp, ls, pl, ps, iv, times, sp0, spk, last_sp, sps, us,
                     cur, idx, per_u, relay_mode, cmd, seed, has_plan):
    """The node's tick at ``t``: the setpoints, the loop, the command (and the seeds of its
    plan) written to its ring slot."""
    while iv[I_SEG] + 1 < times.shape[0] and t >= times[iv[I_SEG] + 1]:
        iv[I_SEG] += 1
    na = idx.shape[0]
    for j in range(na):
        sps[j] = sp0[j] if iv[I_SEG] < 0 else spk[iv[I_SEG], j]
        last_sp[j] = sps[j]
    status = _tick(g, c, a, lp, ls, pl, ps, t, sps, us)
    for j in range(na):
        rel = 0.0 if status == 0 else float(int(ls[j, C.S_RELAY]))
        cur[idx[j]] = rel if relay_mode else us[j] * per_u[j]
    cmd[:] = cur
    has_plan[0] = g[L.G_HAS_PLANS] != 0.0
    if has_plan[0]:
        seed[:, :] = ps


@jit(inline=True)
def _log(r, t, b, ss, ls, idx, LT, ANG, U, REL, rec_u, rec_rel):
    LT[r, b] = t
    for j in range(idx.shape[0]):
        ANG[r, b, j] = ss[idx[j], K.X_ANGLE] * RAD2DEG
        if rec_u:
            U[r, b, j] = ls[j, C.S_U]
        if rec_rel:
            REL[r, b, j] = ls[j, C.S_RELAY]


@jit(depends=DEPENDS)
def _one_run(b, P, S0, G0, LC, A0, w, ev_t0, idx, per_u, sp0, times, spk, pt, tt, ft, ct,
             run, h, coupled, relay_mode, body, every, LT, ANG, U, REL, SPL, rec_u, rec_rel):
    """Run ``b`` of :func:`run_timed`: its working arrays made here, which own them while
    :func:`_events` runs it on borrowed views; the rows it logged."""
    lead = run[R_LEAD]
    # ring slots for the commands and samples in flight: more than are ever at once
    rc = _in_flight(tt, ct, int(run[R_T_LO]), int(run[R_T_HI]), lead) + 2
    rs = _in_flight(pt, ft, int(run[R_P_LO]), int(run[R_P_HI]), lead) + 2
    na, nx, ns = idx.shape[0], w[1].shape[0], S0.shape[1]
    steps = int(LC[b, L.C_PLAN_STEPS])
    loop = (S0[b * na:(b + 1) * na].copy(), G0[b].copy(), A0[b].copy(),
            np.zeros((na, steps)), np.zeros((na, ns + 1)))
    drive = (np.zeros(D.ND), np.zeros(nx), np.zeros((na, ns + 1)), np.zeros((steps, nx)),
             np.zeros(nx), np.zeros((na, ns + 1)), np.zeros(1, dtype=np.bool_))
    rings = (np.zeros((rc, nx)), np.zeros((rc, na, ns + 1)), np.zeros(rc, dtype=np.bool_),
             np.zeros((rs, 1 + 2 * na)), np.empty(rc + rs + 2),
             np.empty(rc + rs + 2, np.int64), np.empty(rc + rs + 2, np.int64))
    scratch = (np.zeros(5, dtype=np.int64), np.zeros(2), sp0.copy(), np.empty(na),
               np.empty(na), np.empty(na), np.empty(na), np.zeros(nx))
    return _events(b, P, LC, w, ev_t0, idx, per_u, sp0, times, spk, pt, tt, ft, ct, run, h,
                   coupled, relay_mode, body, every, LT, ANG, U, REL, SPL, rec_u, rec_rel,
                   loop, drive, rings, scratch)


@jit(depends=DEPENDS)
def _events(b, P, LC, w, ev_t0, idx, per_u, sp0, times, spk, pt, tt, ft, ct, run, h,
            coupled, relay_mode, body, every, LT, ANG, U, REL, SPL, rec_u, rec_rel,
            loop, drive, rings, scratch):
    """Run ``b`` through all its events, in time order, on views that count no references
    (:func:`adrc_attitude.base.compiled.borrowed`: the caller owns every array)."""
    lead = run[R_LEAD]
    ip, p_hi, it, t_hi = int(run[R_P_LO]), int(run[R_P_HI]), int(run[R_T_LO]), \
        int(run[R_T_HI])
    na = idx.shape[0]
    lp, c = B(P[b * na:(b + 1) * na]), B(LC[b])
    ls, g, a, pl, ps = B(loop[0]), B(loop[1]), B(loop[2]), B(loop[3]), B(loop[4])
    d, dv, dseed, dpl = B(drive[0]), B(drive[1]), B(drive[2]), B(drive[3])
    dfr = (B(drive[4]), B(drive[5]), B(drive[6]))
    cr, csd, chp, sr = B(rings[0]), B(rings[1]), B(rings[2]), B(rings[3])
    ht, hk, hi = B(rings[4]), B(rings[5]), B(rings[6])
    rc, rs = cr.shape[0], sr.shape[0]
    iv, fv, last_sp = B(scratch[0]), B(scratch[1]), B(scratch[2])
    sps, us, meas, app, cur = B(scratch[3]), B(scratch[4]), B(scratch[5]), B(scratch[6]), \
        B(scratch[7])
    w = (B(w[0]), B(w[1]), B(w[2]), B(w[3]), B(w[4]))
    ev_t0, idx, per_u, sp0, times, spk = B(ev_t0), B(idx), B(per_u), B(sp0), B(times), B(spk)
    pt, tt, ft, ct, run, body = B(pt), B(tt), B(ft), B(ct), B(run), B(body)
    LT, ANG, U, REL, SPL = B(LT), B(ANG), B(U), B(REL), B(SPL)
    dt = lp[0, C.P_DT]
    d[D.D_TIMEOUT], d[D.D_TIMED_OUT] = run[R_TIMEOUT], 1.0
    iv[I_SEG] = -1
    fv[F_T0] = fv[F_LAST_PLANT] = -lead
    _shift(w[2], ev_t0, fv[F_T0])
    nh, t, kind, k = 0, 0.0, TICK, 0
    while ip < p_hi or it < t_hi or nh > 0:
        timer = ip < p_hi or it < t_hi
        if timer:       # the timers' next tick: the plant's first at a tie (its kind is)
            if ip < p_hi and (it >= t_hi or pt[ip] - lead <= tt[it] - lead):
                t, kind, k = pt[ip] - lead, PLANT_TICK, ip
            else:
                t, kind, k = tt[it] - lead, TICK, it
        if nh > 0 and (not timer or _earlier(ht[0], hk[0], hi[0], t, kind, k)):
            nh = _pop(ht, hk, hi, nh)               # a message arrives
            t, kind, k = ht[nh], hk[nh], hi[nh]
        elif kind == PLANT_TICK:                    # a timer ticks
            ip += 1
        else:
            it += 1
        if kind == PLANT_TICK:
            _plant_tick(t, k, w, run, iv, fv, d, dv, dseed, dpl, dfr, lp, idx, per_u, ev_t0,
                        h, coupled, relay_mode, body, every, sr[k % rs], dt)
            nh = _push(ht, hk, hi, nh, t + ft[k], SAMPLE, k)
            if t >= 0.0:
                if iv[I_LOGGED] == 0:
                    SPL[b, :] = last_sp
                _log(iv[I_LOGGED], t, b, w[1], ls, idx, LT, ANG, U, REL, rec_u, rec_rel)
                iv[I_LOGGED] += 1
        elif kind == COMMAND:
            s = k % rc
            if t - fv[F_LAST_PLANT] > run[R_STALL]:     # taken after the stalled plant's tick
                dfr[0][:] = cr[s]
                dfr[1][:, :] = csd[s]
                dfr[2][0] = chp[s]
                iv[I_DEFERRED] = 1
            else:
                _run_to(w, iv, d, dv, dseed, dpl, lp, idx, per_u,
                        int((t - fv[F_T0]) / h + 1e-9), fv[F_T0], h, coupled, relay_mode,
                        body, every, run[R_BRAKE] != 0.0)
                _take(iv, d, dv, dseed, dpl, cr[s], csd[s], chp[s], t, dt)
        elif kind == SAMPLE:
            smp = sr[k % rs]
            meas[:] = smp[1:1 + na]
            app[:] = smp[1 + na:]
            _feedback(g, a, meas, t, smp[0], app, True)
        else:
            s = k % rc
            _controller_tick(t, k, g, c, a, lp, ls, pl, ps, iv, times, sp0, spk, last_sp,
                             sps, us, cur, idx, per_u, relay_mode, cr[s], csd[s],
                             chp[s:s + 1])
            nh = _push(ht, hk, hi, nh, t + ct[k], COMMAND, k)
    return iv[I_LOGGED]


@jit(parallel=True, depends=DEPENDS)
def run_timed(P, S0, G0, LC, A0, PP, SS, EV, EV_T0, BASES, HIST, idx, per_u, sp0, times, SPK,
              PT, TT, FT, CT, RUN, h, coupled, relay_mode, body, every, LT, ANG, U, REL, SPL,
              rows, rec_u, rec_rel):
    """Every run ``b`` through its events (in parallel over the runs).

    ``P``, ``S0``: controller rows (run ``b``'s axis ``j`` at ``b * na + j``); ``G0``,
    ``LC``, ``A0``: each run's loop state, configuration and axis rows (:mod:`loop_kernel`);
    ``PP`` .. ``HIST``: the plant rows, ``EV_T0`` the events' configured times. ``sp0[b]``,
    ``SPK``: the clamped start and schedule setpoints, entry ``g`` from ``times[g]``.
    ``PT``, ``TT``: the plant's and the controller's ticks (the timeline's clock, in order;
    run ``b`` uses ``RUN[b, R_P_LO] .. RUN[b, R_P_HI] - 1`` and the ``R_T_`` range),
    ``FT``, ``CT``: the samples' and the commands' transports, by the same index.
    Logged at plant ticks from time 0 into ``LT``, ``ANG``, ``U``, ``REL`` (where
    ``rec_u``, ``rec_rel``), ``SPL`` the setpoint at the first; ``rows[b]`` their count."""
    for b in prange(PP.shape[0]):
        w = (PP[b], SS[b], EV[b], BASES[b], HIST[b])
        rows[b] = _one_run(b, P, S0, G0, LC, A0, w, EV_T0[b], idx, per_u[b], sp0[b], times,
                           SPK, PT[b], TT[b], FT[b], CT[b], RUN[b], h, coupled, relay_mode,
                           body, every, LT, ANG, U, REL, SPL, rec_u, rec_rel)


def warm():
    """Compile (or load) :func:`run_timed` for the logs the simulators keep (the angle as
    float64 and as float32): one short run of each. The seconds it took."""
    import time
    from adrc_attitude.sim.phase import config_dir, load_phase
    from adrc_attitude.sim.timed_batch import run_batch_timed
    from adrc_attitude.sim.timing import Timeline
    t0 = time.perf_counter()
    phase = load_phase(config_dir() / "phase2_separation_hold.yaml")
    tl = Timeline(np.arange(0.0, 0.02, 0.002), np.arange(0.0, 0.02, 0.002), np.full(10, 1e-4),
                  np.full(10, 1e-4))
    for dtype in (np.float64, np.float32):
        run_batch_timed(phase, [tl], dtype=dtype, record_u=True, record_relay=True)
    return time.perf_counter() - t0
