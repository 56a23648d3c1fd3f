# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Simulation: phase files, the offline run loops (scalar, batch, timed), scoring,
the timing model, the robustness campaign's design and the tuning objective. No ROS."""
