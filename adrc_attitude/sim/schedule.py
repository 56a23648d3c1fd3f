# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""A phase's setpoint schedule (the ``sequencer`` section of a phase file) and its
validation. Light on purpose: the sequencer node imports it, and nothing of the control
law or the plant's kernels."""
from dataclasses import dataclass

from adrc_attitude.base.typed import finite, require


@dataclass(frozen=True)
class Schedule:
    """Setpoint schedule: at ``times_s[k]`` every axis goes to ``targets_deg[axis][k]``."""

    axes: tuple
    duration_s: float
    times_s: tuple
    targets_deg: dict

    def target_at(self, axis: str, t: float, initial: float = 0.0) -> float:
        v = initial
        for tk, x in zip(self.times_s, self.targets_deg[axis]):
            if t >= tk:
                v = x
            else:
                break
        return v


def schedule_section(values: dict) -> Schedule:
    axes = values.get("axes")
    require(isinstance(axes, (list, tuple)) and len(axes) > 0, "axes",
            "must be a non-empty list of axis names", axes)
    dur = values.get("duration_s")
    require(isinstance(dur, (int, float)) and not isinstance(dur, bool) and finite(dur)
            and dur > 0, "duration_s", "must be a number > 0", dur)
    times = values.get("times_s", [])
    require(isinstance(times, (list, tuple)) and all(
        isinstance(x, (int, float)) and not isinstance(x, bool) and finite(x) and x >= 0
        for x in times), "times_s", "must be a list of times >= 0", times)
    require(all(b > a for a, b in zip(times, times[1:])), "times_s", "must increase", times)
    require(all(x < dur for x in times), "times_s", "must lie before duration_s", times)
    targets = values.get("targets_deg", {})
    require(isinstance(targets, dict), "targets_deg", "must map each axis to a list", targets)
    out = {}
    for a in axes:
        v = targets.get(a)
        require(isinstance(v, (list, tuple)) and len(v) == len(times), f"targets_deg.{a}",
                f"needs one target per entry of times_s ({len(times)})", v)
        require(all(isinstance(x, (int, float)) and not isinstance(x, bool) and finite(x)
                    for x in v), f"targets_deg.{a}", "must be finite numbers", v)
        out[a] = tuple(float(x) for x in v)
    for a in targets:
        require(a in axes, f"targets_deg.{a}", "names an axis not in the sequencer's axes", a)
    unknown = set(values) - {"axes", "duration_s", "times_s", "targets_deg"}
    require(not unknown, sorted(unknown)[0] if unknown else "", "is not a sequencer parameter")
    return Schedule(tuple(axes), float(dur), tuple(float(x) for x in times), out)
