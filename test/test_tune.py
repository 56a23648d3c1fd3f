# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``tune``: search spaces beside the parameters, the observer bandwidth rule, the
switching floor, the design and evaluation on the batch simulator, the tuned phase file,
bad input, resuming, two workers sharing one SQLite study, and two machines sharing one
PostgreSQL server's study."""
import hashlib
import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from adrc_attitude.sim import tuning
from adrc_attitude.core.config import CONTROLLER_TYPES, ControllerConfig, search_space
from adrc_attitude.core.errors import ParameterError
from adrc_attitude.core.neso import linear_error_poly
from adrc_attitude.sim.phase import load_phase
from adrc_attitude.sim.scoring import switching_floor_per_s
from adrc_attitude.sim.simulation import run_phase, score_run, with_controller
from support import PHASE_FILES, ROOT
import pg_server

pytestmark = pytest.mark.tool

PHASE3 = [p for p in PHASE_FILES if "phase3" in p.name][0]
SMALL = ["--trials", "4", "--population", "2", "--nominal", "1", "--mild", "1",
         "--held-out", "2", "--quiet"]


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.parametrize("kind", CONTROLLER_TYPES)
def test_every_controller_has_a_search_space_of_its_own_parameters(kind):
    space = search_space(kind)
    assert space, kind
    names = set(ControllerConfig.field_names())
    for name, s in space.items():
        assert name in names and s.lo < s.hi and kind in s.by
    phase = with_controller(load_phase(PHASE3), kind)
    for name, (lo, hi, log) in tuning.space(phase, kind).items():
        assert lo < hi and (lo > 0 or not log), name


def test_observer_bandwidth_places_the_linear_zone_poles_at_minus_w():
    # (s + w)^3 = s^3 + 3w s^2 + 3w^2 s + w^3: the reference is the expansion
    for w, d in ((12.0, 0.01), (5.0, 0.002), (30.0, 0.02)):
        cfg = ControllerConfig(rate_hz=500.0, neso_omega_o_rad_s=w, delta_deg=d)
        poly = linear_error_poly(*cfg.neso_gains, d)
        assert poly == pytest.approx((3 * w, 3 * w * w, w ** 3), rel=1e-12)
    table = ControllerConfig(rate_hz=500.0)
    assert table.neso_gains == (table.beta01, table.beta02, table.beta03)
    with pytest.raises(ParameterError, match="neso_omega_o_rad_s"):
        ControllerConfig(rate_hz=500.0, neso_omega_o_rad_s=-1.0)


def test_floor_matches_the_table_of_chatter_md():
    # docs/CHATTER.md, "The floor", a_c = 5 deg/s^2 (rounded to one decimal there)
    for band, a_d, want in ((0.02, 0.1, 1.6), (0.02, 0.5, 3.4), (0.01, 0.1, 2.2),
                            (0.01, 0.5, 4.7)):
        assert round(switching_floor_per_s(band, 5.0, a_d), 1) == want
    assert switching_floor_per_s(0.02, 5.0, 0.0) == 0.0
    assert math.isnan(switching_floor_per_s(0.02, 5.0, 6.0))


def test_floor_matches_a_simulated_ideal_limit_cycle():
    """Independent computation: integrate theta'' = a_c u - a_d with the cheapest cycle
    (one latched pulse when the axis reaches the band's low edge moving down) and measure
    its period and its excursion; the formula's rate must be 2 / period."""
    a_c, a_d, W = 5.0, 0.3, 0.02
    v_star = math.sqrt(2 * W * a_d * (a_c - a_d) / a_c)
    t_pulse = 2 * v_star / (a_c - a_d)
    dt = 1e-5
    lo = 0.0
    th, v, t = lo + v_star ** 2 / (2 * (a_c - a_d)), -v_star, 0.0   # about to fire
    fires, on_until, low, high = [], -1.0, math.inf, -math.inf
    while t < 12.0:
        if t >= on_until and v < 0 and th <= lo + v ** 2 / (2 * (a_c - a_d)):
            fires.append(t)
            on_until = t + t_pulse
        u = 1.0 if t < on_until else 0.0
        v += (a_c * u - a_d) * dt
        th += v * dt
        t += dt
        if fires:
            low, high = min(low, th), max(high, th)
    period = (fires[-1] - fires[0]) / (len(fires) - 1)
    assert high - low == pytest.approx(W, rel=1e-3)
    assert 2.0 / period == pytest.approx(switching_floor_per_s(W, a_c, a_d), rel=1e-3)


