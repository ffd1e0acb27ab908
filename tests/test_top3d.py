"""The 3-D view of the top (tippetop.plotting.top3d, tippetop.widgets.top3d): its kinematics and the drawn geometry.

The contact point's velocity is checked against the paper's definitions (Section 2: a = R(alpha 3-hat - z-hat)
from CM to A, omega = -phi_dot sin theta 1-hat + theta_dot 2-hat + omega3 3-hat, v_A = nu_x cos theta 1-hat +
nu_y 2-hat + nu_x sin theta 3-hat), built here in vectors, independently of the module's component formula;
its track against SciPy's integration of the same velocity; the picture by reading the drawn artists back at
every frame the static site shows.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

import tippetop as tt
from tippetop.plotting.top3d import axis_vector, contact_track, contact_velocity, draw_top3d, geometry, read_back
from tippetop.validate import ArgumentError
from tippetop.widgets.top3d import RUNS, TopView3D


def _frames(theta: float, phi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """1-hat, 2-hat, 3-hat in the fixed frame: (x, y, z) turned by phi about Z, then by theta about y-hat."""
    xh = np.array([math.cos(phi), math.sin(phi), 0.0])
    yh = np.array([-math.sin(phi), math.cos(phi), 0.0])
    zh = np.array([0.0, 0.0, 1.0])
    e1 = math.cos(theta) * xh - math.sin(theta) * zh
    e3 = math.sin(theta) * xh + math.cos(theta) * zh
    return e1, yh, e3


def test_frames_follow_the_paper():
    """d(3-hat)/dt = omega x 3-hat (TT_equ) for 3-hat(theta(t), phi(t)) as drawn and the paper's omega."""
    t = sp.symbols("t")
    th, ph, w3 = sp.Function("theta")(t), sp.Function("phi")(t), sp.Symbol("omega3")
    xh = sp.Matrix([sp.cos(ph), sp.sin(ph), 0])
    zh = sp.Matrix([0, 0, 1])
    e1 = sp.cos(th) * xh - sp.sin(th) * zh
    e2 = sp.Matrix([-sp.sin(ph), sp.cos(ph), 0])
    e3 = sp.Matrix([sp.sin(th) * sp.cos(ph), sp.sin(th) * sp.sin(ph), sp.cos(th)])  # axis_vector
    omega = -ph.diff(t) * sp.sin(th) * e1 + th.diff(t) * e2 + w3 * e3
    assert sp.simplify(e3.diff(t) - omega.cross(e3)) == sp.zeros(3, 1)
    assert sp.simplify(e1.cross(e2) - e3) == sp.zeros(3, 1)  # a right-handed frame
    assert np.allclose(axis_vector(0.7, -2.1), _frames(0.7, -2.1)[2])


def test_contact_velocity_from_the_paper_vectors(ex1):
    """dA/dt = d(s + a)/dt with ds/dt = v_A - omega x a and da/dt = R alpha omega x 3-hat, for random states."""
    rng = np.random.default_rng(7)
    R, alpha = ex1.R, ex1.alpha
    states = np.vstack([rng.uniform(0.01, 3.13, 50), rng.uniform(-7, 7, 50), rng.normal(0, 20, 50),
                        rng.normal(0, 50, 50), rng.normal(0, 200, 50), rng.normal(0, 1, 50), rng.normal(0, 1, 50)])
    got = contact_velocity(R, states)
    for k, (th, ph, thd, phd, w3, nx, ny) in enumerate(states.T):
        e1, e2, e3 = _frames(th, ph)
        zh = np.array([0.0, 0.0, 1.0])
        omega = -phd * math.sin(th) * e1 + thd * e2 + w3 * e3
        a = R * (alpha * e3 - zh)
        v_A = nx * math.cos(th) * e1 + ny * e2 + nx * math.sin(th) * e3
        assert abs(v_A[2]) < 1e-12  # the gliding velocity lies in the plane
        s_dot = v_A - np.cross(omega, a)
        A_dot = s_dot + R * alpha * np.cross(omega, e3)
        assert abs(A_dot[2]) < 1e-9 * (1 + np.abs(A_dot).max())
        assert np.allclose(got[:, k], A_dot[:2], rtol=1e-12, atol=1e-12)


