"""Figures of the Proposition 2 chapter: the minimum z_min(D) with the eps-intervals and the D
windows of Proposition 2 (local_min) around D1 and D0, and the sharpness of delta_-+ against eps."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from numpy.typing import ArrayLike

from ..integrals import boundary_values
from ..mett import z_min
from ..minimum import (
    D_near_D0,
    D_near_D1,
    delta_by_bisection,
    delta_minus,
    delta_minus_sharp,
    delta_plus,
    delta_plus_sharp,
)
from ..model import TippeTop, check_top
from ..validate import integer, real, reals

__all__ = ["WindowGeometry", "WindowsPlot", "draw_windows", "figure_sharpness", "figure_windows", "window_axes",
           "window_geometry"]

_BAND = "tab:green"
_PAPER = "tab:orange"
_SHARP = "tab:purple"


def window_axes(fig: Figure, **margins: float) -> tuple[Axes, Axes, Axes]:
    """The three axes of :class:`WindowsPlot` on ``fig``: the whole D range on top, zooms below.
    ``margins`` (left, right, bottom, top, hspace, wspace) go to the grid spec.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    **margins
        Keyword arguments of the grid spec.

    Returns
    -------
    tuple of matplotlib.axes._axes.Axes
        (whole range, zoom at D1, zoom at D0).
    """
    gs = fig.add_gridspec(2, 2, height_ratios=[1.1, 1.0], **margins)
    return fig.add_subplot(gs[0, :]), fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[1, 1])


@dataclass(frozen=True)
class WindowGeometry:
    """What :class:`WindowsPlot` draws for one (top, eps, lambda), in kg m^2 s^-1 (D) and z: the poles
    D1 < D0, the windows of Proposition 2 (local_min) ``w1`` around D1 and ``w0`` around D0 as
    (low, high), the sharp limits ``s1`` (two) and ``s0`` (one, or two when the lower-sign bound is
    finite), the zoom half-widths ``hl``, ``hr`` and the three D grids with z_min on them.

    Parameters
    ----------
    D1, D0 : float
        The poles D1 < D0 of the minimiser z_min(D).
    w1, w0 : tuple of float
        The windows of Proposition 2 around D1 and D0, as (low, high).
    s1, s0 : tuple of float
        The sharp limits at D1 (two) and at D0 (one, or two when the lower-sign bound is finite).
    hl, hr : float
        The half-widths of the zooms at D1 and D0.
    curves : tuple of tuple of numpy.ndarray
        (D grid, z_min on it) for the whole range, the zoom at D1 and the zoom at D0.
    """

    D1: float
    D0: float
    w1: tuple[float, float]
    w0: tuple[float, float]
    s1: tuple[float, ...]
    s0: tuple[float, ...]
    hl: float
    hr: float
    curves: tuple[tuple[np.ndarray, np.ndarray], ...]


def window_geometry(top: TippeTop, eps: float, lam: float, n: int = 240) -> WindowGeometry:
    """The numbers behind the windows figure: delta_-+ (:func:`tippetop.delta_minus`,
    :func:`tippetop.delta_plus`), their sharp versions, the D windows and z_min (:func:`tippetop.z_min`)
    on ``n`` points over the whole range and over each zoom (a few window widths around each pole).

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : float
        eps in (0, 1).
    lam : float
        Jellett's integral lambda > lambda_thres.
    n : int, optional
        Points per grid in [2, 10**5] (default 240).

    Returns
    -------
    WindowGeometry
        The numbers.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    n = integer("n", n, 2, 100_000)
    bv = boundary_values(top, lam)
    dm, dp = float(delta_minus(top, eps, lam)), float(delta_plus(top, eps, lam))
    sharp_l = [float(delta_minus_sharp(top, eps, lam, s)) for s in (1, -1)]
    sharp_r = [float(delta_plus_sharp(top, eps, lam, s)) for s in (1, -1)]
    w1 = (float(D_near_D1(top, lam, dm, -1)), float(D_near_D1(top, lam, dm, 1)))
    w0 = (float(D_near_D0(top, lam, dp, 1)), float(D_near_D0(top, lam, dp, -1)))
    s1 = (float(D_near_D1(top, lam, sharp_l[0], 1)), float(D_near_D1(top, lam, sharp_l[1], -1)))
    s0 = (float(D_near_D0(top, lam, sharp_r[0], 1)),)
    if np.isfinite(sharp_r[1]):
        s0 = (*s0, float(D_near_D0(top, lam, sharp_r[1], -1)))
    span = bv.D0 - bv.D1
    hl = 2.2 * max(w1[1] - bv.D1, bv.D1 - s1[1])
    hr = 2.2 * max(bv.D0 - w0[0], (s0[1] - bv.D0) if len(s0) > 1 else 0.0, bv.D0 - s0[0])
    grids = [np.linspace(bv.D1 - 0.08 * span, bv.D0 + 0.08 * span, n),
             np.linspace(bv.D1 - hl, bv.D1 + hl, n), np.linspace(bv.D0 - hr, bv.D0 + hr, n)]
    grids = [g[(g != bv.D0) & (g != bv.D1)] for g in grids]  # z_min is on a pole there
    z_all = z_min(top, np.concatenate(grids), lam)  # one vectorised z_min call
    cut = np.cumsum([len(g) for g in grids])[:-1]
    curves = tuple(zip(grids, np.split(z_all, cut)))
    return WindowGeometry(bv.D1, bv.D0, w1, w0, s1, s0, hl, hr, curves)


