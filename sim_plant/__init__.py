# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""sim_plant: the simulated five-DOF mock-up's attitude axes (pure core, no ROS).

``rx`` (roll) and ``rz`` (pitch) are the two-axis turntable, ``ry`` (yaw) the air-bearing
platform. Inside the plant everything is SI (rad, rad/s, N m); the scenario's disturbance
and sensor figures, given in degrees, are converted once when the config is built.
"""
__all__ = ["PlantConfig", "Plant", "AXES"]


def __getattr__(name):
    # lazy: a node that needs only the typed helpers or the DDS profile (the sequencer, the
    # recorder) does not load the plant's compiled kernels
    if name in ("PlantConfig", "AXES"):
        from . import config
        return getattr(config, name)
    if name == "Plant":
        from .plant import Plant
        return Plant
    raise AttributeError(f"module 'sim_plant' has no attribute {name!r}")
