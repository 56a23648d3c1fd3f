# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The plant: dynamics, disturbance, sensor and actuator of every axis, advanced on a fixed
substep that is independent of the controller's rate.

Decoupled (paper section 2, orbital-rate terms neglected): ``I theta_dd = T_c + T_d`` per
axis. Coupled: Euler's equation ``I w_dot + w x (I w) = T`` with principal inertia,
angles as the integrals of the body rates (small angles), to test the paper's decoupling.
Coulomb friction opposes the rate, and holds the axis at rest while the other torques are
below it (stiction). Deterministic for a given seed.
"""

from .actuator import Actuator
from .config import AXES, PlantConfig
from .disturbance import DEG, DisturbanceProfile
from .sensor import Sensor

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


def stream_keys(seed: int, i: int):
    """Noise stream keys of axis ``i``: disturbance, sensor angle, sensor rate."""
    b = seed * 1000 + 17 * i
    return b + 1, b + 2, b + 3


class Plant:
    def __init__(self, cfg: PlantConfig):
        self.cfg = cfg
        self.axes = tuple(cfg.axes)
        self.n = len(self.axes)
        h = cfg.substep_s
        self.h = h
        self.inertia = tuple(cfg.inertia_kgm2)
        self.coulomb = tuple((cfg.coulomb_deg_s2 * DEG if a in cfg.disturbance_axes else 0.0)
                             for a in self.axes)
        delay_steps = int(round(cfg.sensor_delay_s / h))
        self.sensor_every = max(1, int(round(cfg.plant_rate_hz / cfg.sensor_rate_hz)))
        self.dist = [DisturbanceProfile(cfg, h, stream_keys(cfg.seed, i)[0],
                                        a in cfg.disturbance_axes)
                     for i, a in enumerate(self.axes)]
        self.sensors = [Sensor(cfg.sensor_noise_deg * DEG, cfg.sensor_quantisation_deg * DEG,
                               cfg.rate_noise_deg_s * DEG, delay_steps,
                               *stream_keys(cfg.seed, i)[1:])
                        for i in range(self.n)]
        self.act = [Actuator(cfg.actuator_mode, cfg.torque_limit_nm[i], cfg.actuator_lag_s,
                             cfg.relay_torque_nm[i], cfg.min_on_time_s, h, cfg.torque_gain)
                    for i in range(self.n)]
        if cfg.dynamics == "coupled":
            self.body = [self.axes.index(a) for a in AXES]   # index of body x, y, z
        self.reset()

    def reset(self):
        self.t = 0.0
        self.k = 0
        self.angle = [d * DEG for d in self.cfg.initial_deg]
        self.rate = [0.0] * self.n
        self.dist_acc = [0.0] * self.n      # true disturbance, incl. friction [rad/s^2]
        self.torque = [0.0] * self.n        # delivered torque [N m]
        self.injected_nm = [0.0] * self.n   # operator-injected disturbance torque [N m]
        for a in self.act:
            a.reset()
        for i, s in enumerate(self.sensors):
            s.reset(self.angle[i], 0.0)
        self._sample()

    def inject(self, torques_nm):
        """Extra disturbance torque per axis [N m] on top of the profile, until changed."""
        self.injected_nm = [float(x) for x in torques_nm]

    def command(self, values):
        """Torque per axis [N m] (torque mode) or relay state per axis (relay mode)."""
        for a, v in zip(self.act, values):
            a.command = float(v)

    def _sample(self):
        self.measured = [s.read() for s in self.sensors]

    def advance(self, duration_s: float) -> None:
        """Integrate whole substeps until ``duration_s`` more has elapsed."""
        steps = int(round(duration_s / self.h))
        for _ in range(steps):
            self.substep()

    def substep(self):
        """Integrate one substep of ``1/plant_rate_hz``."""
        h, t, n = self.h, self.t, self.n
        ext = [d.step(t) + j / i for d, j, i in zip(self.dist, self.injected_nm, self.inertia)]
        tq = [a.step() for a in self.act]
        acc = [0.0] * n
        extra = [0.0] * n                       # gyroscopic acceleration (coupled only)
        if self.cfg.dynamics == "coupled":
            ix, iy, iz = self.body
            I, w = self.inertia, self.rate
            gyro = [(I[iy] - I[iz]) * w[iy] * w[iz],     # -(w x Iw)_x
                    (I[iz] - I[ix]) * w[iz] * w[ix],
                    (I[ix] - I[iy]) * w[ix] * w[iy]]
            for j, i in enumerate((ix, iy, iz)):
                extra[i] = gyro[j] / I[i]
                acc[i] = tq[i] / I[i] + extra[i] + ext[i]
        else:
            for i in range(n):
                acc[i] = tq[i] / self.inertia[i] + ext[i]
        for i in range(n):
            c = self.coulomb[i]
            w0 = self.rate[i]
            a = acc[i]
            if c:
                if w0 == 0.0 and abs(a) <= c:
                    fr = -a                      # stiction holds the axis
                else:
                    fr = -c if (w0 > 0.0 or (w0 == 0.0 and a > 0.0)) else c
                a_tot = a + fr
                w1 = w0 + a_tot * h
                if w0 != 0.0 and (w1 > 0.0) != (w0 > 0.0):
                    # the rate crosses zero inside the substep: friction stops it there
                    tstop = -w0 / a_tot
                    self.angle[i] += w0 * tstop + 0.5 * a_tot * tstop * tstop
                    self.rate[i] = 0.0
                    self.dist_acc[i] = ext[i] + extra[i] + fr
                    continue
            else:
                fr = 0.0
                a_tot = a
                w1 = w0 + a_tot * h
            self.angle[i] += w0 * h + 0.5 * a_tot * h * h
            self.rate[i] = w1
            self.dist_acc[i] = ext[i] + extra[i] + fr
        self.torque = tq
        self.t = t + h
        self.k += 1
        for i, s in enumerate(self.sensors):
            s.push(self.angle[i], self.rate[i])
        if self.k % self.sensor_every == 0:
            self._sample()
