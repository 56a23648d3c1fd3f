# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The ROS helpers every node of both packages uses: declaring a node's parameters from a
config dataclass and reading them back, the executor, and the nodes' shared ``main``.

One place turns a typed config (``ControllerConfig``, ``PlantConfig``) into ROS parameters
with descriptors (description from the field's ``#:`` comment, type, range where one is
simple), and turns ROS parameter values back into the plain mapping the config's
``from_mapping`` validates. Nodes call :func:`declare_from` and :func:`values_of`.
"""
import dataclasses
import gc
import inspect
import re
import sys

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, ParameterType
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.exceptions import (InvalidParameterTypeException, InvalidParameterValueException,
                              ParameterUninitializedException)
from rclpy.parameter import Parameter

from . import realtime
from .dds import use_dds_profile
from .typed import ParameterError

_TYPES = {float: ParameterType.PARAMETER_DOUBLE, int: ParameterType.PARAMETER_INTEGER,
          str: ParameterType.PARAMETER_STRING, bool: ParameterType.PARAMETER_BOOL}
_PTYPE = {ParameterType.PARAMETER_DOUBLE: Parameter.Type.DOUBLE,
          ParameterType.PARAMETER_INTEGER: Parameter.Type.INTEGER,
          ParameterType.PARAMETER_STRING: Parameter.Type.STRING,
          ParameterType.PARAMETER_BOOL: Parameter.Type.BOOL,
          ParameterType.PARAMETER_DOUBLE_ARRAY: Parameter.Type.DOUBLE_ARRAY,
          ParameterType.PARAMETER_INTEGER_ARRAY: Parameter.Type.INTEGER_ARRAY,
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
    _integer_to_double(node, name, ptype)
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


def _integer_to_double(node, name, ptype):
    """A params-file integer given for a double (``rate_hz: 500``) is taken as that double,
    as the phase-file reader takes it. rclpy would refuse the type; the override is
    converted ahead of the declaration reads it (rclpy keeps overrides in
    ``Node._parameter_overrides``, its only store of them)."""
    overrides = getattr(node, "_parameter_overrides", None)
    if ptype != ParameterType.PARAMETER_DOUBLE or not isinstance(overrides, dict):
        return
    given = overrides.get(name)
    if given is not None and given.type_ == Parameter.Type.INTEGER:
        overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(given.value))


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


def declare_realtime(node):
    """Declare the real-time parameters (:data:`.realtime.PARAMS`) on a loop node; its
    :class:`~.realtime.Realtime` request, which :func:`spin_node` applies once the node is
    built."""
    for name, (default, doc) in realtime.PARAMS.items():
        declare(node, name, default, doc, read_only=True,
                ptype=ParameterType.PARAMETER_INTEGER_ARRAY if name == "cpu_affinity"
                else None)
    return realtime.Realtime.from_mapping(values_of(node, list(realtime.PARAMS)))


def make_executor():
    """The EventsExecutor (Jazzy's rclpy.experimental) unless ADRC_EXECUTOR=single: it
    holds the loop rate for a fraction of the SingleThreadedExecutor's CPU
    (docs/ros_contract.md, "Executor")."""
    import os
    if os.environ.get("ADRC_EXECUTOR", "events") == "single":
        from rclpy.executors import SingleThreadedExecutor
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def spin_node(factory, args=None, until=None):
    """Shared main(): init, build, spin (until ``until(node)`` if given, or a managed node
    is finalized), clean up; a bad parameter exits 2 with its name."""
    use_dds_profile()
    rclpy.init(args=args)
    node = None
    try:
        try:
            node = factory()
        except ParameterError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except Exception:
            if rclpy.ok():
                raise
            return 0        # interrupted while starting (the context went with the signal)
        ex = make_executor()
        ex.add_node(node)
        # what start-up allocated stays: keep it out of the cyclic GC's scans, so a
        # collection in the loop costs microseconds, not milliseconds
        gc.collect()
        gc.freeze()
        rt = getattr(node, "realtime", None)
        if rt is not None:
            # after start-up: every thread the participant started is there to be raised
            state = realtime.apply(rt, on_demote=node.get_logger().error)
            log = node.get_logger().warning if state["notes"] else node.get_logger().info
            log(f"scheduling: {realtime.describe(state)}")
        # EventsExecutor.spin() does not return on SIGINT/SIGTERM in Jazzy's rclpy 7.1.6;
        # rclpy's signal handler does clear rclpy.ok(), which this loop watches.
        # a managed node that was shut down (finalized) ends the process, as ros2_control's do
        while rclpy.ok(context=node.context) and not getattr(node, "finalized", False) \
                and not (until and until(node)):
            try:
                ex.spin_once(timeout_sec=0.1)
            except Exception:
                # a callback that publishes while a signal shuts the context down fails
                # ("publisher's context is invalid"): that is the stop asked for, not a fault
                if rclpy.ok(context=node.context):
                    raise
                break
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        try:
            rclpy.try_shutdown()
        except Exception:   # rclpy's signal handler shut the context down meanwhile
            if rclpy.ok():
                raise
    return 0
