# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""Gaps in a topic's stream: an interval between consecutive messages longer than
``factor`` times the topic's median interval (the topics here are periodic: joint states,
truth, commands and controller state at fixed rates)."""
import numpy as np


def gap_report(times_ns, factor=3.0):
    """``dict(count, median_period_ms, gaps, longest_gap_ms)`` of sorted receive times."""
    t = np.sort(np.asarray(times_ns, dtype=np.int64))
    if len(t) < 3:
        return {"count": int(len(t)), "median_period_ms": None, "gaps": 0,
                "longest_gap_ms": None}
    dt = np.diff(t) * 1e-6
    med = float(np.median(dt))
    big = dt > factor * med if med > 0 else np.zeros_like(dt, dtype=bool)
    return {"count": int(len(t)), "median_period_ms": round(med, 3), "gaps": int(big.sum()),
            "longest_gap_ms": round(float(dt.max()), 3)}
