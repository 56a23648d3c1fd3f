# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The package's manifest tells the truth: every third-party module the code imports has
a dependency in package.xml, the license of package.xml is the LICENSE file's and every
source file says so."""
import ast
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

import pytest

from support import ROOT

pytestmark = pytest.mark.unit

SOURCES = sorted(p for d in ("adrc_attitude", "sim_plant", "test")
                 for p in (ROOT / d).rglob("*.py"))
# import name -> the package.xml key that provides it (ROS packages are their own key)
KEYS = {"numpy": "python3-numpy", "yaml": "python3-yaml", "matplotlib": "python3-matplotlib",
        "mcap": "python3-mcap", "mcap_ros2": "python3-mcap-ros2-support",
        "optuna": "python3-optuna", "sqlalchemy": "python3-sqlalchemy",
        "numba": "python3-numba", "rosbags": "python3-rosbags",
        "pytest": "python3-pytest",
        "hypothesis": "python3-hypothesis"}
# measured beside ours by the benchmarks only (requirements-bench.txt), imported guarded
BENCH_ONLY = {"ADRC", "pyinstrument"}
OWN = {"adrc_attitude", "sim_plant", "conftest", "support", "canary", "flood_setpoints",
       "pg_server"}


def imports(path):
    out = set()
    for n in ast.walk(ast.parse(path.read_text())):
        if isinstance(n, ast.Import):
            out |= {a.name.split(".")[0] for a in n.names}
        elif isinstance(n, ast.ImportFrom) and n.level == 0:
            out.add(n.module.split(".")[0])
    return out


def manifest():
    return ET.parse(ROOT / "package.xml").getroot()


def test_every_third_party_import_has_a_dependency():
    root = manifest()
    deps = {e.text for tag in ("exec_depend", "depend", "test_depend") for e in root.iter(tag)}
    missing = {}
    for path in SOURCES:
        for m in imports(path) - set(sys.stdlib_module_names) - OWN - BENCH_ONLY:
            if KEYS.get(m, m) not in deps:
                missing.setdefault(m, path.relative_to(ROOT).as_posix())
    assert not missing, f"imported without a package.xml dependency: {missing}"


def test_license_file_matches_the_manifest_and_every_source_says_it():
    lic = manifest().find("license").text
    assert lic == "Apache-2.0"
    text = (ROOT / "LICENSE").read_text()
    assert "Apache License" in text and "Version 2.0, January 2004" in text
    setup = (ROOT / "setup.py").read_text()
    assert f'license="{lic}"' in setup
    unmarked = [p.relative_to(ROOT).as_posix() for p in SOURCES + [ROOT / "setup.py"]
                if f"# SPDX-License-Identifier: {lic}" not in p.read_text().split("\n", 3)[:3]]
    assert not unmarked, f"no license header: {unmarked}"


ROS = {"rclpy", "rcl_interfaces", "std_msgs", "sensor_msgs", "std_srvs", "diagnostic_msgs",
       "geometry_msgs", "rosgraph_msgs", "builtin_interfaces", "ament_index_python"}


def _imports_of(folder):
    """``{module path: set of imported top-level names and adrc_attitude sub-packages}``."""
    return {path.relative_to(ROOT).as_posix(): _imports_of_file(path)
            for path in sorted((ROOT / folder).rglob("*.py"))}


def _imports_of_file(path):
    """The imported top-level names and adrc_attitude sub-packages of one file."""
    names = set()
    for n in ast.walk(ast.parse(path.read_text())):
        if isinstance(n, ast.Import):
            names |= {a.name for a in n.names}
        elif isinstance(n, ast.ImportFrom):
            if n.level == 0:
                names.add(n.module)
            else:                       # relative: resolve against the module's package
                pkg = pathlib.Path(path).resolve().relative_to(ROOT).parent.parts
                base = pkg[:len(pkg) - (n.level - 1)]
                names.add(".".join(base + ((n.module,) if n.module else ())))
    return names


# adrc_attitude's rooms, lowest first: a room imports only from the rooms before it and
# from itself (``cli`` is the tools' and nodes' shared error plumbing, above recording)
ROOMS = ("base", "core", "sim", "recording", "cli", "nodes", "tools")


def _room(name):
    parts = name.split(".")
    return parts[1] if parts[0] == "adrc_attitude" and len(parts) > 1 else None


def test_imports_point_one_way():
    """The controller never needs the simulator: ``base`` (what both use) and ``core``
    (the laws) import nothing of sim_plant, and sim_plant imports nothing of adrc_attitude
    but ``base``. In adrc_attitude the rooms point one way: base <- core <- sim (phase
    files, run loops, scoring, timing, campaign: the simulator's users) <- recording <-
    nodes <- tools. core, sim and recording import no rclpy or message package."""
    wrong = []
    for mod, names in _imports_of("sim_plant").items():
        wrong += [(mod, n) for n in names if n.split(".")[0] == "adrc_attitude"
                  and _room(n) != "base"]
    for room in ("base", "core"):
        for mod, names in _imports_of(f"adrc_attitude/{room}").items():
            wrong += [(mod, n) for n in names if n.split(".")[0] == "sim_plant"]
    # sim and recording may look files up through the ament index (no rclpy): the
    # installed phase files, the .msg definitions
    no_ros = {"core": set(), "sim": {"ament_index_python"},
              "recording": {"ament_index_python"}}
    for room in ROOMS:
        path = f"adrc_attitude/{room}" + (".py" if room == "cli" else "")
        mods = ({path: _imports_of_file(ROOT / path)} if room == "cli"
                else _imports_of(path))
        assert mods, f"no room {path}"
        below = set(ROOMS[:ROOMS.index(room) + 1])
        for mod, names in mods.items():
            if room in no_ros:
                wrong += [(mod, n) for n in names if n.split(".")[0] in ROS - no_ros[room]]
            wrong += [(mod, n) for n in names
                      if _room(n) is not None and _room(n) not in below]
    top = sorted(p.name for p in (ROOT / "adrc_attitude").glob("*.py"))
    assert top == ["__init__.py", "cli.py"], f"modules outside a room: {top}"
    assert not wrong, f"imports against the layering: {wrong}"


def test_nothing_follows_a_main_guard():
    """``python -m MODULE`` runs the guard's body where it stands: a function defined after
    ``if __name__ == "__main__":`` does not exist yet when the tool calls it (a report
    writer placed there loses a whole live-acceptance run at its last line)."""
    late = []
    for path in SOURCES:
        body = ast.parse(path.read_text()).body
        for k, node in enumerate(body):
            if isinstance(node, ast.If) and "__main__" in ast.unparse(node.test):
                late += [f"{path.relative_to(ROOT)}:{n.lineno}" for n in body[k + 1:]]
    assert not late, f"statements after the main guard: {late}"


PRODUCT = sorted(p for d in ("adrc_attitude", "sim_plant") for p in (ROOT / d).rglob("*.py"))
MAX_FUNCTION_LINES = 80
MAX_MODULE_DOCSTRING_LINES = 15
# words that tell a story of the code's past rather than what it is (its history is git's
# and the CHANGELOG's)
HISTORY = re.compile(r"\b(tried|reverted|used to|not kept|scratch|before the)\b", re.I)


def test_functions_and_module_docstrings_fit_in_ones_head():
    long_fns, long_docs = [], []
    for path in PRODUCT:
        tree = ast.parse(path.read_text())
        doc = ast.get_docstring(tree) or ""
        if len(doc.splitlines()) > MAX_MODULE_DOCSTRING_LINES:
            long_docs.append(f"{path.relative_to(ROOT)} ({len(doc.splitlines())} lines)")
        for n in ast.walk(tree):
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)):
                size = n.end_lineno - n.lineno + 1
                if size > MAX_FUNCTION_LINES:
                    long_fns.append(f"{path.relative_to(ROOT)}:{n.lineno} {n.name} ({size})")
    assert not long_fns, f"functions over {MAX_FUNCTION_LINES} lines: {long_fns}"
    assert not long_docs, f"module docstrings over {MAX_MODULE_DOCSTRING_LINES} lines: " \
        f"{long_docs}"


def test_docs_and_docstrings_carry_no_history():
    texts = [ROOT / "README.md"] + sorted((ROOT / "docs").rglob("*.md"))
    found = []
    for path in texts:
        found += [f"{path.relative_to(ROOT)}:{k}: {m.group(0)!r}"
                  for k, line in enumerate(path.read_text().splitlines(), 1)
                  for m in HISTORY.finditer(line)]
    for path in PRODUCT:
        tree = ast.parse(path.read_text())
        for n in [tree] + [n for n in ast.walk(tree) if isinstance(
                n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))]:
            doc = ast.get_docstring(n) or ""
            found += [f"{path.relative_to(ROOT)}:{getattr(n, 'lineno', 1)}: {m.group(0)!r}"
                      for m in HISTORY.finditer(doc)]
    assert not found, f"history words in docs or docstrings: {found}"
