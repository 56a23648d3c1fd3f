# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Typed configuration, one way for every config of both packages: the one exception a
bad parameter raises (:class:`ParameterError`, naming it), and building a frozen config
dataclass from a plain mapping.

This is the lowest layer: ``sim_plant`` imports nothing from ``adrc_attitude``, and the
controller's configs use these helpers from here.

Values come from YAML or ROS parameters: an integer where a float is declared is accepted
(and made a float), lists become tuples, anything else of the wrong type is refused with
a :class:`ParameterError` naming the field.
"""
from dataclasses import fields, replace


class ParameterError(ValueError):
    """A parameter broke a rule. ``name`` is the parameter, ``rule`` what it must satisfy."""

    def __init__(self, name: str, rule: str, value=None):
        self.name = name
        self.rule = rule
        self.value = value
        shown = "" if value is None else f" (got {value!r})"
        super().__init__(f"parameter '{name}': {rule}{shown}")


def require(ok: bool, name: str, rule: str, value=None) -> None:
    """Raise :class:`ParameterError` naming ``name`` unless ``ok``."""
    if not ok:
        raise ParameterError(name, rule, value)


def finite(x) -> bool:
    try:
        return x == x and abs(x) != float("inf")
    except TypeError:
        return False


def check_finite_floats(obj) -> None:
    """Every float field of ``obj`` holds a finite number (not a bool, NaN or inf)."""
    for f in fields(obj):
        if f.type in ("float", float):
            v = getattr(obj, f.name)
            require(isinstance(v, (int, float)) and not isinstance(v, bool) and finite(v),
                    f.name, "must be a finite number", v)


def from_mapping(cls, values: dict, base=None, what: str = "config"):
    """``cls`` built from ``values``: on top of ``base`` if given, else of the defaults."""
    types = {f.name: f.type for f in fields(cls)}
    clean = {}
    for k, v in values.items():
        if k not in types:
            raise ParameterError(k, f"is not a {what} parameter")
        t = types[k]
        if t in ("tuple", tuple):
            require(isinstance(v, (list, tuple)), k, "must be a list", v)
            v = tuple(float(x) if isinstance(x, int) and not isinstance(x, bool) else x
                      for x in v)
        elif t in ("float", float) and isinstance(v, int) and not isinstance(v, bool):
            v = float(v)
        elif t in ("str", str):
            require(isinstance(v, str), k, "must be a string", v)
        elif t in ("bool", bool):
            require(isinstance(v, bool), k, "must be true or false", v)
        clean[k] = v
    return replace(base, **clean) if base is not None else cls(**clean)
