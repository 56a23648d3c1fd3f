# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The live loop's timing rules (core/loop_kernel.py, through core/loop.py) and the timing
model (sim/timing.py).

References: the rules as the module states them, checked on hand-made cases; the lateness
estimator against timelines whose lateness is known because the test drew it."""
import math
import pathlib

import numpy as np
import pytest

from adrc_attitude.core import ControllerConfig, make_axis_controller
from adrc_attitude.core import kernel as K
from adrc_attitude.core.errors import ParameterError
from adrc_attitude.core import loop_kernel as L
from adrc_attitude.core.loop import MATCH_LIMIT, ControlLoop, step_axis
from adrc_attitude.sim.timing import (TimingModel, _grid_ticks, _lateness, command_transport,
                                      draw_timeline)

pytestmark = pytest.mark.unit

DT = 0.002


def test_step_clock_counts_elapsed_periods_and_restarts_after_a_long_stall():
    g, c, _ = L.new_state(1, DT, 0.05, None, 0, False, True)
    c[L.C_MAX_CATCH_UP] = 20
    assert L.clock_advance(g, c, 1.0) == (1, pytest.approx(1.0 - DT))
    assert L.clock_advance(g, c, 1.0 + DT)[0] == 1
    n, t_prev = L.clock_advance(g, c, 1.0 + 4.5 * DT)    # late: 3.5 periods since
    assert n == 3 and t_prev == pytest.approx(1.0 + DT)
    n, _ = L.clock_advance(g, c, 1.0 + 100 * DT)         # beyond 20 periods: a fresh start
    assert n == 1


@pytest.mark.parametrize("sample_t, expected", [
    (math.nan, -1),               # no new sample: every step predicts
    (0.0 - 0.010, 0),             # older than the catch-up: the first step
    (0.0 + 0.5 * DT, 0),          # within the first step's period
    (0.0 + 1.0 * DT, 0),          # exactly at the first step's time
    (0.0 + 2.2 * DT, 2),          # inside the third
    (0.0 + 9.0 * DT, 3),          # newer than the last step: the last
])
def test_a_sample_goes_to_the_first_step_at_or_after_it(sample_t, expected):
    assert L.sample_step(4, 0.0, DT, sample_t) == expected


def test_a_prediction_step_leaves_the_observer_uncorrected():
    """Feeding one stale sample to every step of a catch-up drags the observer; predicting
    on the steps without a sample does not: with the plant at rest and no command, the
    enhanced controller's disturbance estimate stays put."""
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    c = make_axis_controller(cfg)
    c.reset(0.0)
    c.s[K.S_Z2] = 1.0                  # the estimate says the axis moves at 1 deg/s
    z3 = c.s[K.S_Z3]
    c.step(0.0, None)
    assert c.s[K.S_Z3] == z3           # no innovation: z3 unchanged
    assert c.s[K.S_Z1] == pytest.approx(DT * 1.0)


def test_step_axis_predicts_on_all_but_the_sample_step():
    """Four steps, the sample on the third: the same state as stepping a twin by hand with
    no sample, no sample, the sample, no sample."""
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    c, twin = make_axis_controller(cfg), make_axis_controller(cfg)
    for x in (c, twin):
        x.reset(0.0)
        x.s[K.S_Z2] = 1.0
    step_axis(c, 1.0, 0.5, 4, 2)
    for y in (None, None, 0.5, None):
        twin.step(1.0, y)
    assert np.array_equal(c.s, twin.s)
    twin.step(1.0, None)
    assert not np.array_equal(c.s, twin.s)


