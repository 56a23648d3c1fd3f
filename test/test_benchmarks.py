"""The benchmark command runs and writes every variant's row. It asserts no time: the
numbers are for BENCHMARKS.md, not for the test suite."""
from adrc_attitude import benchmarks
from adrc_attitude.core import CONTROLLER_TYPES


def test_benchmark_command_writes_a_row_per_controller(tmp_path, capsys):
    out = tmp_path / "B.md"
    assert benchmarks.main(["--steps", "400", "--out", str(out), "--no-ros", "--quick"]) == 0
    text = out.read_text()
    for kind in CONTROLLER_TYPES:
        assert f"| {kind} |" in text
    assert "axis-steps/s" in text and "| cores |" in text