def test_design_is_fixed_by_its_seed_and_held_out_differs():
    a, b = tuning.design(3, 4, 7), tuning.design(3, 4, 7)
    assert a == b and len(a) == 7
    held = tuning.design(3, 4, 7 + tuning.HELD_OUT_OFFSET)
    assert not {r.seed for r in a} & {r.seed for r in held}
    assert [r.factors for r in a[3:]] != [r.factors for r in held[3:]]


def test_evaluation_of_nominal_runs_agrees_with_the_scalar_simulator():
    from dataclasses import replace
    for kind in ("ladrc", "relay"):
        phase = with_controller(load_phase(PHASE3), kind)
        runs = tuning.design(2, 0, 3)
        ev = tuning.evaluate(phase, [phase.controller.core], runs)[0]
        scalar = [all(s.passed for s in score_run(p, run_phase(p)))
                  for p in (replace(phase, plant=replace(phase.plant, seed=r.seed))
                            for r in runs)]
        assert ev.pass_share == pytest.approx(sum(scalar) / len(scalar))
        assert ev.runs == 2


def test_a_margin_to_the_band_counts_the_nominal_runs_steady_state_error():
    # the reference: each nominal run's own worst steady-state error from the scalar
    # simulator (summarise over score_run), against margins between two runs' errors (the
    # batch kernels agree with it to rounding, not bit for bit); the mild run keeps the band
    from dataclasses import replace
    from adrc_attitude.sim.campaign import summarise
    phase = load_phase(PHASE3)                    # the shipped controller
    runs = tuning.design(3, 1, 5)
    nominal = [r for r in runs if not r.factors]
    assert len(nominal) == 3
    ss = [summarise(score_run(p, run_phase(p)))["ss_error_deg"]
          for p in (replace(phase, plant=replace(phase.plant, seed=r.seed)) for r in nominal)]
    plain = tuning.evaluate(phase, [phase.controller.core], runs)[0]
    assert plain.pass_share == 1.0, ss            # the band alone: every run passes
    cuts = sorted(ss)
    assert cuts[-1] - cuts[0] > 1e-5, ss          # the runs differ: the cuts mean something
    for margin in [(a + b) / 2.0 for a, b in zip(cuts, cuts[1:])] + [1.01 * cuts[-1]]:
        ev = tuning.evaluate(phase, [phase.controller.core], runs, max_ss=margin)[0]
        assert ev.pass_share == pytest.approx((sum(x <= margin for x in ss) + 1) / 4)
    tight = tuning.evaluate(phase, [phase.controller.core], runs, max_ss=min(ss) / 2)[0]
    assert tight.pass_share == pytest.approx(1 / 4)   # the mild run alone


def test_choose_orders_pass_share_then_switching_then_cost():
    E = tuning.Evaluation
    ev = [("a", E(0.9, 1, 0.5, 1, 1, 10)), ("b", E(1.0, 9, 3.0, 1, 1, 10)),
          ("c", E(1.0, 2, 1.0, 5, 2, 10)), ("d", E(1.0, 2, 1.05, 1, 1, 10))]
    assert tuning.choose(ev)[0] == "d"


