# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The ROS 2 nodes (controller, recorder, sequencer, replay) and the helpers that
start them as processes the way ``ros2 run`` does."""
