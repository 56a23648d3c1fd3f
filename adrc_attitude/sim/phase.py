# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Phase files: one YAML file per test phase, in the ``node_name: ros__parameters:`` form the
nodes load with ``--ros-args --params-file``. This module reads one without ROS, for the
offline simulator and the tools, and validates every section with the same config objects
the nodes build, so a file refused here is refused by the nodes too.

Sections: ``controller`` (node parameters plus every :class:`ControllerConfig` field),
``plant`` (:class:`PlantConfig`); both may also hold the process's real-time parameters
(:data:`adrc_attitude.base.realtime.PARAMS`, validated here, used only by the live nodes);
``sequencer`` (the setpoint schedule) and ``scoring`` (acceptance figures; no node reads
it). A *gains file* holds a ``controller`` section only and is layered over a phase file
the way ROS 2 layers ``--params-file A --params-file B`` (later wins, per parameter):
:func:`load_phase` ``(phase, gains=...)``; its ``output_mode`` picks the plant's actuator.
"""
from dataclasses import dataclass, field
import math
import pathlib

import yaml

from adrc_attitude.core.config import ControllerConfig
from adrc_attitude.core.errors import ParameterError, finite, require
from sim_plant.config import AXES, LOSS_ACTIONS, PlantConfig
from sim_plant.plant import COMMAND_TIMEOUT_S
from adrc_attitude.base.realtime import pop_realtime

from .schedule import Schedule, schedule_section  # noqa: F401 (the phase's section)

CONTROLLER_NODE_PARAMS = {
    "axes": ("rx", "rz"),                # controlled axes, names from sim_plant.AXES
    "inertia_kgm2": (50.0, 50.0),        # [kg m^2] model inertia per axis: T = I a_c u
    "feedback_timeout_s": 0.05,          # [s] feedback older than this: zero torque
    "actuator_hold_s": COMMAND_TIMEOUT_S,  # [s] the plant holds a command this long, then 0
    "setpoint_min_deg": -30.0,           # [deg] setpoints below are clamped (and reported)
    "setpoint_max_deg": 30.0,            # [deg] setpoints above are clamped (and reported)
    "command_plan_s": 0.05,              # [s] each tick's torque plan for a stall (0: none)
    "actuator_loss_action": "brake",     # what the drive does when commands stop (the
    #                                      plant's loss_action): brake or coast
}
MAX_PLAN_S = 1.0                         # [s] the longest plan a tick may send


ONOFF_DIR = "onoff"      # beside a phase file: its gains tuned for the on/off actuator


def for_actuator(path, actuator):
    """The gains file to run the phase file ``path`` with on ``actuator``: for the on/off
    actuator (``relay``) the file of the same name in ``onoff/`` beside it, where there is
    one (gains tuned for that actuator, ``tune --actuator relay``); else None (the phase
    file's own gains)."""
    path = pathlib.Path(path)
    onoff = path.parent / ONOFF_DIR / path.name
    return onoff if actuator == "relay" and onoff.is_file() else None


def config_dir() -> pathlib.Path:
    """The folder of the shipped phase files: ``config/`` of the source tree when running
    from it, else the installed ``share/adrc_attitude/config`` (through the ament index)."""
    here = pathlib.Path(__file__).resolve().parents[2] / "config"
    if here.is_dir():
        return here
    try:
        from ament_index_python.packages import get_package_share_directory
        return pathlib.Path(get_package_share_directory("adrc_attitude")) / "config"
    except (ImportError, LookupError, ValueError):
        return here


GAINS = ("tuned", "hand-set", "paper")


def tuned_file(phase_file, controller_type: str):
    """The shipped tuned variant of a phase file for one controller,
    ``config/tuned/<controller>/<phase file name>`` (written by ``tune``), or None."""
    p = config_dir() / "tuned" / controller_type / pathlib.Path(phase_file).name
    return p if p.is_file() else None


def comparator_file(phase_file, controller_type: str, gains: str = "tuned"):
    """``(gains file or None, label)``: what a comparator runs a phase with.
    ``gains="tuned"`` takes the tuned gains file when one ships (label ``tuned``), else the
    phase file's own gains (None, label ``hand-set``); ``"hand-set"`` always those;
    ``"paper"`` the paper's (``config/paper/``); anything else names a gains file."""
    name = pathlib.Path(phase_file).name
    if gains == "paper":
        p = config_dir() / "paper" / name
        if not p.is_file():
            raise PhaseFileError(f"--gains paper: no {p} for {phase_file}")
        return p, "paper"
    if gains not in GAINS:
        if not pathlib.Path(gains).is_file():
            raise PhaseFileError(f"--gains {gains}: neither {', '.join(GAINS)} nor a gains "
                                 "file")
        return pathlib.Path(gains), pathlib.Path(gains).name
    t = tuned_file(phase_file, controller_type) if gains == "tuned" else None
    return (t, "tuned") if t is not None else (None, "hand-set")


class PhaseFileError(ValueError):
    """A phase file could not be used; the message names the file and what is wrong."""


@dataclass(frozen=True)
class ControllerSection:
    axes: tuple
    inertia_kgm2: tuple
    feedback_timeout_s: float
    setpoint_min_deg: float
    setpoint_max_deg: float
    core: ControllerConfig
    actuator_hold_s: float = COMMAND_TIMEOUT_S
    command_plan_s: float = 0.05
    actuator_loss_action: str = "brake"

    @property
    def plan_steps(self) -> int:
        """Control periods each tick's torque plan covers (0: no plan, and none for a
        controller that drives an on/off actuator: ``output_mode: relay``)."""
        if self.core.output_mode == "relay":
            return 0
        return int(round(self.command_plan_s / self.core.dt_s))

    def torque_per_u_nm(self):
        """[N m] torque for u = 1 on each axis: ``I * a_c`` with ``a_c`` in rad/s^2."""
        return tuple(i * math.radians(self.core.a_c_deg_s2) for i in self.inertia_kgm2)


@dataclass(frozen=True)
class Scoring:
    tolerance_deg: float = 0.01        # band of settling and steady-state error (paper)
    settle_limit_s: float = 3.0        # paper: settling under 3 s
    overshoot_limit_deg: float = 0.01  # paper: no overshoot (within the band)
    hold_window_s: tuple = ()          # [start, end] of the hold-error window (phase 2)
    recovery_events_s: tuple = ()      # disturbance events whose recovery time is reported


@dataclass(frozen=True)
class Phase:
    name: str
    path: str
    controller: ControllerSection
    plant: PlantConfig
    schedule: Schedule
    scoring: Scoring = field(default_factory=Scoring)


def _params(doc, section, path):
    node = doc.get(section)
    if node is None:
        raise PhaseFileError(f"{path}: no '{section}' section")
    if not isinstance(node, dict) or not isinstance(node.get("ros__parameters"), dict):
        raise PhaseFileError(f"{path}: section '{section}' must hold a 'ros__parameters' "
                             "mapping")
    return dict(node["ros__parameters"])


def controller_section(values: dict) -> ControllerSection:
    """Split a controller parameter mapping into the node's own parameters and the core
    config, validating both (raises :class:`ParameterError`)."""
    values = dict(values)
    pop_realtime(values)                 # the process's, not the law's (raises if bad)
    node = {k: values.pop(k, d) for k, d in CONTROLLER_NODE_PARAMS.items()}
    axes = node["axes"]
    require(isinstance(axes, (list, tuple)) and len(axes) > 0, "axes",
            "must be a non-empty list of axis names", axes)
    for a in axes:
        require(a in AXES, "axes", f"each must be one of {', '.join(AXES)}", a)
    require(len(set(axes)) == len(axes), "axes", "must not repeat", axes)
    inertia = node["inertia_kgm2"]
    require(isinstance(inertia, (list, tuple)) and len(inertia) == len(axes), "inertia_kgm2",
            f"needs one value per axis ({len(axes)})", inertia)
    require(all(isinstance(x, (int, float)) and not isinstance(x, bool) and finite(x) and x > 0
                for x in inertia), "inertia_kgm2", "must be numbers > 0", inertia)
    for k in ("feedback_timeout_s", "setpoint_min_deg", "setpoint_max_deg", "actuator_hold_s",
              "command_plan_s"):
        v = node[k]
        require(isinstance(v, (int, float)) and not isinstance(v, bool) and finite(v), k,
                "must be a finite number", v)
    require(node["feedback_timeout_s"] > 0, "feedback_timeout_s", "must be > 0",
            node["feedback_timeout_s"])
    require(node["actuator_hold_s"] > 0, "actuator_hold_s", "must be > 0",
            node["actuator_hold_s"])
    require(0.0 <= node["command_plan_s"] <= MAX_PLAN_S, "command_plan_s",
            f"must be in [0, {MAX_PLAN_S:g}] s", node["command_plan_s"])
    require(node["actuator_loss_action"] in LOSS_ACTIONS, "actuator_loss_action",
            "must be 'brake' or 'coast'", node["actuator_loss_action"])
    require(node["setpoint_min_deg"] < node["setpoint_max_deg"], "setpoint_max_deg",
            "must be > setpoint_min_deg", node["setpoint_max_deg"])
    core = ControllerConfig.from_mapping(values)
    return ControllerSection(tuple(axes), tuple(float(x) for x in inertia),
                             float(node["feedback_timeout_s"]), float(node["setpoint_min_deg"]),
                             float(node["setpoint_max_deg"]), core,
                             float(node["actuator_hold_s"]), float(node["command_plan_s"]),
                             node["actuator_loss_action"])


def plant_section(values: dict) -> PlantConfig:
    """The plant's config from its parameter mapping (real-time keys validated, set
    aside)."""
    values = dict(values)
    pop_realtime(values)
    return PlantConfig.from_mapping(values)


def scoring_section(values: dict) -> Scoring:
    known = Scoring.__dataclass_fields__
    for k, v in values.items():
        require(k in known, k, "is not a scoring parameter")
        if known[k].type in ("tuple", tuple):
            require(isinstance(v, list) and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and finite(x)
                for x in v), k, "must be a list of finite numbers", v)
        else:
            require(isinstance(v, (int, float)) and not isinstance(v, bool) and finite(v)
                    and v > 0, k, "must be a number > 0", v)
    clean = {k: (tuple(float(x) for x in v) if isinstance(v, list) else float(v))
             for k, v in values.items()}
    sc = Scoring(**clean)
    require(len(sc.hold_window_s) in (0, 2), "hold_window_s", "must be [start, end] or empty",
            sc.hold_window_s)
    return sc


