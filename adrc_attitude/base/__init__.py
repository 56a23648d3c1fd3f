# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The base room: what the controller and the simulated plant both use, and nothing of
either. Errors and typed configs (``typed``), the numba wrapper (``compiled``), the axes'
names (``axes``), the nodes' ROS helpers (``ros``, ``managed``), the Fast DDS profile
(``dds``) and real-time scheduling (``realtime``). It imports nothing of ``adrc_attitude``
outside itself and nothing of ``sim_plant``.
"""
