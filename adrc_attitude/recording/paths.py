# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Message paths of the Foxglove kind (``/topic.field[3].sub``), resolved on decoded
messages: how the tests prove that config/foxglove_layout.json names only what a bag
holds."""
import re

_STEP = re.compile(r"([A-Za-z_]\w*)((?:\[\d+\])*)")


def split(path):
    """``"/plant/truth.position[0]"`` -> ``("/plant/truth", [("position", [0])])``."""
    topic, _, rest = path.partition(".")
    steps = []
    for part in rest.split(".") if rest else []:
        m = _STEP.fullmatch(part)
        if not m:
            raise ValueError(f"'{path}': cannot parse '{part}'")
        steps.append((m.group(1), [int(i) for i in re.findall(r"\[(\d+)\]", m.group(2))]))
    return topic, steps


def resolve(msg, steps):
    """The value at ``steps`` in a decoded message; raises LookupError if absent."""
    v = msg
    for name, idx in steps:
        if not hasattr(v, name):
            raise LookupError(f"no field '{name}'")
        v = getattr(v, name)
        for i in idx:
            if i >= len(v):
                raise LookupError(f"'{name}' has {len(v)} elements, not index {i}")
            v = v[i]
    return v