def _read(path):
    path = pathlib.Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise PhaseFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise PhaseFileError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(doc, dict):
        raise PhaseFileError(f"{path}: must be a mapping of node names to 'ros__parameters'")
    return doc


def layered(path, gains=None) -> dict:
    """The phase file ``path`` as a mapping, with the gains file ``gains`` (a ``controller``
    section only) laid over its controller section, parameter by parameter; a gains file's
    ``output_mode`` sets the plant's ``actuator_mode`` too. Raises :class:`PhaseFileError`
    naming the file at fault."""
    doc = _read(path)
    if gains is None:
        if set(doc) == {"controller"}:
            raise PhaseFileError(f"{path}: holds a controller section only: a gains file, to "
                                 "be layered over a phase file (--gains)")
        return doc
    g = _read(gains)
    if set(g) != {"controller"}:
        raise PhaseFileError(f"{gains}: a gains file holds a 'controller' section only, "
                             f"not {sorted(set(g) - {'controller'}) or 'nothing'}")
    over = _params(g, "controller", gains)
    doc["controller"] = {"ros__parameters": {**_params(doc, "controller", path), **over}}
    if "output_mode" in over and isinstance(doc.get("plant"), dict):
        plant = _params(doc, "plant", path)
        doc["plant"] = {"ros__parameters": {**plant, "actuator_mode": over["output_mode"]}}
    return doc


