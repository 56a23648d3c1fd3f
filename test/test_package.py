# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The package's manifest tells the truth: every third-party module the code imports has
a dependency in package.xml, the license of package.xml is the LICENSE file's and every
source file says so."""
import ast
import sys
import xml.etree.ElementTree as ET

from conftest import ROOT

SOURCES = sorted(p for d in ("adrc_attitude", "sim_plant", "test")
                 for p in (ROOT / d).rglob("*.py"))
# import name -> the package.xml key that provides it (ROS packages are their own key)
KEYS = {"numpy": "python3-numpy", "yaml": "python3-yaml", "matplotlib": "python3-matplotlib",
        "mcap": "python3-mcap", "mcap_ros2": "python3-mcap-ros2-support",
        "optuna": "python3-optuna", "numba": "python3-numba", "rosbags": "python3-rosbags",
        "pytest": "python3-pytest",
        "hypothesis": "python3-hypothesis"}
# measured beside ours by the benchmarks only (requirements-bench.txt), imported guarded
BENCH_ONLY = {"ADRC", "pyinstrument"}
OWN = {"adrc_attitude", "sim_plant", "conftest", "canary", "flood_setpoints"}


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
    out = {}
    for path in sorted((ROOT / folder).rglob("*.py")):
        names = set()
        for n in ast.walk(ast.parse(path.read_text())):
            if isinstance(n, ast.Import):
                names |= {a.name for a in n.names}
            elif isinstance(n, ast.ImportFrom):
                if n.level == 0:
                    names.add(n.module)
                else:                       # relative: resolve against the module's package
                    pkg = path.relative_to(ROOT).parent.parts
                    base = pkg[:len(pkg) - (n.level - 1)]
                    names.add(".".join(base + ((n.module,) if n.module else ())))
        out[path.relative_to(ROOT).as_posix()] = names
    return out


def test_imports_point_one_way():
    """sim_plant is the lower layer: it imports nothing of adrc_attitude. The control laws
    (adrc_attitude/core) import no ROS, the recording library no rclpy or message package,
    and neither anything of adrc_attitude outside its own folder."""
    wrong = []
    for mod, names in _imports_of("sim_plant").items():
        wrong += [(mod, n) for n in names if n.split(".")[0] == "adrc_attitude"]
    # the recording library may locate .msg files through the ament index (no rclpy)
    for room, allowed in (("adrc_attitude/core", set()),
                          ("adrc_attitude/recording", {"ament_index_python"})):
        own = room.replace("/", ".")
        for mod, names in _imports_of(room).items():
            wrong += [(mod, n) for n in names if n.split(".")[0] in ROS - allowed]
            wrong += [(mod, n) for n in names if n.startswith("adrc_attitude")
                      and not n.startswith(own)]
    assert not wrong, f"imports against the layering: {wrong}"
