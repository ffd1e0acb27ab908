"""Fig. 1 (TT_diagram_3): the tippe top, its centre of mass, the contact point A, the vector a
and the frames, drawn from a :class:`~tippetop.TippeTop` and an inclination theta; and the four
panels of a simulated run (:func:`figure_run`).

The points and vectors of Fig. 1 carry a ``gid`` ("O", "CM", "A", "sphere", "ground", "e3",
"e1", "z", "a"), and :func:`drawn_geometry` reads their coordinates back from the artists, so a
check can compare what is drawn with the geometry of Section 2 computed on its own."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Arc, Circle, FancyArrowPatch

from ..model import TippeTop, check_open_interval, check_top
from ..validate import ArgumentError, real
from . import _check_axes

__all__ = ["draw_top", "drawn_geometry", "figure1", "figure_run"]


def _arrow(ax, start, vec, color, label=None, label_at=1.12, gid=None, **kw):
    start = np.asarray(start, float)
    end = start + np.asarray(vec, float)
    # shrinkA = shrinkB = 0: the arrow starts exactly at ``start`` and its tip is exactly ``end``
    ax.add_patch(FancyArrowPatch(tuple(start), tuple(end), arrowstyle="-|>", mutation_scale=14, color=color, lw=1.6,
                                 shrinkA=0.0, shrinkB=0.0, gid=gid, **kw))
    if label:
        pos = start + label_at * np.asarray(vec, float)
        ax.text(pos[0], pos[1], label, color=color, ha="center", va="center", fontsize=12)


def figure1(top: TippeTop | None = None, theta: float = 0.6) -> Figure:
    """Fig. 1 (TT_diagram_3) as a new Figure: the top ``top`` (Example 1 by default) at inclination ``theta``.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    theta : float, optional
        Inclination in [0, pi], rad (default 0.6).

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
    fig = Figure(figsize=(6.4, 4.6), layout="constrained")
    draw_top(fig.add_subplot(), top.alpha, theta)
    return fig


