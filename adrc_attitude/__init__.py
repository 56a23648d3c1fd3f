# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""adrc_attitude: attitude loop of the docking test bench's two-axis turntable.

Rooms, each importing only from the ones before it: ``base`` (what the controller and the
simulated plant, ``sim_plant``, both use), ``core`` (the control laws, no ROS, no clock),
``sim`` (phase files, the offline simulators, scoring, timing, the campaign),
``recording`` (bags written and read), ``nodes`` (thin ROS 2 shells around the core, and
how to start them) and ``tools`` (the command-line tools).
"""
