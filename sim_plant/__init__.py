# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""sim_plant: the simulated five-DOF mock-up's attitude axes (pure core, no ROS).

``rx`` (roll) and ``rz`` (pitch) are the two-axis turntable, ``ry`` (yaw) the air-bearing
platform. Inside the plant everything is SI (rad, rad/s, N m); the scenario's disturbance
and sensor figures, given in degrees, are converted once when the config is built.
"""
from .config import PlantConfig, AXES
from .plant import Plant

__all__ = ["PlantConfig", "Plant", "AXES"]
