# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The one exception the core raises for a bad configuration, and its checks. They live in
:mod:`sim_plant.typed` (both packages' configs share them; ``sim_plant`` is the lower
layer) and are named here for the core's modules."""
from sim_plant.typed import ParameterError, finite, require

__all__ = ["ParameterError", "finite", "require"]
