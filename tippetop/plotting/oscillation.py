"""Fig. 3 (quadplot) and the pictures of the oscillation chapter (Section 5): theta(t) in its
nutational band, D(t) and E~(t) against their boundary values, closed orbits of (dyn_sys_theta),
the symmetry axis on the unit sphere (a picture and a JavaScript animation) and the inversion
times against mu and lambda/lambda_thres."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

import matplotlib
import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..dynamics import Trajectory
from ..integrals import boundary_values
from ..oscillation import InversionRow, Orbit, nutational_band
from ..runs import check_run
from ..validate import ArgumentError
from . import smallest_text_px

__all__ = [
    "animate_sphere",
    "draw_band",
    "figure3",
    "figure_band",
    "figure_boundary_values",
    "figure_inversion_times",
    "figure_orbits",
    "figure_sphere",
]

Band = tuple[np.ndarray, np.ndarray]


def _new(figsize: tuple[float, float], dpi: int = 100) -> Figure:
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


#: what :func:`figure3` reads from each of its runs (:func:`tippetop.runs.check_run` checks them)
_FIGURE3_FIELDS = ("t", "theta", "theta_dot", "omega3", "mu")


def _check_runs(runs: object) -> tuple[Trajectory, Trajectory]:
    """The two runs of :func:`figure3`, each with the fields it reads, else an ArgumentError naming
    ``runs`` (not a pair) or ``runs[0]``, ``runs[1]`` (a run lacking a field), with what was given."""
    if isinstance(runs, (str, bytes)) or not isinstance(runs, Sequence) or len(runs) != 2:
        raise ArgumentError("runs", "a pair of runs (Example 1's, Cohen's), such as Trajectory objects", runs)
    ex1, coh = (check_run(run, _FIGURE3_FIELDS, name=f"runs[{k}]") for k, run in enumerate(runs))
    return ex1, coh


def figure3(runs: Sequence[Trajectory]) -> Figure:
    """Fig. 3 (quadplot) as a new Figure: (t, theta(t)) left and (theta, theta_dot) right, for
    Example 1's top (a, b) and Cohen's (c, d): ``runs`` is that pair of runs, as
    :func:`tippetop.oscillation.figure3_runs` returns it.

    Parameters
    ----------
    runs : collections.abc.Sequence
        The two runs (Example 1's, Cohen's): :class:`~tippetop.Trajectory` objects, or any runs with
        the fields ``t``, ``theta``, ``theta_dot``, ``omega3`` and ``mu``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        ``runs`` is not a pair, or one of its runs lacks one of those fields (an
        :class:`~tippetop.validate.ArgumentError`, naming ``runs[0]`` or ``runs[1]`` and the fields it lacks).
    """
    ex1, coh = _check_runs(runs)
    fig = _new((9.0, 6.4))
    axs = fig.subplots(2, 2)
    for row, (tr, name) in enumerate(((ex1, "Example 1"), (coh, "Cohen"))):
        left, right = axs[row]
        left.plot(tr.t, tr.theta, color="k", lw=0.6)
        left.set_xlabel("t (s)")
        left.set_ylabel(r"$\theta$ (rad)")
        left.set_ylim(0, 3.3)
        left.set_xlim(tr.t[0], tr.t[-1])
        right.plot(tr.theta, tr.theta_dot, color="k", lw=0.3)
        right.set_xlabel(r"$\theta$ (rad)")
        right.set_ylabel(r"$\dot\theta$ (rad/s)")
        right.set_xlim(0, 3.3)
        for ax, letter in ((left, "abcd"[2 * row]), (right, "abcd"[2 * row + 1])):
            ax.set_title(f"{letter}: {name}, " + rf"$\mu$ = {tr.mu:g}, $\omega_3(0)$ = {tr.omega3[0]:g} rad/s",
                         fontsize=11, loc="left")
    return fig


def draw_band(ax, traj: Trajectory, band: Band | None = None, *, lw: float = 0.5) -> None:
    """Draw theta(t) and its nutational band [theta_-(t), theta_+(t)] on ``ax``.

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes.
    traj : Trajectory
        The run.
    band : tuple of numpy.ndarray, optional
        Its band (theta_minus, theta_plus) (default :func:`~tippetop.nutational_band` of the run).
    lw : float, optional
        Line width of theta(t) (default 0.5).
    """
    th_m, th_p = nutational_band(traj) if band is None else band
    ax.fill_between(traj.t, th_m, th_p, color="tab:orange", alpha=0.35, lw=0, label=r"band $[\theta_-,\theta_+]$")
    ax.plot(traj.t, traj.theta, color="k", lw=lw, label=r"$\theta(t)$")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\theta$ (rad)")
    ax.set_xlim(traj.t[0], traj.t[-1])


def figure_band(runs: Sequence[tuple[Trajectory, Band, str]], zoom: tuple[float, float] | None = (0.0, 4.0)) -> Figure:
    """theta(t) inside its nutational band for each (run, band, title); with ``zoom`` = (t0, t1) a
    second row magnifies that time window (where the band is thin).

    Parameters
    ----------
    runs : collections.abc.Sequence
        (run, band, title) for each column.
    zoom : tuple of float, optional
        (t0, t1) of the second row, s (default (0, 4); None: no second row).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    nrow = 1 if zoom is None else 2
    fig = _new((4.6 * len(runs), 3.0 * nrow))
    axs = np.atleast_2d(fig.subplots(nrow, len(runs), squeeze=False))
    for j, (tr, band, title) in enumerate(runs):
        draw_band(axs[0, j], tr, band)
        axs[0, j].set_title(title, fontsize=11)
        axs[0, j].legend(loc="upper left", fontsize=11)
        if zoom is not None:
            draw_band(axs[1, j], tr, band, lw=0.4)
            sel = (tr.t >= zoom[0]) & (tr.t <= zoom[1])
            axs[1, j].set_xlim(*zoom)
            axs[1, j].set_ylim(0, 1.1 * float(np.max(band[1][sel])))
            axs[1, j].set_title(rf"{title}: ${zoom[0]:g} \leq t \leq {zoom[1]:g}$ s", fontsize=11)
    return fig


