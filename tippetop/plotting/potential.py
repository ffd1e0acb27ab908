"""Figures of the main-equation and Proposition 1 chapters: Fig. 2 (ab_diagram), the deforming potential
V(z, D, lambda) with z_min and the eps-neighbourhoods of the poles, the track of z_min as D goes from
D0 to D1, q(z) of Proposition 1, and the map of the algebraic-potential convexity scan."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..integrals import boundary_values
from ..mett import ConvexityScan, a_param, b_param, convexity_q, potential, z_min
from ..model import TippeTop, check_open_interval, check_positive
from ..validate import MAX_MAGNITUDE, real, reals
from . import _check_axes

__all__ = [
    "convexity_map",
    "convexity_maps",
    "draw_potential",
    "draw_q",
    "figure2",
    "potential_family",
    "zmin_track",
]

_Z = np.cos(np.linspace(1e-4, np.pi - 1e-4, 801))[::-1]


def figure2(top: TippeTop, lam: float) -> Figure:
    """Fig. 2 (ab_diagram): the line b + alpha a = lambda gamma alpha in the (a, b) plane, the segment
    D1 <= D <= D0 on it, and the lines b = a (D = D1) and b = -a (D = D0). Needs a rational top.

    Parameters
    ----------
    top : TippeTop
        A rational top.
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        A non-rational top or lam <= 0.
    """
    lam = check_positive("lam", lam)
    bv = boundary_values(top, lam)
    fig = Figure(figsize=(8.0, 4.4), layout="constrained")
    ax = fig.add_subplot()
    D = np.linspace(bv.D1, bv.D0, 2)
    a_seg, b_seg = a_param(top, D, lam), b_param(top, D, lam)
    span = 1.6 * float(np.max(np.abs(np.concatenate([a_seg, b_seg]))))
    a_line = np.linspace(-span, span, 2)
    ax.plot(a_line, a_line, color="tab:blue", lw=1.2, label="$b = a$ ($D = D_1$)")
    ax.plot(a_line, -a_line, color="tab:green", lw=1.2, label="$b = -a$ ($D = D_0$)")
    ax.plot(a_line, lam * top.gamma * top.alpha - top.alpha * a_line, color="0.5", ls="--", lw=1,
            label=r"$b + \alpha a = \lambda\gamma\alpha$")
    ax.plot(a_seg, b_seg, color="tab:red", lw=2.5, label=r"$D_1 \leq D \leq D_0$")
    ax.plot(a_seg[1], b_seg[1], "o", color="tab:green")
    ax.annotate("$D_0$", (a_seg[1], b_seg[1]), textcoords="offset points", xytext=(6, 6))
    ax.plot(a_seg[0], b_seg[0], "o", color="tab:blue")
    ax.annotate("$D_1$", (a_seg[0], b_seg[0]), textcoords="offset points", xytext=(6, -14))
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlim(-span, span)
    ax.set_ylim(-span, span)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$a$  (kg m$^3$ s$^{-1}$)")
    ax.set_ylabel(r"$b$  (kg m$^3$ s$^{-1}$)")
    ax.ticklabel_format(style="sci", scilimits=(-3, 3))
    ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5))
    return fig


def draw_potential(ax: Axes, top: TippeTop, D: float, lam: float, eps: float = 0.1) -> float:
    """Draw V(z, D, lambda) over (-1, 1) with z_min, the levels E~0 and E~1 and the eps-neighbourhoods
    [-1, -1 + eps], [1 - eps, 1] of the poles; return z_min (+-1 when D is D0 or D1 itself).

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes.
    top : TippeTop
        The top.
    D : float
        Routh's integral D in [D1, D0].
    lam : float
        Jellett's integral lambda > 0.
    eps : float, optional
        eps in (0, 1) (default 0.1).

    Returns
    -------
    float
        z_min.

    Raises
    ------
    ValueError
        ``ax`` is not an Axes, or bad input.
    """
    _check_axes(ax)
    eps = check_open_interval("eps", eps, 0.0, 1.0)
    bv = boundary_values(top, lam)
    V = potential(top, _Z, D, lam)
    if D == bv.D0:
        zm = 1.0
    elif D == bv.D1:
        zm = -1.0
    else:
        zm = float(z_min(top, D, lam))
    lo = min(float(V.min()), bv.E1, bv.E0)
    hi = max(bv.E0, bv.E1)
    pad = 0.15 * (hi - lo)
    ax.axvspan(-1, -1 + eps, color="tab:blue", alpha=0.12, lw=0)
    ax.axvspan(1 - eps, 1, color="tab:green", alpha=0.12, lw=0)
    ax.plot(_Z, V, color="k", lw=1.6)
    ax.axhline(bv.E0, color="tab:green", ls=":", lw=1)
    ax.axhline(bv.E1, color="tab:blue", ls=":", lw=1)
    ax.text(-0.98, bv.E0, r"$\tilde E_0$", color="tab:green", va="bottom")
    ax.text(-0.98, bv.E1, r"$\tilde E_1$", color="tab:blue", va="bottom")
    vm = float(potential(top, np.clip(zm, -1 + 1e-12, 1 - 1e-12), D, lam))
    ax.plot([zm], [vm], "o", color="tab:red", zorder=5)
    ax.annotate(r"$z_{\min}$" + f" = {zm:.4f}", (zm, vm), textcoords="offset points", xytext=(0, -16),
                ha="center", color="tab:red")
    ax.set_xlim(-1, 1)
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel(r"$z = \cos\theta$")
    ax.set_ylabel(r"$V(z, D, \lambda)$  (J)")
    return zm


def potential_family(top: TippeTop, lam: float, fractions: Sequence[float] = (0.02, 0.2, 0.4, 0.6, 0.8, 0.98),
                     eps: float = 0.1) -> Figure:
    """V(z, D, lambda) for D = D0 - s (D0 - D1), s in ``fractions`` (each in (0, 1)), with z_min marked:
    the potential deforming as D goes from D0 to D1.

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda > 0.
    fractions : collections.abc.Sequence, optional
        The s of each curve, each in (0, 1), at most 100.
    eps : float, optional
        eps in (0, 1) (default 0.1).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    lam = check_positive("lam", lam)
    eps = check_open_interval("eps", eps, 0.0, 1.0)
    bv = boundary_values(top, lam)
    fr = reals("fractions", fractions, 0.0, 1.0, lo_open=True, hi_open=True, max_size=100)
    D = bv.D0 - fr * (bv.D0 - bv.D1)
    V = potential(top, _Z, D[:, None], lam)
    zm = z_min(top, D, lam)
    fig = Figure(figsize=(8.0, 4.2), layout="constrained")
    ax = fig.add_subplot()
    ax.axvspan(-1, -1 + eps, color="tab:blue", alpha=0.12, lw=0)
    ax.axvspan(1 - eps, 1, color="tab:green", alpha=0.12, lw=0)
    colors = [(1 - s, 0.2, s) for s in fr]
    for k in range(len(fr)):
        ax.plot(_Z, V[k], color=colors[k], lw=1.4, label=f"{fr[k]:.2f}")
    ax.plot(zm, potential(top, zm, D, lam), "o", color="k", ms=4, label=r"$z_{\min}$")
    lo = float(V.min())
    hi = max(bv.E0, bv.E1)
    ax.set_ylim(lo - 0.1 * (hi - lo), hi + 0.15 * (hi - lo))
    ax.set_xlim(-1, 1)
    ax.set_xlabel(r"$z = \cos\theta$")
    ax.set_ylabel(r"$V(z, D, \lambda)$  (J)")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), title=r"$s = (D_0-D)/(D_0-D_1)$")
    return fig