def draw_top(ax, alpha: float, theta: float) -> None:
    """Draw Fig. 1 on ``ax``: the sphere of radius R resting at A, centre O, CM offset alpha R from O along
    the symmetry axis 3-hat (inclined by ``theta`` from z-hat), a = R(alpha 3-hat - z-hat), and the
    frames (X, Z), (x, z) and (1, 3); 2-hat points into the page.

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes.
    alpha : float
        Centre-of-mass offset in (0, 1).
    theta : float
        Inclination in [0, pi], rad.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    _check_axes(ax)
    theta = real("theta", theta, 0.0, math.pi)
    R, a = 1.0, check_open_interval("alpha", alpha, 0.0, 1.0)  # drawn in units of R
    e3 = np.array([math.sin(theta), math.cos(theta)])
    e1 = np.array([math.cos(theta), -math.sin(theta)])
    A = np.array([0.6, 0.0])
    O = A + np.array([0.0, R])
    CM = O - a * R * e3
    ax.set_aspect("equal")
    ax.axis("off")
    ax.plot([-1.6, 2.4], [0, 0], color="0.3", lw=1.5, gid="ground")
    ax.fill_between([-1.6, 2.4], [-0.08, -0.08], [0, 0], color="0.85")
    # truncated sphere: the body below the cut, plus the peg along +3
    cut = 0.75
    phi0 = math.degrees(math.atan2(e3[1], e3[0]))
    half = math.degrees(math.acos(cut))
    ax.add_patch(Arc(tuple(O), 2 * R, 2 * R, theta1=phi0 + half, theta2=phi0 - half + 360, color="k", lw=2,
                     gid="sphere"))
    chord_c = O + cut * R * e3
    w = math.sqrt(1 - cut**2) * R
    p, q = chord_c + w * e1, chord_c - w * e1
    ax.plot([p[0], q[0]], [p[1], q[1]], color="k", lw=2)
    peg0, peg1 = chord_c, O + 1.35 * R * e3
    ax.plot([peg0[0], peg1[0]], [peg0[1], peg1[1]], color="k", lw=5, solid_capstyle="round")
    ax.add_patch(Circle(tuple(O), 0.03, color="k", gid="O"))
    ax.text(O[0] + 0.07, O[1] + 0.02, "O", fontsize=12)
    ax.add_patch(Circle(tuple(CM), 0.045, color="tab:red", gid="CM"))
    ax.text(CM[0] - 0.2, CM[1] - 0.05, "CM", color="tab:red", fontsize=12)
    ax.add_patch(Circle(tuple(A), 0.03, color="k", gid="A"))
    ax.text(A[0] + 0.05, A[1] + 0.06, "A", fontsize=12)
    # vectors at CM
    _arrow(ax, CM, 0.9 * e3, "tab:blue", r"$\hat{\mathbf{3}}$", gid="e3")
    _arrow(ax, CM, 0.6 * e1, "tab:blue", r"$\hat{\mathbf{1}}$", gid="e1")
    ax.text(CM[0] + 0.12, CM[1] + 0.12, r"$\otimes\,\hat{\mathbf{2}}$", color="tab:blue", fontsize=11)
    _arrow(ax, CM, [0, 0.9], "tab:green", r"$\hat{z}$", gid="z")
    _arrow(ax, CM, [0.6, 0], "tab:green", r"$\hat{x}$")
    _arrow(ax, CM, A - CM, "tab:purple", None, gid="a")
    mid = CM + 0.55 * (A - CM)
    ax.text(mid[0] - 0.2, mid[1], r"$\mathbf{a}$", color="tab:purple", fontsize=13)
    ax.add_patch(Arc(tuple(CM), 0.8, 0.8, theta1=phi0, theta2=90, color="0.2"))
    tpos = CM + 0.5 * np.array([math.sin(theta / 2), math.cos(theta / 2)])
    ax.text(tpos[0], tpos[1], r"$\theta$", fontsize=12)
    # inertial frame at the origin of the plane
    origin = np.array([-1.3, 0.0])
    _arrow(ax, origin, [0, 0.7], "0.3", r"$\hat{Z}$")
    _arrow(ax, origin, [0.7, 0], "0.3", r"$\hat{X}$", label_at=1.18)
    ax.set_xlim(-1.6, 2.4)
    ax.set_ylim(-0.15, 2.6)
    ax.set_title(rf"The tippe top at $\theta$ = {theta:.2f} rad, $\alpha$ = {a:.2f}; "
                 r"$\mathbf{a} = R(\alpha\hat{\mathbf{3}} - \hat{z})$", fontsize=12)


def drawn_geometry(ax) -> dict[str, np.ndarray]:
    """The coordinates of Fig. 1 as drawn on ``ax`` by :func:`draw_top`, read back from the artists
    (in units of R, page coordinates: horizontal, vertical).

    Points: "O", "CM", "A" (centres of their dots), "sphere_centre" and "sphere_radius" (the arc of
    the sphere's outline), "ground" (the two ends of the table line). Vectors: "e3", "e1", "z", "a"
    as (start, tip) pairs: the two positions the arrow is drawn between (``FancyArrowPatch`` keeps
    them as ``_posA_posB``; it has no public getter; the arrows are drawn with no shrinking, so the
    line starts at the first and the head points at the second).

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        Axes drawn by :func:`draw_top`.

    Returns
    -------
    dict
        Points and (start, tip) vectors by name, each a :class:`numpy.ndarray`.
    """
    found: dict[str, np.ndarray] = {}
    for artist in [*ax.patches, *ax.get_lines()]:
        gid = artist.get_gid()
        if gid is None:
            continue
        if isinstance(artist, Circle):
            found[gid] = np.asarray(artist.center, float)
        elif isinstance(artist, Arc):
            found["sphere_centre"] = np.asarray(artist.center, float)
            found["sphere_radius"] = np.array([artist.width / 2, artist.height / 2])
        elif isinstance(artist, FancyArrowPatch):
            found[gid] = np.asarray(artist._posA_posB, float)
        else:
            found[gid] = np.column_stack(artist.get_data()).astype(float)
    return found


def figure_run(traj, title: str = "") -> Figure:
    """Four panels of one simulated run: theta(t); the relative drift of Jellett's lambda; the
    energy E(t) beside the modified energy E~(t) (modified_energy3); the normal force g_n(t) (equ_for_g_n).

    Parameters
    ----------
    traj : Trajectory
        A run of :func:`~tippetop.simulate`.
    title : str, optional
        The figure's title (default none).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        ``traj`` is not a run or ``title`` not a string.
    """
    if not all(hasattr(traj, k) for k in ("t", "theta", "jellett", "energy", "modified_energy", "normal_force")):
        raise ArgumentError("traj", "a run of tippetop.simulate (a Trajectory)", traj)
    if not isinstance(title, str):
        raise ArgumentError("title", "a string", title)
    t = traj.t
    fig = Figure(figsize=(9.0, 5.6), layout="constrained")
    axs = fig.subplots(2, 2, sharex=True)
    ax = axs[0, 0]
    ax.plot(t, traj.theta, lw=0.8)
    ax.axhline(math.pi, color="0.6", ls=":", lw=1)
    ax.set_ylabel(r"$\theta$ (rad)")
    ax.set_title(r"inclination $\theta(t)$")
    ax = axs[0, 1]
    ax.plot(t, traj.jellett / traj.jellett[0] - 1.0, lw=0.8)
    ax.set_ylabel(r"$\lambda(t)/\lambda(0) - 1$")
    ax.set_title(r"Jellett's integral: relative drift")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    ax = axs[1, 0]
    ax.plot(t, traj.energy * 1e3, lw=1.2, label=r"$E$ (gliding included)")
    ax.plot(t, traj.modified_energy * 1e3, lw=0.8, ls="--", label=r"$\tilde E$, eq. (12)")
    ax.set_ylabel("energy (mJ)")
    ax.set_xlabel("t (s)")
    ax.legend()
    ax.set_title("energy")
    ax = axs[1, 1]
    ax.plot(t, traj.normal_force * 1e3, lw=0.8)
    ax.axhline(traj.top.m * traj.top.g * 1e3, color="0.6", ls=":", lw=1, label=r"$mg$")
    ax.set_ylabel(r"$g_n$ (mN)")
    ax.set_xlabel("t (s)")
    ax.legend()
    ax.set_title(r"normal force $g_n(t)$")
    if title:
        fig.suptitle(title)
    return fig
