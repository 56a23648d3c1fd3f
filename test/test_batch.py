# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The batch simulator against the scalar one: every controller variant and every plant
feature, run by run.

Reference: the scalar simulator (``run_phase``) on the same configs, an independent code
path (plain floats, one run at a time). Both follow the same arithmetic and draw the same
counter-based noise, so the stated tolerance is rounding: 1e-9 deg on the angle and 1e-9 on
u (in practice they agree bit for bit).
"""
from dataclasses import replace

import numpy as np
import pytest

from adrc_attitude.sim.batch_sim import run_batch, scalar_phase, score_batch
from adrc_attitude.core import CONTROLLER_TYPES
from adrc_attitude.sim.phase import load_phase
from adrc_attitude.sim.simulation import run_phase, score_run, with_controller
from sim_plant import PlantConfig
from sim_plant.batch import BatchPlant
from sim_plant import kernel as PK
from sim_plant.noise import key_hash, normal

from support import CONFIG, LAW_CASES as CASES, LAW_VARIANTS as VARIANTS

pytestmark = pytest.mark.unit

TOL = 1e-9


def short(phase, duration_s):
    return replace(phase, schedule=replace(phase.schedule, duration_s=duration_s))


def variants(plant):
    """Plant configs exercising every feature the batch plant vectorises."""
    n = len(plant.axes)
    return [
        plant,
        replace(plant, seed=11, sensor_delay_s=0.004, sensor_noise_deg=0.002,
                inertia_kgm2=tuple(1.3 * i for i in plant.inertia_kgm2), torque_gain=0.75),
        replace(plant, seed=5, sensor_quantisation_deg=0.001, coulomb_deg_s2=0.2,
                torque_limit_nm=tuple(0.7 * x for x in plant.torque_limit_nm),
                actuator_lag_s=0.01, bias_deg_s2=-0.4),
        replace(plant, seed=3, noise_rms_deg_s2=0.3, sine_amp_deg_s2=0.5, sine_freq_hz=1.3,
                initial_deg=(0.5,) * n),
    ]


def compare(phase, plant_cfgs, ctrl_cfg=None):
    ctrl_cfg = ctrl_cfg or phase.controller.core
    lg = run_batch(phase, plant_cfgs, [ctrl_cfg], record_u=True)
    for b, pc in enumerate(plant_cfgs):
        ref = run_phase(scalar_phase(phase, pc, ctrl_cfg))
        for j, a in enumerate(lg.axes):
            assert np.max(np.abs(ref[a].angle_deg - lg.angle_deg[:, b, j])) <= TOL, (b, a)
            assert np.max(np.abs(ref[a].col("u") - lg.u[:, b, j])) <= TOL, (b, a)
            assert ref[a].setpoint_deg[0] == lg.initial_setpoint_deg[b, j]
    return lg


@pytest.mark.parametrize("kind", CONTROLLER_TYPES)
def test_every_controller_matches_the_scalar_simulator(kind):
    phase = short(with_controller(load_phase(CONFIG / "phase1_attitude_setting.yaml"), kind), 2.5)
    compare(phase, variants(phase.plant))


@pytest.mark.parametrize("kind,variant", CASES)
def test_every_variant_of_a_law_matches_the_scalar_simulator(kind, variant):
    """The NTD's sign mode, the relay output, no compensation, the observer on the command
    sent, the enhanced law without its fine stage and with the pulses on the proportional
    actuator: each run's own gains too (a tuner's batch). Under a timeline:
    test_timed_batch.py."""
    phase = short(with_controller(load_phase(CONFIG / "phase1_attitude_setting.yaml"), kind), 1.5)
    core = phase.controller.core.from_mapping(VARIANTS[variant], base=phase.controller.core)
    cfgs = [core, core.from_mapping({"r_deg_s2": 0.8 * core.r_deg_s2,
                                     "theta_d0_deg": 0.8 * core.theta_d0_deg,
                                     "fine_omega_c_rad_s": 0.5 * core.fine_omega_c_rad_s},
                                    base=core)]
    lg = run_batch(phase, [phase.plant], cfgs, record_u=True)
    for b, c in enumerate(cfgs):
        ref = run_phase(scalar_phase(phase, phase.plant, c))
        for j, a in enumerate(lg.axes):
            assert np.max(np.abs(ref[a].angle_deg - lg.angle_deg[:, b, j])) <= TOL, (b, a)
            assert np.max(np.abs(ref[a].col("u") - lg.u[:, b, j])) <= TOL, (b, a)


def test_impulse_events_and_the_hold_phase_match():
    phase = short(load_phase(CONFIG / "phase2_separation_hold.yaml"), 12.0)
    lg = compare(phase, variants(phase.plant)[:2])
    # the scores are the scalar scores too
    ref = score_run(phase, run_phase(phase))
    got = score_batch(phase, lg)[0]
    assert [s.passed for s in ref] == [s.passed for s in got]
    assert got[0].hold_error_deg == pytest.approx(ref[0].hold_error_deg, abs=TOL)


def test_per_run_events_rate_noise_and_injected_torques_match():
    """Runs of one batch with their own events (times, lengths, sizes) and rate noise
    against the scalar simulator; and the plant rows with their own injected torques
    against a plant alone with the same injection, bit for bit."""
    from sim_plant.plant import Plant
    phase = short(load_phase(CONFIG / "phase2_separation_hold.yaml"), 3.0)
    p = replace(phase.plant, rate_noise_deg_s=0.01)
    runs = [replace(p, event_times_s=(1.0,), event_durations_s=(0.2,),
                    event_magnitudes_deg_s2=(5.0,)),
            replace(p, seed=7, event_times_s=(1.7,), event_durations_s=(0.05,),
                    event_magnitudes_deg_s2=(-3.0,))]
    compare(phase, runs)
    batch, plain = BatchPlant(runs), BatchPlant(runs)
    alone = [Plant(c) for c in runs]
    torques = np.array([[0.4], [-0.9]])
    batch.inject(torques)
    for a, tq in zip(alone, torques):
        a.inject(tq)
    for _ in range(50):
        batch.advance(0.002)
        plain.advance(0.002)
        for a in alone:
            a.advance(0.002)
    for b, a in enumerate(alone):
        assert np.array_equal(batch.SS[b], a.SS[0]) and np.array_equal(batch.HIST[b], a.HIST[0])
    # the injection acts: torque / inertia more acceleration for 0.1 s, the axis drifting
    # one way under the bias throughout (friction the same on both), 0.5 a t^2 of angle
    moved = (batch.angle - plain.angle)[:, 0]
    expect = 0.5 * torques[:, 0] / np.array([c.inertia_kgm2[0] for c in runs]) * 0.1 ** 2
    assert moved == pytest.approx(expect, rel=0.02)


def test_coupled_rigid_body_and_relay_actuator_match():
    phase = short(load_phase(CONFIG / "phase3_docking_initial.yaml"), 3.0)
    p = phase.plant
    coupled = PlantConfig.from_mapping(dict(
        axes=["rx", "ry", "rz"], dynamics="coupled", plant_rate_hz=p.plant_rate_hz,
        sensor_rate_hz=p.sensor_rate_hz, inertia_kgm2=[50.0, 80.0, 65.0],
        torque_limit_nm=[5.0, 5.0, 5.0], relay_torque_nm=[5.0, 5.0, 5.0],
        initial_deg=[0.0, 0.0, 0.0], disturbance_axes=["rx", "ry", "rz"], bias_deg_s2=0.2,
        noise_rms_deg_s2=0.05, sensor_noise_deg=0.0005))
    compare(phase, [coupled, replace(coupled, seed=9, inertia_kgm2=(40.0, 90.0, 60.0))])
    relay = replace(p, actuator_mode="relay", min_on_time_s=0.004)
    compare(phase, [relay, replace(relay, seed=4, min_on_time_s=0.0)])


def test_per_run_controller_gains():
    phase = short(load_phase(CONFIG / "phase3_docking_initial.yaml"), 2.0)
    core = phase.controller.core
    cfgs = [core, core.from_mapping({"switching_tau_s": 0.2, "r_deg_s2": 2.0}, base=core)]
    lg = run_batch(phase, [phase.plant], cfgs, record_u=True)
    for b, c in enumerate(cfgs):
        ref = run_phase(scalar_phase(phase, phase.plant, c))
        for j, a in enumerate(lg.axes):
            assert np.max(np.abs(ref[a].angle_deg - lg.angle_deg[:, b, j])) <= TOL


def test_noise_streams_agree_with_the_plain_python_formula():
    base = np.uint64(key_hash(1234))
    got = [PK.normal(base, k) for k in range(700)]   # the plant kernel's (compiled) draws
    ref = [normal(key_hash(1234), k) for k in range(700)]
    assert max(abs(a - b) for a, b in zip(got, ref)) < 1e-12
    x = np.array([normal(key_hash(7), k) for k in range(50000)])
    assert abs(x.mean()) < 0.02 and abs(x.std() - 1.0) < 0.02   # 4.5 sigma of the estimate


def test_the_draws_have_the_normal_distributions_moments_and_tails():
    """The ziggurat's layers, wedges and tail (beyond R = 3.654, about one draw in 3,900)
    against the standard normal: the fourth moment (3) and the share beyond 1, 2, 3 and R
    sigma (erfc(z / sqrt 2)), each within 5 standard errors of 400,000 draws; and the
    compiled draws are the plain-Python ones over the same span (the slow paths too)."""
    import math
    from sim_plant.noise import R
    base = np.uint64(key_hash(99))
    x = np.array([PK.normal(base, k) for k in range(400_000)])
    n = len(x)
    assert abs(x.mean()) < 5 / math.sqrt(n)
    assert abs(x.var() - 1.0) < 5 * math.sqrt(2.0 / n)
    assert abs(np.mean(x ** 4) - 3.0) < 5 * math.sqrt(96.0 / n)     # var(x^4) = 105 - 9
    for z in (1.0, 2.0, 3.0, R):
        p = math.erfc(z / math.sqrt(2.0))
        assert abs(np.mean(np.abs(x) > z) - p) < 5 * math.sqrt(p * (1 - p) / n), z
    slow = np.flatnonzero(np.abs(x) > R)[:20]
    assert len(slow) > 10
    assert all(x[k] == normal(key_hash(99), int(k)) for k in slow)


def test_runs_that_cannot_share_a_batch_are_refused_by_name():
    p = load_phase(CONFIG / "phase1_attitude_setting.yaml").plant
    with pytest.raises(ValueError, match="plant_rate_hz"):
        BatchPlant([p, replace(p, plant_rate_hz=5000.0)])
    with pytest.raises(ValueError, match="number of events"):
        BatchPlant([p, replace(p, event_times_s=(1.0,), event_durations_s=(0.1,),
                               event_magnitudes_deg_s2=(1.0,))])