def test_design_draws_wide_runs_apart_and_evaluation_scores_them_apart():
    from adrc_attitude.sim.campaign import JOINT
    d = tuning.design(2, 1, 7, n_wide=3)
    assert [r.wide for r in d] == [False, False, False, True, True, True]
    assert tuning.design(2, 1, 7)[:3] == d[:3]                 # the rest is unchanged
    for r in d[3:]:
        assert all(lo <= r.factors[k] <= hi for k, (lo, hi) in JOINT.items())
    phase = with_controller(load_phase(PHASE3), "ladrc")
    e = tuning.evaluate(phase, [phase.controller.core], d)[0]
    assert (e.runs, e.wide_runs) == (3, 3)
    # the wide runs, one at a time in the scalar simulator, give the wide pass share
    from dataclasses import replace
    from adrc_attitude.sim.batch_sim import scalar_phase
    from adrc_attitude.sim.campaign import plant_for, timeline_for
    ok = []
    for r in d[3:]:
        p = scalar_phase(phase, plant_for(phase, r.factors, r.seed), phase.controller.core)
        ok.append(all(s.passed for s in score_run(p, run_phase(
            p, timeline=timeline_for(phase, r.factors, r.seed)))))
    assert e.wide_pass_share == pytest.approx(sum(ok) / 3)
    assert e.objectives()[1] == pytest.approx(1.0 - e.wide_pass_share)
    assert math.isfinite(e.nominal_switches_per_s)
    assert replace(e, wide_runs=0, wide_pass_share=math.nan).objectives()[1] == 0.0


def test_choose_caps_the_nominal_switching_then_asks_for_the_wide_share():
    def E(pass_share, sof, wide, nominal_sw, effort=1.0, settle=1.0):
        return tuning.Evaluation(pass_share, sof, sof, effort, settle, 10, wide, nominal_sw, 8)
    ev = [("fast", E(1.0, 2.0, 0.8, 9.0)), ("calm", E(1.0, 1.0, 0.3, 3.0)),
          ("both", E(1.0, 1.5, 0.55, 4.0)), ("fails", E(0.9, 0.5, 1.0, 1.0))]
    assert tuning.choose(ev)[0] == "fast"                       # the most robust
    assert tuning.choose(ev, max_switching=5.0)[0] == "both"    # the most robust under 5 /s
    assert tuning.choose(ev, max_switching=5.0, min_wide=0.2)[0] == "calm"
    assert tuning.choose(ev, max_switching=1.0)[0] == "fast"    # none meets it: no cap
    assert tuning.choose(ev, min_wide=0.9)[0] == "fast"         # none meets it: the best


def test_tuned_file_sets_the_gains_and_leaves_the_input_alone(tmp_path):
    out = tmp_path / "t.yaml"
    before = _sha(PHASE3)
    tuning.write_tuned(PHASE3, out, "ladrc", {"ladrc_omega_c_rad_s": 7.25,
                                              "r_deg_s2": 4.5}, ["made by a test"], "tuned")
    assert _sha(PHASE3) == before
    assert set(yaml.safe_load(out.read_text())) == {"controller"}      # a gains file
    ph = load_phase(PHASE3, out)
    assert ph.controller.core.controller_type == "ladrc"
    assert ph.controller.core.ladrc_omega_c_rad_s == 7.25 and ph.controller.core.r_deg_s2 == 4.5
    assert out.read_text().startswith("# made by a test")
    with pytest.raises(ParameterError, match="never changed"):
        tuning.write_tuned(PHASE3, out, "ladrc", {}, [], "tuned", gains=out)
    # from a gains file: its lines and comments, the tuned values set in them
    paper = ROOT / "config" / "paper" / PHASE3.name
    out2 = tmp_path / "t2.yaml"
    tuning.write_tuned(PHASE3, out2, "enhanced", {"h0": 0.2}, ["from the paper"], "tuned",
                       gains=paper)
    ph2, was = load_phase(PHASE3, out2), load_phase(PHASE3, paper)
    assert ph2.controller.core.h0 == 0.2
    assert ph2.controller.core.beta02 == was.controller.core.beta02
    assert "# Table 4" in out2.read_text()


def _run(args, cwd, timeout=300):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "adrc_attitude.tools.tune", *args], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=timeout)


