# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""What ``tune`` optimises, with no optimiser in it: the scenario design, the evaluation of
candidate gains on the batch simulator, the choice of the best trial and the tuned file.

- A **design** is a fixed list of runs ``(factors, seed)``: nominal runs, runs of the
  campaign's mild joint design (:data:`adrc_attitude.sim.campaign.JOINT_MILD`) and
  optionally of its wide one (:data:`adrc_attitude.sim.campaign.JOINT`, which measures
  robustness, not acceptance). Every candidate meets the same runs (common random numbers).
- :func:`evaluate` runs every candidate on every run in one lockstep batch and returns the
  objectives in their order of importance: the share of nominal and mild runs that fail,
  the share of wide runs that fail, settled relay transitions per second over the floor
  (:func:`adrc_attitude.sim.scoring.switching_floor_per_s`), the effort ``int |u| dt``, and
  the worst settling time.

:func:`choose` picks one trial in that order; a cap on the nominal runs' switching
(``max_switching``, a test procedure's limit) comes ahead of the wide runs."""
from dataclasses import dataclass
import math
import pathlib
import re

import numpy as np

from adrc_attitude.core.config import ControllerConfig, search_space
from adrc_attitude.core.errors import ParameterError
from adrc_attitude.sim.phase import load_phase
from adrc_attitude.sim.campaign import (JOINT, JOINT_MILD, plant_for, score_runs, summarise,
                                        timeline_for)
from adrc_attitude.sim.scoring import switching_floor_per_s

HELD_OUT_OFFSET = 50_000          # held-out designs draw from seeds this far away
OBJECTIVES = ("fail_share", "wide_fail_share", "switching_over_floor", "effort_u_s",
              "settle_s")


@dataclass(frozen=True)
class DesignRun:
    factors: dict
    seed: int
    wide: bool = False          #: drawn from the wide joint design (robustness)


def design(n_nominal: int, n_mild: int, seed: int, n_wide: int = 0):
    """``n_nominal`` nominal runs (seeds ``seed, seed+1, ..``), ``n_mild`` runs drawn from
    the mild joint design (factors from ``default_rng(seed)``, seeds from ``seed + 1000``)
    and ``n_wide`` from the wide one (factors from ``default_rng(seed + 1)``, seeds from
    ``seed + 2000``). The held-out design of a study is ``design(.., seed +
    HELD_OUT_OFFSET)``: other seeds, other draws."""
    runs = [DesignRun({}, seed + i) for i in range(n_nominal)]
    rng = np.random.default_rng(seed)
    for j in range(n_mild):
        runs.append(DesignRun({k: float(rng.uniform(lo, hi)) for k, (lo, hi)
                               in JOINT_MILD.items()}, seed + 1000 + j))
    rng = np.random.default_rng(seed + 1)
    for j in range(n_wide):
        runs.append(DesignRun({k: float(rng.uniform(lo, hi)) for k, (lo, hi)
                               in JOINT.items()}, seed + 2000 + j, wide=True))
    return runs


def phase_floor(phase) -> float:
    """Transitions/s of the ideal limit cycle for the phase's disturbance: its constant
    bias plus the sine amplitude (the largest steady push), on the tolerance band."""
    p = phase.plant
    a_d = abs(p.bias_deg_s2) + abs(p.sine_amp_deg_s2)
    return switching_floor_per_s(2.0 * phase.scoring.tolerance_deg,
                                 phase.controller.core.a_c_deg_s2, a_d)


@dataclass
class Evaluation:
    """One candidate on a design. ``pass_share``, the switching, the effort and the
    settling are over the nominal and mild runs; ``wide_pass_share`` over the wide runs
    (NaN without any), ``nominal_switches_per_s`` over the nominal runs alone."""

    pass_share: float
    switches_per_s: float
    switching_over_floor: float
    effort_u_s: float
    settle_s: float
    runs: int
    wide_pass_share: float = math.nan
    nominal_switches_per_s: float = math.nan
    wide_runs: int = 0

    def objectives(self):
        """The values the study minimises, in :data:`OBJECTIVES` order."""
        wide = 1.0 - self.wide_pass_share if self.wide_runs else 0.0
        return (1.0 - self.pass_share, wide, self.switching_over_floor, self.effort_u_s,
                self.settle_s)


def _finite(x, fallback):
    return x if x is not None and math.isfinite(x) else fallback


@dataclass(frozen=True)
class Prepared:
    """A design made ready for a phase: every run's plant and timeline. They do not
    depend on the candidates, so a study builds them once (:func:`prepare`)."""

    plants: list
    timelines: list          # per run: a Timeline, or None (ideal periods)
    kinds: tuple = ()        # per run: "nominal", "mild" or "wide"


def prepare(phase, runs, timing=None) -> Prepared:
    """The plants and timelines of ``runs`` on ``phase``. With a
    :class:`adrc_attitude.sim.timing.TimingModel`, every run's timeline is drawn from it
    (with the run's seed) instead of from the design's ``late`` factor
    (:func:`adrc_attitude.sim.campaign.timeline_for`)."""
    plants = [plant_for(phase, r.factors, r.seed) for r in runs]
    timelines = [timeline_for(phase, r.factors, r.seed, timing) for r in runs]
    kinds = tuple("wide" if r.wide else ("mild" if r.factors else "nominal") for r in runs)
    return Prepared(plants, timelines, kinds)


def evaluate(phase, candidates, runs, progress=None, timing=None, max_ss=None):
    """Every candidate (a :class:`ControllerConfig` of the phase's controller) on every
    run of the design (a list of :class:`DesignRun`, or a :class:`Prepared` one), in one
    batch; a list of :class:`Evaluation` in candidate order. ``timing``: see
    :func:`prepare`. ``max_ss`` [deg]: a nominal run counts as passed only when its worst
    steady-state error is at most this as well (a procedure's margin to the band, on the
    bench as built; the mild and wide runs, the plant off its nominal values, keep the
    band alone)."""
    prep = runs if isinstance(runs, Prepared) else prepare(phase, runs, timing)
    plants = prep.plants
    kinds = prep.kinds
    n = len(plants)
    ctrls = [c for c in candidates for _ in range(n)]
    scores = score_runs(phase, plants * len(candidates), ctrls,
                        list(prep.timelines) * len(candidates), record=True, progress=progress)
    floor = phase_floor(phase)
    limit = phase.scoring.settle_limit_s
    out = []
    for i in range(len(candidates)):
        every = scores[i * n:(i + 1) * n]
        wide = [sc for sc, k in zip(every, kinds) if k == "wide"]
        mine = [sc for sc, k in zip(every, kinds) if k != "wide"]
        summ = [summarise(sc) for sc in mine]
        margin = [max_ss if k == "nominal" else None for k in kinds if k != "wide"]
        sw = [max((_finite(s.switches_per_s_settled, 0.0) for s in sc), default=0.0)
              for sc in mine]
        nominal = [r for r, k in zip(sw, (k for k in kinds if k != "wide")) if k == "nominal"]
        eff = [sum(_finite(s.effort_u_s, 0.0) for s in sc) for sc in mine]
        settle = [_finite(s["settle_s"], 2.0 * limit) if not math.isnan(s["settle_s"])
                  else 0.0 for s in summ]
        rate = float(np.mean(sw))
        out.append(Evaluation(
            pass_share=float(np.mean([_passed(s, m) for s, m in zip(summ, margin)])),
            switches_per_s=rate,
            switching_over_floor=rate / floor if floor > 0.0 else rate,
            effort_u_s=float(np.mean(eff)), settle_s=float(np.mean(settle)), runs=len(mine),
            wide_pass_share=float(np.mean([summarise(sc)["passed"] for sc in wide]))
            if wide else math.nan,
            nominal_switches_per_s=float(np.mean(nominal)) if nominal else math.nan,
            wide_runs=len(wide)))
    return out


def _passed(summary, max_ss=None) -> bool:
    return bool(summary["passed"]) and (max_ss is None or summary["ss_error_deg"] <= max_ss)


def candidate(phase, values: dict) -> ControllerConfig:
    """The phase's controller with ``values`` set (validated: a rule broken raises
    :class:`ParameterError`)."""
    return ControllerConfig.from_mapping(values, base=phase.controller.core)


def space(phase, controller_type: str) -> dict:
    """``{name: (lo, hi, log)}``: the search ranges of ``controller_type`` on this phase
    (ranges with a scale follow the phase's own values)."""
    base = phase.controller.core
    pulses = base.uses_pulses and base.controller_type == controller_type
    return {k: (*s.bounds(base), s.log)
            for k, s in search_space(controller_type, pulses, base.output_mode).items()}


def choose(evaluated, max_switching=None, min_wide=None):
    """The best of ``[(key, Evaluation)]``: the highest pass share; of those, the ones
    whose nominal runs switch at most ``max_switching`` times a second (if any does); of
    those, the ones that pass at least ``min_wide`` of the wide runs (if any does; without
    ``min_wide``, or if none does, the highest share); then switching within 10 % (or 0.1
    of the floor) of the lowest; then the least ``effort / min effort + settle / min
    settle``. Returns ``(key, Evaluation)``."""
    if not evaluated:
        raise ValueError("no evaluated trial to choose from")
    top = max(e.pass_share for _, e in evaluated)
    pool = [(k, e) for k, e in evaluated if e.pass_share >= top - 1e-12]
    if max_switching is not None:
        pool = [(k, e) for k, e in pool if e.nominal_switches_per_s <= max_switching] or pool
    if any(e.wide_runs for _, e in pool):
        wide = [(k, e) for k, e in pool if min_wide is not None
                and _finite(e.wide_pass_share, 0.0) >= min_wide]
        if not wide:
            best = max(_finite(e.wide_pass_share, 0.0) for _, e in pool)
            wide = [(k, e) for k, e in pool if _finite(e.wide_pass_share, 0.0) >= best - 1e-12]
        pool = wide
    low = min(e.switching_over_floor for _, e in pool)
    pool = [(k, e) for k, e in pool if e.switching_over_floor <= 1.1 * low + 0.1]
    eff = max(min(e.effort_u_s for _, e in pool), 1e-9)
    st = max(min(e.settle_s for _, e in pool), 1e-9)
    return min(pool, key=lambda ke: ke[1].effort_u_s / eff + ke[1].settle_s / st)


def yaml_number(v: float) -> str:
    text = f"{float(v):.6g}"
    if "e" in text:
        mant, exp = text.split("e")
        text = (mant if "." in mant else mant + ".0") + "e" + exp
    elif "." not in text:
        text += ".0"
    return text


def _scalar(v) -> str:
    """A YAML scalar's text for a ``--set`` value."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return yaml_number(v)
    return str(v)


_TOP = re.compile(r"^\S")


def _set_in_section(lines, section, todo, note, src):
    """Set ``todo`` (``{name: text}``) in the ``section:`` block of ``lines``, in place."""
    start, end = _section_bounds(lines, section, src)
    todo = dict(todo)
    for i in range(start, end):
        m = re.match(r"^(\s+)(\w+):\s*([^#]*?)\s*(#.*)?$", lines[i])
        if m and m.group(2) in todo:
            name = m.group(2)
            was = m.group(3)
            lines[i] = f"{m.group(1)}{name}: {todo.pop(name)}  # {note}; was {was}"
    lines[end:end] = [f"    {k}: {v}  # {note}" for k, v in todo.items()]


def write_tuned(src, out, controller_type: str, values: dict, header, note: str,
                actuator: str = None, fixed: dict = None, gains=None):
    """Write ``out``, a gains file: the controller section of ``gains`` (a gains file) or
    else of the phase file ``src``, with ``controller_type`` and ``values`` set (a line
    each, marked ``note``; with ``actuator``, the ``output_mode`` too, which picks the
    plant's actuator when the file is laid over the phase; ``fixed``, the parameters the
    study held fixed, marked ``set by tune --set``), ``header`` comment lines first; every
    other line as it was. It is loaded back over ``src`` before it is kept; neither input
    is ever written."""
    src, out = pathlib.Path(src), pathlib.Path(out)
    base = pathlib.Path(gains) if gains else src
    for p in {src, base}:
        if out.exists() and out.resolve() == p.resolve():
            raise ParameterError("--out", "is an input file; it is never changed", str(out))
    lines = _controller_lines(base.read_text().splitlines(), base)
    ctrl = {"controller_type": controller_type,
            **{k: yaml_number(v) for k, v in values.items()}}
    if actuator:
        ctrl["output_mode"] = actuator
    _set_in_section(lines, "controller", ctrl, note, base)
    if fixed:
        _set_in_section(lines, "controller", {k: _scalar(v) for k, v in fixed.items()},
                        "set by tune --set", base)
    use = [f"A gains file, laid over {src} (later wins):",
           f"  ros2 run adrc_attitude <node> --ros-args --params-file {src} --params-file "
           "<this file>", f"and in every tool: {src} --gains <this file>", ""]
    text = "\n".join([f"# {h}" if h else "#" for h in list(header) + use] + lines) + "\n"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(text)
    try:
        load_phase(src, tmp)
    except Exception:
        tmp.unlink()
        raise
    tmp.replace(out)
    return out


def _section_bounds(lines, section, src):
    """``(start, end)``: the ``section:`` block of a parameter file's ``lines``, from its
    line to the next top-level key (comments between belong to the block)."""
    try:
        start = lines.index(f"{section}:")
    except ValueError:
        raise ParameterError(section, "section not found in the parameter file",
                             str(src)) from None
    end = next((i for i in range(start + 1, len(lines)) if _TOP.match(lines[i])
                and not lines[i].startswith("#")), len(lines))
    return start, end


def _controller_lines(lines, path):
    """The ``controller:`` section of a parameter file's lines, its comments kept."""
    start, end = _section_bounds(lines, "controller", path)
    return lines[start:end]
