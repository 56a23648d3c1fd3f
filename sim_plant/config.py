# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant's configuration: one typed, validated object, built from a mapping.

Scalar disturbance, sensor and actuator figures apply to every axis that the lists name
(``disturbance_axes``); inertias, torque limits and initial angles are per axis, in the
order of ``axes``.
"""
from dataclasses import dataclass, fields

from adrc_attitude.base.axes import AXES
from adrc_attitude.base.typed import check_finite_floats, finite, from_mapping, require

LOSS_ACTIONS = ("brake", "coast")


@dataclass(frozen=True)
class PlantConfig:
    axes: tuple = ("rx", "rz")                  #: simulated axes, names from AXES
    dynamics: str = "decoupled"                 #: "decoupled" or "coupled" (Euler + gyroscopic)
    plant_rate_hz: float = 5000.0               #: [Hz] integration substep rate
    inertia_kgm2: tuple = (50.0, 50.0)          #: [kg m^2] principal inertia per axis
    initial_deg: tuple = ()                     #: [deg] initial angle per axis (empty: 0)
    seed: int = 1                               #: seed of every random stream
    # disturbance on disturbance_axes, as angular acceleration (docs/SCENARIOS.md units)
    disturbance_axes: tuple = ("rx", "rz")
    bias_deg_s2: float = 0.0                    #: [deg/s^2] constant
    sine_amp_deg_s2: float = 0.0                #: [deg/s^2] sinusoid amplitude
    sine_freq_hz: float = 0.0                   #: [Hz] sinusoid frequency
    noise_rms_deg_s2: float = 0.0               #: [deg/s^2] band-limited noise RMS
    noise_bandwidth_hz: float = 5.0             #: [Hz] first-order noise bandwidth
    coulomb_deg_s2: float = 0.0                 #: [deg/s^2] Coulomb friction (opposes rate)
    event_times_s: tuple = ()                   #: [s] start of each step/impulse
    event_durations_s: tuple = ()               #: [s] duration (<= 0: a step that stays)
    event_magnitudes_deg_s2: tuple = ()         #: [deg/s^2] magnitude
    # sensor
    sensor_rate_hz: float = 1000.0              #: [Hz] sampling rate of the encoder
    sensor_noise_deg: float = 0.0               #: [deg] angle noise RMS
    sensor_quantisation_deg: float = 0.0        #: [deg] encoder resolution (0: none)
    sensor_delay_s: float = 0.0                 #: [s] transport delay of the measurement
    rate_noise_deg_s: float = 0.0               #: [deg/s] rate noise RMS
    # actuator
    actuator_mode: str = "torque"               #: "torque" or "relay" (on/off)
    torque_limit_nm: tuple = (4.363, 4.363)     #: [N m] saturation per axis
    torque_gain: float = 1.0                    #: delivered / commanded torque (authority)
    actuator_lag_s: float = 0.0                 #: [s] first-order lag (0: none)
    relay_torque_nm: tuple = (4.363, 4.363)     #: [N m] on-level per axis (relay mode)
    min_on_time_s: float = 0.0                  #: [s] minimum on-time (relay mode)
    #: what the drive does when its commands stop: "brake" (to rest at its torque limit,
    #: then hold the rate at zero: a turntable drive's safe state) or "coast" (zero torque)
    loss_action: str = "brake"

    def __post_init__(self):
        check_finite_floats(self)
        require(len(self.axes) > 0, "axes", "must name at least one axis", self.axes)
        require(len(set(self.axes)) == len(self.axes), "axes", "must not repeat", self.axes)
        for a in self.axes:
            require(a in AXES, "axes", f"each must be one of {', '.join(AXES)}", a)
        require(self.dynamics in ("decoupled", "coupled"), "dynamics",
                "must be 'decoupled' or 'coupled'", self.dynamics)
        if self.dynamics == "coupled":
            require(set(self.axes) == set(AXES), "axes",
                    "coupled dynamics needs all three axes rx, ry, rz", self.axes)
        require(self.plant_rate_hz > 0.0, "plant_rate_hz", "must be > 0", self.plant_rate_hz)
        n = len(self.axes)
        if len(self.initial_deg) == 0:
            object.__setattr__(self, "initial_deg", (0.0,) * n)
        for name in ("inertia_kgm2", "initial_deg", "torque_limit_nm", "relay_torque_nm"):
            v = getattr(self, name)
            require(len(v) == n, name, f"needs one value per axis ({n})", v)
            require(all(isinstance(x, (int, float)) and finite(x) for x in v), name,
                    "must be finite numbers", v)
        require(all(x > 0 for x in self.inertia_kgm2), "inertia_kgm2", "must be > 0",
                self.inertia_kgm2)
        require(all(x > 0 for x in self.torque_limit_nm), "torque_limit_nm", "must be > 0",
                self.torque_limit_nm)
        require(all(x >= 0 for x in self.relay_torque_nm), "relay_torque_nm", "must be >= 0",
                self.relay_torque_nm)
        for a in self.disturbance_axes:
            require(a in self.axes, "disturbance_axes", "each must be one of axes", a)
        require(isinstance(self.seed, int) and not isinstance(self.seed, bool), "seed",
                "must be an integer", self.seed)
        require(0 <= self.seed < 2 ** 63, "seed", "must be in [0, 2**63) (the noise streams "
                "key an unsigned 64-bit counter with it)", self.seed)
        for name in ("sine_freq_hz", "noise_rms_deg_s2", "coulomb_deg_s2", "sensor_noise_deg",
                     "sensor_quantisation_deg", "sensor_delay_s", "rate_noise_deg_s",
                     "actuator_lag_s", "min_on_time_s"):
            require(getattr(self, name) >= 0.0, name, "must be >= 0", getattr(self, name))
        require(self.torque_gain > 0.0, "torque_gain", "must be > 0", self.torque_gain)
        require(self.noise_bandwidth_hz > 0.0, "noise_bandwidth_hz", "must be > 0",
                self.noise_bandwidth_hz)
        require(self.sensor_rate_hz > 0.0, "sensor_rate_hz", "must be > 0", self.sensor_rate_hz)
        require(self.sensor_delay_s <= 1.0, "sensor_delay_s", "must be <= 1 s",
                self.sensor_delay_s)
        k = len(self.event_times_s)
        for name in ("event_durations_s", "event_magnitudes_deg_s2"):
            require(len(getattr(self, name)) == k, name,
                    "needs one value per entry of event_times_s", getattr(self, name))
        for name in ("event_times_s", "event_durations_s", "event_magnitudes_deg_s2"):
            require(all(isinstance(x, (int, float)) and finite(x) for x in getattr(self, name)),
                    name, "must be finite numbers", getattr(self, name))
        require(self.actuator_mode in ("torque", "relay"), "actuator_mode",
                "must be 'torque' or 'relay'", self.actuator_mode)
        require(self.loss_action in LOSS_ACTIONS, "loss_action",
                "must be 'brake' or 'coast'", self.loss_action)

    @property
    def substep_s(self) -> float:
        return 1.0 / self.plant_rate_hz

    @classmethod
    def field_names(cls):
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_mapping(cls, values: dict, base: "PlantConfig" = None) -> "PlantConfig":
        """Build from a ``{name: value}`` mapping (a phase file's section, or a node's
        parameters): unknown names are refused, missing ones keep ``base``'s (or the
        defaults), integers given for floats are accepted, lists become tuples."""
        return from_mapping(cls, values, base, "plant")