def test_control_loop_goes_stale_and_resumes_keeping_the_rate_after_a_short_loss():
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    c = make_axis_controller(cfg)
    loop = ControlLoop([c], DT, 0.05)
    assert loop.tick(0.0, [0.0]) is None                  # no feedback yet
    t = 0.0
    for k in range(200):                                   # moving at 2 deg/s
        t = k * DT
        loop.feedback([2.0 * t], t, t)
        assert loop.tick(t, [10.0]) is not None
    rate = c.s[K.S_Z2]
    assert rate == pytest.approx(2.0, abs=0.3)
    t_lost = t
    while t < t_lost + 0.2:                                # the loop ticks on, no feedback
        t += DT
        out = loop.tick(t, [10.0])
    assert out is None and loop.stale
    loop.feedback([2.0 * t], t, t)                         # back after 0.2 s
    epoch = loop.epoch
    profile = (c.s[K.S_X1], c.s[K.S_X2])
    assert loop.tick(t + DT, [10.0]) is not None and loop.resumed
    assert loop.epoch == epoch + 1
    # the observer restarts on the sample keeping the rate it predicted through the loss;
    # the reference profile goes on from where it was (one step on), not from the sample
    assert c.s[K.S_Z2] == pytest.approx(rate, abs=0.3)
    assert c.s[K.S_X2] > 1.0
    assert abs(c.s[K.S_X1] - profile[0]) <= abs(profile[1]) * DT + 1e-9


def test_a_plant_stall_while_braking_resumes_on_the_profile_it_had():
    """Phase 1's return steps, with the plant silent for 126 ms at t = 9.354 s and the
    controller ticking on: feedback goes stale, the loop coasts, and resumes. rx is then
    braking at 3.6 deg/s with 1.8 deg to go (the moment of a live failure on the bench:
    restarting the profile from the sample and the estimated rate asked for more braking
    than ``r`` allows and the profile itself overshot 0.26 deg; on this timeline offline
    0.281 deg). Going on with the profile it had, rx stays within the acceptance. rz is
    0.25 s from its target there: the coast put it 0.4 deg/s ahead of the profile, which
    ``a_c - r - |a_d|`` (~1 deg/s^2) cannot take back in time; measured 0.100 deg here
    (0.210 restarting from the rate): bounded, not within the band."""
    import dataclasses
    from support import PHASE_FILES
    from adrc_attitude.sim.phase import load_phase
    from adrc_attitude.sim.simulation import run_phase_timed, score_run
    from adrc_attitude.sim.timing import Timeline
    ph = load_phase([p for p in PHASE_FILES if "phase1" in p.name][0])
    ph = dataclasses.replace(ph, schedule=dataclasses.replace(ph.schedule, duration_s=12.0))
    dt = ph.controller.core.dt_s
    ticks = np.arange(0.0, 12.5, dt) + 0.0003
    plant = np.arange(0.0, 12.5, 1.0 / ph.plant.sensor_rate_hz)
    plant = plant[~((plant > 9.354) & (plant < 9.480))]
    tl = Timeline(ticks, plant, np.full(len(plant), 4e-4), np.full(len(ticks), 3e-4))
    scores = {(s.axis, round(s.t_start_s)): s for s in score_run(ph, run_phase_timed(ph, tl))}
    assert all(s.passed for (a, _), s in scores.items() if a == "rx"), scores
    assert scores[("rz", 8)].overshoot_deg <= 0.12


def _running_loop(timeout=0.05, kind="enhanced"):
    c = make_axis_controller(ControllerConfig(controller_type=kind, rate_hz=500.0))
    loop = ControlLoop([c], DT, timeout)
    for k in range(100):
        loop.feedback([0.0], k * DT, k * DT)
        assert loop.tick(k * DT, [0.1]) is not None
    return c, loop


@pytest.mark.parametrize("stall_s", [0.060, 0.250])
def test_a_sample_older_than_the_timeout_drives_no_torque_after_a_stall_of_the_loop(stall_s):
    """One tick ``stall_s`` late (this process stalled) and no newer sample: the newest is
    as old as the stall, past the 50 ms timeout, so the tick gives no command (the
    contract's rule: older than ``feedback_timeout_s`` by the clock, whatever made it
    old); the next sample, taken after the stall, resumes the loop."""
    c, loop = _running_loop()
    t = 99 * DT + stall_s
    assert loop.tick(t, [0.1]) is None and loop.stale
    loop.feedback([0.0], t + 0.0005, t)
    assert loop.tick(t + 0.001, [0.1]) is not None and loop.resumed


