# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``ablation``: the variants it compares are the laws it names, and fixing the deadband and
hysteresis changes what the controller does wherever the adaptation has room to act (so
an identical row in results/ABLATION.md is a finding about the shipped gains, not a tool
that compares a law with itself)."""
import json
import subprocess
import sys

import pytest

from adrc_attitude.sim import tuning
from adrc_attitude.tools.ablation import FIXED, variants
from support import PHASE_FILES, ROOT

pytestmark = pytest.mark.tool

PHASE2 = [p for p in PHASE_FILES if "phase2" in p.name][0]


def test_the_variants_are_the_laws_they_name():
    phase, cands = variants(PHASE2, "torque")
    shipped = cands["shipped"]
    assert shipped == phase.controller.core
    fixed = cands["fixed deadband and hysteresis"]
    assert (fixed.k_d_deg_per_deg_s2, fixed.e_max_deg) == (0.0, 1e6)
    assert fixed.from_mapping({k: getattr(shipped, k) for k in FIXED}, base=fixed) == shipped
    assert cands["paper's form (no fine stage)"].fine_omega_c_rad_s == 0.0
    assert cands["paper's Table gains"].neso_omega_o_rad_s == 0.0      # the Table's betas
    _, relay = variants(PHASE2, "relay")
    assert "paper's form (no fine stage)" not in relay                 # none to remove
    assert all(c.output_mode == "relay" for c in relay.values())


def test_fixing_the_shape_changes_the_law_where_the_adaptation_has_room():
    # phase 2's separation impulse (5 deg/s^2) with the clamp opened to 0.02 deg: theta_D
    # rises k_d * |z3| above theta_D0 during it, and h falls with the error
    phase, cands = variants(PHASE2, "torque")
    room = cands["paper's form (no fine stage)"].from_mapping(
        {"theta_d_max_deg": 0.02, "k_d_deg_per_deg_s2": 0.004})
    fixed = room.from_mapping(FIXED, base=room)
    a, b = tuning.evaluate(phase, [room, fixed], tuning.design(2, 0, 0))
    assert (a.switches_per_s, a.effort_u_s) != (b.switches_per_s, b.effort_u_s), (a, b)


def test_the_command_writes_its_table(tmp_path):
    out = tmp_path / "ABLATION.md"
    r = subprocess.run([sys.executable, "-m", "adrc_attitude.tools.ablation", "--nominal", "1",
                        "--mild", "1", "--wide", "1", "--phase", str(PHASE2), "--out", str(out),
                        "--json"], capture_output=True, text=True, timeout=300, cwd=str(ROOT))
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads(r.stdout)
    assert sorted(res) == ["phase2_separation_hold relay", "phase2_separation_hold torque"]
    text = out.read_text()
    assert text.startswith("# Ablation of the enhanced law")
    # torque: 4 laws, relay: 3; and what the adaptation has to act on, per actuator
    assert text.count("| phase2_separation_hold |") == 4 + 3 + 2