def zmin_track(top: TippeTop, lam: float, eps: float = 0.1) -> Figure:
    """z_min(D, lambda) against s = (D0 - D)/(D0 - D1) in (0, 1), with the eps-neighbourhoods of the poles.

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda > 0.
    eps : float, optional
        eps in (0, 1) (default 0.1).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    lam = check_positive("lam", lam)
    eps = check_open_interval("eps", eps, 0.0, 1.0)
    bv = boundary_values(top, lam)
    s = np.concatenate([np.geomspace(1e-6, 1e-2, 40), np.linspace(1e-2, 1 - 1e-2, 200)[1:-1],
                        1 - np.geomspace(1e-2, 1e-6, 40)])
    zm = z_min(top, bv.D0 - s * (bv.D0 - bv.D1), lam)
    fig = Figure(figsize=(6.4, 3.6), layout="constrained")
    ax = fig.add_subplot()
    ax.axhspan(1 - eps, 1, color="tab:green", alpha=0.12, lw=0)
    ax.axhspan(-1, -1 + eps, color="tab:blue", alpha=0.12, lw=0)
    ax.plot(s, zm, color="k")
    ax.set_xlim(0, 1)
    ax.set_ylim(-1.02, 1.02)
    ax.set_xlabel(r"$(D_0 - D)/(D_0 - D_1)$")
    ax.set_ylabel(r"$z_{\min}$")
    ax.text(0.3, 1 - eps / 2, rf"$[1-\epsilon, 1]$, $\epsilon$ = {eps:g}", va="center", fontsize=11)
    ax.text(0.6, -1 + eps / 2, r"$[-1, -1+\epsilon]$", va="center", fontsize=11)
    return fig


def draw_q(ax: Axes, a: float, b: float) -> float:
    """Draw q(z) of Proposition 1 on [-1, 1] with its minimum; return min q on the plotted grid.

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes.
    a, b : float
        The coefficients, finite.

    Returns
    -------
    float
        min q on the grid.

    Raises
    ------
    ValueError
        ``ax`` is not an Axes, or bad input.
    """
    _check_axes(ax)
    a, b = real("a", a, -MAX_MAGNITUDE, MAX_MAGNITUDE), real("b", b, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    z = np.linspace(-1, 1, 401)
    q = convexity_q(a, b, z)
    i = int(np.argmin(q))
    ax.plot(z, q, color="k", lw=1.6)
    ax.axhline(0, color="tab:red", lw=0.8)
    ax.plot([z[i]], [q[i]], "o", color="tab:red")
    ax.set_xlim(-1, 1)
    top = max(float(q.max()), 1e-12)
    ax.set_ylim(-0.08 * top, 1.08 * top)
    ax.set_xlabel("$z$")
    ax.set_ylabel("$q(z)$")
    return float(q[i])


def _draw_convexity(ax: Axes, scans: Sequence[ConvexityScan], legend: bool) -> None:
    al = np.array([s.alpha for s in scans])
    ga = np.array([s.gamma for s in scans])
    cv = np.array([s.convex for s in scans])
    nc = np.array([s.nonconvex for s in scans])
    x = np.linspace(0, 1, 101)
    ax.plot(x, 1 - x, color="0.4", lw=1)
    ax.plot(x, 1 + x, color="0.4", lw=1)
    ax.plot(x, 1 - x**2, color="0.4", lw=1, ls="--", label=r"$\gamma = 1-\alpha^2$")
    ax.axhline(1, color="0.4", lw=0.8, ls=":")
    ax.plot(al[cv], ga[cv], "o", color="tab:green", ms=4, label="convex")
    ax.plot(al[nc], ga[nc], "x", color="tab:red", ms=6, mew=1.5, label="not convex")
    und = ~cv & ~nc
    if np.any(und):
        ax.plot(al[und], ga[und], "o", mfc="none", color="0.3", ms=4, label="undecided")
    ax.set_xlabel(r"$\alpha$")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 2)
    if legend:
        ax.legend(loc="upper left", fontsize=11)


def convexity_map(scans: Sequence[ConvexityScan], title: str = "") -> Figure:
    """Scatter of the scanned tops in the (alpha, gamma) plane: convex on the inversion range (filled),
    not convex (cross), undecided (open); the lines gamma = 1 -+ alpha, 1 - alpha^2 and gamma = 1.

    Parameters
    ----------
    scans : collections.abc.Sequence
        The :class:`~tippetop.ConvexityScan` of each top, at least one.
    title : str, optional
        The title (default none).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        ``scans`` is empty.
    """
    if len(scans) == 0:
        raise ValueError("scans must not be empty")
    fig = Figure(figsize=(5.6, 4.4), layout="constrained")
    ax = fig.add_subplot()
    _draw_convexity(ax, scans, legend=True)
    ax.set_ylabel(r"$\gamma = I_1/I_3$")
    if title:
        ax.set_title(title)
    return fig


def convexity_maps(sweeps: Mapping[float, Sequence[ConvexityScan]]) -> Figure:
    """One :func:`convexity_map` panel per sigma of ``sweeps`` (sigma -> scans), side by side with a
    shared gamma axis, each titled with its sigma and its count of non-convex tops.

    Parameters
    ----------
    sweeps : collections.abc.Mapping
        sigma -> the :class:`~tippetop.ConvexityScan` list of each top, none empty.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        ``sweeps`` is empty or maps a sigma to no scans.
    """
    if len(sweeps) == 0 or any(len(s) == 0 for s in sweeps.values()):
        raise ValueError("sweeps must map each sigma to a non-empty list of scans")
    fig = Figure(figsize=(8.0, 4.4), layout="constrained")
    axes = fig.subplots(1, len(sweeps), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, (sigma, scans) in zip(axes, sweeps.items()):
        _draw_convexity(ax, scans, legend=False)
        ax.set_xticks([0, 0.5, 1])
        ax.set_title(rf"$\sigma$ = {sigma:g}: {sum(s.nonconvex for s in scans)} not convex")
    axes[0].set_ylabel(r"$\gamma = I_1/I_3$")
    handles, labels = {}, {}
    for ax in axes:  # one legend for all panels, below them
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    del labels
    fig.legend(list(handles.values()), list(handles), loc="outside lower center", ncol=len(handles))
    return fig
