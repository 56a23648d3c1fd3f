# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What the scorer cannot judge fails, with its reason (sim/scoring.py, sim/wire.py).

References: hand-made series whose scores follow from docs/SCENARIOS.md's definitions."""
import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from adrc_attitude.sim.phase import load_phase
from adrc_attitude.sim.scoring import format_table, score_axis, verdict
from adrc_attitude.sim.wire import WireData, missing_setpoints, schedule_t0, score_wire
from support import PHASE_FILES

pytestmark = pytest.mark.unit

SCORING = SimpleNamespace(tolerance_deg=0.01, settle_limit_s=3.0, overshoot_limit_deg=0.01,
                          hold_window_s=(), recovery_events_s=())


def test_a_run_with_no_segment_fails_saying_so():
    ok, why = verdict([])
    assert not ok and why == ["no segment was scored"]
    assert "FAIL" in format_table([])


def test_a_segment_with_no_samples_fails_instead_of_being_skipped():
    """Two scheduled targets, samples only in the first: the second segment is scored as
    a FAIL (it used to be left out, and the run passed on the first alone)."""
    t = np.arange(0.0, 5.0, 0.01)
    sc = score_axis("rx", t, np.zeros_like(t), [0.0, 6.0], [0.0, 0.0], 0.0, SCORING,
                    t_end_s=10.0)
    assert [s.passed for s in sc] == [True, False]
    assert sc[1].reason == "no samples in the segment"
    ok, why = verdict(sc)
    assert not ok and "no samples" in why[0]


def test_a_nan_steady_state_error_is_a_failure():
    """A hold segment shorter than the settle limit: its steady-state error cannot be
    measured (NaN), and NaN is not a pass (``not ss > tol`` passed it)."""
    t = np.arange(0.0, 2.0, 0.01)
    (s,) = score_axis("rx", t, np.zeros_like(t), [0.0], [0.0], 0.0, SCORING)
    assert math.isnan(s.steady_state_error_deg)
    assert not s.passed and "steady-state error not measured" in s.reason


def test_non_finite_angles_fail_the_segment():
    t = np.arange(0.0, 5.0, 0.01)
    a = np.zeros_like(t)
    a[100] = math.nan
    (s,) = score_axis("rx", t, a, [0.0], [0.0], 0.0, SCORING)
    assert not s.passed and "not numbers" in s.reason


def test_each_failed_criterion_is_named():
    """A 1 deg step that settles at 3.5 s and overshoots by 0.05 deg."""
    t = np.arange(0.0, 8.0, 0.01)
    a = np.where(t < 3.5, 1.05, 1.0)
    (s,) = score_axis("rx", t, a, [0.0], [1.0], 0.0, SCORING)
    assert not s.passed
    assert "settling 3.500 s >= 3 s" in s.reason and "overshoot 0.0500 deg" in s.reason
    assert "steady-state error 0.0500 deg" in s.reason


def _wire(phase, stamps_targets, start=None):
    """A recording of ``phase`` with the truth on the target throughout and the given
    setpoints ``[(t from schedule 0, {axis: deg})]``."""
    w = WireData()
    t0 = 1000.0
    w.schedule_start = None if start is None else t0 + start
    axes = list(phase.controller.axes)
    fields = ("stamp_s", "relay", "u", "torque_nm", "z3_deg_s2")
    w.state_layout = (axes, list(fields))
    sched = phase.schedule
    for k in range(int(sched.duration_s * 100) + 1):
        t = k * 0.01
        ang = [math.radians(sched.target_at(a, t, 0.0)) for a in axes]
        w.truth.append((t0 + t, axes, ang, [0.0] * len(axes)))
        w.state.append([x for _ in axes for x in (t0 + t, 0.0, 0.0, 0.0, 0.0)])
    for t, tg in stamps_targets:
        w.setpoints.append((t0 + t, list(tg), [math.radians(v) for v in tg.values()]))
    return w


PHASE1 = [p for p in PHASE_FILES if "phase1" in p.name][0]


def test_a_recording_is_scored_on_the_schedule_and_a_missing_setpoint_fails():
    """Phase 1 schedules two setpoints (1 s, 8 s). A recording that holds both passes; one
    whose sequencer sent only the first is scored on both segments all the same (the
    schedule's), and the second fails, naming the setpoint that is not in the recording."""
    ph = load_phase(PHASE1)
    sched = ph.schedule
    sps = [(tk, {a: sched.targets_deg[a][k] for a in sched.axes})
           for k, tk in enumerate(sched.times_s)]
    full = score_wire(ph, _wire(ph, sps, start=0.0))
    assert len(full) == len(sched.times_s) * len(ph.controller.axes)
    assert verdict(full)[0], [s.reason for s in full]
    short = score_wire(ph, _wire(ph, sps[:1], start=0.0))
    assert len(short) == len(full)
    ok, why = verdict(short)
    assert not ok and all("setpoint 1" in w and "not in the recording" in w for w in why)
    assert len(why) == len(ph.controller.axes)


def test_a_schedule_that_started_but_sent_no_setpoint_fails_every_segment():
    """``schedule/start`` recorded, no setpoint: scored all the same, every segment fails
    naming its setpoint; with neither, the recording cannot be placed on the schedule."""
    ph = load_phase(PHASE1)
    ok, why = verdict(score_wire(ph, _wire(ph, [], start=0.0)))
    n = len(ph.schedule.times_s) * len(ph.controller.axes)
    assert not ok and len(why) == n and all("not in the recording" in w for w in why)
    with pytest.raises(ValueError, match="no setpoint"):
        score_wire(ph, _wire(ph, []))


def test_the_schedule_start_sets_the_time_base():
    """With ``schedule/start`` recorded, time 0 is its stamp, whatever the setpoints say;
    without it, the first setpoint's stamp less its schedule time."""
    ph = load_phase(PHASE1)
    sps = [(1.0, {a: ph.schedule.targets_deg[a][0] for a in ph.schedule.axes})]
    assert schedule_t0(ph, _wire(ph, sps, start=0.25)) == pytest.approx(1000.25)
    assert schedule_t0(ph, _wire(ph, sps)) == pytest.approx(1000.0)
    w = _wire(ph, sps, start=0.0)
    assert missing_setpoints(ph, w, ph.schedule.axes[0], 1000.0) == [1]
    moved = replace(ph, schedule=replace(ph.schedule, times_s=(1.5, 8.0)))
    assert missing_setpoints(moved, w, ph.schedule.axes[0], 1000.0) == [0, 1]