def test_a_sample_that_waited_in_the_queue_is_as_old_as_its_stamp():
    """A sample that arrives now but was taken 0.24 s ago (it waited in a queue through a
    stall of this process, the tick itself 0.2 s late) is 0.24 s old: no command comes of
    it (counting the tick's lateness off its age, as the loop once did, passed it)."""
    c, loop = _running_loop()
    now = 99 * DT + 0.2
    loop.feedback([0.0], now, now - 0.24)
    assert not loop.fresh(now)
    assert loop.tick(now, [0.1]) is None
    loop.feedback([0.0], now + 0.001, now + 0.0008)
    assert loop.fresh(now + 0.002)


@pytest.mark.parametrize("kind", ["enhanced", "ladrc", "relay", "pid"])
@pytest.mark.parametrize("slot", ["S_Z3", "S_Z2", "S_X1"])
def test_a_non_finite_state_gives_zero_output_and_a_fresh_controller(kind, slot):
    """A NaN in a controller's state (the observer's disturbance estimate, its rate, the
    profile, the command): the tick's output is zero (relay off), the fault is counted and
    flagged, the controller restarts on the last sample with nothing kept (every state
    finite again), and the next tick commands a finite value."""
    c, loop = _running_loop(kind=kind)
    c.s[getattr(K, slot)] = math.nan
    loop.feedback([0.0], 100 * DT, 100 * DT)
    out = loop.tick(100 * DT, [0.1])
    assert out == [0.0] and loop.faulted and loop.non_finite == 1
    assert c.relay_state == 0 and loop.sent == [0.0] and loop.plans is None
    assert np.isfinite(c.s).all() and c.s[K.S_Z3] == 0.0
    loop.feedback([0.0], 101 * DT, 101 * DT)
    out = loop.tick(101 * DT, [0.1])
    assert math.isfinite(out[0]) and not loop.faulted and loop.non_finite == 1


def test_grid_ticks_skip_the_slots_a_late_tick_overran():
    late = np.zeros(20)
    late[3] = 2.5 * DT
    t = _grid_ticks(DT, 19 * DT, late)
    assert t[3] == pytest.approx(5.5 * DT)
    assert t[4] == pytest.approx(6 * DT)                   # slots 4 and 5 skipped
    assert len(t) == 20 - 2


def test_lateness_is_recovered_from_tick_times():
    """Draw lateness, build the ticks, estimate it back: the skipped slots and the large
    lateness come back to within the estimator's grid phase (a few microseconds)."""
    rng = np.random.default_rng(1)
    late = rng.uniform(0, 5e-5, 3000)
    late[rng.choice(3000, 60, replace=False)] = rng.uniform(0.6, 3.0, 60) * DT
    t = 0.37 + _grid_ticks(DT, 2999 * DT, late)
    est = _lateness(t, DT)
    assert len(est) == len(t)
    assert np.sum(est > 0.5 * DT) == pytest.approx(np.sum(late > 0.5 * DT), abs=3)
    assert est.max() == pytest.approx(late.max(), abs=1e-4)


def test_a_command_recorded_before_its_tick_s_stamp_is_not_a_period_late():
    """The controller stamps a tick's state row after publishing its commands, so the
    recorder gets some commands before their own stamp. Built here: every other command
    arrives 0.1 ms before its stamp, the rest 0.3 ms after, one tick sends none. The
    transport is 0 or 0.3 ms (by construction), never the 1.9 ms of the stamp before."""
    ticks = 0.5 + DT * np.arange(400)
    arrive = ticks + np.where(np.arange(400) % 2 == 0, -1e-4, 3e-4)
    sent = np.delete(arrive, 7)                  # tick 7's command never came
    tr = command_transport(ticks, sent)
    want = np.where(np.arange(400) % 2 == 0, 0.0, 3e-4)
    want[7] = np.median(want[np.arange(400) != 7])
    assert tr == pytest.approx(want, abs=1e-9)
    late = command_transport(ticks, ticks + 0.4 * DT)  # under half a period: its own tick
    assert late == pytest.approx(np.full(400, 0.4 * DT), abs=1e-9)