class WindowsPlot:
    """z_min(D) with the eps-intervals [-1, -1+eps], [1-eps, 1] (green), the windows
    |D - D1| < delta_-/(R(1+alpha)k), |D - D0| < delta_+/(R(1-alpha)k) of Proposition 2 (orange) and
    the sharp limits for each side (purple, dotted), on ``axes`` = (whole range, zoom at D1, zoom at
    D0), e.g. from :func:`window_axes`. ``with_key`` puts the colour :attr:`key` into the top title
    (the static figure leaves it to its caption).

    The zooms show the distance from the pole in units of eps, (1 + z_min)/eps near D1 and
    (1 - z_min)/eps near D0, so the eps-interval is [0, 1] there whatever eps is: the curve is in it
    exactly where it is below 1, and the y axes of the zooms do not change with the sliders.

    The artists are made once; :meth:`update` moves them (``set_data``, ``set_bounds``) and sets the
    x limits and the top title. That keeps a slider move of the Proposition 2 explorer to data changes
    and the one Agg draw, with no artists created or removed. Symbols are mathtext at the book's
    text size (:data:`tippetop.plotting.STYLE`).

    Parameters
    ----------
    axes : collections.abc.Sequence
        Three axes (whole range, zoom at D1, zoom at D0).
    n : int, optional
        Points per grid (default 240).
    with_key : bool, optional
        Put the colour key into the top title (default True).
    """

    scale = 1e4  # D is shown in units of 1e-4 kg m^2 s^-1

    #: the colour key, in the top title of the static figure and under the picture of the explorer
    key = "z_min(D) black, ε-intervals green, windows of Prop. 2 orange, sharp limits dotted purple"

    def __init__(self, axes: Sequence[Axes], n: int = 240, with_key: bool = True) -> None:
        self.axes = ax, axl, axr = tuple(axes)
        self.n = int(n)
        self.with_key = with_key
        self._windows, self._curves, self._poles = [], [], []
        for a in self.axes:
            a.set_autoscale_on(False)
            self._windows.append([a.add_patch(Rectangle((0, 0), 0, 1, transform=a.get_xaxis_transform(),
                                                        color=_PAPER, alpha=0.35, lw=0)) for _ in range(2)])
            (curve,) = a.plot([], [], color="k", lw=1.6)
            self._curves.append(curve)
            self._poles.append([a.axvline(0, color="0.4", lw=0.8, ls="--") for _ in range(2)])
            a.set_xlabel(r"$D$ / $10^{-4}$ kg m$^2$ s$^{-1}$")
        ytr = ax.get_yaxis_transform()
        self._bands = [ax.add_patch(Rectangle((0, 0), 1, 0, transform=ytr, color=_BAND, alpha=0.18, lw=0))
                       for _ in range(2)]
        for a in (axl, axr):
            a.axhspan(0, 1, color=_BAND, alpha=0.18, lw=0)
            a.set_ylim(-0.1, 2.2)
            a.set_yticks([0, 1, 2])
        ax.set_ylim(-1.05, 1.05)
        ax.set_yticks([-1, -0.5, 0, 0.5, 1])
        self._sharp = [[a.axvline(0, color=_SHARP, lw=1.2, ls=":") for _ in range(2)] for a in (axl, axr)]
        ax.set_ylabel(r"$z_{\min} = \cos\theta_{\min}$")
        axl.set_ylabel(r"$(1 + z_{\min})/\epsilon$")
        axr.set_ylabel(r"$(1 - z_{\min})/\epsilon$")
        # titles at a fixed height (y given): matplotlib otherwise measures the tick labels on every
        # draw to place them (about a tenth of the explorer's draw)
        axl.set_title(r"near $D_1$", y=1.0)
        axr.set_title(r"near $D_0$", y=1.0)
        ax.set_title(" ", y=1.0)

    def update(self, top: TippeTop, eps: float, lam: float) -> WindowGeometry:
        """Show ``top`` at ``eps`` and ``lam``; returns the :class:`WindowGeometry` drawn.

        Parameters
        ----------
        top : TippeTop
            The top.
        eps : float
            eps in (0, 1).
        lam : float
            Jellett's integral lambda > lambda_thres.

        Returns
        -------
        WindowGeometry
            What is drawn.

        Raises
        ------
        ValueError
            Bad input (:func:`window_geometry`).
        """
        geo = window_geometry(top, eps, lam, self.n)
        k = self.scale
        self._bands[0].set_bounds(0, -1, 1, eps)
        self._bands[1].set_bounds(0, 1 - eps, 1, eps)
        ys = (lambda z: z, lambda z: (1 + z) / eps, lambda z: (1 - z) / eps)
        for windows, curve, poles, (D, z), y in zip(self._windows, self._curves, self._poles, geo.curves, ys):
            for rect, (lo, hi) in zip(windows, (geo.w1, geo.w0)):
                rect.set_bounds(lo * k, 0, (hi - lo) * k, 1)
            curve.set_data(D * k, y(z))
            for line, d in zip(poles, (geo.D1, geo.D0)):
                line.set_xdata([d * k, d * k])
        for lines, xs in zip(self._sharp, (geo.s1, geo.s0)):
            for i, line in enumerate(lines):
                line.set_visible(i < len(xs))
                if i < len(xs):
                    line.set_xdata([xs[i] * k, xs[i] * k])
        ax, axl, axr = self.axes
        D_all = geo.curves[0][0]
        ax.set_xlim(D_all[0] * k, D_all[-1] * k)
        axl.set_xlim((geo.D1 - geo.hl) * k, (geo.D1 + geo.hl) * k)
        axr.set_xlim((geo.D0 - geo.hr) * k, (geo.D0 + geo.hr) * k)
        title = rf"$\epsilon = {eps:.3g}$, $\lambda = {lam / top.lambda_thres:.3g}\,\lambda_{{\rm thres}}$"
        ax.set_title(f"{title}\n{self.key}" if self.with_key else title)
        return geo


