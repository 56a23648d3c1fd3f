# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The benchmark command runs and writes every variant's row. It asserts no time: the
numbers are for BENCHMARKS.md, not for the test suite."""
import pytest

from adrc_attitude.tools import benchmarks
from adrc_attitude.core import CONTROLLER_TYPES

pytestmark = pytest.mark.live


def test_benchmark_command_writes_a_row_per_controller(tmp_path, capsys):
    out = tmp_path / "B.md"
    assert benchmarks.main(["--steps", "400", "--out", str(out), "--no-ros", "--quick"]) == 0
    text = out.read_text()
    for kind in CONTROLLER_TYPES:
        assert f"| {kind} |" in text
    assert "axis-steps/s" in text and "| cores |" in text


def test_loop_benchmark_reports_every_figure(tmp_path):
    """A short ROS loop run: every figure the BENCHMARKS.md row needs is there and finite.
    No figure is compared with a target here (benchmarks print numbers; they assert none)."""
    import math
    from adrc_attitude.tools.loop_bench import run_loop
    from support import next_domain_id
    r = run_loop(200.0, 2.0, next_domain_id())
    for k in ("rate_hz", "period_err_p50_us", "period_err_p99_us", "period_err_max_us",
              "latency_p50_us", "latency_p99_us", "transport_p50_us", "transport_p99_us",
              "cpu_controller_pct", "cpu_plant_pct", "cpu_recorder_pct",
              "peak_rss_controller_mb", "peak_rss_plant_mb", "peak_rss_recorder_mb"):
        assert r[k] is not None and math.isfinite(r[k]), k
    # each tick catches up at most MAX_CATCH_UP periods (core/loop.py)
    from adrc_attitude.core.loop import MAX_CATCH_UP
    assert r["ticks"] > 0 and 0 <= r["missed_cycles"] <= MAX_CATCH_UP * r["ticks"]
    assert r["transport_p50_us"] <= r["latency_p50_us"]     # transport is part of the age


def test_graph_benchmark_measures_the_graph_and_bare_rclpy_in_one_run():
    """The ``graph`` section: a bench run and the bare-rclpy graph built from its recording,
    each process's CPU finite and positive (the bare graph publishes what the run's did).
    No figure is compared with a target."""
    import math
    rows = benchmarks.graph_section(quick=True)
    assert len(rows) == 1
    for side in ("graph", "bare"):
        for role in ("plant", "controller", "recorder", "total"):
            v = rows[0][side][role]
            assert v is not None and math.isfinite(v) and v > 0, (side, role, rows)
    assert rows[0]["ratio"] == round(rows[0]["graph"]["total"] / rows[0]["bare"]["total"], 2)


def test_a_recorder_measurement_that_fails_leaves_no_recorder_running(monkeypatch):
    """An error in the middle of a recorder measurement goes on up, and the recorder
    process it started is stopped on the way (not left recording, nor its context open)."""
    import subprocess
    from adrc_attitude.tools import recorder_bench
    from support import next_domain_id
    started = []
    real = subprocess.Popen

    def popen(*args, **kwargs):
        started.append(real(*args, **kwargs))
        return started[-1]

    def fail(pid):
        raise RuntimeError("measurement failed")
    monkeypatch.setattr(subprocess, "Popen", popen)
    monkeypatch.setattr(recorder_bench, "cpu_seconds", fail)
    with pytest.raises(RuntimeError, match="measurement failed"):
        recorder_bench.run_rate(1000, 0.2, next_domain_id())
    assert len(started) == 1 and started[0].poll() is not None
