# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""adrc_attitude: attitude loop of the docking test bench's two-axis turntable.

``adrc_attitude.core`` is the pure controller (no ROS, no clock); the node modules
(``controller_node``, ``sequencer_node``, ...) are thin ROS 2 shells around it.
"""