def test_geometry_puts_the_contact_point_under_the_centre(fig3_runs):
    """A = CM + a (the paper's a), O = A + R z-hat, the drawn 3-hat at the run's theta and phi."""
    ex1 = fig3_runs[0]
    track = contact_track(ex1)
    R, alpha = ex1.top.R, ex1.top.alpha
    for t in (0.0, 3.3, 6.0, 11.9):
        g = geometry(ex1, track, t)
        th, ph = ex1.at(t)[:2]
        a = R * (alpha * axis_vector(th, ph) - np.array([0.0, 0.0, 1.0]))
        assert np.allclose(g["CM"] + a, g["A"], atol=1e-15)
        assert g["A"][2] == 0.0 and g["O"][2] == pytest.approx(R, abs=1e-16)
        assert math.acos(g["e3"][2]) == pytest.approx(th, abs=1e-12)


def test_track_matches_an_independent_integration(fig3_runs):
    """The track (Gauss-Legendre on the dense output) against SciPy's DOP853 of the same dA/dt, 2 s of Fig. 3a."""
    ex1 = fig3_runs[0]
    track = contact_track(ex1)
    t_end = 2.0
    sol = solve_ivp(lambda t, y: contact_velocity(ex1.top.R, ex1.at(np.array([t])))[:, 0], (0.0, t_end), [0.0, 0.0],
                    method="DOP853", rtol=1e-11, atol=1e-13, dense_output=True)
    ts = ex1.t[ex1.t <= t_end]
    ref = sol.sol(ts)
    scale = np.abs(ref).max()
    assert scale > 1e-3  # the contact point does move (by millimetres at least)
    assert np.abs(track.xy[:, : ts.size] - ref).max() < 1e-8 * scale
    assert np.array_equal(track.xy[:, 0], [0.0, 0.0])


def test_track_needs_the_dense_output(ex1):
    """A run without its dense output, or anything without the fields read, is refused by the name traj:
    the run with why it has no dense output, the rest with the fields it lacks."""
    tr = tt.simulate(ex1, 0.3, 0.1, 155.0, 0.05, dense=False)
    with pytest.raises(ArgumentError, match=r"^traj must be a run of tippetop.simulate with dense output; got traj="
                       r"Trajectory\(.*; its dense is None \(not requested\): re-run it with simulate\(\.\.\., dense=True\)$"):
        contact_track(tr)
    with pytest.raises(ArgumentError, match=r"^traj must be a run with the fields top, t, dense; got traj='run'; "
                       r"str has no top, t, dense$"):
        contact_track("run")
    vec = tt.simulate_vector(ex1, 0.3, 0.1, 155.0, 0.05)
    with pytest.raises(ArgumentError, match=r"; VectorTrajectory has no dense$") as info:
        contact_track(vec)
    assert info.value.name == "traj"
    with pytest.raises(ArgumentError, match=r"^traj must be a run with the fields top, t and the dense-output methods "
                       r"at; got traj=.*; VectorTrajectory has no at$"):
        geometry(vec, contact_track(tt.simulate(ex1, 0.3, 0.1, 155.0, 0.05)), 0.01)


@pytest.fixture(scope="module")
def view() -> TopView3D:
    return TopView3D()


@pytest.mark.parametrize("run", list(RUNS))
def test_drawn_geometry_at_every_frame(view, run):
    """At every frame of the static site: the drawn axis makes the angle theta(t) with the vertical, the
    drawn ball (every point R from A + R z-hat) touches the plane at the drawn contact point, which is A(t)
    of the track, and the centre of mass is drawn alpha R from O on the side away from the stem."""
    r, track = view.run(run)
    R, alpha = view.top.R, view.top.alpha
    progress = view.live_grid()["progress"]
    assert progress[0] == 0.0 and progress[-1] == 1.0 and len(progress) >= 50
    for p in progress:
        view.update(run=run, progress=p)
        drawn = read_back(view.figure.axes[0])
        t = r.traj.t[0] + p * (r.traj.t[-1] - r.traj.t[0])
        theta = r.traj.at(t)[0]
        lo, hi = drawn["axis"][:, 0], drawn["axis"][:, 1]
        axis = hi - lo
        assert math.acos(axis[2] / np.linalg.norm(axis)) == pytest.approx(theta, abs=1e-9)
        A = drawn["contact"]
        assert A[2] == 0.0
        assert np.allclose(A[:2], track.at(t), rtol=0, atol=1e-12)
        centre = A + np.array([0.0, 0.0, R])
        assert np.allclose((lo + hi) / 2, centre, atol=1e-12)
        assert np.allclose(np.linalg.norm(drawn["ball"] - centre[:, None], axis=0), R, rtol=1e-12)
        assert drawn["ball"][2].min() >= -1e-15  # nothing of the ball below the plane
        assert np.allclose(drawn["cm"], centre - alpha * R * axis / np.linalg.norm(axis), atol=1e-12)
        assert f"θ = {theta:.3f} rad" in view.figure.get_suptitle() and f"t = {t:.2f} s" in view.figure.get_suptitle()
    view.update(run=next(iter(RUNS)), progress=0.0)