def draw_windows(axes: Sequence[Axes], top: TippeTop, eps: float, lam: float, n: int = 240,
                 with_key: bool = False) -> WindowsPlot:
    """Draw the windows figure of :class:`WindowsPlot` on ``axes`` once; returns the plot.

    Parameters
    ----------
    axes : collections.abc.Sequence
        Three axes (whole range, zoom at D1, zoom at D0).
    top : TippeTop
        The top.
    eps : float
        eps in (0, 1).
    lam : float
        Jellett's integral lambda > lambda_thres.
    n : int, optional
        Points per grid (default 240).
    with_key : bool, optional
        Put the colour key into the top title (default False).

    Returns
    -------
    WindowsPlot
        The plot.

    Raises
    ------
    ValueError
        Bad input (:func:`window_geometry`).
    """
    plot = WindowsPlot(axes, n, with_key=with_key)
    plot.update(top, eps, lam)
    return plot


def figure_windows(top: TippeTop | None = None, eps: float = 0.1, C: float = 2.0) -> Figure:
    """z_min(D) with the eps-intervals and the windows of Proposition 2 as a new Figure, for ``top``
    (Example 1 by default) and lambda = C lambda_thres.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    eps : float, optional
        eps in (0, 1) (default 0.1).
    C : float, optional
        C = lambda/lambda_thres > 1 (default 2).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    top = TippeTop.example1() if top is None else check_top(top)
    C = real("C", C, 1.0, 1e6, lo_open=True, hint="C = lambda/lambda_thres; Proposition 2 assumes lambda > lambda_thres")
    fig = Figure(figsize=(8.0, 6.0), layout="constrained")
    draw_windows(window_axes(fig), top, eps, C * top.lambda_thres)
    return fig


def figure_sharpness(top: TippeTop | None = None, C: float = 2.0, eps: ArrayLike | None = None,
                     eps_marks: ArrayLike = (0.003, 0.01, 0.03, 0.1, 0.3, 0.9)) -> Figure:
    """delta_- and delta_+ of Proposition 2 (lines) against eps, beside the largest delta keeping
    z_min in the eps-interval measured from z_min by bisection (markers), for both signs; lambda =
    C lambda_thres, ``top`` Example 1 by default.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    C : float, optional
        C = lambda/lambda_thres > 1 (default 2).
    eps : array_like, optional
        The eps of the lines, each in [1e-15, 1) (default 120 from 1e-3 to 0.95).
    eps_marks : array_like, optional
        The eps of the markers, each in [1e-15, 1).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    top = TippeTop.example1() if top is None else check_top(top)
    C = real("C", C, 1.0, 1e6, lo_open=True, hint="C = lambda/lambda_thres; Proposition 2 assumes lambda > lambda_thres")
    lam = C * top.lambda_thres
    e = np.geomspace(1e-3, 0.95, 120) if eps is None else reals("eps", eps, 1e-15, 1.0, hi_open=True, max_size=10_000)
    em = reals("eps_marks", eps_marks, 1e-15, 1.0, hi_open=True, max_size=100)
    fig = Figure(figsize=(8.0, 4.6), layout="constrained")
    axl, axr = fig.subplots(1, 2, sharey=False)
    for a, pole, paper, sharp in ((axl, "D1", delta_minus, delta_minus_sharp), (axr, "D0", delta_plus, delta_plus_sharp)):
        a.loglog(e, paper(top, e, lam), color=_PAPER, lw=2.2, label=r"the paper's $\delta_-$, $\delta_+$ (sharp for sign $+1$)")
        lower = sharp(top, e, lam, -1)
        fin = np.isfinite(lower)
        a.loglog(e[fin], lower[fin], color=_SHARP, lw=1.4, ls="--", label=r"sharp bound for sign $-1$")
        for sign, mk in ((1, "o"), (-1, "s")):
            got = delta_by_bisection(top, em, lam, pole, sign)
            f = np.isfinite(got)
            a.loglog(em[f], got[f], mk, mfc="none", color="k", label=f"from $z_{{\\min}}$, sign ${sign:+d}$")
        a.set_xlabel(r"$\epsilon$")
        a.set_title(f"near ${pole[0]}_{pole[1]}$")
        a.grid(True, which="major", alpha=0.3)
    axl.set_ylabel(r"largest $\delta$ / kg m$^3$ s$^{-1}$")
    fig.legend(*axl.get_legend_handles_labels(), loc="outside lower center", ncols=2)
    return fig
