"""Declaring a node's parameters from a config dataclass, and reading them back.

One place turns a typed config (``ControllerConfig``, ``PlantConfig``) into ROS parameters
with descriptors (description from the field's ``#:`` comment, type, range where one is
simple), and turns ROS parameter values back into the plain mapping the config's
``from_mapping`` validates. Nodes call :func:`declare_from` and :func:`values_of`.
"""
import dataclasses
import inspect
import re

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, ParameterType
from rclpy.exceptions import (InvalidParameterTypeException, InvalidParameterValueException,
                              ParameterUninitializedException)
from rclpy.parameter import Parameter

from .core.errors import ParameterError

_TYPES = {float: ParameterType.PARAMETER_DOUBLE, int: ParameterType.PARAMETER_INTEGER,
          str: ParameterType.PARAMETER_STRING, bool: ParameterType.PARAMETER_BOOL}
_PTYPE = {ParameterType.PARAMETER_DOUBLE: Parameter.Type.DOUBLE,
          ParameterType.PARAMETER_INTEGER: Parameter.Type.INTEGER,
          ParameterType.PARAMETER_STRING: Parameter.Type.STRING,
          ParameterType.PARAMETER_BOOL: Parameter.Type.BOOL,
          ParameterType.PARAMETER_DOUBLE_ARRAY: Parameter.Type.DOUBLE_ARRAY,
          ParameterType.PARAMETER_STRING_ARRAY: Parameter.Type.STRING_ARRAY}
_TYPE_NAMES = {v: k for k, v in vars(ParameterType).items() if k.startswith("PARAMETER_")}


def docs_of(cls):
    """``{field: description}`` from the ``#:`` comments of a dataclass's source."""
    out = {}
    try:
        src = inspect.getsource(cls)
    except (OSError, TypeError):
        return out
    for m in re.finditer(r"^\s+(\w+):[^\n]*?#:\s*(.+)$", src, re.M):
        out[m.group(1)] = m.group(2).strip()
    return out


def ptype_of(default, hint=None):
    """ROS parameter type of a default value (tuples: arrays of their element type)."""
    if isinstance(default, bool):
        return ParameterType.PARAMETER_BOOL
    if isinstance(default, tuple):
        elem = hint or (type(default[0]) if default else float)
        return (ParameterType.PARAMETER_STRING_ARRAY if elem is str
                else ParameterType.PARAMETER_DOUBLE_ARRAY)
    return _TYPES[type(default)]


def declare(node, name, default, description, ptype=None, float_range=None, read_only=False):
    """Declare one parameter; a wrongly typed value in the params file becomes a
    :class:`ParameterError` naming it."""
    ptype = ptype if ptype is not None else ptype_of(default)
    desc = ParameterDescriptor(name=name, type=ptype, description=description,
                               read_only=read_only)
    if float_range is not None:
        desc.floating_point_range = [FloatingPointRange(from_value=float(float_range[0]),
                                                        to_value=float(float_range[1]),
                                                        step=0.0)]
    value = list(default) if isinstance(default, tuple) else default
    try:
        if isinstance(default, tuple) and not default:
            node.declare_parameter(name, _PTYPE[ptype], desc)
        else:
            node.declare_parameter(name, value, desc)
    except InvalidParameterTypeException as exc:
        given = node.get_parameter_overrides_type(name) if hasattr(
            node, "get_parameter_overrides_type") else None
        hint = " (a YAML 2 is an integer: write 2.0)" if ptype == ParameterType.PARAMETER_DOUBLE \
            else ""
        raise ParameterError(name, f"must be of type {_TYPE_NAMES[ptype][10:].lower()}{hint}",
                             given) from exc
    except InvalidParameterValueException as exc:
        raise ParameterError(name, f"out of its declared range {float_range}") from exc


def declare_from(node, cls, skip=(), ranges=None, read_only=(), element_hints=None):
    """Declare every field of dataclass ``cls`` (defaults from ``cls()``) on ``node``."""
    docs = docs_of(cls)
    ranges = ranges or {}
    element_hints = element_hints or {}
    names = []
    for f in dataclasses.fields(cls):
        if f.name in skip:
            continue
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        declare(node, f.name, default, docs.get(f.name, f.name),
                ptype_of(default, element_hints.get(f.name)), ranges.get(f.name),
                f.name in read_only)
        names.append(f.name)
    return names


def values_of(node, names):
    """``{name: python value}`` of declared parameters (arrays as tuples, unset as ())."""
    out = {}
    for n in names:
        try:
            v = node.get_parameter(n).value
        except ParameterUninitializedException:
            v = ()
        if v is None:
            v = ()
        if isinstance(v, (list, tuple)) or hasattr(v, "tolist"):
            v = tuple(v.tolist() if hasattr(v, "tolist") else v)
        out[n] = v
    return out


def param_value(p: Parameter):
    v = p.value
    if hasattr(v, "tolist"):
        v = v.tolist()
    return tuple(v) if isinstance(v, list) else v
