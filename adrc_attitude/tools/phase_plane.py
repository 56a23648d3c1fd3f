# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""``phase-plane``: phase portraits of the baseline deadband-hysteresis relay (paper
section 3, Figs 5-11) and the facts they show, computed rather than drawn by hand.

Error dynamics for a constant target: ``e = theta_ref - y``, ``y_dd = a_c u + a_d``, so
``e_dd = -a_c u - a_d`` with ``u`` the Schmitt relay on ``e``.

What the computation shows (and the tests check):

- no disturbance: every half-cycle the peak grows by exactly ``h * theta_D`` (the relay
  stays on ``h * theta_D`` longer on the way in than on the way out, so it adds energy).
  The oscillation around the deadband grows without limit, slowly (peaks linear in the
  number of half-cycles, so roughly like ``sqrt(t)``): the paper's "bounded" holds over
  its figures' windows, not forever;
- ``|a_d| < a_c``: the relay still turns the error around every time (an offset cycle);
- ``|a_d| > a_c``: the relay cannot stop the error, which diverges quadratically.
"""
import argparse
import pathlib
import sys

import numpy as np

from adrc_attitude.core.relay import SchmittRelay

# the paper's cases (section 3.3-3.4, Figs 5-11): a_c = 0.5
CASES = [(th, h, ad) for th in (1.0, 1.5) for h in (0.2, 0.5) for ad in (0.0, 0.1, 1.0)]
A_C = 0.5


def simulate(theta_d, h, a_c, a_d, e0=2.0, edot0=0.0, duration_s=60.0, dt_s=1e-3):
    """Integrate the relay loop exactly between samples (constant acceleration per step).
    Returns ``(t, e, edot)`` arrays."""
    n = int(round(duration_s / dt_s))
    t = np.arange(n + 1) * dt_s
    e = np.empty(n + 1)
    v = np.empty(n + 1)
    e[0], v[0] = e0, edot0
    r = SchmittRelay()
    ek, vk = e0, edot0
    for k in range(n):
        a = -a_c * r.step(ek, theta_d, h) - a_d
        ek += vk * dt_s + 0.5 * a * dt_s * dt_s
        vk += a * dt_s
        e[k + 1], v[k + 1] = ek, vk
    return t, e, v


def peaks(e, v):
    """``|e|`` at each turning point (``edot`` changes sign)."""
    idx = np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1])) + 1
    return np.abs(e[idx])


def plot_case(path, theta_d, h, a_c, a_d, **kw):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t, e, v = simulate(theta_d, h, a_c, a_d, **kw)
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(e, v, lw=0.7)
    for x in (theta_d, -theta_d, (1 - h) * theta_d, -(1 - h) * theta_d):
        ax.axvline(x, color="grey", ls=":", lw=0.7)
    ax.set_xlabel("e [deg]")
    ax.set_ylabel("de/dt [deg/s]")
    ax.set_title(f"theta_D={theta_d}, h={h}, a_c={a_c}, a_d={a_d}")
    if abs(a_d) > a_c:
        ax.set_xlim(-10, 10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(prog="phase-plane", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="runs/phase_plane", help="folder for the PNG figures")
    p.add_argument("--duration", type=float, default=60.0, help="[s] simulated time per case")
    args = p.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"{'theta_D':>7} {'h':>4} {'a_d':>4}  {'max|e|':>8} {'turns':>5}  verdict")
    for th, h, ad in CASES:
        t, e, v = simulate(th, h, A_C, ad, duration_s=args.duration)
        pk = peaks(e, v)
        verdict = ("diverges (|a_d| > a_c)" if abs(ad) > A_C else
                   f"oscillates, peak grows {h * th:.2f}/half-cycle" if ad == 0 else
                   "offset cycle, keeps turning")
        print(f"{th:7.1f} {h:4.1f} {ad:4.1f}  {np.max(np.abs(e)):8.2f} {len(pk):5d}  {verdict}")
        plot_case(out / f"relay_th{th}_h{h}_ad{ad}.png", th, h, A_C, ad,
                  duration_s=args.duration)
    print(f"figures in {out}", file=sys.stderr)
    return 0


def entry():
    sys.exit(main())


if __name__ == "__main__":
    entry()