def test_tune_from_a_gains_file_writes_a_gains_file_over_the_same_phase(tmp_path):
    """``tune PHASE --gains FILE``: the study starts from FILE's gains laid over PHASE, and
    the tuned file is a gains file that loads over PHASE with what the study chose."""
    paper = ROOT / "config" / "paper" / PHASE3.name
    out = tmp_path / "g.yaml"
    r = _run([str(PHASE3), "--gains", str(paper), "--controller", "enhanced", "--out", str(out),
              *SMALL, "--run-dir", str(tmp_path / "runs")], tmp_path)
    assert r.returncode == 0, r.stderr
    params = json.loads(r.stdout)["params"]
    assert set(yaml.safe_load(out.read_text())) == {"controller"}
    assert f"--gains {paper}" in out.read_text().splitlines()[0]
    ph, start = load_phase(PHASE3, out), load_phase(PHASE3, paper)
    for k, v in params.items():
        assert getattr(ph.controller.core, k) == pytest.approx(v, rel=1e-5)
    # what the study did not search stays the paper's, not the phase file's own gains
    assert "observer_input" not in params
    assert ph.controller.core.observer_input == start.controller.core.observer_input == "sent"
    assert load_phase(PHASE3).controller.core.observer_input == "applied"
    again = _run([str(PHASE3), "--gains", str(out), "--controller", "enhanced", "--out",
                  str(out), "--force", *SMALL, "--run-dir", str(tmp_path / "r2")], tmp_path)
    assert again.returncode == 2 and "input gains file" in again.stderr


def test_tune_writes_a_loadable_file_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "tuned.yaml"
    r = _run([str(PHASE3), "--controller", "ladrc", "--out", str(out), *SMALL,
              "--run-dir", str(tmp_path / "runs")], tmp_path)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    text = out.read_text()
    assert "held-out design (2 runs" in text and "4 complete trials" in text
    ph = load_phase(PHASE3, out)
    for k, v in summary["params"].items():
        assert getattr(ph.controller.core, k) == pytest.approx(v, rel=1e-5)
    fixed = _run([str(PHASE3), "--controller", "ladrc", "--out", str(tmp_path / "f.yaml"),
                  *SMALL, "--run-dir", str(tmp_path / "runs2"), "--set", "r_deg_s2=2.5",
                  "--set", "observer_input=sent", "--wide", "1", "--max-switching", "5",
                  "--min-wide", "0.5"], tmp_path)
    assert fixed.returncode == 0, fixed.stderr
    assert "r_deg_s2" not in json.loads(fixed.stdout)["params"]      # fixed, not searched
    ph = load_phase(PHASE3, tmp_path / "f.yaml")
    assert ph.controller.core.r_deg_s2 == 2.5 and ph.controller.core.observer_input == "sent"
    head = (tmp_path / "f.yaml").read_text()
    assert "--set r_deg_s2=2.5 --set observer_input=sent --wide 1" in head
    assert "set by tune --set" in head and "+ 1 wide-joint runs" in head
    again = _run([str(PHASE3), "--controller", "ladrc", "--out", str(out), *SMALL,
                  "--run-dir", str(tmp_path / "runs")], tmp_path)
    assert again.returncode == 2 and "exists" in again.stderr
    assert len(again.stderr.strip().splitlines()) == 1
    assert out.read_text() == text