def test_a_drawn_timeline_has_the_model_s_share_of_late_ticks():
    m = TimingModel(late_share=0.1, late_max_periods=3.0)
    tl = draw_timeline(m, 20.0, DT, DT, seed=2)
    est = _lateness(tl.tick_s, DT)
    assert np.mean(est > 0.5 * DT) == pytest.approx(0.1 * (2.5 / 3.0), abs=0.02)
    assert len(tl.feedback_transport_s) == len(tl.plant_s)
    assert len(tl.command_transport_s) == len(tl.tick_s)


@pytest.mark.parametrize("field, value", [("late_share", 1.5), ("stall_s", -1.0),
                                          ("feedback_transport_s", (2e-3, 1e-3)),
                                          ("jitter_s", math.nan)])
def test_a_bad_timing_model_names_its_field(field, value):
    with pytest.raises(ParameterError, match=field):
        TimingModel(**{field: value})


def test_a_timing_file_round_trips_and_a_bad_one_is_refused(tmp_path):
    m = TimingModel(late_share=0.05, controller_lateness_s=(0.0, 1e-3))
    m.to_json(tmp_path / "t.json")
    assert TimingModel.from_json(tmp_path / "t.json") == m
    (tmp_path / "bad.json").write_text('{"late_shar": 0.1}')
    with pytest.raises(ParameterError, match="late_shar"):
        TimingModel.from_json(tmp_path / "bad.json")
    (tmp_path / "junk.json").write_text("[1, 2")
    with pytest.raises(ParameterError, match="junk.json"):
        TimingModel.from_json(tmp_path / "junk.json")


def test_a_catch_up_holds_the_last_command_only_as_long_as_the_actuator_does():
    """The plant drops a command after ``command_timeout_s`` (0.02 s: 10 periods at 500 Hz).
    With no innovation (every step predicts) and no disturbance estimate, the observer's
    rate after the catch-up is ``dt * a_c * sum(u applied)`` (docs/MATH.md section 4): the
    held command for 10 periods and zero after, not for all 30."""
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    for hold_steps, periods in ((10, 10), (None, 30)):
        c = make_axis_controller(cfg)
        c.reset(0.0)
        c.hold(1.0)                                 # the command the last tick sent
        step_axis(c, 0.0, None, 30, -1, 1.0, hold_steps)
        assert c.s[K.S_Z2] == pytest.approx(periods * DT * cfg.a_c_deg_s2, rel=1e-12)
    loop = ControlLoop([make_axis_controller(cfg)], DT, 0.05, hold_s=0.02)
    assert loop.hold_steps == 10


def test_the_step_that_takes_a_sample_integrates_the_drives_report_not_the_command_sent():
    """``observer_input: applied``: the sample's reported command replaces, for the step
    that takes the sample, the one the last tick sent; with no innovation (the sample is
    the prediction) the observer's rate moves by ``dt * a_c * u`` (docs/MATH.md section 4)
    with that ``u``. ``sent`` (the paper's) and a sample without a report keep the sent one."""
    for oi, applied, u_seen in (("applied", [0.25], 0.25), ("applied", None, 1.0),
                                ("sent", [0.25], 1.0)):
        cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0, observer_input=oi)
        c = make_axis_controller(cfg)
        loop = ControlLoop([c], DT, 0.05, hold_s=0.02)
        loop.feedback([0.0], 0.0, 0.0)
        loop.tick(0.0, [0.0])
        c.hold(1.0)                                 # the command the last tick sent
        z1, z2 = c.s[K.S_Z1], c.s[K.S_Z2]
        loop.feedback([z1], DT, DT, applied)        # innovation zero
        loop.tick(DT, [0.0])
        assert c.s[K.S_Z2] - z2 == pytest.approx(DT * cfg.a_c_deg_s2 * u_seen, rel=1e-9), oi
        assert loop.applied_used == (applied or [None])