def figure_boundary_values(runs: Sequence[tuple[Trajectory, str]]) -> Figure:
    """D(t) and E~(t) of each (run, title), with the boundary values D0, D1 and E~0, E~1 of its lambda.

    Parameters
    ----------
    runs : collections.abc.Sequence
        (run, title) for each column.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig = _new((4.6 * len(runs), 5.2))
    axs = fig.subplots(2, len(runs), squeeze=False)
    for j, (tr, title) in enumerate(runs):
        bv = boundary_values(tr.top, float(tr.jellett[0]))
        a, b = axs[0, j], axs[1, j]
        a.plot(tr.t, tr.routh * 1e4, color="k", lw=0.7, label=r"$D(t)$")
        a.axhline(bv.D0 * 1e4, color="tab:blue", ls="--", lw=1, label=r"$D_0$")
        a.axhline(bv.D1 * 1e4, color="tab:red", ls="--", lw=1, label=r"$D_1$")
        a.set_ylabel(r"$D$ ($10^{-4}$ kg m$^2$/s)")
        a.set_title(title, fontsize=11)
        a.legend(fontsize=11)
        b.plot(tr.t, tr.modified_energy * 1e3, color="k", lw=0.7, label=r"$\tilde E(t)$")
        b.axhline(bv.E0 * 1e3, color="tab:blue", ls="--", lw=1, label=r"$\tilde E_0$")
        b.axhline(bv.E1 * 1e3, color="tab:red", ls="--", lw=1, label=r"$\tilde E_1$")
        b.set_ylabel(r"$\tilde E$ (mJ)")
        b.set_xlabel("t (s)")
        b.legend(fontsize=11)
        for ax in (a, b):
            ax.set_xlim(tr.t[0], tr.t[-1])
    return fig


def figure_orbits(groups: Sequence[tuple[Sequence[Orbit], str]], traj: Trajectory | None = None,
                  window: tuple[float, float] | None = None) -> Figure:
    """Closed orbits of (dyn_sys_theta) in the (theta, theta_dot) plane, one panel per (orbits,
    title); with ``traj`` and ``window`` the last panel also shows the run over that time window.

    Parameters
    ----------
    groups : collections.abc.Sequence
        (orbits, title) for each panel, the orbits from :func:`~tippetop.closed_orbit`.
    traj : Trajectory, optional
        A run shown in the last panel.
    window : tuple of float, optional
        (t0, t1) of the run shown, s.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig = _new((4.6 * len(groups), 5.6))
    axs = fig.subplots(1, len(groups), squeeze=False)[0]
    for ax, (orbits, title) in zip(axs, groups, strict=True):
        for k, o in enumerate(orbits):
            ax.plot(o.theta, o.y, lw=1.2, color=f"C{k}", label=rf"$\tilde E$ = {o.E_tilde * 1e3:.4f} mJ")
        ax.set_xlabel(r"$\theta$ (rad)")
        ax.set_ylabel(r"$y = \dot\theta$ (rad/s)")
        ax.set_title(title, fontsize=11)
    if traj is not None and window is not None:
        sel = (traj.t >= window[0]) & (traj.t <= window[1])
        axs[-1].plot(traj.theta[sel], traj.theta_dot[sel], color="k", lw=0.5, alpha=0.6,
                     label=rf"the run, ${window[0]:g} \leq t \leq {window[1]:g}$ s")
    for ax in axs:
        ax.legend(fontsize=11, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2, frameon=False)
    return fig


