"""Through the pole theta = pi: inside the polar cap (pi - theta < POLE_CAP_IN) a viscous run of
tippetop.simulate changes from the Euler angles, singular there, to the polar chart (the axis' horizontal
components, omega and the planar velocity of the centre of mass), and back at POLE_CAP_OUT.

The chart is checked against what it does not share code with: its conversion against the vector
model's own (NumPy) conversion, its right-hand side against the printed Euler-angle equations by the
chain rule, and a run through the cap against the vector model integrated by SciPy."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tippetop as tt
from tippetop import motion, vector_model
from tippetop.dynamics import _params

TOP = tt.TippeTop.example1()
MU = 0.3


def _states(n: int, seed: int = 1) -> np.ndarray:
    """Euler-angle states (n, 7) with theta in (pi/2, pi - 1e-3)."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(1.7, math.pi - 1e-3, n), rng.uniform(-20, 20, n), 5 * rng.normal(size=n),
                            20 * rng.normal(size=n), 100 * rng.normal(size=n), 0.01 * rng.normal(size=n),
                            0.01 * rng.normal(size=n)])


def _to_pole(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    p = _params(TOP, MU)
    p[motion.P_PHI_REF] = y[1]
    c = np.empty(7)
    motion.pole_from_euler(p, y, c)
    return p, c


def _to_euler(p: np.ndarray, c: np.ndarray) -> np.ndarray:
    out = np.empty((7, 1))
    motion.euler_from_pole_many(p, np.ascontiguousarray(c, dtype=float)[:, None], out)
    return out[:, 0]


def test_the_chart_conversion_is_the_vector_models_and_inverts():
    for y in _states(200):
        p, c = _to_pole(y)
        v = vector_model.vector_state_from_euler(TOP, *y)  # NumPy, written separately
        np.testing.assert_allclose(c, v[[0, 1, 3, 4, 5, 8, 9]], rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(_to_euler(p, c), y, rtol=1e-12, atol=1e-13)


def test_the_charts_right_hand_side_is_the_printed_equations_by_the_chain_rule():
    """d/dt of the Euler state along the chart's flow, by central differences of euler_from_pole, is
    (ddth3)-(nu_y3): the difference falls as h^2 (by 100 for h / 10) until round-off, below 1e-6 relative: a wrong term would stay."""
    for y in _states(50, seed=2):
        p, c = _to_pole(y)
        dc = np.empty(7)
        gn_chart = motion.pole_rhs(p, c, dc)
        de = np.empty(7)
        gn_euler = motion.rhs_nb(motion.VISCOUS, p, y, de)
        errs = []
        for h in (1e-4, 1e-5, 1e-6):
            fd = (_to_euler(p, c + h * dc) - _to_euler(p, c - h * dc)) / (2 * h)
            errs.append(np.max(np.abs(fd - de) / (1 + np.abs(de))))
        assert errs[0] > 50 * errs[1] and min(errs) < 1e-6, errs
        assert abs(gn_chart - gn_euler) <= 1e-12 * abs(gn_euler)


@pytest.fixture(scope="module")
def long_run():
    return tt.simulate(TOP, MU, 0.1, 155.0, t_end=100.0, dt_out=0.01)


@pytest.fixture(scope="module")
def fig3():
    return tt.simulate(TOP, MU, 0.1, 155.0, t_end=12.0)


def test_the_fig3_run_stays_in_the_euler_angles(fig3):
    assert fig3.info["polar_chart"] == () and fig3._dense().phi_ref is None
    assert math.pi - fig3.theta.max() > motion.POLE_CAP_IN


def test_a_long_run_enters_the_cap_once_and_costs_per_second_no_more_than_the_inversion(fig3, long_run):
    caps = long_run.info["polar_chart"]
    assert len(caps) == 1 and caps[0][1] == 100.0
    t_in = caps[0][0]
    i = np.searchsorted(long_run.t, t_in)
    assert math.pi - long_run.theta[i - 1] >= motion.POLE_CAP_IN >= math.pi - long_run.theta[i + 1]
    per_second_12 = fig3.info["nsteps"] / 12.0
    per_second_after = (long_run.info["nsteps"] - fig3.info["nsteps"]) / 88.0
    assert per_second_after < per_second_12, (per_second_after, per_second_12)
    assert np.min(math.pi - long_run.theta) < 1e-12  # it goes that close to the pole, and on


def test_the_integrals_do_not_jump_at_the_change_of_chart(long_run):
    lam, E = long_run.jellett, long_run.energy
    t_in = long_run.info["polar_chart"][0][0]
    i = np.searchsorted(long_run.t, t_in)
    before, after = lam[i - 50:i], lam[i:i + 50]
    assert np.max(np.abs(after / before.mean() - 1)) < 1e-12
    assert np.max(np.abs(lam / lam[0] - 1)) < 1e-10  # the whole run at rtol 1e-10
    assert np.all(np.diff(E) <= 1e-15 * E[0])  # E_dot = -mu g_n |v_A|^2 <= 0, in both charts


def test_the_run_through_the_cap_is_the_vector_models():
    """The vector model, integrated by SciPy's DOP853 at rtol 1e-10 from the same start, agrees with the
    run across the cap (entered at about 29 s): axis and angular velocity at 28-40 s."""
    t_end = 40.0
    run = tt.simulate(TOP, MU, 0.1, 155.0, t_end=t_end, dt_out=0.5)
    vec = tt.simulate_vector(TOP, MU, 0.1, 155.0, t_end=t_end, dt_out=0.5, rtol=1e-10, atol=1e-12)
    assert run.info["polar_chart"] and run.info["polar_chart"][0][0] < 30.0
    sel = run.t >= 28.0
    mine = vector_model.vector_state_from_euler(TOP, run.theta[sel], run.phi[sel], run.theta_dot[sel],
                                                run.phi_dot[sel], run.omega3[sel], run.nu_x[sel], run.nu_y[sel])
    theirs = vec.y[:, sel]
    np.testing.assert_allclose(mine[:3], theirs[:3], atol=1e-7)  # the axis (unit vector)
    np.testing.assert_allclose(mine[3:6], theirs[3:6], atol=1e-5 * np.abs(theirs[3:6]).max())


def test_dense_output_and_located_times_in_the_cap(long_run):
    t_in = long_run.info["polar_chart"][0][0]
    sel = (long_run.t > t_in + 1) & (long_run.t < t_in + 3)
    at = long_run.at(long_run.t[sel])
    for k, name in enumerate(("theta", "phi", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y")):
        np.testing.assert_allclose(at[k], getattr(long_run, name)[sel], rtol=1e-9, atol=1e-12)
    # in the cap theta rises steadily to pi: the time it crosses pi - 5e-6, located on the chart's interpolant
    level = math.pi - 5e-6
    roots = long_run.locate("theta", level, t_span=(t_in, t_in + 10))
    assert roots.size == 1
    k = np.searchsorted(long_run.t, roots[0])
    assert long_run.theta[k - 1] < level <= long_run.theta[k]
    assert abs(long_run.at(roots[0])[0] - level) <= 4 * np.spacing(math.pi)


def test_phi_in_the_cap_is_the_azimuth_within_pi_of_its_entry_value(long_run):
    t_in = long_run.info["polar_chart"][0][0]
    i = np.searchsorted(long_run.t, t_in)
    inside = long_run.phi[i + 1:]
    assert np.all(np.abs(inside - long_run.phi[i - 1]) <= math.pi + 1e-6)
    assert np.any(np.abs(np.diff(inside)) > math.pi)  # where the azimuth wraps, phi jumps by 2 pi


def test_a_start_inside_the_cap_starts_in_the_polar_chart():
    run = tt.simulate(TOP, MU, math.pi - 1e-6, 100.0, t_end=1.0, dt_out=0.1)
    assert run.info["polar_chart"][0][0] == 0.0
    assert run.theta[0] == math.pi - 1e-6 or abs(run.theta[0] - (math.pi - 1e-6)) < 1e-15
    assert np.all(np.isfinite(run.state))
