# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Pure controller core: imports no ROS and reads no clock.

Every law is written once, as a compiled kernel over a flat per-axis state
(:mod:`.kernel`), driven for one axis (:class:`AxisController`) or for many runs at once
(the parameter rows of :func:`.batch.batch_params`, stepped by the batch simulator); the
blocks are also small objects with ``step(...)`` and ``reset(...)`` over the same kernel
functions. Time comes in as the fixed step ``dt_s``.
Angles are in degrees, accelerations in deg/s^2,
the units the paper's gains were tuned in (docs/MATH.md section 4); the ROS nodes convert
to SI at their boundary.
"""
from . import kernel
from .errors import ParameterError
from .relay import SchmittRelay
from .ntd import fhan, TrackingDifferentiator
from .neso import fal, NESO
from .adaptive import AdaptiveRelayShape
from .config import ControllerConfig
from .controllers import STATE_FIELDS, AxisController, make_axis_controller, CONTROLLER_TYPES

__all__ = [
    "kernel", "ParameterError", "ControllerConfig", "SchmittRelay", "fhan",
    "TrackingDifferentiator", "fal", "NESO",
    "AdaptiveRelayShape", "STATE_FIELDS", "AxisController", "make_axis_controller",
    "CONTROLLER_TYPES",
]
