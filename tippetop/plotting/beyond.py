"""Figures of the chapter "Beyond the paper: another friction law, another engine": theta(t) under the
friction laws and the engine, and the map of the Coulomb scans. They draw the runs and scans of
:mod:`tippetop.laws` (and of :func:`tippetop.engine.simulate_mujoco`), which the caller passes in.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure

from ..laws import INVERTED, NOT_INVERTED, ROLLS_PAST_HALF, sampled_phases

__all__ = ["draw_phases", "figure_coulomb_map", "figure_three_models"]

_PHASE_COLOURS = {"gliding": "#fde2c8", "rolling": "#cfe3f5"}


def draw_phases(ax: Axes, phases, *, label: bool = True) -> None:
    """Shade the rolling stretches of ``phases`` ((t0, t1, mode), ...) light blue (gliding is left white).

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes.
    phases : collections.abc.Iterable
        (t0, t1, mode) stretches, mode ``"gliding"`` or ``"rolling"``.
    label : bool, optional
        Label the first shaded stretch for the legend (default True).
    """
    first = True
    for a, b, mode in phases:
        if mode == "rolling" and b > a:
            ax.axvspan(a, b, color=_PHASE_COLOURS["rolling"], lw=0, zorder=0,
                       label="Coulomb: rolling" if (label and first) else None)
            first = False


def figure_three_models(runs) -> Figure:
    """theta(t) under the three models, one panel per top: ``runs`` is a sequence of
    (title, viscous Trajectory, Coulomb Trajectory, MuJoCo run or None); the Coulomb run's rolling
    stretches (:func:`~tippetop.laws.sampled_phases`) are shaded.

    Parameters
    ----------
    runs : collections.abc.Iterable
        (title, viscous Trajectory, Coulomb Trajectory, MuJoCo run or None) for each panel.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    runs = list(runs)
    fig = Figure(figsize=(8.0, 3.2 * len(runs)), layout="constrained")
    axes = fig.subplots(len(runs), 1, squeeze=False)[:, 0]
    for k, (ax, (title, vis, cou, muj)) in enumerate(zip(axes, runs)):
        draw_phases(ax, sampled_phases(cou), label=k == 0)
        ax.plot(vis.t, vis.theta, color="black", lw=1.2, label="paper's law (viscous)" if k == 0 else None)
        ax.plot(cou.t, cou.theta, color="tab:orange", lw=2.2, label="Coulomb stick–slip" if k == 0 else None)
        if muj is not None:
            ax.plot(muj.t, muj.theta, color="tab:blue", lw=1.0, ls="--", label="MuJoCo (Coulomb)")
        ax.set_xlim(0, max(vis.t[-1], cou.t[-1]))
        ax.set_ylim(0, 3.3)
        ax.set_ylabel("θ (rad)")
        ax.set_title(title, loc="left")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="center right", fontsize=10)
    axes[-1].set_xlabel("t (s)")
    return fig


def figure_coulomb_map(scans) -> Figure:
    """The outcome (colour) and the inversion time (numbers, s) of each run of each :class:`~tippetop.laws.LawScan`
    over (omega3(0), mu), one panel per scan; the dotted line marks where Fig. 3's spin is.

    Parameters
    ----------
    scans : collections.abc.Iterable
        The :class:`~tippetop.laws.LawScan` of each panel.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    scans = list(scans)
    fig = Figure(figsize=(8.0, 3.6 * len(scans)), layout="constrained")
    axes = fig.subplots(len(scans), 1, squeeze=False)[:, 0]
    cmap = ListedColormap(["#74c476", "#d9d9d9", "#fb6a4a", "#9e9ac8", "#9ecae1"])
    norm = BoundaryNorm([-0.5, 0.5, 1.5, 2.5, 3.5, 4.5], cmap.N)
    for ax, s in zip(axes, scans):
        ny, nx = s.outcome.shape
        ax.pcolormesh(np.arange(nx + 1) - 0.5, np.arange(ny + 1) - 0.5, s.outcome, cmap=cmap, norm=norm,
                      edgecolors="white", linewidth=0.5)
        for i in range(ny):
            for j in range(nx):
                if s.outcome[i, j] == INVERTED:
                    ax.text(j, i, f"{s.t_inverted[i, j]:.0f}", ha="center", va="center", fontsize=9)
                elif s.outcome[i, j] == NOT_INVERTED and s.glide_after_roll[i, j] == 0.0:
                    ax.text(j, i, "R", ha="center", va="center", fontsize=9, color="#2b5d8a")
                elif s.outcome[i, j] == ROLLS_PAST_HALF:  # the lowest angle it rolls at, in rad
                    ax.text(j, i, f"{s.roll_lo[i, j]:.1f}", ha="center", va="center", fontsize=9, color="#08306b")
        ax.set_xticks(range(nx), [f"{w:.0f}" for w in s.omega3_0], fontsize=10)
        ax.set_yticks(range(ny), [f"{m:.3g}" for m in s.mu], fontsize=10)
        ax.set_xlabel("ω3(0) (rad/s)")
        ax.set_ylabel("μ")
        ax.set_title(f"{s.friction}, {s.start} start, t ≤ {s.t_max:g} s", loc="left")
    return fig
