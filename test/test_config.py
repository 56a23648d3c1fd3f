# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Each invalid controller or plant parameter is refused at construction, named."""
import dataclasses

import pytest

from adrc_attitude.core.config import CONTROLLER_TYPES, ControllerConfig
from adrc_attitude.core.errors import ParameterError
from sim_plant.config import PlantConfig

pytestmark = pytest.mark.unit

BAD_CONTROLLER = [
    ("rate_hz", 0.0), ("rate_hz", float("nan")), ("controller_type", "bangbang"),
    ("output_mode", "pwm"), ("a_c_deg_s2", -1.0), ("u_max", 1.5), ("r_deg_s2", 0.0),
    ("r_deg_s2", 5.0),                      # = a_c: docs/MATH.md section 5
    ("ntd_mode", "cubic"), ("beta01", 20.0), ("beta02", 0.0), ("beta03", 1.0),
    ("delta_deg", 0.0), ("fal_alpha2", 1.5), ("theta_d0_deg", 0.0),
    ("k_d_deg_per_deg_s2", -0.1), ("theta_d_max_deg", 0.0005), ("h0", 1.0),
    ("e_max_deg", 0.0), ("switching_tau_s", -1.0), ("relay_theta_d_deg", 0.0),
    ("relay_h", -0.1), ("rate_filter_hz", 600.0), ("ladrc_omega_o_rad_s", 2000.0),
    ("ladrc_omega_c_rad_s", 0.0), ("pid_omega_rad_s", -2.0), ("compensate", "yes"),
    ("h0", "0.1"), ("fine_omega_c_rad_s", -1.0), ("fine_omega_c_rad_s", 2000.0),
    ("pulse_band_deg", -0.001),
]


@pytest.mark.parametrize("name,value", BAD_CONTROLLER)
def test_bad_controller_parameter_is_refused_with_its_name(name, value):
    # checked for a controller that runs the parameter's block (the default: enhanced)
    kind = next((k for prefix, k in (("relay", "relay_rate"), ("rate_filter", "pid"),
                                     ("ladrc", "ladrc"), ("pid", "pid"))
                 if name.startswith(prefix)), None)
    values = {name: value, **({"controller_type": kind} if kind else {})}
    with pytest.raises(ParameterError, match=name):
        ControllerConfig.from_mapping(values)


def test_unknown_controller_parameter_is_refused():
    with pytest.raises(ParameterError, match="betaO1"):
        ControllerConfig.from_mapping({"betaO1": -20.0})


def test_observer_too_fast_for_the_rate_is_refused():
    with pytest.raises(ParameterError, match="rate_hz = 50"):
        ControllerConfig.from_mapping({"rate_hz": 50.0, "beta01": -60.0, "beta02": -1000.0,
                                       "beta03": -60.0, "rate_filter_hz": 10.0})


def test_integer_for_a_float_is_accepted():
    assert ControllerConfig.from_mapping({"a_c_deg_s2": 5}).a_c_deg_s2 == 5.0


def test_defaults_are_valid_and_frozen():
    c = ControllerConfig()
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.rate_hz = 1.0


BAD_PLANT = [
    ("axes", ["rx", "rq"]), ("axes", ["rx", "rx"]), ("axes", []), ("dynamics", "rigid"),
    ("plant_rate_hz", -1.0), ("inertia_kgm2", [50.0]), ("inertia_kgm2", [50.0, -1.0]),
    ("torque_limit_nm", [1.0, 0.0]), ("disturbance_axes", ["ry"]), ("seed", 1.5), ("seed", -1),
    ("noise_rms_deg_s2", -0.1), ("noise_bandwidth_hz", 0.0), ("sensor_delay_s", 2.0),
    ("sensor_quantisation_deg", -1e-4), ("event_durations_s", [0.2]),
    ("actuator_mode", "pwm"), ("initial_deg", [0.0]), ("bias_deg_s2", float("inf")),
]


@pytest.mark.parametrize("name,value", BAD_PLANT)
def test_bad_plant_parameter_is_refused_with_its_name(name, value):
    with pytest.raises(ParameterError, match=name):
        PlantConfig.from_mapping({name: value})


def test_coupled_dynamics_needs_three_axes():
    with pytest.raises(ParameterError, match="coupled"):
        PlantConfig.from_mapping({"dynamics": "coupled"})


def test_absurd_observer_gain_is_refused_not_overflowed():
    # found by the long fuzz run: -7e51 overflowed the stability analysis
    with pytest.raises(ParameterError, match="beta01"):
        ControllerConfig.from_mapping({"beta01": -7.127006934688732e+51})


@pytest.mark.parametrize("name,value,users", [
    ("beta02", -3e6, ("enhanced", "literal")),                 # Euler-unstable observer
    ("ladrc_omega_o_rad_s", 5000.0, ("ladrc",)),               # beyond the sampling rate
    ("relay_h", 1.5, ("relay", "relay_rate")),
    ("pid_omega_rad_s", -1.0, ("pid",)),
    ("r_deg_s2", 50.0, ("enhanced", "literal", "ladrc", "pid")),   # > a_c: no NTD can follow
    ("rate_filter_hz", 600.0, ("relay", "relay_rate", "pid")),     # above rate_hz / 2
])
def test_a_rule_binds_only_the_controllers_that_run_its_block(name, value, users):
    for kind in CONTROLLER_TYPES:
        values = {"controller_type": kind, name: value}
        if kind in users:
            with pytest.raises(ParameterError, match=name):
                ControllerConfig.from_mapping(values)
        else:
            ControllerConfig.from_mapping(values)


def test_a_relay_or_pid_at_200_hz_is_not_refused_for_the_observer():
    # the default observer gains are forward-Euler unstable at 200 Hz (docs/MATH.md section 4)
    for kind in ("relay", "relay_rate", "pid", "ladrc"):
        ControllerConfig.from_mapping({"rate_hz": 200.0, "controller_type": kind})
    with pytest.raises(ParameterError, match="too fast for rate_hz = 200"):
        ControllerConfig.from_mapping({"rate_hz": 200.0, "controller_type": "enhanced"})


def test_relay_stage_is_refused_where_it_cannot_run():
    with pytest.raises(ParameterError, match="relay_stage"):
        ControllerConfig(relay_stage="pwpf")
    with pytest.raises(ParameterError, match="relay_stage"):     # the paper's law as written
        ControllerConfig(controller_type="literal", relay_stage="pulses")
    with pytest.raises(ParameterError, match="pulse_band_deg"):
        ControllerConfig(relay_stage="pulses", pulse_band_deg=0.0)
    # a stage the selected controller does not run is not refused: a PID has no relay
    ControllerConfig(controller_type="pid", relay_stage="pwpf")


@pytest.mark.parametrize("kind,mode,stage,band,want", [
    ("enhanced", "torque", "auto", 0.006, False),      # the shipped phases: the trigger
    ("enhanced", "relay", "auto", 0.006, True),        # the on/off actuator: the pulses
    ("enhanced", "relay", "auto", 0.0, False),         # band 0: the trigger on it too
    ("enhanced", "torque", "pulses", 0.004, True),
    ("enhanced", "relay", "trigger", 0.006, False),
    ("literal", "relay", "auto", 0.006, False),        # the literal law keeps its trigger
])
def test_relay_stage_resolves_per_controller_and_actuator(kind, mode, stage, band, want):
    cfg = ControllerConfig(controller_type=kind, output_mode=mode, relay_stage=stage,
                           pulse_band_deg=band)
    assert cfg.uses_pulses is want