def _match_inputs(arrivals, reported, sent):
    """The inputs the sample steps of a run of ticks integrate through the input match
    (``arrivals``: the samples each tick finds, each reporting ``reported`` over its 2 ms
    interval), the other steps the ``sent`` command, integrated as step_axis does: the
    input of each step added to the observer's count."""
    a = np.zeros(L.NA)
    a[L.A_M_STAMP] = math.nan
    seen = []
    for found in arrivals:
        for k in found:
            L.match_report(a, reported, 0.0005 + k * DT)
        u = L.match_input(a, reported, DT) if found else sent
        a[L.A_M_INTEGRATED] += u * DT
        seen.append(u)
    return seen, a


def test_slipped_samples_leave_the_observer_with_the_impulse_the_drive_reported():
    """The drive reports a full-authority pulse (mean 1 over every 2 ms interval) while the
    controller sends 0.25. Ticks: one finds a sample, the next none (the step integrates
    the 0.25 it sent), the next two (the older one's report would be lost), then one each.
    Integral matching (docs/MATH.md section 4): at each step that takes a sample the sum
    of the inputs integrated equals the impulse reported since the count started there,
    so the slip costs nothing after the next sample: inputs 1, 0.25, 1.75, 1, 1
    (1.75 = (3 periods x 1 - 1 - 0.25) / 1 period). Without the match the step with two
    samples takes their mean, 1, and 0.75 of a period of full authority is lost for good."""
    seen, a = _match_inputs([[0], [], [1, 2], [3], [4]], 1.0, 0.25)
    assert seen == pytest.approx([1.0, 0.25, 1.75, 1.0, 1.0], rel=1e-12)
    assert a[L.A_M_INTEGRATED] == pytest.approx(a[L.A_M_REPORTED], rel=1e-12)
    # a larger slip than MATCH_LIMIT periods can take is carried to the next sample
    seen, a = _match_inputs([[0], [], [], [], [1, 2, 3, 4]], 1.0, 0.0)
    assert seen[-1] == MATCH_LIMIT
    assert a[L.A_M_REPORTED] - a[L.A_M_INTEGRATED] == pytest.approx((4 - MATCH_LIMIT) * DT)


def test_the_loop_s_observer_input_matches_the_reported_impulse_through_slips():
    """The same bookkeeping in the node's loop, with an enhanced controller that integrates
    the drive's report: samples every 2 ms reporting 0.3, ticks that find none, one or two.
    After every tick that took a sample the count of what the observer integrated equals
    the impulse reported (the match's invariant), unless the input it took was at
    MATCH_LIMIT (the rest is carried), and what the sample step integrated is what the
    loop says it used (``applied_used``)."""
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    loop = ControlLoop([make_axis_controller(cfg)], DT, 0.05)
    found = [1, 0, 2, 1, 1, 0, 0, 3, 1, 1]
    k, checked = 0, 0
    for i, m in enumerate(found * 3):
        for _ in range(m):
            loop.feedback([0.0], (k + 0.5) * DT, (k + 0.25) * DT, [0.3])
            k += 1
        loop.tick((i + 1) * DT, [0.0])
        a = loop.A[0]
        if m and i > 0:
            assert loop.applied_used == [a[L.A_M_TAKEN]]
            if abs(a[L.A_M_TAKEN]) < MATCH_LIMIT:
                assert a[L.A_M_INTEGRATED] == pytest.approx(a[L.A_M_REPORTED], abs=1e-12)
                checked += 1
    assert checked >= 10


