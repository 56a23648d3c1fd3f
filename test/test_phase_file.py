# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Malformed phase files are refused with a message naming the file, section and parameter;
the command line prints that one line and exits 2 (no traceback); what README.md and
docs/SCENARIOS.md state of the shipped gains is what the files hold."""
import dataclasses
import math
import re
import subprocess
import sys

import pytest
import yaml

from adrc_attitude.sim.phase import PhaseFileError, load_phase
from support import PHASE_FILES, ROOT

pytestmark = pytest.mark.tool


@pytest.mark.parametrize("path", PHASE_FILES, ids=lambda p: p.stem)
def test_every_shipped_file_loads(path):
    ph = load_phase(path)
    assert ph.controller.axes and ph.schedule.duration_s > 0


@pytest.mark.parametrize("path", PHASE_FILES, ids=lambda p: p.stem)
def test_every_shipped_file_carries_the_gains_tune_wrote(path):
    """The shipped files say their enhanced gains are the ones `tune` found: each searched
    parameter equals config/tuned/enhanced/<file>'s, and so does the observer input the
    studies were run with (scripts/tune_all.sh)."""
    from adrc_attitude.sim.tuning import space
    ship = load_phase(path)
    tuned = load_phase(path, ROOT / "config" / "tuned" / "enhanced" / path.name)
    names = list(space(ship, "enhanced")) + ["observer_input", "controller_type"]
    assert len(names) > 2                                # the study searched something
    for name in names:
        assert getattr(ship.controller.core, name) == getattr(tuned.controller.core, name), name


GAINS_FILES = sorted(p for d in ("tuned/*", "paper", "onoff")
                     for p in (ROOT / "config").glob(f"{d}/phase*.yaml"))


def test_each_scenario_is_written_once():
    """The plant, sequencer and scoring sections live in config/PHASE.yaml alone; every
    gains file (tuned, the paper's, the on/off actuator's) holds a controller section only
    and loads over the phase file of its name."""
    assert len(GAINS_FILES) >= 24
    for g in GAINS_FILES:
        assert set(yaml.safe_load(g.read_text())) == {"controller"}, g
        assert load_phase(ROOT / "config" / g.name, g).controller.axes, g


def test_gains_are_laid_over_the_phase_parameter_by_parameter(tmp_path):
    """ROS 2's rule for two --params-file: the later file's value wins, parameters it does
    not name keep the first file's; a gains file's output_mode picks the plant's actuator."""
    base = load_phase(PHASE_FILES[0])
    g = tmp_path / "g.yaml"
    g.write_text("controller:\n  ros__parameters:\n    h0: 0.25\n    output_mode: relay\n")
    ph = load_phase(PHASE_FILES[0], g)
    assert ph.controller.core.h0 == 0.25 != base.controller.core.h0
    assert ph.controller.core.r_deg_s2 == base.controller.core.r_deg_s2
    assert ph.plant.actuator_mode == "relay" != base.plant.actuator_mode
    assert ph.schedule == base.schedule and ph.scoring == base.scoring


def test_a_scenario_change_is_one_edit_that_every_gains_file_runs(tmp_path):
    """The phase-2 impulse's size changed in config/phase2_separation_hold.yaml alone: the
    phase loaded with each shipped gains file carries the new impulse."""
    import shutil
    cfg = tmp_path / "config"
    shutil.copytree(ROOT / "config", cfg)
    f = cfg / "phase2_separation_hold.yaml"
    doc = yaml.safe_load(f.read_text())
    plant = doc["plant"]["ros__parameters"]
    key = "event_magnitudes_deg_s2"                  # the separation impulse's size
    plant[key] = [2.0 * x for x in plant[key]]
    f.write_text(yaml.safe_dump(doc))
    for g in sorted(cfg.glob("*/phase2_separation_hold.yaml")) + sorted(
            cfg.glob("tuned/*/phase2_separation_hold.yaml")):
        was = load_phase(ROOT / "config" / f.name, ROOT / g.relative_to(tmp_path))
        now = load_phase(f, g)
        assert list(getattr(now.plant, key)) == [2.0 * x for x in getattr(was.plant, key)], g
        assert now.controller == was.controller, g


@pytest.mark.parametrize("text, needle", [
    ("controller:\n  ros__parameters:\n    h0: 0.2\nplant:\n  ros__parameters: {}\n",
     "a 'controller' section only, not ['plant']"),
    ("plant:\n  ros__parameters: {}\n", "not ['plant']"),
    ("controller:\n  ros__parameters:\n    h0: 2.0\n", "h0"),
])
def test_a_bad_gains_file_is_refused_naming_it(tmp_path, text, needle):
    g = tmp_path / "gains.yaml"
    g.write_text(text)
    with pytest.raises(PhaseFileError) as exc:
        load_phase(PHASE_FILES[0], g)
    assert needle in str(exc.value) and str(g) in str(exc.value)


def test_a_gains_file_given_as_the_phase_says_what_it_is():
    with pytest.raises(PhaseFileError, match="gains file"):
        load_phase(GAINS_FILES[0])


def mutate(tmp_path, fn):
    doc = yaml.safe_load(PHASE_FILES[0].read_text())
    fn(doc)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


