# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The paper's acceptance in the offline simulator, with sensor noise and quantisation on:
met by the enhanced controller on every step of every shipped phase, and on variations
that were not tuned for; failed by the baseline relay and the literal law where they fail."""
from dataclasses import replace

import pytest

from adrc_attitude.sim.phase import load_phase
from adrc_attitude.sim.simulation import run_phase, score_run, with_controller
from support import CONFIG, PHASE_FILES, TUNED_ENHANCED

pytestmark = pytest.mark.unit


def scores(phase, plant_kw=None, **core):
    phase = with_controller(phase, **core) if core else phase
    plant = phase.plant.from_mapping(plant_kw, base=phase.plant) if plant_kw else None
    return score_run(phase, run_phase(phase, plant))


@pytest.mark.parametrize("path", PHASE_FILES + TUNED_ENHANCED,
                         ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_enhanced_meets_the_acceptance_on_every_step(path):
    phase = load_phase(CONFIG / path.name, path if path.parent != CONFIG else None)
    assert phase.plant.sensor_noise_deg > 0 and phase.plant.sensor_quantisation_deg > 0
    sc = scores(phase)
    assert sc, "no segment scored"
    for s in sc:
        assert s.passed, s
        assert s.settling_time_s < 3.0 and s.overshoot_deg <= 0.01
        assert s.steady_state_error_deg <= 0.01


def _schedule(phase, times, targets):
    return replace(phase, schedule=replace(phase.schedule, times_s=tuple(times),
                                           targets_deg={a: tuple(v) for a, v in targets.items()}))


@pytest.mark.parametrize("targets,plant_kw", [
    # other step sizes and signs, other disturbance magnitudes and seeds than phase 1's;
    # a step settles in 3 s only up to 9 r / 4 (the NTD's 2 sqrt(S / r), docs/MATH.md
    # section 3): 6.0 deg at the shipped r = 2.681
    ({"rx": [3.0, -3.0], "rz": [-1.5, 2.5]}, {"bias_deg_s2": -0.3, "seed": 11}),
    ({"rx": [5.5, 5.0], "rz": [0.5, -5.0]}, {"sine_amp_deg_s2": 0.3, "sine_freq_hz": 0.5,
                                             "seed": 12}),
    ({"rx": [-2.0, 0.0], "rz": [4.0, 0.0]}, {"noise_rms_deg_s2": 0.1, "coulomb_deg_s2": 0.1,
                                             "seed": 13}),
])
def test_enhanced_holds_for_setpoints_and_disturbances_not_tuned_for(targets, plant_kw):
    phase = _schedule(load_phase(PHASE_FILES[0]), [1.0, 8.0], targets)
    for s in scores(phase, plant_kw):
        # a step so small it is a hold (5.5 -> 5.0 is not) is scored the same way
        assert s.passed, s


def test_a_step_longer_than_the_profile_allows_cannot_settle_in_time():
    # the NTD's minimum time for a step S is 2*sqrt(S/r) (docs/MATH.md section 3): with phase 1's
    # r a 9 deg step takes more than 3 s (3.66 s at r = 2.681), so the 3 s settling is out of
    # reach
    phase = _schedule(load_phase(PHASE_FILES[0]), [1.0, 8.0], {"rx": [3.0, -6.0],
                                                               "rz": [0.0, 0.0]})
    r = phase.controller.core.r_deg_s2
    assert 2 * (9.0 / r) ** 0.5 > 3.0
    big = [s for s in scores(phase) if s.axis == "rx" and abs(s.step_deg) == 9.0][0]
    # the angle enters the band before the profile ends: x1 is within tol of the target for
    # the last sqrt(2 tol / r) of it, and the angle leads x1 by up to the deadband
    tol, th = phase.scoring.tolerance_deg, phase.controller.core.theta_d_max_deg
    assert big.settling_time_s >= 2 * (9.0 / r) ** 0.5 - (2 * (tol + th) / r) ** 0.5
    assert big.settling_time_s > 3.0 and not big.passed


@pytest.mark.parametrize("seed", [21, 22])
def test_separation_hold_with_other_seeds_and_a_larger_impulse(seed):
    phase = load_phase([p for p in PHASE_FILES if "phase2" in p.name][0])
    for s in scores(phase, {"seed": seed, "event_magnitudes_deg_s2": [-7.0]}):
        assert s.passed, s
        assert s.hold_error_deg <= 0.01


@pytest.mark.parametrize("kind", ["relay", "literal"])
def test_baseline_relay_and_literal_law_fail_phase1(kind):
    sc = scores(load_phase(PHASE_FILES[0]), controller_type=kind)
    failed = [s for s in sc if not s.passed]
    assert failed
    # they fail by overshooting past the paper's limit, as docs/MATH.md section 5 says of the
    # literal law (by how much depends on the profile's r: 0.015 deg at the file's 3.0)
    assert max(s.overshoot_deg for s in sc) > 0.01


def test_same_phase_same_scores():
    phase = load_phase(PHASE_FILES[-1])
    a = [s.as_dict() for s in scores(phase)]
    b = [s.as_dict() for s in scores(phase)]
    assert a == b


@pytest.mark.parametrize("path", PHASE_FILES, ids=lambda p: p.stem)
@pytest.mark.parametrize("seed", [None, 5])
def test_shipped_phases_hold_with_at_most_5_transitions_per_second(path, seed):
    """The shipped phases on their proportional actuator: the acceptance met and every
    settled segment at most 5 transitions/s (the target docs/CHATTER.md sets for it; its
    floor for these disturbances is 1.5-3.6 /s on the tolerance band, lower with the
    compensation)."""
    phase = load_phase(path)
    plant = phase.plant.from_mapping({"seed": seed}, base=phase.plant) if seed else None
    for s in score_run(phase, run_phase(phase, plant)):
        assert s.passed, s
        assert s.switches_per_s_settled <= 5.0, s


@pytest.mark.parametrize("path", PHASE_FILES, ids=lambda p: p.stem)
@pytest.mark.parametrize("seed", [None, 5])
def test_on_off_actuator_meets_the_acceptance_with_few_designed_pulses(path, seed):
    """``--actuator relay`` on every shipped phase, with the gains it runs there
    (config/onoff/): the acceptance met and at most 10 transitions/s once settled (the
    target for an on/off actuator; docs/CHATTER.md's floor for these disturbances is 1.5-3.6
    /s), with pulses longer than one sample (the Schmitt trigger's were one or two,
    docs/CHATTER.md "Why it chatters")."""
    from adrc_attitude.sim.phase import for_actuator
    from adrc_attitude.sim.scoring import switching
    from adrc_attitude.sim.simulation import with_actuator
    assert for_actuator(path, "relay").parent.name == "onoff"
    phase = with_actuator(load_phase(path, for_actuator(path, "relay")), "relay")
    plant = phase.plant.from_mapping({"seed": seed}, base=phase.plant) if seed else None
    logs = run_phase(phase, plant)
    for s in score_run(phase, logs):
        assert s.passed, s
        assert s.switches_per_s_settled <= 10.0, s
    for a, lg in logs.items():
        for r in switching(phase, a, lg.t, lg.col("relay"), lg.dist_deg_s2,
                           phase.schedule.times_s):
            one_sample = r["pulse_width_hist"][0]         # pulses of 0-4 ms
            assert r["pulses"] and one_sample <= r["pulses"] // 4, r