def test_a_gap_in_the_samples_or_a_reset_restarts_the_count():
    """Samples more than 0.1 s apart, and a reset of the loop (a resume after stale
    feedback), start the count again: the step takes the sample's own mean, as it would
    without the match."""
    a = np.zeros(L.NA)
    a[L.A_M_STAMP] = math.nan
    L.match_report(a, 1.0, 0.0)
    assert L.match_input(a, 1.0, DT) == 1.0
    a[L.A_M_INTEGRATED] += 1.0 * DT
    a[L.A_M_INTEGRATED] += 0.0 * DT             # a step without a sample: 0 sent
    L.match_report(a, 0.5, 0.5)                 # 0.5 s later: a gap
    assert L.match_input(a, 0.5, DT) == 0.5
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    loop = ControlLoop([make_axis_controller(cfg)], DT, 0.05)
    loop.feedback([0.0], 0.0, 0.0, [1.0])
    loop.tick(0.0, [0.0])
    assert loop.A[0, L.A_M_SYNCED] == 1.0
    loop.reset(keep_disturbance=True)
    assert loop.A[0, L.A_M_SYNCED] == 0.0
    sent = make_axis_controller(ControllerConfig(controller_type="enhanced", rate_hz=500.0,
                                                 observer_input="sent"))
    assert ControlLoop([sent], DT, 0.05).A[0, L.A_USES_APPLIED] == 0.0


def _recorded_timeline(name):
    from adrc_attitude.sim.timing import Timeline
    z = np.load(pathlib.Path(__file__).parent / "data" / name)
    keys = ("tick_us", "plant_us", "feedback_transport_us", "command_transport_us")
    return Timeline(*(z[k] * 1e-6 for k in keys), lead_s=float(z["lead_us"]) * 1e-6)


# the phase-3 gains tuned before the fine stage (tune trial #148), which ran when the
# recordings below were made and replayed: the relay alone feeds the error back, so what
# the observer estimates and when the drive applies a command show in the angle. The
# shipped gains' fine stage (docs/MATH.md section 5c) pulls the error back between relay
# pulses, and these differences shrink into the noise (each test says by how much)
RELAY_LAW_GAINS = {"r_deg_s2": 2.95515, "h0": 0.179997, "theta_d0_deg": 0.00378098,
                   "delta_deg": 0.00820005, "switching_tau_s": 0.140842,
                   "neso_omega_o_rad_s": 11.0039, "fine_omega_c_rad_s": 0.0}


def _docking_scores(timeline, mean=False, plan_s=None, gains=None):
    from support import CONFIG
    from dataclasses import replace
    from adrc_attitude.sim.phase import load_phase
    from adrc_attitude.sim.simulation import run_phase, score_run, with_controller
    phase = with_controller(load_phase(CONFIG / "phase3_docking_initial.yaml"), None,
                            **(gains or {}))
    if plan_s is not None:
        phase = replace(phase, controller=replace(phase.controller, command_plan_s=plan_s))
    return score_run(phase, run_phase(phase, timeline=timeline, match_input=not mean))


