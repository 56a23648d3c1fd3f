# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The baseline relay's phase-plane facts (paper section 3, Figs 5-11, a_c = 0.5).

Reference: with no disturbance the relay stays on ``h*theta_D`` longer on the way in than
on the way out, so each half-cycle's peak exceeds the last by exactly ``h*theta_D``
(derivation in adrc_attitude/tools/phase_plane.py). For ``|a_d| > a_c`` the error accelerates
away at ``|a_d| - a_c`` at least."""
import numpy as np
import pytest

from adrc_attitude.tools import phase_plane as pp

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("th,h", [(1.0, 0.2), (1.0, 0.5), (1.5, 0.2), (1.5, 0.5)])
def test_no_disturbance_peaks_grow_by_h_theta_d_per_half_cycle(th, h):
    t, e, v = pp.simulate(th, h, pp.A_C, 0.0, e0=2.0, duration_s=60.0, dt_s=1e-4)
    pk = pp.peaks(e, v)
    assert len(pk) >= 5
    growth = np.diff(pk)
    assert np.allclose(growth, h * th, atol=2e-3)   # dt-limited switching: a few dt*v


@pytest.mark.parametrize("th,h", [(1.0, 0.2), (1.5, 0.5)])
def test_disturbance_below_authority_keeps_turning_the_error_around(th, h):
    t, e, v = pp.simulate(th, h, pp.A_C, 0.1, duration_s=60.0)
    pk = pp.peaks(e, v)
    assert len(pk) >= 6                               # bounded swings, repeated turns
    assert np.max(np.abs(e)) < 10.0


@pytest.mark.parametrize("th,h", [(1.0, 0.2), (1.5, 0.5)])
def test_disturbance_above_authority_diverges(th, h):
    a_d = 1.0
    t, e, v = pp.simulate(th, h, pp.A_C, a_d, duration_s=60.0)
    # |e| grows at least like (a_d - a_c) t^2 / 2 after the start
    assert abs(e[-1]) >= 0.5 * (a_d - pp.A_C) * 60.0 ** 2 - 2.0 - th
    assert len(pp.peaks(e, v)) <= 1


def test_cli_writes_every_case(tmp_path, capsys):
    assert pp.main(["--out", str(tmp_path), "--duration", "20"]) == 0
    assert len(list(tmp_path.glob("*.png"))) == len(pp.CASES)
    assert "diverges" in capsys.readouterr().out
