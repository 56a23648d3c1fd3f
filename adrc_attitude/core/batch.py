# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Every controller of :mod:`adrc_attitude.core.controllers`, for many runs at once: the
kernel's parameter rows (:mod:`adrc_attitude.core.kernel`), one per run.

Each run has its own :class:`ControllerConfig` (so a tuning tool can vary gains, even the
controller type, across a batch); the runs must share ``rate_hz``, the batch's clock. The
batch simulator (:mod:`adrc_attitude.sim.batch_kernel`) steps run ``i``'s axes with these
parameters through the same :func:`~adrc_attitude.core.kernel.step` the node calls, so run
``i`` is the scalar controller built from ``cfgs[i]``, bit for bit (``test/test_batch.py``).
"""
import numpy as np

from .config import ControllerConfig
from .controllers import params


def batch_params(cfgs) -> np.ndarray:
    """The parameter row of each run's controller, shape ``(runs, NP)``; refuses a list that
    is empty, holds anything but :class:`ControllerConfig`, or mixes rates."""
    cfgs = list(cfgs)
    if not cfgs or not all(isinstance(c, ControllerConfig) for c in cfgs):
        raise ValueError("batch controller: needs a non-empty list of ControllerConfig")
    for i, c in enumerate(cfgs):
        if c.rate_hz != cfgs[0].rate_hz:
            raise ValueError(f"batch controller: run {i} has rate_hz={c.rate_hz!r}, run 0 "
                             f"{cfgs[0].rate_hz!r}; every run of a batch must share rate_hz")
    return np.array([params(c) for c in cfgs])