def test_integral_matching_on_the_recorded_docking_run_that_slipped():
    """test/data/timing_docking_slip.npz is the timing (timer ticks, sample and command
    transport, lead; microseconds) of a recorded live phase-3 run of the docking test whose
    offline replay once failed (rx 0.0121 deg), with about one tick in five finding no new
    sample and one in five two. Replayed under it, the run passes with the shipped seed, and
    the matched input keeps the observer's disturbance estimate closer to the true
    disturbance than each sample's own mean does (``match_input=False``): the mean over
    plant seeds 1-8 of the worst axis's z3 RMS error after the first second, measured 0.084
    against 0.108 deg/s^2 (0.78). The overshoot itself is no measure of it: over 24 seeds
    the matched replay overshot less in 18 with one noise generator and in 7 with another
    of the same statistics (the recorded slips dominate it, not the estimate). The ratio is
    asserted on RELAY_LAW_GAINS; with the shipped gains it is 0.031 against 0.032 (0.97)."""
    from dataclasses import replace
    from support import CONFIG
    from adrc_attitude.sim.phase import load_phase
    from adrc_attitude.sim.simulation import run_phase
    from adrc_attitude.sim.simulation import with_controller
    tl = _recorded_timeline("timing_docking_slip.npz")
    assert all(s.passed for s in _docking_scores(tl))
    assert all(s.passed for s in _docking_scores(tl, gains=RELAY_LAW_GAINS))
    phase = with_controller(load_phase(CONFIG / "phase3_docking_initial.yaml"), None,
                            **RELAY_LAW_GAINS)
    err = {False: [], True: []}
    for seed in range(1, 9):
        ph = replace(phase, plant=replace(phase.plant, seed=seed))
        for mean in (False, True):
            r = run_phase(ph, timeline=tl, match_input=not mean)
            err[mean].append(max(
                np.sqrt(np.mean((r[a].col("z3_deg_s2") - r[a].dist_deg_s2)[500:] ** 2))
                for a in r))
    print(np.mean(err[False]), np.mean(err[True]))
    assert np.mean(err[False]) < 0.85 * np.mean(err[True])


@pytest.mark.parametrize("loss_action", ["brake", "coast"])
@pytest.mark.parametrize("plan_s", [0.0, 0.05])
def test_the_shipped_gains_ride_through_the_recorded_docking_stall(plan_s, loss_action):
    """test/data/timing_docking_stall.npz: a recorded live phase-3 run that failed (rx
    0.0325 deg) when the whole machine stalled while rx braked into its target: the plant's
    process for 62 and then 99 ms, the controller's for 37-56 ms. Feedback older than the
    timeout drives no torque, so the loop goes stale through the plant's stall. The shipped
    gains pass it with the plan and without, whatever the drive does when its commands stop
    (worst overshoot measured 0.0011-0.0013 deg). The relay-only gains the run was recorded
    with (RELAY_LAW_GAINS) pass it without a plan either way, and with the plan only on a
    coasting drive: with the plan and a braking drive rx overshoots 0.033 deg (the drive
    stops the axis short of the profile the loop resumes on), a limit of those gains that
    the shipped fine stage does not have."""
    from dataclasses import replace
    tl = _recorded_timeline("timing_docking_stall.npz")
    from support import CONFIG
    from adrc_attitude.sim.phase import load_phase
    from adrc_attitude.sim.simulation import run_phase, score_run
    phase = load_phase(CONFIG / "phase3_docking_initial.yaml")
    phase = replace(phase, controller=replace(phase.controller, command_plan_s=plan_s),
                    plant=replace(phase.plant, loss_action=loss_action))
    scores = score_run(phase, run_phase(phase, timeline=tl))
    assert all(s.passed for s in scores), scores
    assert max(s.overshoot_deg for s in scores) < 0.005


def test_a_late_tick_integrates_the_plan_the_drive_follows():
    """With a plan sent, the steps a late tick catches up integrate the plan's steps (the
    drive follows it), zero after its end; with no innovation the observer's rate moves by
    ``dt a_c sum(u)`` (docs/MATH.md section 4)."""
    cfg = ControllerConfig(controller_type="enhanced", rate_hz=500.0)
    c = make_axis_controller(cfg)
    c.reset(0.0)
    plan = np.array([1.0, 0.5, -0.25])
    c.hold(plan[0])
    step_axis(c, 0.0, None, 5, -1, plan, 10)
    assert c.s[K.S_Z2] == pytest.approx(DT * cfg.a_c_deg_s2 * 1.25, rel=1e-12)
    # the loop sends one each tick: the controller's own prediction, the command first
    loop = ControlLoop([make_axis_controller(cfg)], DT, 0.05, hold_s=0.02, plan_steps=25)
    loop.feedback([0.0], 0.0, 0.0)
    us = loop.tick(0.0, [1.0])
    assert len(loop.plans[0]) == 25 and loop.plans[0][0] == us[0]
    twin = make_axis_controller(cfg)
    twin.s = loop.controllers[0].s.copy()
    assert list(loop.plans[0][1:]) == [twin.step(1.0, None) for _ in range(24)]


