# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""An independent canary for the fault tests: sleeps 1 ms at a time and reports, on SIGINT,
how late it woke (the machine's own stalls, not the graph's)."""
import signal
import sys
import time

late = []
stop = []
signal.signal(signal.SIGINT, lambda *_: stop.append(1))
while not stop:
    t = time.monotonic()
    time.sleep(0.001)
    late.append(time.monotonic() - t - 0.001)
late.sort()
n = len(late)
if n:
    def q(f):
        return late[min(n - 1, int(f * n))] * 1e3
    print(f"{n} wakes, late p50 {q(0.5):.2f} ms, p99 {q(0.99):.2f} ms, "
          f"max {late[-1] * 1e3:.1f} ms, "
          f"{sum(x > 0.010 for x in late)} over 10 ms")
sys.stdout.flush()