def _sphere(ax) -> None:
    u = np.linspace(0, 2 * np.pi, 25)
    v = np.linspace(0, np.pi, 13)
    ax.plot_wireframe(np.outer(np.cos(u), np.sin(v)), np.outer(np.sin(u), np.sin(v)),
                      np.outer(np.ones_like(u), np.cos(v)), color="0.8", lw=0.4)
    ax.set_box_aspect((1, 1, 1), zoom=1.3)
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_zlim(-1, 1)
    ax.set_axis_off()
    ax.text(0, 0, 1.12, "N", ha="center")
    ax.text(0, 0, -1.22, "S", ha="center")


def _circle(theta: float, n: int = 60) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    u = np.linspace(0, 2 * np.pi, n)
    return math.sin(theta) * np.cos(u), math.sin(theta) * np.sin(u), np.full(n, math.cos(theta))


def figure_sphere(traj: Trajectory, band: Band, times: Sequence[float]) -> Figure:
    """The tip of the symmetry axis 3-hat(t) on the unit sphere, with the band's boundary circles
    theta = theta_-(t_k), theta_+(t_k) at the given ``times`` (coloured by time).

    Parameters
    ----------
    traj : Trajectory
        The run.
    band : tuple of numpy.ndarray
        Its band (theta_minus, theta_plus).
    times : collections.abc.Sequence
        The times t_k, s.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig = _new((6.0, 6.0))
    ax = fig.add_subplot(projection="3d")
    _sphere(ax)
    e3 = traj.axis()
    step = max(1, traj.t.size // 6000)
    ax.plot(*e3[:, ::step], color="k", lw=0.3, alpha=0.6)
    idx = np.searchsorted(traj.t, np.asarray(times, dtype=float))
    idx = np.clip(idx, 0, traj.t.size - 1)
    cmap = matplotlib.colormaps["viridis"]
    for k, i in enumerate(idx):
        c = cmap(k / max(1, len(idx) - 1))
        for th in (band[0][i], band[1][i]):
            ax.plot(*_circle(float(th)), color=c, lw=1.4)
        ax.text(*(1.08 * e3[:, i]), f"{traj.t[i]:.1f} s", color=c, fontsize=11)
    ax.view_init(elev=12, azim=-60)
    ax.set_title(r"$\hat{\mathbf{3}}(t)$ on $S^2$ and the band at a few times", fontsize=11)
    return fig


def animate_sphere(traj: Trajectory, band: Band, *, frames: int = 80, t_span: tuple[float, float] | None = None,
                   trail: float = 0.4, dpi: int = 80, size: float = 5.0,
                   alt: str = "The symmetry axis of the tippe top moving on the unit sphere with its nutational band") -> str:
    """An HTML/JavaScript animation (matplotlib ``to_jshtml``, frames embedded as JPEG; no kernel and
    no network request: the CDN link of the buttons is dropped) of 3-hat(t) on the unit sphere with the current nutational band: ``frames``
    frames evenly spaced over ``t_span`` (default the whole run), the last ``trail`` seconds of the
    path drawn; ``alt`` is the frames' alternative text. Returns the HTML string.

    Parameters
    ----------
    traj : Trajectory
        The run.
    band : tuple of numpy.ndarray
        Its band (theta_minus, theta_plus).
    frames : int, optional
        Number of frames in [2, 400] (default 80).
    t_span : tuple of float, optional
        (t0, t1) inside the run, s (default the whole run).
    trail : float, optional
        Length of the path drawn, s (default 0.4).
    dpi : int, optional
        Resolution of the frames (default 80).
    size : float, optional
        Size of the frames, inches (default 5).
    alt : str, optional
        The frames' alternative text.

    Returns
    -------
    str
        The HTML.

    Raises
    ------
    ValueError
        ``frames`` or ``t_span`` outside its range.
    """
    if not (isinstance(frames, int) and 2 <= frames <= 400):
        raise ValueError(f"frames must be an integer in [2, 400]; got frames={frames!r}")
    t0, t1 = (float(traj.t[0]), float(traj.t[-1])) if t_span is None else map(float, t_span)
    if not (traj.t[0] <= t0 < t1 <= traj.t[-1]):
        raise ValueError(f"t_span must satisfy {traj.t[0]!r} <= t0 < t1 <= {traj.t[-1]!r}; got t_span={t_span!r}")
    fig = _new((size, size), dpi=dpi)
    fig.set_layout_engine("none")
    ax = fig.add_axes((0, 0, 1, 1), projection="3d")
    _sphere(ax)
    ax.view_init(elev=12, azim=-60)
    e3 = traj.axis()
    idx = np.searchsorted(traj.t, np.linspace(t0, t1, frames))
    idx = np.clip(idx, 0, traj.t.size - 1)
    path, = ax.plot([], [], [], color="k", lw=0.6)
    lo, = ax.plot([], [], [], color="tab:orange", lw=1.6)
    hi, = ax.plot([], [], [], color="tab:orange", lw=1.6)
    tip, = ax.plot([], [], [], "o", color="tab:red", ms=4)
    label = ax.text2D(0.03, 0.95, "", transform=ax.transAxes, fontsize=11)
    dt = float(np.median(np.diff(traj.t)))
    ntrail = max(2, int(trail / dt))

    def draw(k: int):
        i = int(idx[k])
        j = max(0, i - ntrail)
        path.set_data_3d(*e3[:, j : i + 1])
        lo.set_data_3d(*_circle(float(band[0][i])))
        hi.set_data_3d(*_circle(float(band[1][i])))
        tip.set_data_3d(e3[0, i : i + 1], e3[1, i : i + 1], e3[2, i : i + 1])
        label.set_text(f"t = {traj.t[i]:4.1f} s   θ = {traj.theta[i]:.2f} rad")
        return path, lo, hi, tip, label

    anim = FuncAnimation(fig, draw, frames=frames, interval=100, blit=False)
    # JPEG frames: a 400 px frame of the sphere is about 70 kB as PNG (80 frames, 5.4 MB of HTML) and 20 kB as JPEG
    with matplotlib.rc_context({"animation.frame_format": "jpeg"}):
        html = _offline(anim.to_jshtml(default_mode="once"))
    # the frames' smallest text (pixels of a frame), for the site's test of text sizes (as Tippetop-Text in a PNG)
    draw(0)
    html = html.replace('<div class="animation"', f'<div class="animation" data-tippetop-text="minpx='
                        f'{smallest_text_px(fig):.2f}"', 1)
    alt_attr = alt.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
    return re.sub(r"<img\b(?![^>]*\balt=)", f'<img alt="{alt_attr}"', html)


#: the animation buttons' Font Awesome icons as characters that DejaVu Sans (Debian's fonts-dejavu-core,
#: the fallback of a system without other fonts) has: the media-control symbols U+23ED-23F8 are not in
#: it and would draw as empty boxes
_ICONS = {"fa fa-minus": "\u2212", "fa fa-fast-backward": "|\u25c0\u25c0", "fa fa-step-backward": "|\u25c0",
          "fa fa-play fa-flip-horizontal": "\u25c0", "fa fa-pause": "\u275a\u275a", "fa fa-play": "\u25b6",
          "fa fa-step-forward": "\u25b6|", "fa fa-fast-forward": "\u25b6\u25b6|", "fa fa-plus": "+"}


def _offline(html: str) -> str:
    """matplotlib's JavaScript animation without its one network request: the Font Awesome
    stylesheet link is dropped and the button icons become Unicode symbols."""
    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", html)
    return re.sub(r'<i class="(fa [^"]+)"></i>', lambda m: _ICONS.get(m.group(1), m.group(1)), html)


def figure_inversion_times(rows_mu: Sequence[InversionRow], rows_lam: Sequence[InversionRow]) -> Figure:
    """Inversion times against mu (left) and against lambda/lambda_thres (right): t_inverted,
    t_half and duration = t_inverted - t_min; runs that lost contact are marked at their loss time.

    Parameters
    ----------
    rows_mu : collections.abc.Sequence
        The :class:`~tippetop.InversionRow` rows of the scan over mu.
    rows_lam : collections.abc.Sequence
        The rows of the scan over lambda/lambda_thres.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig = _new((9.2, 3.8))
    axs = fig.subplots(1, 2)
    for ax, rows, key, xlabel in ((axs[0], rows_mu, "mu", r"$\mu$"),
                                  (axs[1], rows_lam, "lam_ratio", r"$\lambda/\lambda_{\mathrm{thres}}$")):
        ok = [r for r in rows if r.times is not None]
        lost = [r for r in rows if r.times is None]
        x = [getattr(r, key) for r in ok]
        ax.plot(x, [r.times.t_inverted for r in ok], "o-", label=r"$t_{\mathrm{inv}}$: $\theta \geq \pi - 0.1$")
        ax.plot(x, [r.times.t_half for r in ok], "s-", label=r"$t_{1/2}$: $\theta \geq \pi/2$")
        ax.plot(x, [r.times.duration for r in ok], "^-", label=r"$t_{\mathrm{inv}} - t_{\min}$")
        if lost:
            ax.plot([getattr(r, key) for r in lost], [r.lost_contact_at for r in lost], "x", color="tab:red",
                    ms=8, mew=2, label=r"$g_n = 0$ before inverting (time)")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("time (s)")
        ax.set_ylim(bottom=0)
        ax.legend()
    axs[0].set_title(rf"Example 1, $\omega_3(0)$ = {rows_mu[0].omega3_0:g} rad/s", fontsize=11)
    axs[1].set_title(rf"Example 1, $\mu$ = {rows_lam[0].mu:g}", fontsize=11)
    return fig
