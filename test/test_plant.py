# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Plant core against analytic truth: double integrator, friction, sensor, actuator,
coupled rigid body (torque-free Euler: kinetic energy and |H| conserved), determinism."""
import math

import numpy as np
import pytest

from sim_plant import Plant, PlantConfig

pytestmark = pytest.mark.unit

DEG = math.pi / 180


def plant(**kw):
    base = dict(axes=["rx"], inertia_kgm2=[50.0], torque_limit_nm=[100.0],
                relay_torque_nm=[10.0], disturbance_axes=["rx"])
    base.update(kw)
    return Plant(PlantConfig.from_mapping(base))


def test_constant_torque_gives_the_double_integrator_parabola():
    p = plant()
    p.command([5.0])
    p.advance(2.0)
    a = 5.0 / 50.0                                  # rad/s^2
    assert p.angle[0] == pytest.approx(0.5 * a * 2.0 ** 2, rel=1e-9)
    assert p.rate[0] == pytest.approx(a * 2.0, rel=1e-9)


def test_torque_saturation():
    p = plant(torque_limit_nm=[2.0])
    p.command([50.0])
    p.advance(1.0)
    assert p.rate[0] == pytest.approx(2.0 / 50.0, rel=1e-9)


def test_first_order_lag_reaches_63_percent_at_tau():
    p = plant(actuator_lag_s=0.1)
    p.command([10.0])
    p.advance(0.1)
    assert p.torque[0] == pytest.approx(10.0 * (1 - math.exp(-1)), rel=2e-3)


def test_coulomb_friction_holds_a_small_torque_and_opposes_motion():
    p = plant(coulomb_deg_s2=0.05)
    p.command([0.04 * DEG * 50.0])                   # below friction: stiction holds
    p.advance(1.0)
    assert p.angle[0] == 0.0 and p.rate[0] == 0.0
    p.command([0.15 * DEG * 50.0])                   # above: accelerates at 0.10 deg/s^2
    p.advance(1.0)
    assert p.rate[0] == pytest.approx(0.10 * DEG, rel=1e-3)


def test_bias_and_impulse_events():
    p = plant(bias_deg_s2=0.2, event_times_s=[0.5], event_durations_s=[0.2],
              event_magnitudes_deg_s2=[5.0])
    p.advance(1.0)
    # integral of the acceleration: 0.2*1 + 5*0.2 deg/s (one substep of rounding)
    assert p.rate[0] / DEG == pytest.approx(0.2 + 1.0, abs=5.0 / 5000)


def test_sensor_quantisation_noise_and_delay():
    p = plant(sensor_quantisation_deg=0.001)
    p.command([1.0])
    p.advance(0.3)
    m = p.measured[0][0] / DEG
    assert round(m / 0.001) * 0.001 == pytest.approx(m, abs=1e-12)
    p = plant(sensor_noise_deg=0.01, seed=3)
    samples = []
    for _ in range(3000):
        p.advance(1e-3)
        samples.append(p.measured[0][0] / DEG)
    assert np.std(samples) == pytest.approx(0.01, rel=0.08)     # 3000 samples: ~1.3% sd
    p = plant(sensor_delay_s=0.01)
    p.command([5.0])
    p.advance(0.5)
    expected = 0.5 * 0.1 * (0.5 - 0.01) ** 2                    # the angle 10 ms ago
    assert p.measured[0][0] == pytest.approx(expected, rel=1e-3)


def test_relay_actuator_min_on_time():
    p = plant(actuator_mode="relay", min_on_time_s=0.05)
    p.command([1])
    p.advance(0.01)
    p.command([0])
    p.advance(0.03)
    assert p.torque[0] == 10.0                      # still held on (40 ms < 50 ms)
    p.advance(0.02)
    assert p.torque[0] == 0.0


def test_each_sample_reports_the_drives_mean_setpoint_over_its_interval():
    """``applied``: the torque the drive was set to over the sample's interval, its mean
    (what goes out in JointState.effort): a command taken mid-interval weighs by the
    substeps it ran, the drive's limit applies, the gain error and the lag do not (the drive
    cannot see them), and in relay mode it is the relay torque the relay held."""
    p = plant(plant_rate_hz=2000.0, sensor_rate_hz=500.0, torque_limit_nm=[8.0],
              torque_gain=0.8, actuator_lag_s=0.05)
    every = 4                                       # substeps a sample: 2000 / 500
    p.command([2.0])
    p.run(every)
    assert p.applied[0] == pytest.approx(2.0, rel=1e-12)
    p.command([6.0])                                # one substep of 6, then three of 3
    p.run(1)
    assert p.applied[0] == pytest.approx(2.0, rel=1e-12)   # no new sample yet
    p.command([3.0])
    p.run(every - 1)
    assert p.applied[0] == pytest.approx((6.0 + 3 * 3.0) / every, rel=1e-12)
    assert p.torque[0] != pytest.approx(3.0, rel=1e-3)     # the lag and the gain: not seen
    p.command([50.0])                               # beyond the drive's limit
    p.run(every)
    assert p.applied[0] == pytest.approx(8.0, rel=1e-12)
    r = plant(actuator_mode="relay", min_on_time_s=0.05, plant_rate_hz=2000.0,
              sensor_rate_hz=500.0)
    r.command([1])
    r.run(every)
    r.command([0])                                  # held on by the minimum on-time
    r.run(every)
    assert r.applied[0] == pytest.approx(10.0, rel=1e-12)


def test_same_seed_same_run_other_seed_other_run():
    def run(seed):
        p = plant(noise_rms_deg_s2=0.05, sensor_noise_deg=0.001, seed=seed)
        out = []
        for _ in range(200):
            p.advance(1e-3)
            out.append(p.measured[0][0])
        return out
    assert run(4) == run(4)
    assert run(4) != run(5)


def test_coupled_torque_free_motion_conserves_energy_and_momentum():
    cfg = PlantConfig.from_mapping(dict(axes=["rx", "ry", "rz"], dynamics="coupled",
                                        inertia_kgm2=[50.0, 200.0, 80.0],
                                        torque_limit_nm=[1.0] * 3, relay_torque_nm=[1.0] * 3,
                                        disturbance_axes=[], plant_rate_hz=20000.0))
    p = Plant(cfg)
    p.rate = [0.3, 0.05, 0.2]
    I = np.array(cfg.inertia_kgm2)  # noqa: E741 (Euler's equation's I)

    def inv():
        w = np.array(p.rate)
        return 0.5 * np.sum(I * w * w), np.linalg.norm(I * w)
    e0, h0 = inv()
    p.advance(5.0)
    e1, h1 = inv()
    assert e1 == pytest.approx(e0, rel=1e-4)
    assert h1 == pytest.approx(h0, rel=1e-4)
    assert p.rate[1] != 0.05                          # the coupling did move the rates


def test_the_axis_by_axis_path_is_the_all_axes_substep_bit_for_bit():
    """Decoupled rows advance axis by axis (``kernel.axis_run``, the state of one axis
    while it is in the registers); the all-axes ``kernel.substep`` (what the coupled body
    needs) with the gyroscopic term off must give the same numbers exactly: same blocks,
    same order. Every feature on: noise, sine, an event, friction, delay, quantisation,
    rate noise, relay and torque actuators."""
    import numpy as np
    from dataclasses import replace
    from sim_plant import kernel as K
    from sim_plant.batch import BatchPlant
    base = PlantConfig(axes=("rx", "ry"), disturbance_axes=("rx", "ry"), seed=4,
                       noise_rms_deg_s2=0.2, sine_amp_deg_s2=0.3,
                       coulomb_deg_s2=0.1, sensor_delay_s=0.003, sensor_noise_deg=0.002,
                       sensor_quantisation_deg=0.001, rate_noise_deg_s=0.01,
                       event_times_s=(0.05,), event_durations_s=(0.05,),
                       event_magnitudes_deg_s2=(2.0,))
    for cfg in (base, replace(base, actuator_mode="relay")):
        a, b = BatchPlant([cfg]), BatchPlant([cfg])
        for p in (a, b):
            p.command(np.array([[0.3, -0.7]]) if cfg.actuator_mode == "torque"
                      else np.array([[1.0, -1.0]]))
        a.run(400)                                  # axis by axis
        slots = b.HIST.shape[1]
        scratch = np.empty((3, b.n))
        for k in range(400):                        # every axis at once, substep by substep
            K.substep(b.PP[0], b.SS[0], b.EV[0], b.BASES[0], b.HIST[0], k, b.h, False,
                      b.relay_mode, b.body, slots, scratch)
            if (k + 1) % b.sensor_every == 0:
                K.sample(b.PP[0], b.SS[0], b.BASES[0], b.HIST[0], k + 1, slots,
                         (k + 1) // b.sensor_every)
                b.SS[0, :, K.X_APPLIED] = b.SS[0, :, K.X_SETSUM] / (b.sensor_every * b.h)
                b.SS[0, :, K.X_SETSUM] = 0.0
        # the path driven by hand here keeps no counters; the axis-by-axis path counts the
        # delay line's slot, the sensor's phase and the samples (k mod slots, k mod every,
        # k // every after k = 400 substeps)
        counters = [K.X_SLOT, K.X_PHASE, K.X_SAMPLE]
        cols = [c for c in range(K.NX) if c not in counters]
        assert np.array_equal(a.SS[..., cols], b.SS[..., cols])
        assert np.array_equal(a.HIST, b.HIST)
        assert (a.SS[0, :, counters] == np.array(
            [[400 % slots], [400 % b.sensor_every], [400 // b.sensor_every]])).all()


@pytest.mark.parametrize("mode, dynamics", [("torque", "decoupled"), ("relay", "decoupled"),
                                            ("torque", "coupled")])
def test_with_no_command_the_drive_brakes_the_axis_to_rest_at_its_limit(mode, dynamics):
    """An axis spinning at 5 deg/s when the commands stop (``command(None)``), against a
    bias of 0.5 deg/s^2 pushing it on: the braking drive decelerates it at its limit,
    ``4.363 / 50`` rad/s^2 = 5.0 deg/s^2, less the bias, so it must be at rest (below 0.01
    deg/s: the rate loop's residual against the bias is ``0.5 * BRAKE_TAU_S`` = 0.005)
    within ``5 / 4.5`` s plus five of the rate loop's 10 ms time constants; and it stays
    there (the bias is well inside the limit). In relay mode too: the brake is the
    drive's, not the on/off valve's. What the drive reports is the brake's torque."""
    axes = ["rx", "ry", "rz"] if dynamics == "coupled" else ["rx"]
    n = len(axes)
    p = plant(axes=axes, dynamics=dynamics, inertia_kgm2=[50.0] * n,
              torque_limit_nm=[4.363] * n, relay_torque_nm=[4.363] * n, actuator_mode=mode,
              disturbance_axes=axes, bias_deg_s2=0.5, loss_action="brake")
    p.rate = [5.0 * DEG] * n
    p.command(None)
    assert p.braking
    a_max = 4.363 / 50.0 / DEG                       # deg/s^2
    t_stop = 5.0 / (a_max - 0.5) + 5 * 0.01
    p.advance(t_stop)
    assert all(abs(w) / DEG < 0.01 for w in p.rate), p.rate
    half = p.rate
    p.advance(2.0)
    assert all(abs(w) / DEG < 0.01 for w in p.rate), (half, p.rate)
    assert all(a < 0 for a in p.applied)            # holding against the bias
    p.command([0.0] * n)                            # a command again: the brake lets go
    assert not p.braking
    p.advance(0.5)
    assert all(w / DEG > 0.2 for w in p.rate)       # the bias accelerates it again


def test_the_controller_models_the_drive_s_brake_with_the_plant_s_time_constant():
    """core/loop.py cannot import the plant; the two constants must agree."""
    from adrc_attitude.core.loop import DRIVE_BRAKE_TAU_S
    from sim_plant.kernel import BRAKE_TAU_S
    assert DRIVE_BRAKE_TAU_S == BRAKE_TAU_S


def test_with_no_command_a_coasting_drive_gives_zero_torque():
    p = plant(torque_limit_nm=[4.363], loss_action="coast")
    p.rate = [5.0 * DEG]
    p.command(None)
    assert not p.braking
    p.advance(1.0)
    assert p.rate[0] / DEG == pytest.approx(5.0, rel=1e-12)
    assert p.angle[0] / DEG == pytest.approx(5.0, rel=1e-9)


def test_a_bad_loss_action_is_refused_by_name():
    from adrc_attitude.base.typed import ParameterError
    with pytest.raises(ParameterError, match="loss_action"):
        plant(loss_action="stop")
