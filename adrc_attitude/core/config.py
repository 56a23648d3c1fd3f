# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The controller's configuration: one typed, validated object per axis loop.

Every rule is checked once, here, at construction, and a broken one raises
:class:`ParameterError` naming the parameter. The ROS node builds this object from its
declared parameters (at start-up and again on every runtime change), the offline simulator
from the phase file; both go through :func:`ControllerConfig.from_mapping`.
"""
from dataclasses import dataclass, field, fields

from .errors import ParameterError, require
from adrc_attitude.base.typed import check_finite_floats, from_mapping
from .neso import euler_stable, hurwitz, linear_error_poly

CONTROLLER_TYPES = ("enhanced", "literal", "relay", "relay_rate", "ladrc", "pid")
OUTPUT_MODES = ("torque", "relay")
OBSERVER_INPUTS = ("applied", "sent")
#: the enhanced controller's relay stage: "trigger", the paper's three-level Schmitt
#: trigger on s; "pulses", the designed-pulse stage (docs/MATH.md section 5b); "auto",
#: pulses on the on/off actuator (with pulse_band_deg > 0), the trigger on the proportional
RELAY_STAGES = ("auto", "trigger", "pulses")
ADRC = ("enhanced", "literal")
OBSERVERS = ADRC + ("ladrc",)   # the controllers with an extended state observer (z3)


@dataclass(frozen=True)
class Search:
    """Where ``tune`` looks for a parameter: ``[lo, hi]`` (times the field ``scale`` when
    given, so a range can follow a phase's authority), log-uniform when ``log``, for the
    controller types in ``by`` (and, with ``stage``, only where the enhanced controller's
    relay stage is that one: the trigger's deadband is not searched for the pulses; with
    ``actuator``, only where the command goes to that actuator)."""

    lo: float
    hi: float
    log: bool
    scale: str
    by: tuple
    stage: str = None
    actuator: str = None

    def bounds(self, cfg) -> tuple:
        k = getattr(cfg, self.scale) if self.scale else 1.0
        return self.lo * k, self.hi * k


def _tuned(default, lo, hi, by, log=False, scale=None, stage=None, actuator=None):
    """A field with its search range beside it (read by :func:`search_space`)."""
    return field(default=default,
                 metadata={"search": Search(lo, hi, log, scale, tuple(by), stage, actuator)})


@dataclass(frozen=True)
class ControllerConfig:
    """Parameters of one axis loop. Units are in the names; angles in degrees."""

    rate_hz: float = 1000.0              #: [Hz] control rate; the step is 1/rate_hz
    controller_type: str = "enhanced"    #: one of CONTROLLER_TYPES
    output_mode: str = "torque"          #: "torque" (continuous u) or "relay" (u in -1,0,1)
    a_c_deg_s2: float = 5.0              #: [deg/s^2] control authority T_max / I (paper a_c)
    u_max: float = 1.0                   #: [-] saturation of the normalised command
    # Parameters ``tune`` searches carry their range: _tuned(default, lo, hi, used by, ...)
    # NTD (paper section 4.1)
    #: [deg/s^2] NTD acceleration limit; < a_c - |a_d|
    r_deg_s2: float = _tuned(4.0, 0.2, 0.85, ADRC + ("ladrc", "pid"), scale="a_c_deg_s2")
    ntd_mode: str = "fhan"               #: "fhan" (Han, discrete) or "sign" (paper, Euler)
    # NESO (paper section 4.2)
    beta01: float = -20.0                #: [1/s] observer gain, < 0
    beta02: float = -300.0               #: observer gain, < 0
    beta03: float = -20.0                #: observer gain, < 0
    #: [rad/s] observer bandwidth; > 0 places the linear-zone poles at -w_o and replaces
    #: beta01-03 (:attr:`neso_gains`); 0 runs the betas as given (the paper's tables)
    neso_omega_o_rad_s: float = _tuned(0.0, 2.0, 60.0, ADRC, log=True)
    #: [deg] fal linear zone; not given by the paper
    delta_deg: float = _tuned(0.002, 0.002, 0.03, ADRC, log=True)
    fal_alpha1: float = 1.0              #: fal exponent of the z1 channel (paper: 1)
    fal_alpha2: float = 0.5              #: fal exponent of the z2 channel (paper: 1/2)
    fal_alpha3: float = 0.25             #: fal exponent of the z3 channel (paper: 1/4)
    # adaptive deadband and hysteresis (paper section 4.3)
    #: [deg] base deadband
    theta_d0_deg: float = _tuned(0.001, 0.0005, 0.004, ADRC, log=True, stage="trigger")
    k_d_deg_per_deg_s2: float = 0.01     #: [deg per deg/s^2] deadband growth with |z3|
    theta_d_max_deg: float = 0.004       #: [deg] clamp on the adaptive deadband (project's)
    h0: float = _tuned(0.1, 0.0, 0.9, ADRC, stage="trigger")  #: [-] base hysteresis coefficient
    e_max_deg: float = 0.01              #: [deg] error at which the hysteresis vanishes
    #: [s] rate weight of s = e + tau*e_dot (enhanced)
    switching_tau_s: float = _tuned(0.12, 0.02, 0.5, ("enhanced",), log=True, stage="trigger")
    compensate: bool = True              #: subtract z3/a_c from the relay output
    #: [rad/s] the fine stage of the proportional actuator: ``(a_ref + w^2 e + 2 w e_dot)
    #: / a_c`` added to the command (``a_ref`` the profile's acceleration), the nominal
    #: loop's poles at a double ``-w`` (docs/MATH.md section 5c); 0: none, the paper's law
    #: (the relay alone feeds the error back)
    fine_omega_c_rad_s: float = _tuned(0.0, 0.5, 20.0, ("enhanced",), log=True,
                                       actuator="torque")
    #: the enhanced controller's relay stage: one of RELAY_STAGES
    relay_stage: str = "auto"
    #: [deg] the band the designed-pulse stage holds the deviation in (with
    #: ``relay_stage: auto``, 0 gives the on/off actuator the paper's Schmitt trigger)
    pulse_band_deg: float = _tuned(0.006, 0.003, 0.008, ("enhanced",), stage="pulses")
    #: [s] time constant of the low-pass on z3 that sizes the pulses (0: none)
    pulse_filter_s: float = 0.0
    #: [rad/s] with ``output_mode: relay``, the observer bandwidth instead of
    #: ``neso_omega_o_rad_s`` (0: the same observer for both actuators)
    pulse_omega_o_rad_s: float = 0.0
    #: what the observer integrates as the input: "applied", the drive's report of the
    #: torque it was set to over each sample (JointState.effort; the command it sent where a
    #: sample has none), or "sent", the command as computed (the paper's)
    observer_input: str = "applied"
    # baseline relay (paper section 3)
    #: [deg] deadband of the baseline relay
    relay_theta_d_deg: float = _tuned(0.005, 0.001, 0.009, ("relay", "relay_rate"), log=True)
    #: [-] hysteresis of the baseline relay
    relay_h: float = _tuned(0.2, 0.0, 0.9, ("relay", "relay_rate"))
    #: [s] rate weight of the relay_rate variant
    relay_tau_s: float = _tuned(0.3, 0.05, 1.0, ("relay_rate",), log=True)
    #: [Hz] cut-off of the measured-rate filter
    rate_filter_hz: float = _tuned(20.0, 2.0, 100.0, ("relay_rate", "pid"), log=True)
    # linear ADRC (Gao's bandwidth parameterisation)
    #: [rad/s] observer bandwidth
    ladrc_omega_o_rad_s: float = _tuned(60.0, 5.0, 300.0, ("ladrc",), log=True)
    #: [rad/s] controller bandwidth
    ladrc_omega_c_rad_s: float = _tuned(8.0, 0.5, 30.0, ("ladrc",), log=True)
    # PID (poles placed at a triple -omega on the nominal double integrator)
    #: [rad/s] closed-loop bandwidth
    pid_omega_rad_s: float = _tuned(4.0, 0.5, 20.0, ("pid",), log=True)

    def __post_init__(self):
        check_finite_floats(self)
        require(self.rate_hz > 0.0, "rate_hz", "must be > 0", self.rate_hz)
        require(self.controller_type in CONTROLLER_TYPES, "controller_type",
                f"must be one of {', '.join(CONTROLLER_TYPES)}", self.controller_type)
        require(self.output_mode in OUTPUT_MODES, "output_mode",
                f"must be one of {', '.join(OUTPUT_MODES)}", self.output_mode)
        require(self.a_c_deg_s2 > 0.0, "a_c_deg_s2", "must be > 0", self.a_c_deg_s2)
        require(0.0 < self.u_max <= 1.0, "u_max", "must be in (0, 1]", self.u_max)
        require(isinstance(self.compensate, bool), "compensate", "must be true or false",
                self.compensate)
        require(self.observer_input in OBSERVER_INPUTS, "observer_input",
                f"must be one of {', '.join(OBSERVER_INPUTS)}", self.observer_input)
        # the rules of the blocks the selected controller runs, and only those: a relay
        # at 200 Hz is not refused for observer gains it never uses
        kind = self.controller_type
        if kind in ADRC + ("ladrc", "pid"):
            self._check_ntd()
        if kind in ADRC:
            self._check_neso()
            self._check_adaptive_relay()
        self._check_comparators()

    def _check_ntd(self):
        require(self.r_deg_s2 > 0.0, "r_deg_s2", "must be > 0", self.r_deg_s2)
        require(self.r_deg_s2 < self.a_c_deg_s2 * self.u_max, "r_deg_s2",
                "must be < a_c_deg_s2 * u_max: with r = a_c no authority is left for the "
                "disturbance and the profile cannot be followed (docs/MATH.md section 3)",
                self.r_deg_s2)
        require(self.ntd_mode in ("fhan", "sign"), "ntd_mode", "must be 'fhan' or 'sign'",
                self.ntd_mode)

    def _check_neso(self):
        """The NESO's gains: signs, and a linearised error dynamics that is stable in
        continuous time (Routh-Hurwitz) and under forward Euler at ``rate_hz``."""
        for name in ("beta01", "beta02", "beta03"):
            require(getattr(self, name) < 0.0, name,
                    "must be < 0 (the paper's sign convention)", getattr(self, name))
        require(self.delta_deg > 0.0, "delta_deg", "must be > 0", self.delta_deg)
        for name in ("fal_alpha1", "fal_alpha2", "fal_alpha3"):
            require(0.0 < getattr(self, name) <= 1.0, name, "must be in (0, 1]",
                    getattr(self, name))
        require(self.neso_omega_o_rad_s >= 0.0, "neso_omega_o_rad_s", "must be >= 0",
                self.neso_omega_o_rad_s)
        try:
            poly = linear_error_poly(*self.neso_gains, self.delta_deg,
                                     self.fal_alpha1, self.fal_alpha2, self.fal_alpha3)
            routh = hurwitz(*poly)
            euler = routh and euler_stable(*poly, self.dt_s)
        except (OverflowError, ZeroDivisionError):
            raise ParameterError("beta01, beta02, beta03",
                                 "observer gains too large to analyse (overflow); "
                                 "no such observer can run at any rate") from None
        require(routh, "beta01, beta02, beta03",
                "observer gains fail Routh-Hurwitz: need b1*k1 * b2*k2 > b3*k3 with "
                "b_i = -beta0i, k_i = delta_deg**(alpha_i - 1) (docs/MATH.md section 4)",
                tuple(round(c, 6) for c in poly))
        require(euler, "beta01, beta02, beta03",
                f"observer too fast for rate_hz = {self.rate_hz}: its forward-Euler "
                "discretisation is unstable (raise rate_hz or lower the gains)",
                tuple(round(c, 6) for c in poly))

    def _check_adaptive_relay(self):
        """The adaptive deadband, the hysteresis, the switching line and the relay stage."""
        kind = self.controller_type
        require(self.theta_d0_deg > 0.0, "theta_d0_deg", "must be > 0", self.theta_d0_deg)
        require(self.k_d_deg_per_deg_s2 >= 0.0, "k_d_deg_per_deg_s2", "must be >= 0",
                self.k_d_deg_per_deg_s2)
        require(self.theta_d_max_deg >= self.theta_d0_deg, "theta_d_max_deg",
                "must be >= theta_d0_deg", self.theta_d_max_deg)
        require(0.0 <= self.h0 < 1.0, "h0", "must be in [0, 1)", self.h0)
        require(self.e_max_deg > 0.0, "e_max_deg", "must be > 0", self.e_max_deg)
        require(self.switching_tau_s >= 0.0, "switching_tau_s", "must be >= 0",
                self.switching_tau_s)
        for name in ("pulse_band_deg", "pulse_filter_s", "pulse_omega_o_rad_s"):
            require(getattr(self, name) >= 0.0, name, "must be >= 0", getattr(self, name))
        require(self.fine_omega_c_rad_s >= 0.0, "fine_omega_c_rad_s", "must be >= 0",
                self.fine_omega_c_rad_s)
        require(self.fine_omega_c_rad_s * self.dt_s < 1.0, "fine_omega_c_rad_s",
                "must be < rate_hz (poles beyond the sampling rate)",
                self.fine_omega_c_rad_s)
        require(self.relay_stage in RELAY_STAGES, "relay_stage",
                f"must be one of {', '.join(RELAY_STAGES)}", self.relay_stage)
        if self.relay_stage == "pulses":
            require(kind == "enhanced", "relay_stage",
                    "'pulses' is the enhanced controller's stage; the literal controller "
                    "is the paper's trigger", self.relay_stage)
            require(self.pulse_band_deg > 0.0, "pulse_band_deg",
                    "must be > 0 with relay_stage: pulses", self.pulse_band_deg)

    def _check_comparators(self):
        """The baseline relays', LADRC's and PID's own gains."""
        kind = self.controller_type
        if kind in ("relay", "relay_rate"):
            require(self.relay_theta_d_deg > 0.0, "relay_theta_d_deg", "must be > 0",
                    self.relay_theta_d_deg)
            require(0.0 <= self.relay_h < 1.0, "relay_h", "must be in [0, 1)", self.relay_h)
        if kind == "relay_rate":
            require(self.relay_tau_s >= 0.0, "relay_tau_s", "must be >= 0", self.relay_tau_s)
        if kind in ("relay", "relay_rate", "pid"):              # the measured-rate filter
            require(0.0 < self.rate_filter_hz < 0.5 * self.rate_hz, "rate_filter_hz",
                    "must be in (0, rate_hz/2)", self.rate_filter_hz)
        if kind == "ladrc":
            require(self.ladrc_omega_o_rad_s > 0.0, "ladrc_omega_o_rad_s", "must be > 0",
                    self.ladrc_omega_o_rad_s)
            require(self.ladrc_omega_o_rad_s * self.dt_s < 1.0, "ladrc_omega_o_rad_s",
                    "must be < rate_hz (observer poles beyond the sampling rate)",
                    self.ladrc_omega_o_rad_s)
            require(self.ladrc_omega_c_rad_s > 0.0, "ladrc_omega_c_rad_s", "must be > 0",
                    self.ladrc_omega_c_rad_s)
        if kind == "pid":
            require(self.pid_omega_rad_s > 0.0, "pid_omega_rad_s", "must be > 0",
                    self.pid_omega_rad_s)

    @property
    def dt_s(self) -> float:
        return 1.0 / self.rate_hz

    @property
    def uses_pulses(self) -> bool:
        """Whether the designed-pulse stage drives the relay (else the Schmitt trigger):
        ``relay_stage`` resolved for this controller and actuator."""
        if self.controller_type != "enhanced" or self.relay_stage == "trigger":
            return False
        if self.relay_stage == "pulses":
            return True
        return self.output_mode == "relay" and self.pulse_band_deg > 0.0

    @property
    def neso_gains(self) -> tuple:
        """``(beta01, beta02, beta03)`` the observer runs. With ``neso_omega_o_rad_s = w``
        > 0, the gains whose linear zone (every ``fal`` slope ``delta**(alpha_i - 1)``) has
        the error polynomial ``(s + w)^3``: ``-beta0i * k_i = (3w, 3w^2, w^3)`` (Gao's
        bandwidth rule applied to Han's fal, docs/MATH.md section 4)."""
        w = self.neso_omega_o_rad_s
        if self.output_mode == "relay" and self.pulse_omega_o_rad_s > 0.0:
            w = self.pulse_omega_o_rad_s
        if w <= 0.0:
            return (self.beta01, self.beta02, self.beta03)
        k = [self.delta_deg ** (a - 1.0) for a in (self.fal_alpha1, self.fal_alpha2,
                                                   self.fal_alpha3)]
        return (-3.0 * w / k[0], -3.0 * w * w / k[1], -w ** 3 / k[2])

    @classmethod
    def field_names(cls):
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_mapping(cls, values: dict, base: "ControllerConfig" = None) -> "ControllerConfig":
        """Build from a ``{name: value}`` mapping (a phase file's section, or a node's
        parameters): unknown names are refused, missing ones keep ``base``'s (or the
        defaults), integers given for floats are accepted, lists become tuples."""
        return from_mapping(cls, values, base, "controller")


def search_space(controller_type: str, pulses: bool = False,
                 actuator: str = "torque") -> dict:
    """``{name: Search}``: the parameters ``tune`` varies for ``controller_type``, whose
    relay stage is the designed pulses if ``pulses`` (else the trigger), on ``actuator``
    (an output mode)."""
    require(controller_type in CONTROLLER_TYPES, "controller_type",
            f"must be one of {', '.join(CONTROLLER_TYPES)}", controller_type)
    stage = "pulses" if pulses and controller_type == "enhanced" else "trigger"
    out = {}
    for f in fields(ControllerConfig):
        s = f.metadata.get("search")
        if (s is not None and controller_type in s.by and s.stage in (None, stage)
                and s.actuator in (None, actuator)):
            out[f.name] = s
    return out
