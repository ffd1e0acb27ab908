"""Figures of the atlas chapter: maps of the inversion atlas over (mu, omega3(0)) and (gamma, alpha),
and the runs along the rational curve beside the bound T_upp of Proposition 4 (T_upp).

Both figures are about 8 in wide, so that their text (the book's :data:`tippetop.plotting.STYLE`)
reads near body size; every panel plots data (panels that would be empty are not drawn)."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap, LogNorm
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.ticker import LogFormatter, NullFormatter

from ..atlas import Atlas, family_rational_gamma

__all__ = ["STATUS_COLOURS", "STATUS_SHORT", "plot_map", "plot_rational_curve"]

#: the colour of each outcome (``tippetop.atlas.STATUS``) in the outcome maps
STATUS_COLOURS = ("#4c9a2a", "#bbbbbb", "#d9534f", "#f0ad4e", "#000000", "#1f77b4")
#: the outcome names in the figure legend (``tippetop.atlas.STATUS``, shortened)
STATUS_SHORT = {0: "inverted", 1: "not inverted by $t_{\\max}$", 2: "lost contact",
                3: r"$\theta$ reached 0 or $\pi$", 4: "integrator failure", 5: "inverted, then lost contact"}


def _log_axis(axis, ticks: list[float]) -> None:
    axis.set_ticks(ticks, [f"{t:g}" for t in ticks])
    axis.set_minor_formatter(NullFormatter())


def _colorbar(fig: Figure, mappable, ax, label: str = "") -> None:
    """A colorbar with plain numbers (40, not 4 x 10^1) on a log scale."""
    cb = fig.colorbar(mappable, ax=ax, label=label)
    if isinstance(mappable.norm, LogNorm):
        fmt = LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.6))
        cb.ax.yaxis.set_major_formatter(fmt)
        cb.ax.yaxis.set_minor_formatter(fmt)


def _log_norm(values: np.ndarray) -> LogNorm | None:
    """A log colour scale over the finite positive values, or None (linear) when there are none
    (a grid where no run inverted: the panel then shows only its axes)."""
    good = values[np.isfinite(values) & (values > 0)]
    return LogNorm(vmin=float(good.min()), vmax=float(good.max())) if good.size else None


def plot_map(atlas: Atlas, grid: str) -> Figure:
    """The atlas over ``grid`` ("mu_omega" or "alpha_gamma") in four panels: (a) the outcome of
    each run, (b) T_inv where it inverted, (c) the sign changes n_osc of theta_dot during the
    inversion, and (d) for "mu_omega" the ratio T_inv / T_upp with the runs where
    T_inv > 10 T_upp marked (T_upp is defined for rational tops only), for "alpha_gamma" the
    largest theta each run reached (the (gamma, alpha) family is rational only on the dashed curve).

    Parameters
    ----------
    atlas : tippetop.atlas.Atlas
        The atlas.
    grid : {"mu_omega", "alpha_gamma"}
        The grid to show.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        ``grid`` is neither ``"mu_omega"`` nor ``"alpha_gamma"``.
    """
    if grid not in ("mu_omega", "alpha_gamma"):
        raise ValueError(f"grid must be 'mu_omega' or 'alpha_gamma'; got grid={grid!r}")
    if grid == "mu_omega":
        X, Y = np.meshgrid(atlas.omega3_0, atlas.mu)
        xlabel, ylabel = r"$\omega_3(0)$ (rad/s)", r"$\mu$"
    else:
        X, Y = atlas.gamma, np.broadcast_to(atlas.alpha[:, None], atlas.gamma.shape)
        xlabel, ylabel = r"$\gamma = I_1/I_3$", r"$\alpha$"
    status = atlas.get(grid, "status")
    fig = Figure(figsize=(8.2, 7.6), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True, sharey=True)
    (a0, a1), (a2, a3) = axes
    a0.pcolormesh(X, Y, status, cmap=ListedColormap(STATUS_COLOURS), vmin=-0.5, vmax=len(STATUS_COLOURS) - 0.5,
                  shading="nearest")
    a0.set_title("(a) outcome")
    shown = sorted({int(k) for k in status.ravel() if np.isfinite(k)})
    fig.legend(handles=[Patch(color=STATUS_COLOURS[k], label=STATUS_SHORT[k]) for k in shown],
               loc="outside lower center", ncols=min(len(shown), 3), title="(a) outcome of the run")
    t_inv = atlas.get(grid, "T_inv")
    m1 = a1.pcolormesh(X, Y, t_inv, shading="nearest", cmap="viridis", norm=_log_norm(t_inv))
    _colorbar(fig, m1, a1, "s")
    a1.set_title(r"(b) time of inversion $T_{\rm inv}$")
    n_osc = atlas.get(grid, "n_osc")
    m2 = a2.pcolormesh(X, Y, n_osc, shading="nearest", cmap="magma", norm=_log_norm(n_osc))
    _colorbar(fig, m2, a2)
    a2.set_title(r"(c) sign changes of $\dot\theta$")
    if grid == "mu_omega":
        ratio = t_inv / atlas.get(grid, "T_upp")
        m3 = a3.pcolormesh(X, Y, ratio, shading="nearest", cmap="cividis", norm=_log_norm(ratio))
        _colorbar(fig, m3, a3)
        crit = atlas.criterion(grid)
        yes = crit == 1
        a3.scatter(X[yes], Y[yes], marker="+", c="k", s=30, linewidths=1.0, label=r"$T_{\rm inv} > 10\,T_{\rm upp}$")
        if yes.any():
            a3.legend(loc="upper right")
        a3.set_title(r"(d) $T_{\rm inv}/T_{\rm upp}$")
        for ax in axes.ravel():
            ax.set_xscale("log")
            ax.set_yscale("log")
        _log_axis(a2.xaxis, [50, 100, 200, 400])
        _log_axis(a2.yaxis, [0.05, 0.1, 0.2, 0.5, 1.0])
    else:
        m3 = a3.pcolormesh(X, Y, atlas.get(grid, "theta_max"), shading="nearest", cmap="plasma")
        _colorbar(fig, m3, a3, "rad")
        a3.set_title(r"(d) largest $\theta$ reached")
        a = np.linspace(atlas.alpha.min(), atlas.alpha.max(), 50)
        g = family_rational_gamma(a, atlas.spec["family"]["I3_over_mR2"])
        for ax in axes.ravel():
            ax.plot(g, a, "w--", lw=1.2)
    for ax in axes[1]:
        ax.set_xlabel(xlabel)
    for ax in axes[:, 0]:
        ax.set_ylabel(ylabel)
    return fig


def plot_rational_curve(atlas: Atlas) -> Figure:
    """Along the rational curve of the (gamma, alpha) family: T_inv and 10 T_upp against alpha (left)
    and the sign changes of theta_dot during the inversion (right); runs that do not invert are left out.

    Parameters
    ----------
    atlas : tippetop.atlas.Atlas
        The atlas.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    a = atlas.rational_alpha
    t_inv = atlas.get("rational", "T_inv")
    ok = np.isfinite(t_inv)
    up = np.isfinite(atlas.get("rational", "T_upp"))
    fig = Figure(figsize=(8.2, 3.8), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2, sharex=True)
    ax1.semilogy(a[ok], t_inv[ok], "o-", label=r"$T_{\rm inv}$, simulated")
    ax1.semilogy(a[up], 10 * atlas.get("rational", "T_upp")[up], "s--", label=r"$10\,T_{\rm upp}$")
    ax1.set_xlabel(r"$\alpha$")
    ax1.set_ylabel("time (s)")
    fmt = LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.6))
    ax1.yaxis.set_major_formatter(fmt)
    ax1.yaxis.set_minor_formatter(fmt)
    ax1.legend()
    ax2.plot(a[ok], atlas.get("rational", "n_osc")[ok], "o-", color="tab:purple")
    ax2.set_xlabel(r"$\alpha$")
    ax2.set_ylabel(r"sign changes of $\dot\theta$")
    return fig
