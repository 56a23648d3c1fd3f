# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The paper's subject live: the enhanced relay on the on/off actuator (the plant's
``actuator_mode: relay``, ``turntable/relay_command`` over DDS), one recorded run of the
docking phase as ``scripts/run.sh PHASE --actuator relay`` makes it, no retry. It runs the
gains tuned for that actuator (config/onoff/) and reports its switching against the floor
of docs/CHATTER.md."""
import json
import math
import subprocess
import sys

import pytest

from adrc_attitude.sim.phase import for_actuator, load_phase
from support import PHASE_FILES, ROOT, next_domain_id

pytestmark = pytest.mark.live

PHASE3 = [p for p in PHASE_FILES if "phase3" in p.name][0]


def test_docking_on_the_on_off_actuator_over_dds(tmp_path):
    onoff = for_actuator(PHASE3, "relay")
    assert onoff != PHASE3 and onoff.parent.name == "onoff"     # the tuned gains exist
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.bench", str(PHASE3),
                        "--actuator", "relay", "--json", "--domain-id", str(next_domain_id()),
                        "--runs", str(tmp_path / "runs")],
                       capture_output=True, text=True, timeout=180, cwd=str(ROOT))
    assert r.returncode in (0, 1), r.stderr[-3000:]
    live = json.loads(r.stdout)
    summary = [(s["axis"], s["settling_time_s"], s["overshoot_deg"], s["steady_state_error_deg"])
               for s in live["steps"]]
    print("live:", summary, live["loop"], live["switching"])
    assert str(onoff) in r.stderr                                 # it said whose gains
    assert live["actuator"] == "relay" and live["passed"], (summary, live["loop"])
    assert live["phase"] == PHASE3.stem          # the phase's name, not the rewritten file's
    phase = load_phase(PHASE3, onoff)
    n = phase.schedule.duration_s * phase.controller.core.rate_hz
    # the on/off commands crossed the wire and were recorded, numbered, nothing lost
    assert live["topics"]["/turntable/relay_command"] > 0.8 * n, live["topics"]
    assert live["sequence"]["/turntable/relay_command"]["lost"] <= 0.01 * n
    # each axis's settled segment has its switching against the floor
    rows = live["switching"]
    assert sorted(x["axis"] for x in rows) == sorted(phase.controller.axes)
    for x in rows:
        assert x["floor_per_s"] > 0 and math.isfinite(x["over_floor"]), x
        assert x["pulses"] == sum(x["pulse_width_hist"]), x