def write_layered(path, gains, dst, actuator=None):
    """``dst``: the phase file ``path`` with ``gains`` laid over it and, with ``actuator``,
    the plant's ``actuator_mode`` and the controller's ``output_mode`` set to it: one file
    that holds what a run runs (bench gives it to every node and keeps it beside the bag)."""
    doc = layered(path, gains)
    if actuator:
        doc["plant"]["ros__parameters"]["actuator_mode"] = actuator
        doc["controller"]["ros__parameters"]["output_mode"] = actuator
    what = f"{path}" + (f" with the gains of {gains}" if gains else "") + (
        f" on the {actuator} actuator" if actuator else "")
    pathlib.Path(dst).write_text(f"# {what}\n" + yaml.safe_dump(doc, sort_keys=False))
    return pathlib.Path(dst)


def load_phase(path, gains=None) -> Phase:
    """Read and validate a phase file, with a gains file laid over it where given (see
    :func:`layered`). Raises :class:`PhaseFileError` naming the file, the section and the
    parameter at fault."""
    path = pathlib.Path(path)
    doc = layered(path, gains)
    where = f"{path} + {gains}" if gains is not None else str(path)
    sections = {}
    for name, build in (("controller", controller_section), ("plant", plant_section),
                        ("sequencer", schedule_section)):
        try:
            sections[name] = build(_params(doc, name, path))
        except ParameterError as exc:
            raise PhaseFileError(f"{where}: {name}: {exc}") from None
        except (TypeError, ValueError) as exc:
            raise PhaseFileError(f"{where}: {name}: {exc}") from None
    try:
        scoring = scoring_section(_params(doc, "scoring", path)) if "scoring" in doc else Scoring()
    except ParameterError as exc:
        raise PhaseFileError(f"{where}: scoring: {exc}") from None
    ctrl, plant, sched = sections["controller"], sections["plant"], sections["sequencer"]
    for a in ctrl.axes:
        if a not in plant.axes:
            raise PhaseFileError(f"{where}: controller: parameter 'axes': axis '{a}' is not "
                                 f"simulated by the plant (plant axes {list(plant.axes)})")
        if a not in sched.axes:
            raise PhaseFileError(f"{where}: sequencer: parameter 'axes': controlled axis '{a}' "
                                 "has no schedule")
    return Phase(path.stem, str(path), ctrl, plant, sched, scoring)
