# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant: dynamics, disturbance, sensor and actuator of every axis, advanced on a fixed
substep that is independent of the controller's rate.

Decoupled (paper section 2, orbital-rate terms neglected): ``I theta_dd = T_c + T_d`` per
axis. Coupled: Euler's equation ``I w_dot + w x (I w) = T`` with principal inertia,
angles as the integrals of the body rates (small angles), to test the paper's decoupling.
Coulomb friction opposes the rate, and holds the axis at rest while the other torques are
below it (stiction). Deterministic for a given seed.

The equations are written once, in :mod:`sim_plant.kernel`. :class:`Rows` holds the kernel's
arrays for a list of configs; :class:`Plant` is one run of it (lists of floats, what the
node and the scalar simulator read), :class:`sim_plant.batch.BatchPlant` many (arrays of
shape ``(runs, axes)``).
"""
import math

import numpy as np

from . import kernel as K
from .config import AXES, PlantConfig
from .noise import key_hash

DEG = math.pi / 180.0

# After a stall of its process the live plant (plant_node) integrates the time it missed,
# as the real mock-up would have moved on meanwhile: with the command it holds, and with
# zero torque from where that command timed out. Only a stall longer than this [s] pauses
# the simulated world (counted in /diagnostics as sim_paused_s): catching up further would
# cost the next control periods too. Pausing for every stall desynchronises the plant's
# time from the controller's, whose reference profile moves on (live phase 1 overshot by
# 0.2 deg after one 30 ms stall of the whole machine that way; offline:
# ``simulate --timing BAG --plant-catch-up 0.005``).
MAX_CATCH_UP_S = 1.0
# No command for this long [s]: zero torque. Ten control periods at 500 Hz: ordinary late
# ticks never reach it, and a stalled controller's last command (a relay pulse at full
# authority) is not held for longer (compare a recording's replay with
# ``simulate --timing BAG --plant-command-timeout 0.1``).
COMMAND_TIMEOUT_S = 0.02

# what every run of one set of rows must share: it shapes the arrays and the clock
SHARED = ("axes", "dynamics", "plant_rate_hz", "sensor_rate_hz", "actuator_mode",
          "disturbance_axes")


def stream_keys(seed: int, i: int):
    """Noise stream keys of axis ``i``: disturbance, sensor angle, sensor rate."""
    b = seed * 1000 + 17 * i
    return b + 1, b + 2, b + 3


class Rows:
    """The kernel's arrays for the runs ``cfgs`` (one row each), advanced in lockstep."""

    def __init__(self, cfgs, what="plant"):
        cfgs = list(cfgs)
        if not cfgs or not all(isinstance(c, PlantConfig) for c in cfgs):
            raise ValueError(f"{what}: needs a non-empty list of PlantConfig")
        c0 = cfgs[0]
        for name in SHARED:
            for i, c in enumerate(cfgs):
                if getattr(c, name) != getattr(c0, name):
                    raise ValueError(f"{what}: run {i} has {name}={getattr(c, name)!r}, run 0 "
                                     f"{getattr(c0, name)!r}; every run of a batch must share "
                                     f"{', '.join(SHARED)}")
        ne = len(c0.event_times_s)
        if any(len(c.event_times_s) != ne for c in cfgs):
            raise ValueError(f"{what}: every run must have the same number of events")
        self.cfgs = cfgs
        self.axes = tuple(c0.axes)
        self.B, self.n = len(cfgs), len(self.axes)
        self.h = h = c0.substep_s
        self.coupled = c0.dynamics == "coupled"
        self.relay_mode = c0.actuator_mode == "relay"
        self.sensor_every = max(1, int(round(c0.plant_rate_hz / c0.sensor_rate_hz)))
        self.body = np.array([self.axes.index(a) for a in AXES] if self.coupled else [0, 0, 0],
                             dtype=np.int64)
        B, n = self.B, self.n
        PP = np.zeros((B, n, K.NQ))
        EV = np.zeros((B, n, ne, 3))
        bases = np.zeros((B, n, 3), dtype=np.uint64)
        for b, c in enumerate(cfgs):
            lag = c.actuator_lag_s
            for i, a in enumerate(self.axes):
                k = DEG if a in c.disturbance_axes else 0.0
                q = PP[b, i]
                q[K.Q_INERTIA] = c.inertia_kgm2[i]
                q[K.Q_LIMIT] = c.torque_limit_nm[i]
                q[K.Q_RELAY_TORQUE] = c.relay_torque_nm[i]
                q[K.Q_TORQUE_GAIN] = c.torque_gain
                q[K.Q_BIAS] = c.bias_deg_s2 * k
                q[K.Q_SINE_AMP] = c.sine_amp_deg_s2 * k
                q[K.Q_SINE_W] = 2.0 * math.pi * c.sine_freq_hz
                q[K.Q_SINE_STEP_SIN] = math.sin(q[K.Q_SINE_W] * h)
                q[K.Q_SINE_STEP_COS] = math.cos(q[K.Q_SINE_W] * h)
                q[K.Q_NOISE_RMS] = c.noise_rms_deg_s2 * k
                q[K.Q_NOISE_A] = math.exp(-2.0 * math.pi * c.noise_bandwidth_hz * h)
                q[K.Q_NOISE_B] = math.sqrt(1.0 - q[K.Q_NOISE_A] * q[K.Q_NOISE_A])
                q[K.Q_COULOMB] = c.coulomb_deg_s2 * k
                q[K.Q_SENSOR_NOISE] = c.sensor_noise_deg * DEG
                q[K.Q_SENSOR_QUANT] = c.sensor_quantisation_deg * DEG
                q[K.Q_RATE_NOISE] = c.rate_noise_deg_s * DEG
                q[K.Q_LAG_ALPHA] = 1.0 - math.exp(-h / lag) if lag > 0.0 else 1.0
                q[K.Q_MIN_ON_S] = c.min_on_time_s
                q[K.Q_DELAY_SUBSTEPS] = int(round(c.sensor_delay_s / h))
                for e in range(ne):
                    EV[b, i, e] = (c.event_times_s[e], c.event_durations_s[e],
                                   c.event_magnitudes_deg_s2[e] * k)
                bases[b, i] = [key_hash(s) for s in stream_keys(c.seed, i)]
        self.PP, self.EV, self.BASES = PP, EV, bases
        self.event_t0 = EV[..., 0].copy()       # the events' times as configured
        self.slots = int(PP[:, :, K.Q_DELAY_SUBSTEPS].max()) + 1
        self.initial = np.array([[d * DEG for d in c.initial_deg] for c in cfgs])
        self.reset()

    def shift_events(self, offset_s: float) -> None:
        """Every disturbance event at its configured time plus ``offset_s`` of this plant's
        clock (``inf``: none happens): the plant node times them on the schedule's clock."""
        self.EV[..., 0] = self.event_t0 + float(offset_s)

    def reset(self):
        self.k = 0
        self.SS = np.zeros((self.B, self.n, K.NX))
        self.SS[:, :, K.X_ANGLE] = self.initial
        self.HIST = np.zeros((self.B, self.slots, self.n, 2))
        K.start_rows(self.PP, self.SS, self.BASES, self.HIST)

    @property
    def t(self) -> float:
        """Simulated time [s]: substep ``k`` starts at ``k h``."""
        return self.k * self.h

    def run(self, steps: int) -> None:
        """Integrate ``steps`` whole substeps of every run."""
        if steps <= 0:
            return
        args = (self.k, int(steps), self.h, self.coupled, self.relay_mode, self.body,
                self.sensor_every)
        if self.B == 1:
            K.advance_row(self.PP[0], self.SS[0], self.EV[0], self.BASES[0], self.HIST[0], *args)
        else:
            K.run_rows(self.PP, self.SS, self.EV, self.BASES, self.HIST, *args)
        self.k += int(steps)

    def substep(self) -> None:
        """Integrate one substep of ``1/plant_rate_hz``."""
        self.run(1)

    def advance(self, duration_s: float) -> None:
        """Integrate whole substeps until ``duration_s`` more has elapsed."""
        self.run(int(round(duration_s / self.h)))


