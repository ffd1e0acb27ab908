"""Figures of the period chapter (Section 5.1)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..integrals import boundary_values
from ..period import DELTA_PROP4, RunPeriods, T_max, T_upp, h1, h3, k_squared, w_param, z_min_normalised
from . import _check_axes

__all__ = ["draw_gliding_vs_rolling", "draw_h_functions", "periods_figure"]


def periods_figure(top, rp: RunPeriods, marks: dict[str, float] | None = None) -> Figure:
    """Nutation periods along a run, one point per nutation: the measured one (time between located
    maxima of theta), the smooth-plane (mu = 0) period of the run's own integrals and the frozen
    (rolling) period T(E~, D) of (Integral_for_period), above, and measured / smooth-plane and
    measured / frozen below; T_max, T_upp where Propositions 3-4 apply. ``marks`` draws vertical
    lines at named times (e.g. t_min, t_inv).

    Parameters
    ----------
    top : TippeTop
        The run's top.
    rp : RunPeriods
        The periods of the run (:func:`~tippetop.run_periods`).
    marks : dict, optional
        Times to mark, s, by name.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig = Figure(figsize=(8.0, 6.4), layout="constrained")
    ax, bx = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    ax.plot(rp.t, rp.measured, "o", ms=3.5, color="k", label="measured")
    ax.plot(rp.t, rp.smooth, "-", lw=1.6, color="tab:blue", label=r"smooth plane $T_s$ ($\mu = 0$)")
    ax.plot(rp.t, rp.frozen, "--", lw=1.6, color="tab:orange", label=r"rolling (frozen) $T(\tilde E, D)$")
    bv = boundary_values(top, rp.lam)
    ok = (rp.D > bv.D1) & (rp.D < bv.D0)
    ok[ok] = np.abs(w_param(top, rp.D[ok], rp.lam)) <= 1 - DELTA_PROP4
    ax.plot(rp.t[ok], T_max(top, rp.D[ok], rp.lam), "-.", color="0.45", label=r"$T_{\max}$ (Prop. 3)")
    ax.plot(rp.t[ok], T_upp(top, rp.D[ok], rp.lam), ":", lw=2, color="0.3", label=r"$T_{\mathrm{upp}}$ (Prop. 4)")
    ax.set_yscale("log")
    ax.set_ylabel("period (s)")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncols=3, frameon=False, fontsize=11)
    bx.plot(rp.t, rp.smooth_ratio, "o", ms=3.5, color="tab:blue", label=r"measured / $T_s$")
    bx.plot(rp.t, rp.ratio, "s", ms=3.0, color="tab:orange", label=r"measured / $T(\tilde E, D)$")
    bx.axhline(1.0, color="k", lw=0.8)
    bx.set_ylim(0.7, 1.3)
    bx.set_xlabel(r"$t$ (s)")
    bx.set_ylabel("ratio")
    bx.legend(loc="lower left", ncols=2, fontsize=11)
    for name, t in (marks or {}).items():
        for a in (ax, bx):
            a.axvline(t, color="0.6", lw=0.8)
        ax.text(t, 0.98, f" {name}", transform=ax.get_xaxis_transform(), va="top", fontsize=11, color="0.35")
    return fig


def draw_h_functions(ax: Axes, eps: float, w: float) -> dict[str, float]:
    """Plot h1(z1, w), h3(z1, w, eps) and k^2(z1, w, eps) over the admissible z1 in (-1, z_min(w, eps))
    (the x range of the axes);
    returns the largest h3, k^2 and 1/sqrt((z2 - z3) eps) K(k^2) on that curve.

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes.
    eps : float
        epsilon = 2 beta / b^2 in (0, 1).
    w : float
        w = a / b in (-1, 1).

    Returns
    -------
    dict
        The largest values by name: ``"h3"``, ``"k2"`` and ``"C1K"``.

    Raises
    ------
    ValueError
        ``ax`` is not an Axes, or a value outside its range.
    """
    _check_axes(ax)
    from scipy.special import ellipk

    zm = float(z_min_normalised(w, eps))
    z1 = np.linspace(-1 + 1e-9, zm - 1e-9 * (1 + zm), 400)
    k2 = k_squared(z1, w, eps)
    H3 = h3(z1, w, eps)
    C1 = np.sqrt((1 - z1**2) / (1 + w * w + 2 * w * z1) / 2) * H3
    ax.plot(z1, h1(z1, w), label="h1")
    ax.plot(z1, H3, label="h3")
    ax.plot(z1, k2, label="k²")
    ax.plot(z1, C1 * ellipk(k2), label="C1·K(k²)")
    ax.axvline(zm, color="k", lw=0.6)
    ax.set_xlabel("z1 (left turning point)")
    # the admissible z1 only: for w near 1 it is a sliver next to -1 (for w = 0.9999, eps = 0.9,
    # 3e-4 wide), which the whole of (-1, 1) would squeeze onto the frame
    ax.set_xlim(-1, zm)
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.legend(loc="center right")
    return {"h3": float(H3.max()), "k2": float(k2.max()), "C1K": float((C1 * ellipk(k2)).max())}




def draw_gliding_vs_rolling(ax: Axes, glide, roll) -> None:
    """theta(t) of a gliding run ``glide`` (a :class:`tippetop.Trajectory`, black) and of the purely
    rolling run ``roll`` (a :class:`tippetop.RollingTrajectory`, orange dashed) from the same start.

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes.
    glide : Trajectory
        The gliding run.
    roll : RollingTrajectory
        The rolling run.
    """
    ax.plot(glide.t, glide.theta, color="k", lw=1.4, label="gliding")
    ax.plot(roll.t, roll.theta, color="tab:orange", lw=1.6, ls="--", label="rolling")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("θ (rad)")