def test_runs_turn_over(view):
    """Both runs start at theta = 0.1 and end inverted (theta >= pi - 0.1)."""
    for run in RUNS:
        r, _ = view.run(run)
        assert r.outcome == "inverted"
        assert r.traj.theta[0] == pytest.approx(0.1) and r.traj.theta[-1] >= math.pi - 0.1
        assert r.traj.friction == RUNS[run][0]


def test_view_refuses_bad_values(view):
    with pytest.raises(ValueError, match="run must be one of"):
        TopView3D(run="sideways")
    with pytest.raises(ValueError, match="run must be one of"):
        view.update(run="sideways")
    with pytest.raises(ArgumentError, match="progress"):
        view.update(progress=1.5)
    with pytest.raises(ValueError, match="no drawn"):
        from matplotlib.figure import Figure

        read_back(Figure().add_subplot(projection="3d"))


def test_draw_top3d_without_plan(fig3_runs):
    from matplotlib.figure import Figure

    ex1 = fig3_runs[0]
    ax = Figure().add_subplot(projection="3d")
    g = draw_top3d(ax, None, ex1, contact_track(ex1), 5.0)
    assert "t = 5.00 s" in g["title"]


def _lines_by_gid(ax) -> dict[str, list]:
    out: dict[str, list] = {}
    for line in ax.get_lines():
        out.setdefault(line.get_gid(), []).append(line)
    return out


def test_drawing_again_moves_the_same_lines(fig3_runs):
    """draw_top3d on axes it drew on moves its lines (the same artists, none added) and draws what a drawing on
    fresh axes draws: every line's data and visibility, the 3-D limits, the plan's limits fitted to the track
    drawn (also after another run's); the trail is hidden where fewer than two samples fall in it (the start of a run)."""
    from matplotlib.figure import Figure

    fig = Figure()
    ax, plan = fig.add_subplot(1, 2, 1, projection="3d"), fig.add_subplot(1, 2, 2)
    tracks = [contact_track(run) for run in fig3_runs]
    draw_top3d(ax, plan, fig3_runs[0], tracks[0], 0.0)
    lines, plan_lines = ax.get_lines()[:], plan.get_lines()[:]
    assert not _lines_by_gid(ax)["track"][0].get_visible()
    for k, t in ((0, 5.0), (0, 0.0), (1, 11.0), (0, 3.0)):
        g = draw_top3d(ax, plan, fig3_runs[k], tracks[k], t, label="x: ")
        fresh = Figure()
        fax, fplan = fresh.add_subplot(1, 2, 1, projection="3d"), fresh.add_subplot(1, 2, 2)
        assert draw_top3d(fax, fplan, fig3_runs[k], tracks[k], t, label="x: ")["title"] == g["title"]
        assert ax.get_lines()[:] == lines and plan.get_lines()[:] == plan_lines
        for mine, theirs in ((ax, fax), (plan, fplan)):
            got, want = _lines_by_gid(mine), _lines_by_gid(theirs)
            assert sorted(got) == sorted(want)
            for gid in want:
                for a, b in zip(got[gid], want[gid], strict=True):
                    data = (a.get_data_3d(), b.get_data_3d()) if mine is ax else (a.get_data(), b.get_data())
                    assert all(np.array_equal(x, y) for x, y in zip(*data, strict=True)), gid
                    assert a.get_visible() == b.get_visible(), gid
        assert _lines_by_gid(ax)["track"][0].get_visible() == (t > 0)
        assert ax.get_xlim() == fax.get_xlim() and ax.get_ylim() == fax.get_ylim()
        assert plan.get_xlim() == pytest.approx(fplan.get_xlim()) and plan.get_ylim() == pytest.approx(fplan.get_ylim())
        for (lo, hi), xs in ((plan.get_xlim(), 1e3 * tracks[k].xy[0]), (plan.get_ylim(), 1e3 * tracks[k].xy[1])):
            assert lo <= xs.min() and hi >= xs.max() and hi - lo <= 1.2 * (xs.max() - xs.min())  # this run's track
    assert ax.get_title() == g["title"]