@pytest.mark.parametrize("args,needle", [
    (["--controller", "nope"], "unknown controller 'nope'"),
    (["--controller", "pid", "--trials", "0"], "--trials must be at least 1"),
    (["--controller", "pid", "--storage", "nosuchdb://x"], "cannot open storage"),
    (["--controller", "pid", "--out", "PHASE"], "never changed"),
    (["--controller", "pid", "--wide", "-1"], "--mild and --wide must be >= 0"),
    (["--controller", "pid", "--max-switching", "0"], "--max-switching must be > 0"),
    (["--controller", "pid", "--min-wide", "2"], "--min-wide must be in [0, 1]"),
    (["--controller", "pid", "--max-ss", "-0.001"], "--max-ss must be > 0 deg"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, args, needle):
    args = [str(PHASE3) if a == "PHASE" else a for a in args]
    r = _run([str(PHASE3), *args, "--run-dir", str(tmp_path)], tmp_path, timeout=60)
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    missing = _run([str(tmp_path / "nope.yaml"), "--controller", "pid"], tmp_path, timeout=60)
    assert missing.returncode == 2 and "nope.yaml" in missing.stderr


def _trials(url):
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(study_name=None, storage=url)
    return study.get_trials()


def test_an_interrupted_study_resumes(tmp_path):
    db = tmp_path / "s.db"
    url = f"sqlite:///{db}"
    common = [str(PHASE3), "--controller", "pid", "--storage", url, "--population", "2",
              "--nominal", "1", "--mild", "1", "--held-out", "2", "--quiet",
              "--out", str(tmp_path / "o.yaml")]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.Popen([sys.executable, "-m", "adrc_attitude.tools.tune", *common, "--trials",
                          "500"], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    from optuna.trial import TrialState
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        time.sleep(0.5)
        if db.exists():
            try:
                if sum(t.state == TrialState.COMPLETE for t in _trials(url)) >= 2:
                    break
            except Exception:          # the study is still being made
                pass
    p.send_signal(signal.SIGINT)
    _out, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "resume" in err
    before = _trials(url)
    n_done = sum(t.state == TrialState.COMPLETE for t in before)
    assert not any(t.state == TrialState.RUNNING for t in before)
    assert not (tmp_path / "o.yaml").exists()
    r = _run([*common, "--trials", str(n_done + 2)], tmp_path)
    assert r.returncode == 0, r.stderr
    after = _trials(url)
    assert sum(t.state == TrialState.COMPLETE for t in after) == n_done + 2
    # the trials done before the interrupt are kept as they were
    kept = {t.number: t.values for t in before if t.state == TrialState.COMPLETE}
    assert all(after[n].values == v for n, v in kept.items())


def test_two_workers_share_one_sqlite_study(tmp_path):
    from optuna.trial import TrialState
    url = f"sqlite:///{tmp_path / 's.db'}"
    r = _run([str(PHASE3), "--controller", "relay", "--storage", url, "--workers", "2",
              "--trials", "16", "--population", "2", "--nominal", "1", "--mild", "1",
              "--held-out", "2", "--quiet", "--out", str(tmp_path / "o.yaml")], tmp_path)
    assert r.returncode == 0, r.stderr
    trials = _trials(url)
    done = [t for t in trials if t.state == TrialState.COMPLETE]
    assert len(done) == 16
    # every complete trial evaluated once, by one worker; surplus asks never evaluated
    assert all("evaluation" in t.user_attrs and "worker" in t.user_attrs for t in done)
    assert not [t for t in trials if t.state != TrialState.COMPLETE
                and "evaluation" in t.user_attrs]
    assert len({t.number for t in done}) == 16
    assert len({t.user_attrs["worker"] for t in done}) == 2


def test_two_machines_share_one_postgresql_study(tmp_path):
    """Two ``tune`` processes started at the same instant on a fresh PostgreSQL server, as
    two machines would be (``--workers 1`` each, one ``--storage`` and ``--study``): the
    first creates Optuna's schema and the study, the second waits for it; together they do
    exactly ``--trials`` trials and each writes the same tuned file."""
    from optuna.trial import TrialState
    _bin, why = pg_server.find_binaries()
    if why:
        pytest.skip(why)
    n = 24
    with pg_server.server() as url:
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        cmd = [sys.executable, "-m", "adrc_attitude.tools.tune", str(PHASE3), "--controller",
               "pid", "--storage", url, "--study", "shared", "--workers", "1", "--trials",
               str(n), "--population", "2", "--nominal", "1", "--mild", "1", "--held-out", "2",
               "--quiet"]
        procs = [subprocess.Popen(cmd + ["--out", str(tmp_path / f"m{i}.yaml"), "--run-dir",
                                         str(tmp_path / f"runs{i}")], cwd=tmp_path, env=env,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for i in range(2)]
        outs = [p.communicate(timeout=600) for p in procs]
        for p, (_out, err) in zip(procs, outs):
            assert p.returncode == 0, err
        trials = _trials(url)
    done = [t for t in trials if t.state == TrialState.COMPLETE]
    assert len(done) == n and len({t.number for t in done}) == n
    assert not [t for t in trials if t.state == TrialState.RUNNING]
    workers = {t.user_attrs["worker"] for t in done}
    pids = {f"{os.uname().nodename}:{p.pid}" for p in procs}
    assert workers == pids, (workers, pids)          # both machines did trials
    summaries = [json.loads(out) for out, _err in outs]
    assert all(sum(s["trials_by_worker"].values()) == n for s in summaries)
    assert summaries[0]["trial"] == summaries[1]["trial"]
    assert (tmp_path / "m0.yaml").read_text() == (tmp_path / "m1.yaml").read_text()


def test_pulses_and_switching_per_segment():
    from dataclasses import replace
    import numpy as np
    from adrc_attitude.sim.scoring import PULSE_BINS_MS, pulses, switching
    t = np.arange(0.0, 10.0, 0.002)
    relay = np.zeros_like(t)
    # in the settled window (4 s on): five +1 pulses of 6 ms and one -1 pulse of 40 ms
    for k in range(5):
        i = int(round((5.0 + k) / 0.002))
        relay[i:i + 3] = 1.0
    i = int(round(4.5 / 0.002))
    relay[i:i + 20] = -1.0
    ps = pulses(t, relay)
    assert [(round(s, 3), round(w, 3), g) for s, w, g in ps][:2] == [(4.5, 0.04, -1),
                                                                     (5.0, 0.006, 1)]
    phase = load_phase(PHASE3)
    phase = replace(phase, schedule=replace(phase.schedule, duration_s=10.0))
    rows = switching(phase, "rx", t, relay, np.full_like(t, 0.1), [1.0])
    assert len(rows) == 1
    r = rows[0]
    assert r["pulses"] == 6
    assert r["transitions_per_s"] == pytest.approx(12 / (t[-1] - 4.0))
    assert r["floor_per_s"] == pytest.approx(switching_floor_per_s(0.02, 10.0, 0.1))
    hist = dict(zip(PULSE_BINS_MS[:-1], r["pulse_width_hist"]))
    assert hist[4.0] == 5 and hist[32.0] == 1 and sum(r["pulse_width_hist"]) == 6


def test_compare_runs_each_comparator_from_its_tuned_file_and_says_so(capsys):
    from adrc_attitude.tools import compare
    from adrc_attitude.sim.phase import comparator_file, tuned_file
    assert tuned_file(PHASE3, "ladrc") == ROOT / "config/tuned/ladrc/phase3_docking_initial.yaml"
    rows = compare.table([str(PHASE3)], ["ladrc"])
    assert rows[0][2] == "tuned"
    src, label = comparator_file(PHASE3, "ladrc", "hand-set")
    assert (src, label) == (None, "hand-set")                   # the phase file's own
    rows = compare.table([str(PHASE3)], ["ladrc"], gains="hand-set")
    assert rows[0][2] == "hand-set"
    assert "| ladrc | tuned |" in capsys.readouterr().out


def test_every_shipped_tuned_file_loads_and_names_its_study():
    """Every controller's tuned file, tuned from the shipped phase file of the same name."""
    tuned = sorted((ROOT / "config" / "tuned").glob("*/*.yaml"))
    assert len(tuned) == len(CONTROLLER_TYPES) * len(PHASE_FILES)
    for p in tuned:
        ph = load_phase(ROOT / "config" / p.name, p)
        kind = p.parent.name
        assert ph.controller.core.controller_type == kind
        head = p.read_text().splitlines()[:6]
        # tuned from the paper's gains (config/paper/) over the phase file; the shipped
        # phase files carry the enhanced controller's result
        assert head[0].startswith(f"# Tuned by: tune config/{p.name} --gains config/paper/"
                                  f"{p.name} --controller {kind}")
        assert "held-out design" in "\n".join(head)
        head = p.read_text().splitlines()[:6]
        assert head[0].startswith("# Tuned by: tune ") and "held-out design" in "\n".join(head)
