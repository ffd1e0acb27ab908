"""The top itself in 3-D: the ball, its axis and stem, the centre of mass and the contact point's track.

At one time of a run: the ball, its symmetry axis with the stem's end marked, the centre of mass and
the contact point with its track on the plane.

Geometry (Section 2 of the paper, Fig. 1). The ball's centre O is at height R above the plane. The
symmetry axis 3-hat has polar angle theta and azimuth phi (the run's Euler angles),
3-hat = (sin theta cos phi, sin theta sin phi, cos theta). The vector from the centre of mass to the
contact point A is a = R(alpha 3-hat - z-hat), and A lies directly below O (A = O - R z-hat), so
CM = A - a = O - alpha R 3-hat: the centre of mass sits alpha R from O on the side away from the stem.

The track of A. The material point of the ball at A glides with v_A = nu_x x-hat + nu_y y-hat
(x-hat = (cos phi, sin phi, 0), y-hat = z-hat x x-hat). Since O = CM + alpha R 3-hat moves with
dO/dt = ds/dt + alpha R omega x 3-hat and v_A = ds/dt + omega x a, the geometric contact point moves
with dA/dt = dO/dt = v_A + R omega x z-hat, that is

    dA/dt = (nu_x + R theta_dot) x-hat + (nu_y - R sin theta (omega3 - phi_dot cos theta)) y-hat,

with omega = -phi_dot sin theta 1-hat + theta_dot 2-hat + omega3 3-hat. :func:`contact_track`
integrates it on the integrator's dense output (4-point Gauss-Legendre on each step, the order of
the 7th-order interpolant) from A(0) = 0.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..dynamics import Trajectory
from ..runs import check_run
from ..validate import ArgumentError, real

__all__ = ["ContactTrack", "axis_vector", "contact_track", "contact_velocity", "draw_top3d", "figure_top3d", "geometry", "read_back"]

#: where the stem leaves the ball, as a fraction of R along +3-hat (the truncation of Fig. 1)
STEM_CUT = 0.75


def axis_vector(theta: float, phi: float) -> np.ndarray:
    """3-hat = (sin theta cos phi, sin theta sin phi, cos theta).

    Parameters
    ----------
    theta : float
        Inclination, rad.
    phi : float
        Azimuth, rad.

    Returns
    -------
    numpy.ndarray
        3-hat, shape (3,).
    """
    s = math.sin(theta)
    return np.array([s * math.cos(phi), s * math.sin(phi), math.cos(theta)])


def contact_velocity(R: float, state: np.ndarray) -> np.ndarray:
    """dA/dt (2, m) in the plane's fixed frame (X, Y) for states (7, m) in the order of
    ``tippetop.dynamics.STATE_NAMES`` (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y).

    Parameters
    ----------
    R : float
        Radius of the ball, m.
    state : numpy.ndarray
        States, shape (7, m).

    Returns
    -------
    numpy.ndarray
        dA/dt, m/s, shape (2, m).
    """
    th, ph, thd, phd, w3, nx, ny = np.asarray(state, dtype=float)
    ux = nx + R * thd                                   # along x-hat
    uy = ny - R * np.sin(th) * (w3 - phd * np.cos(th))  # along y-hat
    c, s = np.cos(ph), np.sin(ph)
    return np.vstack([ux * c - uy * s, ux * s + uy * c])


class ContactTrack:
    """The contact point A(t) = (X, Y, 0) of a run at its sample times ``t`` (``xy`` of shape (2, n)),
    integrated from A(0) = (0, 0) on the run's dense output.

    Parameters
    ----------
    t : numpy.ndarray
        The sample times, s.
    xy : numpy.ndarray
        A(t), m, shape (2, n).
    """

    def __init__(self, t: np.ndarray, xy: np.ndarray) -> None:
        self.t, self.xy = t, xy

    def at(self, t: float) -> np.ndarray:
        """A(t) (2,) by linear interpolation between samples (for drawing between them).

        Parameters
        ----------
        t : float
            The time, s.

        Returns
        -------
        numpy.ndarray
            A(t), m, shape (2,).
        """
        return np.array([np.interp(t, self.t, self.xy[0]), np.interp(t, self.t, self.xy[1])])


_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)
#: the fields each function reads from its run (:func:`tippetop.runs.check_run` checks them)
_TRACK_FIELDS = ("top", "t", "dense")
_GEOMETRY_FIELDS = ("top", "t", "at")


def contact_track(traj: Trajectory) -> ContactTrack:
    """A(t) at the run's sample times: dA/dt of :func:`contact_velocity` integrated exactly up to the
    quadrature's order on every piece between the integrator's steps and the samples (needs the dense
    output; a run without one raises ``ValueError``).

    Parameters
    ----------
    traj : Trajectory
        A run of :func:`~tippetop.simulate` with its dense output: a run with the fields ``top``, ``t``
        and ``dense`` (not None).

    Returns
    -------
    ContactTrack
        A(t) at the run's sample times.

    Raises
    ------
    ValueError
        ``traj`` is not a run (it lacks a field, named in the message), or has no dense output.
    """
    check_run(traj, _TRACK_FIELDS)
    dense = traj.dense
    if dense is None:
        raise ArgumentError("traj", "a run of tippetop.simulate with dense output", traj,
                            hint=f"its dense is None ({getattr(traj, 'info', {}).get('dense', 'not kept')}): "
                                 "re-run it with simulate(..., dense=True)")
    edges = np.unique(np.concatenate([dense.t0, traj.t, [dense.t_end]]))
    edges = edges[(edges >= traj.t[0]) & (edges <= min(traj.t[-1], dense.t_end))]
    a, b = edges[:-1], edges[1:]
    mid, half = (a + b) / 2, (b - a) / 2
    nodes = (mid[:, None] + half[:, None] * _GL_X[None, :]).ravel()
    v = contact_velocity(traj.top.R, dense(nodes)).reshape(2, a.size, _GL_X.size)
    pieces = (v * _GL_W[None, None, :]).sum(axis=2) * half[None, :]
    cum = np.concatenate([np.zeros((2, 1)), np.cumsum(pieces, axis=1)], axis=1)
    idx = np.searchsorted(edges, traj.t)
    return ContactTrack(traj.t.copy(), cum[:, idx])


def geometry(traj: Trajectory, track: ContactTrack, t: float) -> dict[str, np.ndarray | float]:
    """The drawn points at time ``t``: ``A`` (contact point, on the plane), ``O`` = A + R z-hat,
    ``e3`` (3-hat), ``CM`` = O - alpha R 3-hat, ``stem`` = O + R 3-hat (where the stem's axis leaves
    the ball), ``theta`` and ``phi`` (from the dense output).

    Parameters
    ----------
    traj : Trajectory
        A run of :func:`~tippetop.simulate` with its dense output: a run with the fields ``top``, ``t``
        and the dense output's ``at``.
    track : ContactTrack
        Its contact track (:func:`contact_track`).
    t : float
        A time in the run, s.

    Returns
    -------
    dict
        The points (each a :class:`numpy.ndarray`) and angles (float), by name.

    Raises
    ------
    ValueError
        ``traj`` is not a run (it lacks a field, named in the message), or ``t`` outside the run.
    """
    check_run(traj, _GEOMETRY_FIELDS)
    t = real("t", t, float(traj.t[0]), float(traj.t[-1]))
    th, ph = (float(x) for x in traj.at(t)[:2])
    R, alpha = traj.top.R, traj.top.alpha
    xy = track.at(t)
    A = np.array([xy[0], xy[1], 0.0])
    O = A + np.array([0.0, 0.0, R])
    e3 = axis_vector(th, ph)
    return {"A": A, "O": O, "e3": e3, "CM": O - alpha * R * e3, "stem": O + R * e3, "theta": th, "phi": ph}


def _basis(e3: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing e3 to an orthonormal frame."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(e3[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = np.cross(e3, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(e3, u)


#: the ball's circles of latitude about 3-hat (as fractions of R along 3-hat), the last at the stem's cut
_LATITUDES = (-0.75, -0.4, 0.0, 0.4, STEM_CUT)
_ANGLES = np.linspace(0, 2 * np.pi, 49)
#: the points of a drawn circle: cos and sin of 49 angles from 0 to 2 pi
_CIRCLE = np.vstack([np.cos(_ANGLES), np.sin(_ANGLES)])
#: the view of the 3-D axes (elevation, azimuth), degrees
_VIEW = (18.0, -60.0)
#: the lines of the 3-D view, by gid: how many of each, and the style of each
_STYLE_3D = {
    "ball": [{"color": "0.35" if k != 4 else "black", "lw": 0.8 if k != 2 else 1.3} for k in range(len(_LATITUDES))],
    "outline": [{"color": "black", "lw": 1.4}],
    "plane": [{"color": "0.6", "lw": 0.8}],
    "axis": [{"color": "tab:blue", "lw": 1.5}],
    "stem": [{"color": "tab:blue", "lw": 5, "solid_capstyle": "round"}],
    "vertical": [{"color": "0.5", "lw": 0.8, "ls": "--"}],
    "cm": [{"color": "tab:red", "marker": "o", "ls": "none", "ms": 5}],
    "contact": [{"color": "tab:green", "marker": "o", "ls": "none", "ms": 6}],
    "track": [{"color": "tab:green", "lw": 1.2}],
}
#: the lines of the plan, by gid: the whole track, its part up to t, A at t
_STYLE_PLAN = {"plan track": [{"color": "0.75", "lw": 0.7}], "plan done": [{"color": "tab:green", "lw": 1.0}],
               "plan contact": [{"color": "tab:green", "marker": "o", "ls": "none", "ms": 5}]}


def _drawn(ax: Axes, style: dict[str, list[dict]]) -> dict[str, list] | None:
    """The lines of ``ax`` with the gids of ``style``, by gid, if ``ax`` holds exactly one drawing of them
    (as many lines of each gid as ``style`` lists), else None."""
    found: dict[str, list] = {}
    for line in ax.get_lines():
        if line.get_gid() in style:
            found.setdefault(line.get_gid(), []).append(line)
    return found if {gid: len(v) for gid, v in found.items()} == {gid: len(s) for gid, s in style.items()} else None


def _new_lines(ax: Axes, style: dict[str, list[dict]], dims: int) -> dict[str, list]:
    """Empty lines on ``ax`` (2-D or 3-D, ``dims``) in the styles of ``style``, with their gids, by gid."""
    empty = [[]] * dims
    return {gid: [ax.plot(*empty, gid=gid, **s)[0] for s in styles] for gid, styles in style.items()}


def draw_top3d(ax3d: Axes, ax_plan: Axes | None, traj: Trajectory, track: ContactTrack, t: float, *,
               label: str = "", trail: float = 1.0) -> dict[str, np.ndarray | float]:
    """Draw the top at time ``t`` on the 3-D axes ``ax3d`` (centred on the ball, 3.2 R wide): the ball
    as circles of latitude about 3-hat (gid ``"ball"``), the axis 3-hat through O from O - R 3-hat to
    the stem's end O + R 3-hat (``"axis"``; the stem's part from 0.75 R thick, ``"stem"``), the centre
    of mass (``"cm"``), the contact point (``"contact"``), the vertical through O (``"vertical"``)
    and the last ``trail`` seconds of A's track on the plane inside the drawn square (``"track"``, hidden
    while fewer than two samples fall there); the title says ``label``, t and theta (also returned as
    ``"title"``). ``ax_plan`` (optional, 2-D) gets the whole track seen from above with A now.

    Drawn again on the same axes, it moves the lines it drew there to the new time (new data in the same
    artists, the plan's limits fitted anew) instead of adding lines: a slider move redraws in place.
    Returns :func:`geometry` at ``t``.

    Parameters
    ----------
    ax3d : matplotlib.axes._axes.Axes
        3-D axes.
    ax_plan : matplotlib.axes._axes.Axes or None
        2-D axes for the plan, or None.
    traj : Trajectory
        A run of :func:`~tippetop.simulate` with its dense output.
    track : ContactTrack
        Its contact track (:func:`contact_track`).
    t : float
        A time in the run, s.
    label : str, optional
        Start of the title (default none).
    trail : float, optional
        Length of the track drawn in 3-D, s (default 1).

    Returns
    -------
    dict
        :func:`geometry` at ``t``, with the ``"title"``.

    Raises
    ------
    ValueError
        ``t`` outside the run.
    """
    g = geometry(traj, track, t)
    R = traj.top.R
    A, O, e3, CM = g["A"], g["O"], g["e3"], g["CM"]
    lines = _drawn(ax3d, _STYLE_3D)
    if lines is None:
        lines = _new_lines(ax3d, _STYLE_3D, 3)
        elev, azim = _VIEW
        ax3d.view_init(elev=elev, azim=azim)
        ax3d.set_axis_off()
    u, w = _basis(e3)
    for line, lat in zip(lines["ball"], _LATITUDES):
        r = math.sqrt(1 - lat**2)
        line.set_data_3d(*(O[:, None] + R * (lat * e3[:, None] + r * (np.outer(u, _CIRCLE[0]) + np.outer(w, _CIRCLE[1])))))
    # the ball's outline: the great circle perpendicular to the viewing direction
    elev, azim = (math.radians(a) for a in _VIEW)
    view = np.array([math.cos(elev) * math.cos(azim), math.cos(elev) * math.sin(azim), math.sin(elev)])
    vu, vw = _basis(view)
    lines["outline"][0].set_data_3d(*(O[:, None] + R * (np.outer(vu, _CIRCLE[0]) + np.outer(vw, _CIRCLE[1]))))
    span = 1.6 * R
    gx = np.array([O[0] - span, O[0] + span, O[0] + span, O[0] - span, O[0] - span])
    gy = np.array([O[1] - span, O[1] - span, O[1] + span, O[1] + span, O[1] - span])
    lines["plane"][0].set_data_3d(gx, gy, np.zeros(5))
    lines["axis"][0].set_data_3d(*np.vstack([O - R * e3, O + R * e3]).T)
    lines["stem"][0].set_data_3d(*np.vstack([O + STEM_CUT * R * e3, O + R * e3]).T)
    lines["vertical"][0].set_data_3d([O[0], O[0]], [O[1], O[1]], [0.0, 2.0 * R])
    lines["cm"][0].set_data_3d([CM[0]], [CM[1]], [CM[2]])
    lines["contact"][0].set_data_3d([A[0]], [A[1]], [0.0])
    # the trail inside the drawn square only (matplotlib does not clip 3-D lines to the axes)
    near = np.max(np.abs(track.xy - O[:2, None]), axis=0) <= span
    sel = (track.t <= t) & (track.t >= t - trail) & near
    n = np.count_nonzero(sel)
    lines["track"][0].set_data_3d(track.xy[0, sel], track.xy[1, sel], np.zeros(n))
    lines["track"][0].set_visible(n >= 2)
    ax3d.set_xlim(O[0] - span, O[0] + span)
    ax3d.set_ylim(O[1] - span, O[1] + span)
    ax3d.set_zlim(0.0, 2.2 * R)
    ax3d.set_box_aspect((2 * span, 2 * span, 2.2 * R), zoom=1.15)
    g["title"] = f"{label}t = {t:.2f} s, θ = {g['theta']:.3f} rad ({math.degrees(g['theta']):.0f}°)"
    ax3d.set_title(g["title"], fontsize=11)
    if ax_plan is not None:
        mm = 1e3
        plan = _drawn(ax_plan, _STYLE_PLAN)
        if plan is None:
            plan = _new_lines(ax_plan, _STYLE_PLAN, 2)
            ax_plan.set_aspect("equal", adjustable="datalim")
            ax_plan.set_xlabel("X (mm)")
            ax_plan.set_ylabel("Y (mm)")
            ax_plan.set_title("track of A, from above", fontsize=10, y=1.0)  # y given: not re-placed at each draw
        done = track.t <= t
        plan["plan track"][0].set_data(mm * track.xy[0], mm * track.xy[1])
        plan["plan done"][0].set_data(mm * track.xy[0, done], mm * track.xy[1, done])
        plan["plan contact"][0].set_data([mm * A[0]], [mm * A[1]])
        ax_plan.relim()
        ax_plan.autoscale_view()
    return g


def figure_top3d(traj: Trajectory, t: float, *, track: ContactTrack | None = None, label: str = "") -> Figure:
    """A figure of :func:`draw_top3d` (3-D view and plan) at time ``t``.

    Parameters
    ----------
    traj : Trajectory
        A run of :func:`~tippetop.simulate` with its dense output.
    t : float
        A time in the run, s.
    track : ContactTrack, optional
        Its contact track (default computed).
    label : str, optional
        Start of the title (default none).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ValueError
        ``t`` outside the run, or ``traj`` not a run.
    """
    fig = Figure(figsize=(7.0, 3.8), dpi=90, layout="constrained")
    ax3d = fig.add_subplot(1, 2, 1, projection="3d")
    plan = fig.add_subplot(1, 2, 2)
    draw_top3d(ax3d, plan, traj, contact_track(traj) if track is None else track, t, label=label)
    return fig


def read_back(ax3d: Axes) -> dict[str, np.ndarray]:
    """The geometry as drawn on ``ax3d`` by :func:`draw_top3d`, read from its artists (by gid):
    ``axis`` (the two end points, (3, 2)), ``contact`` (3,), ``cm`` (3,), ``ball`` (every point of the
    ball's circles and outline, (3, k)). For checks: the drawn axis makes the angle theta with the vertical,
    the contact point is where the ball touches the plane.

    Parameters
    ----------
    ax3d : matplotlib.axes._axes.Axes
        3-D axes drawn by :func:`draw_top3d`.

    Returns
    -------
    dict
        The drawn points by name, each a :class:`numpy.ndarray`.

    Raises
    ------
    ValueError
        The axes have no such drawing.
    """
    found: dict[str, list[np.ndarray]] = {}
    for line in ax3d.get_lines():
        gid = line.get_gid()
        if gid:
            found.setdefault(gid, []).append(np.asarray(line.get_data_3d(), dtype=float))
    missing = {"axis", "contact", "cm", "ball", "outline"} - set(found)
    if missing:
        raise ValueError(f"the axes have no drawn {sorted(missing)}: draw them with draw_top3d first")
    return {"axis": found["axis"][0], "contact": found["contact"][0][:, 0], "cm": found["cm"][0][:, 0],
            "ball": np.hstack(found["ball"] + found["outline"])}