CASES = [
    (lambda d: d.pop("plant"), "no 'plant' section"),
    (lambda d: d["controller"].pop("ros__parameters"), "ros__parameters"),
    (lambda d: d["controller"]["ros__parameters"].update(beta02=300.0), "beta02"),
    (lambda d: d["controller"]["ros__parameters"].update(h0="0.1"), "h0"),
    (lambda d: d["controller"]["ros__parameters"].update(gain=1.0), "gain"),
    (lambda d: d["controller"]["ros__parameters"].update(inertia_kgm2=[1.0]), "inertia_kgm2"),
    (lambda d: d["controller"]["ros__parameters"].update(axes=["rx", "ry"]), "'ry'"),
    (lambda d: d["plant"]["ros__parameters"].update(seed="x"), "seed"),
    (lambda d: d["sequencer"]["ros__parameters"].update(times_s=[8.0, 1.0]), "times_s"),
    (lambda d: d["sequencer"]["ros__parameters"]["targets_deg"].update(rx=[1.0]),
     "targets_deg.rx"),
    (lambda d: d["scoring"]["ros__parameters"].update(tolerance_deg=-1.0), "tolerance_deg"),
    # found by the long fuzz run: a bool slipped through as the number 1.0
    (lambda d: d["scoring"]["ros__parameters"].update(hold_window_s=True), "hold_window_s"),
]


@pytest.mark.parametrize("fn,needle", CASES)
def test_malformed_file_is_refused_with_the_problem_named(tmp_path, fn, needle):
    p = mutate(tmp_path, fn)
    with pytest.raises(PhaseFileError, match=needle) as exc:
        load_phase(p)
    assert str(p) in str(exc.value)


def test_not_yaml_and_missing_file(tmp_path):
    p = tmp_path / "x.yaml"
    p.write_text("controller: [unclosed\n")
    with pytest.raises(PhaseFileError, match="not valid YAML"):
        load_phase(p)
    with pytest.raises(PhaseFileError, match="cannot read"):
        load_phase(tmp_path / "missing.yaml")
    p.write_text("- just\n- a list\n")
    with pytest.raises(PhaseFileError, match="mapping"):
        load_phase(p)


def test_command_line_prints_one_line_and_exits_2(tmp_path):
    p = mutate(tmp_path, lambda d: d["controller"]["ros__parameters"].update(r_deg_s2=9.0))
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.simulate", str(p)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "r_deg_s2" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.simulate", str(PHASE_FILES[0]),
                        "--set", "delta_deg"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 2 and "NAME=VALUE" in r.stderr


@pytest.mark.parametrize("bad", [-0.01, 1.5, "x", True, float("nan")])
def test_a_bad_command_plan_is_refused_by_name(bad):
    from adrc_attitude.core.errors import ParameterError
    from adrc_attitude.sim.phase import controller_section
    with pytest.raises(ParameterError, match="command_plan_s"):
        controller_section({"command_plan_s": bad})


def test_the_plan_covers_its_seconds_in_control_periods():
    """``command_plan_s`` over the period (0.05 s at 500 Hz: 25); none at 0, and none for
    a controller driving an on/off actuator (it publishes relay states, not torques)."""
    from adrc_attitude.sim.phase import controller_section
    assert controller_section({"rate_hz": 500.0}).plan_steps == 25
    assert controller_section({"rate_hz": 500.0, "command_plan_s": 0.0}).plan_steps == 0
    assert controller_section({"rate_hz": 500.0, "output_mode": "relay"}).plan_steps == 0


# `name: value` in backticks: how README.md and docs/SCENARIOS.md state a shipped gain
STATED = re.compile(r"`([a-z][a-z0-9_]*): ([^`]+)`")


def _shipped(path, name):
    """The controller's value of ``name`` in a shipped file: the file's, else the default
    the node declares (None: not a controller parameter)."""
    from adrc_attitude.core.config import ControllerConfig
    from adrc_attitude.sim.phase import CONTROLLER_NODE_PARAMS
    params = yaml.safe_load(path.read_text())["controller"]["ros__parameters"]
    if name in params:
        return params[name]
    if name in CONTROLLER_NODE_PARAMS:
        return CONTROLLER_NODE_PARAMS[name]
    fields = {f.name: f for f in dataclasses.fields(ControllerConfig)}
    return fields[name].default if name in fields else None


@pytest.mark.parametrize("doc", ["README.md", "docs/SCENARIOS.md"])
def test_every_stated_gain_is_the_shipped_files(doc):
    """Each `name: value` the document states of a controller parameter holds in every
    shipped phase file (the file's line, or the node's default where the file has none)."""
    stated = [(n, v) for n, v in STATED.findall((ROOT / doc).read_text())
              if _shipped(PHASE_FILES[0], n) is not None]
    wrong = []
    for name, text in stated:
        value = yaml.safe_load(text)
        for path in PHASE_FILES:
            have = _shipped(path, name)
            same = (math.isclose(float(have), float(value), rel_tol=1e-9)
                    if isinstance(value, (int, float)) and not isinstance(value, bool)
                    else have == value)
            if not same:
                wrong.append(f"{doc}: `{name}: {text}`, {path.name} has {have!r}")
    assert not wrong, "\n".join(wrong)
    if doc == "README.md":
        assert len(stated) >= 4, stated     # the statements are found at all
