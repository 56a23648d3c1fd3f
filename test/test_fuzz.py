# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Fuzz targets (hypothesis). In the suite they run with a bounded budget; for longer:
``HYPOTHESIS_PROFILE=long scripts/test.sh -k fuzz`` (``scripts/fuzz.sh``).

- controller cores: no NaN or inf ever leaves them, the command stays within u_max, and
  ``reset(y)`` leaves exactly the state of a fresh controller reset on y;
- plant core: finite state and measurements for any finite command sequence;
- message callbacks of the controller and plant nodes: any JointState, command or
  disturbance message is taken or refused whole and counted; nothing non-finite gets in;
- phase-file loader: any mutation of a valid file either loads or is refused with a
  PhaseFileError naming the problem; no other exception escapes.
"""
import math
import os

import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

from adrc_attitude.core import CONTROLLER_TYPES, ControllerConfig, make_axis_controller
from adrc_attitude.sim.phase import PhaseFileError, load_phase
from support import PHASE_FILES
from sim_plant import Plant, PlantConfig

pytestmark = pytest.mark.node

settings.register_profile("suite", max_examples=40, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
settings.register_profile("long", max_examples=3000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow,
                                                 HealthCheck.function_scoped_fixture])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "suite"))

angles = st.floats(min_value=-360.0, max_value=360.0, allow_nan=False)
CFG = ControllerConfig()


@given(kind=st.sampled_from(CONTROLLER_TYPES),
       seq=st.lists(st.tuples(angles, angles), min_size=1, max_size=300),
       y_reset=angles)
def test_controller_outputs_stay_finite_and_bounded_and_reset_is_clean(kind, seq, y_reset):
    cfg = CFG.from_mapping({"controller_type": kind}, base=CFG)
    c = make_axis_controller(cfg)
    for sp, y in seq:
        u = c.step(sp, y)
        assert math.isfinite(u) and abs(u) <= cfg.u_max
        assert all(math.isfinite(x) for x in c.state())
    c.reset(y_reset)
    fresh = make_axis_controller(cfg)
    fresh.reset(y_reset)
    assert c.state() == fresh.state()
    assert c.step(y_reset, y_reset) == fresh.step(y_reset, y_reset)


@given(torques=st.lists(st.lists(st.floats(min_value=-1e3, max_value=1e3, allow_nan=False),
                                 min_size=2, max_size=2), min_size=1, max_size=50),
       seed=st.integers(min_value=0, max_value=2 ** 31 - 1),
       coupled=st.booleans())
def test_plant_stays_finite_for_any_finite_commands(torques, seed, coupled):
    base = load_phase(PHASE_FILES[0]).plant
    if coupled:
        cfg = PlantConfig.from_mapping(dict(
            axes=["rx", "ry", "rz"], dynamics="coupled", inertia_kgm2=[50.0, 200.0, 80.0],
            torque_limit_nm=[5.0] * 3, relay_torque_nm=[5.0] * 3, seed=seed,
            disturbance_axes=["rx", "rz"], bias_deg_s2=0.2, noise_rms_deg_s2=0.05,
            coulomb_deg_s2=0.05, sensor_noise_deg=0.0005), base=None)
    else:
        cfg = base.from_mapping({"seed": seed}, base=base)
    p = Plant(cfg)
    for tq in torques:
        p.command((tq + [0.0])[:p.n])
        p.advance(0.01)
        assert all(math.isfinite(x) for x in p.angle + p.rate)
        assert all(math.isfinite(m[0]) and math.isfinite(m[1]) for m in p.measured)


junk = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 12, 10 ** 12),
                 st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
                 st.lists(st.floats(allow_nan=True), max_size=4),
                 st.dictionaries(st.text(max_size=4), st.integers(), max_size=2))


@given(data=st.data())
def test_any_mutated_phase_file_loads_or_is_refused_with_a_named_problem(tmp_path_factory,
                                                                         data):
    path = data.draw(st.sampled_from(PHASE_FILES))
    doc = yaml.safe_load(path.read_text())
    section = data.draw(st.sampled_from(sorted(doc)))
    params = doc[section]["ros__parameters"]
    key = data.draw(st.sampled_from(sorted(params) + ["not_a_parameter"]))
    params[key] = data.draw(junk)
    out = tmp_path_factory.mktemp("fuzz") / "p.yaml"
    out.write_text(yaml.safe_dump(doc))
    try:
        load_phase(out)
    except PhaseFileError as exc:
        msg = str(exc)
        assert str(out) in msg and (key in msg or section in msg), msg


@given(text=st.text(max_size=200))
def test_any_text_as_a_phase_file_is_refused_cleanly(tmp_path_factory, text):
    out = tmp_path_factory.mktemp("fuzz") / "t.yaml"
    out.write_text(text)
    try:
        load_phase(out)
    except PhaseFileError as exc:
        assert str(out) in str(exc)


# --- message callbacks -------------------------------------------------------------------
# The nodes' callbacks, driven with arbitrary messages (rclpy message objects built from
# fuzzed fields; only the field types the IDL enforces are respected). One node per test,
# reused across examples: each example checks what that one message did.
axis_names = st.one_of(st.sampled_from(["rx", "ry", "rz"]), st.text(max_size=4))
any_float = st.floats(allow_nan=True, allow_infinity=True)


@pytest.fixture(scope="module")
def fuzz_nodes():
    import rclpy
    from rclpy.context import Context
    from adrc_attitude.nodes.controller import ControllerNode
    from support import next_domain_id, params_args
    from sim_plant.plant_node import PlantNode
    path = PHASE_FILES[-1]
    ctx = Context()
    rclpy.init(args=params_args(path), context=ctx, domain_id=next_domain_id())
    ctrl, plant = ControllerNode(context=ctx), PlantNode(context=ctx)
    ctrl._publish = lambda t, r: ctrl.published.append(list(t))
    ctrl.published = []
    yield ctrl, plant
    ctrl.destroy_node()
    plant.destroy_node()
    rclpy.try_shutdown(context=ctx)


@given(names=st.lists(axis_names, max_size=4), pos=st.lists(any_float, max_size=4),
       sec=st.integers(0, 2 ** 31 - 1), nanosec=st.integers(0, 999_999_999),
       as_setpoint=st.booleans())
def test_controller_callbacks_take_any_joint_state(fuzz_nodes, names, pos, sec, nanosec,
                                                   as_setpoint):
    from sensor_msgs.msg import JointState
    ctrl, _ = fuzz_nodes
    m = JointState(name=names, position=pos)
    m.header.stamp.sec, m.header.stamp.nanosec = sec, nanosec
    before = sum(ctrl.counts.values()) + ctrl.duplicates
    measured, setpoint = dict(ctrl.measured), dict(ctrl.setpoint)
    (ctrl.on_setpoint if as_setpoint else ctrl.on_feedback)(m)      # never raises
    after = sum(ctrl.counts.values()) + ctrl.duplicates
    changed = ctrl.measured != measured or ctrl.setpoint != setpoint
    good = (len(names) == len(pos) and len(set(names)) == len(names)
            and all(n in ("rx", "ry", "rz") for n in names) and all(map(math.isfinite, pos)))
    if not good:                               # refused whole, and counted once
        assert not changed and after == before + 1
    assert all(math.isfinite(v) for v in list(ctrl.measured.values()) +
               list(ctrl.setpoint.values()))
    lo, hi = ctrl.section.setpoint_min_deg, ctrl.section.setpoint_max_deg
    assert all(lo <= v <= hi for v in ctrl.setpoint.values())
    ctrl.on_tick()
    assert all(math.isfinite(x) for x in ctrl.published[-1])


@given(data=st.lists(any_float, max_size=5), vec=st.tuples(any_float, any_float, any_float))
def test_plant_callbacks_take_any_command_and_disturbance(fuzz_nodes, data, vec):
    from geometry_msgs.msg import Vector3Stamped
    from std_msgs.msg import Float64MultiArray
    _, plant = fuzz_nodes
    rejected = plant.rejected
    plant.on_command(Float64MultiArray(data=data))
    d = Vector3Stamped()
    d.vector.x, d.vector.y, d.vector.z = vec
    plant.on_disturbance(d)
    good_cmd = len(data) == len(plant.cmd_idx) and all(map(math.isfinite, data))
    good_vec = all(math.isfinite(x) and abs(x) <= 1e4 for x in vec)   # MAX_INJECT_NM
    assert plant.rejected == rejected + (not good_cmd) + (not good_vec)
    plant.plant.advance(0.002)
    assert all(math.isfinite(x) for x in plant.plant.angle + plant.plant.rate)
