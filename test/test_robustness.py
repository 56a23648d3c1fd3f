# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The robustness campaign command on a small design: it writes its report, figures and
run list, and any run of the list replays alone in the scalar simulator to the same scores
(the reference: run_phase, the scalar simulator, an independent code path)."""
import gzip
import json
import math

import pytest

from adrc_attitude.tools import robustness
from adrc_attitude.cli import run_main
from support import PHASE_FILES

pytestmark = pytest.mark.unit

PHASE3 = [p for p in PHASE_FILES if "phase3" in p.name][0]


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    d = tmp_path_factory.mktemp("rob")
    out = d / "R.md"
    rc = robustness.main(["--phase", str(PHASE3), "--controller", "enhanced", "--controller",
                          "relay", "--seeds", "1", "--joint", "2", "--out", str(out),
                          "--dir", str(d / "fig")])
    assert rc == 0
    runs = json.loads(gzip.decompress((d / "fig" / "runs.json.gz").read_bytes()))
    return d, out.read_text(), runs


def test_report_tables_figures_and_run_list(campaign):
    d, md, runs = campaign
    n_levels = sum(len(v[1]) for v in robustness.SWEEPS.values())
    assert len(runs["runs"]) == 2 * (n_levels + 2 * 2)         # 2 controllers
    for factor in robustness.SWEEPS:
        assert f"**{factor}**" in md
    assert "Where the enhanced controller stops" in md
    assert (d / "fig" / "phase3_docking_initial_sweeps.png").stat().st_size > 10_000
    nominal = [r for r in runs["runs"] if r["design"] == "sweep:inertia" and
               r["factors"]["inertia"] == 1.0]
    # the phase file's own conditions: the enhanced controller passes, the bare relay does
    # not (the same outcome as `compare`, README)
    assert {r["controller"]: r["result"]["passed"] for r in nominal} == {"enhanced": True,
                                                                         "relay": False}


def test_any_run_replays_alone_in_the_scalar_simulator(campaign, capsys):
    d, _, runs = campaign
    for rec in (runs["runs"][5], [r for r in runs["runs"] if r["design"] == "joint"][0],
                [r for r in runs["runs"] if r["factors"].get("coupled") == 1.0][0],
                [r for r in runs["runs"] if r["factors"].get("late") == 0.1][0]):
        got = robustness.replay(rec["id"], d / "fig" / "runs.json.gz")
        assert got["passed"] == rec["result"]["passed"]
        for k in ("settle_s", "overshoot_deg", "ss_error_deg"):
            want = rec["result"][k]
            if want is None:
                assert not math.isfinite(got[k])
            else:   # the campaign stores angles as float32
                assert got[k] == pytest.approx(want, abs=1e-5)


def test_unknown_run_or_missing_list_is_refused_with_exit_2(campaign, tmp_path, capsys):
    d, _, _ = campaign
    assert run_main(robustness.main, ["--dir", str(d / "fig"), "--replay", "nope/0"]) == 2
    assert "nope/0" in capsys.readouterr().err
    assert run_main(robustness.main, ["--dir", str(tmp_path), "--replay", "x"]) == 2
    assert "runs.json.gz" in capsys.readouterr().err


def test_run_list_is_portable_and_names_the_gains_each_row_used(campaign, tmp_path,
                                                                monkeypatch):
    d, md, runs = campaign
    files, gains = runs["phase_files"], runs["gains_files"]
    # the shipped files are kept relative to the package's config folder, so a replay
    # works from any folder; each comparator ran with its tuned gains where they ship,
    # laid over the one phase file
    assert files["phase3_docking_initial/enhanced"] == files["phase3_docking_initial/relay"] \
        == "config:phase3_docking_initial.yaml"
    assert gains["phase3_docking_initial/enhanced"] == \
        "config:tuned/enhanced/phase3_docking_initial.yaml"
    assert gains["phase3_docking_initial/relay"] == \
        "config:tuned/relay/phase3_docking_initial.yaml"
    assert "| enhanced | tuned |" in md and "relay (tuned)" in md
    monkeypatch.chdir(tmp_path)
    rec = runs["runs"][0]
    assert robustness.replay(rec["id"], d / "fig" / "runs.json.gz")["passed"] == \
        rec["result"]["passed"]


def test_hand_set_gains_remain_runnable(tmp_path):
    out = tmp_path / "R.md"
    assert robustness.main(["--phase", str(PHASE3), "--controller", "ladrc", "--seeds", "1",
                            "--joint", "1", "--gains", "hand-set", "--out", str(out),
                            "--dir", str(tmp_path / "fig")]) == 0
    runs = json.loads(gzip.decompress((tmp_path / "fig" / "runs.json.gz").read_bytes()))
    assert runs["phase_files"]["phase3_docking_initial/ladrc"] == \
        "config:phase3_docking_initial.yaml"
    assert runs["gains_files"]["phase3_docking_initial/ladrc"] is None
    assert "| ladrc | hand-set |" in out.read_text()
