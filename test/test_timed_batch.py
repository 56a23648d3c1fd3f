# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The timed batch simulator (sim/timed_batch.py, one compiled event loop) against the
scalar timed simulator (``run_phase_timed``: Python events, the loop through
:class:`ControlLoop`, the drive through :class:`Drive`), run by run, bit for bit.

Reference: the scalar timed run on the same phase, configs and timeline, an independent
driver of the same kernels (its events in a heap of tuples, its state in objects). Both do
the same arithmetic in the same order, so the test asks for equality, not a tolerance.
The timelines are drawn to reach every branch: late ticks, stalls of both timers longer
than the feedback timeout (stale feedback, the coast, the resume), a plant that pauses
(``plant_catch_up_s``), commands that arrive while the plant is stalled (deferred), and a
drive that brakes or coasts when its command runs out.
"""
from dataclasses import replace

import numpy as np
import pytest

from adrc_attitude.sim.batch_sim import scalar_phase, score_batch
from adrc_attitude.sim.phase import load_phase
from adrc_attitude.sim.simulation import run_phase, score_run, with_actuator, with_controller
from adrc_attitude.sim.timed_batch import run_batch_timed
from adrc_attitude.sim.timing import TimingModel, draw_timeline

from support import CONFIG, LAW_CASES as CASES, LAW_VARIANTS as VARIANTS

pytestmark = pytest.mark.unit

# late ticks, 30 ms stalls (within the feedback timeout) and 80-300 ms ones (past it)
ROUGH = TimingModel(late_share=0.1, late_max_periods=3.0, stalls_per_s=0.6, stall_s=0.03,
                    lead_s=(0.2, 0.6), stall_rate_per_s=0.4, stall_samples_s=(0.08, 0.3))


def short(phase, duration_s):
    return replace(phase, schedule=replace(phase.schedule, duration_s=duration_s))


def timelines(phase, n, seed0=0, model=ROUGH):
    dt = phase.controller.core.dt_s
    return [draw_timeline(model, phase.schedule.duration_s, dt, 1.0 / phase.plant.sensor_rate_hz,
                          seed=seed0 + s) for s in range(n)]


def assert_equal_runs(phase, tls, plant_cfgs=None, ctrl_cfgs=None, **kw):
    plant_cfgs = plant_cfgs or [phase.plant] * len(tls)
    ctrl_cfgs = ctrl_cfgs or [phase.controller.core] * len(tls)
    lg = run_batch_timed(phase, tls, plant_cfgs, ctrl_cfgs, record_u=True, record_relay=True,
                         **kw)
    for b, (tl, pc, cc) in enumerate(zip(tls, plant_cfgs, ctrl_cfgs)):
        ref = run_phase(scalar_phase(phase, pc, cc), timeline=tl, **kw)
        t, ang, u, rel = lg.run(b)
        for j, a in enumerate(lg.axes):
            r = ref[a]
            assert np.array_equal(t, r.t), (b, a)
            assert np.array_equal(ang[:, j], r.angle_deg), (b, a)
            assert np.array_equal(u[:, j], r.col("u")), (b, a)
            assert np.array_equal(rel[:, j], r.col("relay")), (b, a)
            assert lg.initial_setpoint_deg[b, j] == r.setpoint_deg[0], (b, a)
    return lg


@pytest.mark.parametrize("name", ["phase1_attitude_setting", "phase2_separation_hold",
                                  "phase3_docking_initial"])
@pytest.mark.parametrize("variant", ["shipped", "relay actuator", "ladrc", "pid", "relay",
                                     "relay_rate", "literal"])
def test_each_run_of_a_timed_batch_is_the_scalar_timed_run(name, variant):
    phase = short(load_phase(CONFIG / f"{name}.yaml"), 5.0)
    if variant == "relay actuator":
        phase = with_actuator(phase, "relay")
    elif variant != "shipped":
        phase = with_controller(phase, variant)
    assert_equal_runs(phase, timelines(phase, 3))


@pytest.mark.parametrize("kind,variant", CASES)
def test_every_variant_of_a_law_matches_under_a_timeline(kind, variant):
    """test_batch.py's variants of each law (the NTD's sign mode, the relay output, no
    compensation, the observer on the command sent, ...), each run with its own gains."""
    phase = short(with_controller(load_phase(CONFIG / "phase1_attitude_setting.yaml"), kind), 2.0)
    core = phase.controller.core.from_mapping(VARIANTS[variant], base=phase.controller.core)
    cfgs = [core, core.from_mapping({"r_deg_s2": 0.8 * core.r_deg_s2}, base=core)]
    assert_equal_runs(phase, timelines(phase, 2, seed0=5), ctrl_cfgs=cfgs)


@pytest.mark.parametrize("loss_action", ["brake", "coast"])
def test_plant_pauses_deferred_commands_and_the_loss_action_match(loss_action):
    """A plant that catches up at most 5 ms (every longer stall pauses it), a drive that
    drops a command after 8 ms, per-run plants and controllers that differ."""
    phase = short(load_phase(CONFIG / "phase3_docking_initial.yaml"), 5.0)
    plants = [replace(phase.plant, seed=s, loss_action=loss_action, sensor_delay_s=0.002 * s)
              for s in range(3)]
    ctrls = [phase.controller.core,
             phase.controller.core.from_mapping({"observer_input": "sent"},
                                                base=phase.controller.core),
             phase.controller.core.from_mapping({"theta_d0_deg": 0.003},
                                                base=phase.controller.core)]
    tls = timelines(phase, 3, seed0=10)
    assert_equal_runs(phase, tls, plants, ctrls, plant_catch_up_s=0.005, command_timeout_s=0.008)


def test_a_timed_batch_scores_as_the_scalar_runs_do():
    phase = short(load_phase(CONFIG / "phase2_separation_hold.yaml"), 6.0)
    tls = timelines(phase, 2, seed0=3)
    lg = run_batch_timed(phase, tls, record_u=True, record_relay=True)
    for b, scores in enumerate(score_batch(phase, lg)):
        ref = score_run(phase, run_phase(phase, timeline=tls[b]))

        def key(s):     # what both logs hold (the scalar one also has torque and z3)
            return repr((s.axis, s.settling_time_s, s.overshoot_deg, s.steady_state_error_deg,
                         s.relay_switches, s.effort_u_s, s.passed))
        assert [key(s) for s in scores] == [key(s) for s in ref]


def test_a_timed_batch_refuses_lists_of_the_wrong_length():
    phase = short(load_phase(CONFIG / "phase2_separation_hold.yaml"), 1.0)
    with pytest.raises(ValueError, match="plant_cfgs has 2 entries, expected 1 or 3"):
        run_batch_timed(phase, timelines(phase, 3), [phase.plant] * 2)


def test_a_timeline_out_of_time_order_is_refused():
    phase = short(load_phase(CONFIG / "phase2_separation_hold.yaml"), 1.0)
    tl = timelines(phase, 1)[0]
    bad = replace(tl, tick_s=tl.tick_s[::-1].copy())
    with pytest.raises(ValueError, match="not in time order"):
        run_batch_timed(phase, [bad])