class Plant(Rows):
    """One run: the state as lists of floats, one entry per axis (SI units)."""

    def __init__(self, cfg: PlantConfig):
        super().__init__([cfg])
        self.cfg = cfg
        self.inertia = tuple(cfg.inertia_kgm2)

    def _col(self, j):
        return self.SS[0, :, j].tolist()

    def _set(self, j, values):
        self.SS[0, :, j] = [float(v) for v in values]

    angle = property(lambda self: self._col(K.X_ANGLE),
                     lambda self, v: self._set(K.X_ANGLE, v), doc="true angle [rad]")
    rate = property(lambda self: self._col(K.X_RATE),
                    lambda self, v: self._set(K.X_RATE, v), doc="true rate [rad/s]")
    dist_acc = property(lambda self: self._col(K.X_DACC),
                        doc="true disturbance, friction included [rad/s^2]")
    torque = property(lambda self: self._col(K.X_TORQUE), doc="delivered torque [N m]")
    applied = property(lambda self: self._col(K.X_APPLIED),
                       doc="the drive's torque setpoint over the last sample's interval, "
                           "its mean [N m] (what the sensor's sample reports beside the "
                           "angle: the command as held, limited and timed out)")
    injected_nm = property(lambda self: self._col(K.X_INJ),
                           doc="operator-injected disturbance torque [N m]")

    @property
    def measured(self):
        """``(angle, rate)`` per axis as the sensor reports them now."""
        return list(zip(self._col(K.X_MANGLE), self._col(K.X_MRATE)))

    def inject(self, torques_nm):
        """Extra disturbance torque per axis [N m] on top of the profile, until changed."""
        self.SS[0, :, K.X_INJ] = [float(x) for x in torques_nm]

    def command(self, values):
        """Torque per axis [N m] (torque mode) or relay state per axis (relay mode); None:
        no command holds, and the drive does its ``loss_action`` (brake, or coast at zero
        torque)."""
        if values is None:
            self.SS[0, :, K.X_CMD] = 0.0
            self.SS[0, :, K.X_BRAKE] = 1.0 if self.cfg.loss_action == "brake" else 0.0
            return
        self.SS[0, :, K.X_BRAKE] = 0.0
        self.SS[0, :, K.X_CMD] = [float(v) for v in values]

    @property
    def braking(self) -> bool:
        """Whether the drive brakes: no command holds and ``loss_action`` is brake."""
        return bool(self.SS[0, 0, K.X_BRAKE])
