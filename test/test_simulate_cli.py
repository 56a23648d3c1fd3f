"""The offline simulator's command line: table, JSON, comparator choice, figures."""
import json

from adrc_attitude import simulate
from conftest import PHASE_FILES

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
