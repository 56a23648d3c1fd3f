# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The loop owns its core: a recorded hold (phase 2, 20 s) while seven bystanders read the
turntable's topics and are SIGKILLed one after another, half of them on the project's Fast
DDS profile and half on Fast DDS's default one (adrc_attitude/tools/stress.py). Run once,
no retry. With the shared-memory profile this froze the controller's and the plant's sends
for 2.0-3.0 s, and a default-profile bystander still did now and then on UDP
(docs/ros_contract.md, "Transport"); on the bench the bystanders read the mirror's copies
of the loop's topics ("Isolation")."""
import pathlib

import pytest

from support import CONFIG, next_domain_id
from sim_plant.plant import COMMAND_TIMEOUT_S

pytestmark = pytest.mark.live

PHASE2 = CONFIG / "phase2_separation_hold.yaml"


def test_bystanders_killed_during_a_hold_never_stall_the_loop(tmp_path):
    from adrc_attitude.recording.read import read_bag
    from adrc_attitude.sim.phase import load_phase
    from adrc_attitude.tools.live_acceptance import bench_once, send_intervals
    from adrc_attitude.tools.stress import BYSTANDERS, Stress
    phase = load_phase(PHASE2)
    domain = next_domain_id()
    stress = Stress("kill", domain, phase.schedule.duration_s)
    live = bench_once(PHASE2, tmp_path / "runs", stress, domain)
    assert live.get("run_dir"), live
    kills = [e for e in stress.events if "SIGKILL" in e]
    assert len(kills) == BYSTANDERS, stress.events
    assert {"project profile" in e for e in kills} == {True, False}, kills
    # the recording keeps each message's send time (the writer's source timestamp) apart
    # from its receive time: the intervals below are the loop's, not the recorder's
    from mcap.reader import NonSeekingReader
    from adrc_attitude.recording.read import mcap_file
    with open(mcap_file(pathlib.Path(live["run_dir"]) / "bag"), "rb") as f:
        times = [(m.publish_time, m.log_time) for _, _, m in NonSeekingReader(f).iter_messages(
            topics=["/turntable/effort_command"])]
    assert times and all(p <= t for p, t in times)
    assert sum(p < t for p, t in times) > 0.99 * len(times)
    sent = send_intervals(live, phase)
    print("longest intervals between sent messages [ms]:", sent, "; bystanders:", kills)
    # the loop's own sends, from the writers' send times in the recording: never a gap
    # the plant's hold would not bridge
    assert sent["/turntable/effort_command"] <= COMMAND_TIMEOUT_S * 1e3, sent
    assert sent["/controller/state"] <= COMMAND_TIMEOUT_S * 1e3, sent
    assert live["passed"], (live.get("reasons"), live.get("steps"))
    assert live["loop"].get("cpu_mirror_pct") is not None, live["loop"]   # the bench's layout
    # the nodes say how they are scheduled: at priority where this user may raise it
    wire, _, _ = read_bag(pathlib.Path(live["run_dir"]) / "bag")
    for node in ("controller", "plant"):
        said = wire.diagnostics[f"adrc_attitude: {node}"]["scheduling"]
        assert said.startswith("SCHED_FIFO 50") or "refused" in said, (node, said)


def _live(cmd_ms, passed=True):
    return {"passed": passed, "longest_sent_ms": {"/turntable/effort_command": cmd_ms,
                                                  "/controller/state": cmd_ms},
            "recording": (0, 1.0, True), "steps": [{"steady_state_error_deg": 0.001}],
            "loop": {"cpu_total_pct": 100.0, "overruns": 5, "cpu_controller_pct": 30.0,
                     "cpu_plant_pct": 30.0, "cpu_recorder_pct": 10.0,
                     "cpu_sequencer_pct": 5.0},
            "stress": {"cpu_pct": 50.0}, "run_dir": "runs/x"}


def test_each_stress_kind_keeps_its_table_and_the_report_above_it(tmp_path):
    """The report's "Under stress" section holds one table per kind: writing one kind keeps
    the others and everything above the section; a run over the hold time fails."""
    import argparse
    from adrc_attitude.tools.live_acceptance import STRESS_HEADING, stress_tables, write_stress
    out = tmp_path / "LIVE.md"
    out.write_text("# Live acceptance\n\nthe plain runs\n")
    for kind, ms in (("kill", 6.0), ("term", 25.0), ("kill", 7.0)):
        args = argparse.Namespace(out=str(out), stress=kind, runs=2)
        write_stress(args, {"phase2_separation_hold": (PHASE2, [(_live(ms), None),
                                                                (_live(ms), None)])}, 60.0)
    text = out.read_text()
    assert text.startswith("# Live acceptance\n\nthe plain runs\n")
    tables = stress_tables(text[text.index(STRESS_HEADING):])
    assert sorted(tables) == ["kill", "term"]
    assert "| phase2_separation_hold | 2 of 2 | 7.0 |" in tables["kill"]
    assert "| phase2_separation_hold | 0 of 2 | 25.0 |" in tables["term"]    # over 20 ms


def test_the_on_off_section_and_the_stress_section_are_each_kept(tmp_path):
    """live-acceptance --actuator relay writes its own section; a stress set written after
    keeps it, and it stays before "Under stress", both after the plain runs."""
    import argparse
    from adrc_attitude.tools.live_acceptance import (ONOFF_HEADING, STRESS_HEADING,
                                                     write_onoff, write_stress)
    out = tmp_path / "LIVE.md"
    out.write_text("# Live acceptance\n\nthe plain runs\n")
    sw = [{"axis": "ry", "over_floor": 1.4, "transitions_per_s": 5.0}]
    onoff = {"phase2_separation_hold": (PHASE2, [({**_live(6.0), "switching": sw}, None)])}
    stress = {"phase2_separation_hold": (PHASE2, [(_live(6.0), None)])}
    write_stress(argparse.Namespace(out=str(out), stress="kill", runs=1), stress, 60.0)
    write_onoff(argparse.Namespace(out=str(out), actuator="relay", runs=1), onoff, 60.0)
    write_stress(argparse.Namespace(out=str(out), stress="term", runs=1), stress, 60.0)
    text = out.read_text()
    assert text.startswith("# Live acceptance\n\nthe plain runs\n")
    assert text.count(ONOFF_HEADING) == 1 and text.count(STRESS_HEADING) == 1
    assert text.index(ONOFF_HEADING) < text.index(STRESS_HEADING)
    assert "### kill:" in text and "### term:" in text
    assert "| phase2_separation_hold | 1 of 1 | 0.0010 |" in text
    assert "| ry 1.40 |" in text
