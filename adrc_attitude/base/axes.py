# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The axes' names, shared by the controller and the simulated plant."""

AXES = ("rx", "ry", "rz")   # body x, y, z of Euler's equation
