# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Recording: rosbag2-compatible MCAP bags (schemas, writer, metadata.yaml).

Pure Python plus ``mcap``; the ROS side (the recorder node) only hands it serialized
messages and their types.
"""
