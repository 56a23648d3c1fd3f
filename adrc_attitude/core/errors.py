# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""The one exception the core raises for a bad configuration, and its checks. They live in
:mod:`adrc_attitude.base.typed` (the controller's and the plant's configs share them) and
are named here for the core's modules."""
from adrc_attitude.base.typed import ParameterError, finite, require

__all__ = ["ParameterError", "finite", "require"]
