# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The offline simulator's command line: table, JSON, comparator choice, figures."""
import json

import pytest

from adrc_attitude.tools import simulate
from support import PHASE_FILES

pytestmark = pytest.mark.tool

PHASE3 = str([p for p in PHASE_FILES if "phase3" in p.name][0])


def test_json_has_the_scores_of_every_step(capsys):
    assert simulate.main([PHASE3, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["passed"] is True and out["controller"] == "enhanced"
    assert {s["axis"] for s in out["steps"]} == {"rx", "rz"}
    for s in out["steps"]:
        for k in ("settling_time_s", "overshoot_deg", "steady_state_error_deg",
                  "relay_switches", "effort_u_s"):
            assert k in s


def test_comparator_failing_exits_1_and_table_says_fail(capsys):
    assert simulate.main([str(PHASE_FILES[0]), "--controller", "relay"]) == 1
    assert "FAIL" in capsys.readouterr().out


def test_plot_writes_a_png_per_axis(tmp_path):
    assert simulate.main([PHASE3, "--plot", str(tmp_path)]) == 0
    pngs = sorted(tmp_path.glob("*.png"))
    assert len(pngs) == 2
    assert pngs[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_unusable_timing_exits_2_naming_it(tmp_path, capsys):
    from adrc_attitude.cli import run_main
    empty = tmp_path / "empty_bag"
    empty.mkdir()
    bad_json = tmp_path / "t.json"
    bad_json.write_text('{"late_share": 2.0}')
    for timing, needle in ((str(empty), "empty_bag"), (str(bad_json), "late_share"),
                           (str(tmp_path / "nope.txt"), "nope.txt")):
        assert run_main(simulate.main, [PHASE3, "--timing", timing]) == 2
        err = capsys.readouterr().err
        assert needle in err and "Traceback" not in err, err
    assert run_main(simulate.main, [PHASE3, "--repeat", "3"]) == 2       # no timing model
    assert "--repeat" in capsys.readouterr().err
    assert run_main(simulate.main, [PHASE3, "--plant-command-timeout", "0"]) == 2
    assert "--plant-command-timeout" in capsys.readouterr().err


def test_repeat_draws_a_timing_model_and_counts_the_passes(tmp_path, capsys):
    from adrc_attitude.sim.timing import TimingModel
    TimingModel(late_share=0.05, lead_s=(0.5, 1.5)).to_json(tmp_path / "t.json")
    rc = simulate.main([PHASE3, "--timing", str(tmp_path / "t.json"), "--repeat", "3",
                        "--json"])
    out = json.loads(capsys.readouterr().out)
    assert [r["timing_seed"] for r in out["runs"]] == [0, 1, 2]
    # the count is the runs that passed, and the exit status says whether all did (5 % late
    # ticks is 2.5 times what the live runs show: a draw may fail; measured 19 of 20 pass
    # with the shipped phase 3 file, 20 of 20 with the paper's)
    assert out["passed"] == sum(bool(r["passed"]) for r in out["runs"]) >= 1
    assert rc == (0 if out["passed"] == 3 else 1)
    # a parametric model without stalls draws none over 30 ms (late ticks: 3 periods at most)
    assert out["controller_stalls"] == sum(r["controller_stalls"] for r in out["runs"]) == 0
    assert out["plant_stalls"] == sum(r["plant_stalls"] for r in out["runs"]) == 0
    assert all(r["reasons"] == [] for r in out["runs"] if r["passed"])


def test_relay_actuator_sets_the_plant_and_the_controller_together(capsys):
    """``--actuator relay``: the plant's on/off actuator and the controller's relay
    output. The command is then a relay level: u in {-u_max, 0, u_max}."""
    from adrc_attitude.sim.phase import load_phase
    from adrc_attitude.sim.simulation import run_phase, with_actuator
    phase = with_actuator(load_phase(PHASE3), "relay")
    assert phase.plant.actuator_mode == "relay" and phase.controller.core.output_mode == "relay"
    logs = run_phase(phase)
    u = logs["rx"].col("u")
    assert set(abs(float(x)) for x in u) <= {0.0, phase.controller.core.u_max}
    assert simulate.main([PHASE3, "--actuator", "relay", "--json"]) in (0, 1)
    out = json.loads(capsys.readouterr().out, parse_constant=lambda c: pytest.fail(c))
    assert sum(s["relay_switches"] for s in out["steps"]) > 0
    # the switching once settled, per segment, against the floor (docs/CHATTER.md)
    assert {r["axis"] for r in out["switching"]} == {"rx", "rz"}
    assert all(r["floor_per_s"] > 0 and r["pulses"] > 0 for r in out["switching"])
