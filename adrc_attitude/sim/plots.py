# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""PNG figures in the manner of the paper's Figs 14-18: per axis, target and output, error,
disturbance and its estimate, command. Matplotlib with the Agg backend (no screen)."""
import pathlib

import numpy as np


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_axis(path, axis, t, target_deg, angle_deg, dist_true=None, z3=None, u=None,
              title=""):
    plt = _plt()
    rows = 3 + (u is not None)
    fig, ax = plt.subplots(rows, 1, figsize=(8, 2.2 * rows), sharex=True)
    ax[0].plot(t, target_deg, "k--", lw=1, label="target")
    ax[0].plot(t, angle_deg, "C0", lw=1, label="angle (true)")
    ax[0].set_ylabel(f"{axis} [deg]")
    ax[0].legend(loc="best", fontsize=8)
    err = np.asarray(target_deg) - np.asarray(angle_deg)
    ax[1].plot(t, err, "C3", lw=0.8)
    ax[1].axhline(0.01, color="grey", ls=":")
    ax[1].axhline(-0.01, color="grey", ls=":")
    ax[1].set_ylim(-0.05, 0.05)
    ax[1].set_ylabel("error [deg]")
    if dist_true is not None:
        ax[2].plot(t, dist_true, "C2", lw=0.8, label="a_d (true)")
    if z3 is not None:
        ax[2].plot(t, z3, "C1", lw=0.8, label="z3 (estimate)")
    ax[2].set_ylabel("disturbance [deg/s^2]")
    ax[2].legend(loc="best", fontsize=8)
    if u is not None:
        ax[3].plot(t, u, "C4", lw=0.5)
        ax[3].set_ylabel("u [-]")
    ax[-1].set_xlabel("t [s]")
    if title:
        ax[0].set_title(title)
    return _save(plt, fig, path)


def _save(plt, fig, path):
    """Lay out, write ``fig`` to ``path`` (its folder made), close it; the path."""
    fig.tight_layout()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_error_phase_plane(path, axis, err_deg, err_rate_deg_s, title=""):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(err_deg, err_rate_deg_s, lw=0.5)
    ax.set_xlabel(f"{axis} error [deg]")
    ax.set_ylabel("error rate [deg/s]")
    ax.set_title(title or f"{axis} error phase plane")
    return _save(plt, fig, path)