def test_under_a_command_transport_delay_the_applied_input_overshoots_less():
    """The plant applies each command when it arrives, 0.5-3 ms after the tick that sent it
    (live: p99 2.3 ms). An observer integrating the command as sent books the difference
    as disturbance; on the drive's report it does not, but the report comes a sample
    later. Phase 3 under that transport alone, two timelines: the worst overshoot each way
    (measured: 0.0033 against 0.0048 deg), and z3's RMS error against the true
    disturbance after the first quarter (0.005 against 0.009 deg/s^2; asserted only not
    to be worse by a third, since the report comes a sample late). Asserted on RELAY_LAW_GAINS;
    with the shipped gains the overshoot is 0.0011 against 0.0003 deg, both a tenth of
    the band or less, and the z3 error 0.018 against 0.017: no gain from the report
    there."""
    from support import CONFIG
    from adrc_attitude.sim.phase import load_phase
    from adrc_attitude.sim.simulation import run_phase, score_run, with_controller
    phase = with_controller(load_phase(CONFIG / "phase3_docking_initial.yaml"), None,
                            **RELAY_LAW_GAINS)
    model = TimingModel(command_transport_s=(0.5e-3, 3e-3))
    res = {}
    for oi in ("applied", "sent"):
        p = with_controller(phase, observer_input=oi)
        errs, over = [], []
        for seed in (0, 1):
            tl = draw_timeline(model, p.schedule.duration_s, p.controller.core.dt_s,
                               1.0 / p.plant.sensor_rate_hz, seed=seed)
            logs = run_phase(p, timeline=tl)
            for lg in logs.values():
                q = len(lg.t) // 4
                errs.append(math.sqrt(np.mean((lg.col("z3_deg_s2") - lg.dist_deg_s2)[q:] ** 2)))
            over.append(max(s.overshoot_deg for s in score_run(p, logs)))
        res[oi] = (float(np.mean(errs)), max(over))
    print("z3 RMS error, worst overshoot:", res)
    assert res["applied"][1] < 0.8 * res["sent"][1], res
    assert res["applied"][0] < 1.3 * res["sent"][0], res


def test_a_timing_model_draws_its_stalls_at_their_rate_and_length():
    """Stalls kept apart (0.5 a second, 100 or 300 ms long, as a recording's would be):
    over 200 s the drawn controller timer holds a Poisson count of them, mean 0.5 * 200 =
    100 less the time the stalls themselves take (a stall cannot start inside another:
    about 100 / (1 + 0.5 * 0.2) = 91), so within 4 sigma (~40) of it; the latest tick is as
    late as the longest stall; the plant's timer, with none of its own, has none. A rate
    with no lengths to draw from is refused."""
    model = TimingModel(stall_rate_per_s=0.5, stall_samples_s=(0.1, 0.3))
    tl = draw_timeline(model, 200.0, DT, DT, seed=3)
    from adrc_attitude.sim.timing import stall_count
    n = stall_count(tl.tick_s, DT)
    assert 91 - 40 <= n <= 91 + 40, n
    assert _lateness(tl.tick_s, DT).max() == pytest.approx(0.3, abs=2 * DT)
    assert stall_count(tl.plant_s, DT) == 0
    assert stall_count(draw_timeline(TimingModel(), 200.0, DT, DT, seed=3).tick_s, DT) == 0
    with pytest.raises(ParameterError, match="stall_rate_per_s"):
        TimingModel(stall_rate_per_s=0.5)
