# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Full ``ros2msg`` schema text of a message type, as MCAP's ROS 2 profile wants it: the
type's own ``.msg`` text, then each dependency once (depth first, in order of use), each
after a line of 80 ``=`` and a ``MSG: pkg/Type`` line (the rosbag2 convention).

The ``.msg`` files are found through the ament index (``share/<pkg>/msg/<Type>.msg``), or
in this Python environment's ``share/`` where the PyPI wheels of ROS 2 install them.
"""
import os
import re
import sys

DELIMITER = "=" * 80
BUILTIN = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
           "int32", "uint32", "int64", "uint64", "string", "wstring"}


class MessageDefinitionError(LookupError):
    """A message type's definition could not be found or read; says which and where."""


def _msg_path(pkg, name, share_dirs=None):
    if share_dirs is None:
        # the ament index (a sourced ROS install), then this Python environment's share/
        # (where the PyPI wheels of ROS 2 put the .msg files)
        share_dirs = [os.path.join(sys.prefix, "share", pkg)]
        try:
            from ament_index_python.packages import get_package_share_directory
            share_dirs.insert(0, get_package_share_directory(pkg))
        except Exception:           # not indexed (PackageNotFoundError) or no ament_index
            pass
    else:
        share_dirs = [os.path.join(d, pkg) for d in share_dirs]
    for d in share_dirs:
        p = os.path.join(d, "msg", name + ".msg")
        if os.path.isfile(p):
            return p
    raise MessageDefinitionError(f"no definition for {pkg}/msg/{name} in {share_dirs}")


def dependencies(pkg, text):
    """``[(pkg, Type), ...]`` of the complex field types in a ``.msg`` text, in order."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        tok = line.split()[0]
        if "=" in line.split(None, 1)[-1] and tok in BUILTIN:
            continue                                    # a constant
        base = re.sub(r"\[.*\]$", "", tok)
        base = re.sub(r"<=\d+$", "", base)
        if base in BUILTIN:
            continue
        if "/" in base:
            parts = base.split("/")
            out.append((parts[0], parts[-1]))
        else:
            out.append((pkg, base))
    return out


def message_definition(type_name, share_dirs=None):
    """``"sensor_msgs/msg/JointState"`` -> the concatenated definition text."""
    parts = type_name.split("/")
    if len(parts) != 3 or parts[1] != "msg":
        raise MessageDefinitionError(f"'{type_name}' is not of the form pkg/msg/Type")
    pkg, _, name = parts
    with open(_msg_path(pkg, name, share_dirs)) as f:
        main = f.read()
    seen = {(pkg, name)}
    sections = []

    def visit(p, text):
        for dep in dependencies(p, text):
            if dep in seen:
                continue
            seen.add(dep)
            with open(_msg_path(dep[0], dep[1], share_dirs)) as f:
                dtext = f.read()
            sections.append(f"{DELIMITER}\nMSG: {dep[0]}/{dep[1]}\n{dtext.rstrip()}\n")
            visit(dep[0], dtext)
    visit(pkg, main)
    return main.rstrip() + "\n" + "".join(sections)
