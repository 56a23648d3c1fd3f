# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Pure controller core: imports no ROS and reads no clock.

Every block is a small object with ``step(...)`` and ``reset(...)``; time comes in as the
fixed step ``dt_s`` given at construction. Angles are in degrees, accelerations in deg/s^2,
the units the paper's gains were tuned in (docs/MATH.md section 4); the ROS nodes convert
to SI at their boundary.
"""
from .errors import ParameterError
from .relay import SchmittRelay
from .ntd import fhan, TrackingDifferentiator
from .neso import fal, NESO
from .adaptive import AdaptiveRelayShape
from .config import ControllerConfig
from .controllers import (
    STATE_FIELDS, BaselineRelay, EnhancedADRC, LinearADRC, PIDController, make_axis_controller,
    CONTROLLER_TYPES,
)

__all__ = [
    "ParameterError", "ControllerConfig", "SchmittRelay", "fhan", "TrackingDifferentiator",
    "fal", "NESO",
    "AdaptiveRelayShape", "STATE_FIELDS", "BaselineRelay", "EnhancedADRC", "LinearADRC",
    "PIDController", "make_axis_controller", "CONTROLLER_TYPES",
]
