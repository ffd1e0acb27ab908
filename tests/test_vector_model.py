"""The vector form of (TT_equ), integrated without Euler angles (tippetop.vector_model)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tippetop as tt
from tippetop.vector_model import (
    RunTable,
    compare_runs,
    euler_from_vector_state,
    simulate_vector,
    vector_rhs,
    vector_state_from_euler,
)

EX1 = tt.TippeTop.example1()
COHEN = tt.TippeTop.cohen()

states = st.tuples(
    st.floats(0.05, math.pi - 0.05),  # theta
    st.floats(-3.0, 3.0),  # phi
    st.floats(-10.0, 10.0),  # theta_dot
    st.floats(-200.0, 200.0),  # phi_dot
    st.floats(-200.0, 200.0),  # omega3
    st.floats(-0.5, 0.5),  # nu_x
    st.floats(-0.5, 0.5),  # nu_y
)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(top=st.sampled_from([EX1, COHEN]), state=states)
def test_euler_vector_round_trip(top, state):
    y = vector_state_from_euler(top, *state)
    q = euler_from_vector_state(top, y)
    names = ("theta", "phi", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y")
    for name, v in zip(names, state):
        assert q[name] == pytest.approx(v, rel=1e-9, abs=1e-9), name
    th, _ph, thd, phd, w3, nx, ny = state
    assert q["jellett"] == pytest.approx(float(tt.jellett(top, th, phd, w3)), rel=1e-10, abs=1e-16)
    assert q["energy"] == pytest.approx(float(tt.energy(top, th, thd, phd, w3, nx, ny)), rel=1e-10)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(top=st.sampled_from([EX1, COHEN]), mu=st.floats(0.0, 1.0), state=states)
def test_normal_force_from_vector_constraint_equals_equ_for_g_n(top, mu, state):
    th, _ph, thd, phd, w3, nx, _ny = state
    gn_printed = float(tt.normal_force(top, mu, th, thd, phd, w3, nx))
    if abs(gn_printed) > 1e3:  # near a pole of (equ_for_g_n): relative comparison only
        return
    _, gn = vector_rhs(top, mu, vector_state_from_euler(top, *state))
    assert float(gn) == pytest.approx(gn_printed, rel=1e-9, abs=1e-12)


def test_vector_rhs_is_vectorised():
    th = np.linspace(0.2, 3.0, 7)
    y = vector_state_from_euler(EX1, th, 0.3, 1.0, 5.0, 150.0, 0.1, -0.05)
    dy, gn = vector_rhs(EX1, 0.3, y)
    assert dy.shape == (10, 7) and gn.shape == (7,)
    for k in range(7):
        dyk, gnk = vector_rhs(EX1, 0.3, y[:, k])
        assert np.allclose(dyk, dy[:, k], rtol=1e-14, atol=0) and gnk == pytest.approx(gn[k], rel=1e-14)


def test_axis_and_jellett_are_conserved_by_the_vector_rhs():
    y = vector_state_from_euler(EX1, 0.8, 0.2, 2.0, 10.0, 140.0, 0.2, -0.1)
    dy, _ = vector_rhs(EX1, 0.3, y)
    e3, w, e3d, wd = y[0:3], y[3:6], dy[0:3], dy[3:6]
    assert abs(e3 @ e3d) < 1e-12 * np.linalg.norm(e3d)  # |3-hat| is constant
    I1, I3, R, al = EX1.I1, EX1.I3, EX1.R, EX1.alpha
    z = np.array([0.0, 0.0, 1.0])
    L = I1 * w + (I3 - I1) * (e3 @ w) * e3
    Ld = I1 * wd + (I3 - I1) * ((e3d @ w) * e3 + (e3 @ wd) * e3 + (e3 @ w) * e3d)
    a, ad = R * (al * e3 - z), R * al * e3d
    lam_dot = -(Ld @ a + L @ ad)
    assert abs(lam_dot) < 1e-12 * np.linalg.norm(Ld) * np.linalg.norm(a)


def test_frictionless_run_conserves_energy_and_planar_momentum():
    v = simulate_vector(EX1, 0.0, 0.5, 100.0, 1.0, theta_dot0=1.0, phi_dot0=3.0, nu_x0=0.05, nu_y0=0.02)
    assert np.ptp(v.energy) < 1e-8 * abs(v.energy[0])
    assert np.allclose(v.y[8:10], v.y[8:10, :1], rtol=0, atol=1e-14)
    assert np.ptp(v.jellett) < 1e-8 * abs(v.jellett[0])


def test_energy_decreases_with_friction():
    v = simulate_vector(EX1, 0.3, 0.1, 155.0, 2.0)
    assert np.all(np.diff(v.energy) < 1e-12 * abs(v.energy[0]))
    assert np.ptp(v.jellett) < 1e-8 * abs(v.jellett[0])
    assert np.abs(v.axis_norm_error).max() < 1e-8


@pytest.mark.parametrize("top,omega3_0", [(EX1, 155.0), (COHEN, 100.0)])
def test_theta_agrees_with_euler_angle_integration_short_run(top, omega3_0):
    e = tt.simulate(top, 0.3, 0.1, omega3_0, 2.0)
    v = simulate_vector(top, 0.3, 0.1, omega3_0, 2.0)
    assert np.array_equal(e.t, v.t)
    assert np.abs(e.theta - v.theta).max() < 1e-8
    assert np.abs(e.nu_x - v.nu_x).max() < 1e-8


def test_initial_state_matches_arguments():
    v = simulate_vector(COHEN, 0.3, 0.4, 90.0, 0.01, theta_dot0=0.5, phi_dot0=2.0, nu_x0=0.01, nu_y0=-0.02)
    assert v.theta[0] == pytest.approx(0.4, rel=1e-14)
    assert v.omega3[0] == pytest.approx(90.0, rel=1e-14)
    assert v.phi_dot[0] == pytest.approx(2.0, rel=1e-12)
    assert v.nu_y[0] == pytest.approx(-0.02, rel=1e-12)
    assert v.position.shape == (2, v.t.size) and v.axis.shape == (3, v.t.size) and v.omega.shape == (3, v.t.size)


def test_loss_of_contact_raises():
    with pytest.raises(tt.SimulationError, match="normal force"):
        simulate_vector(EX1, 0.3, 2.5, 10.0, 1.0, theta_dot0=200.0)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"mu": -0.1}, r"mu must be a finite real number in \[0, 1e\+06\]"),
        ({"mu": math.nan}, "mu must be a finite"),
        ({"theta0": 0.0}, r"theta0 must be a finite real number in \(0, 3.14159\)"),
        ({"theta0": 4.0}, r"theta0 must be a finite real number in \(0, 3.14159\)"),
        ({"t_end": 0.0}, r"t_end must be a finite real number in \(0, 10000\]"),
        ({"omega3_0": math.inf}, "omega3_0 must be a finite"),
        ({"rtol": -1.0}, r"rtol must be a finite real number in \[2.22045e-14, 0.001\]"),
        ({"rtol": 0.5}, r"rtol must be a finite real number in \[2.22045e-14, 0.001\]"),
        ({"dt_out": 1e-7}, r"dt_out asks for 1e\+06 values, more than the limit of 1000000"),
        ({"t_end": 1e4, "dt_out": 1e-3}, r"dt_out asks for 1e\+07 values, more than the limit of 1000000; .*raise dt_out"),
        ({"top": "example1"}, "top must be a TippeTop"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"top": EX1, "mu": 0.3, "theta0": 0.1, "omega3_0": 155.0, "t_end": 0.1} | kwargs
    with pytest.raises(ValueError, match=match):
        simulate_vector(**args)


def test_bad_state_shapes_and_vertical_axis():
    with pytest.raises(ValueError, match="y must have shape"):
        vector_rhs(EX1, 0.3, np.zeros(7))
    with pytest.raises(ValueError, match="y must have shape"):
        euler_from_vector_state(EX1, np.zeros((9, 2)))
    y = np.zeros(10)
    y[2] = 1.0
    with pytest.raises(ValueError, match="sin theta = 0"):
        euler_from_vector_state(EX1, y)


def test_compare_runs_and_table():
    # two synthetic runs with a known difference: theta of b differs by 3e-7 at t = 0.6 (in the
    # crossing) and by 1e-8 at t = 0.1 (upright); the comparison must find both, and nothing else
    from types import SimpleNamespace

    t = np.linspace(0.0, 1.0, 11)
    theta = np.linspace(0.1, 3.0, 11)
    base = {"t": t, "theta": theta, "omega3": 100.0 + 0 * t, "nu_x": 0 * t, "nu_y": 0 * t,
            "jellett": 1.0 + 0 * t}
    a = SimpleNamespace(**base)
    b = SimpleNamespace(**(base | {"theta": theta + np.where(t == t[6], 3e-7, 0) + np.where(t == t[1], 1e-8, 0),
                                   "omega3": base["omega3"] + np.where(t == t[4], 2.0, 0),
                                   "jellett": 1.0 + 1e-9 * t}))
    r = compare_runs(a, b)
    assert r.max_dtheta == pytest.approx(3e-7, rel=1e-6) and r.t_at_max == t[6] and r.theta_at_max == theta[6]
    assert math.pi / 4 <= theta[6] <= 3 * math.pi / 4
    assert r.max_dtheta_crossing == r.max_dtheta
    assert r.max_dtheta_upright == pytest.approx(1e-8, rel=1e-6)
    assert r.max_dtheta_inverted == 0.0
    assert r.max_domega3_rel == pytest.approx(2.0 / 100.0) and r.max_dnu == 0.0
    assert r.lambda_drift_a == 0.0 and r.lambda_drift_b == pytest.approx(1e-9)
    # a real pair of runs, upright only: no crossing sample
    e = tt.simulate(EX1, 0.3, 0.1, 155.0, 0.5)
    v = simulate_vector(EX1, 0.3, 0.1, 155.0, 0.5)
    rr = compare_runs(e, v)
    assert rr.max_dtheta_upright == rr.max_dtheta and rr.max_dtheta_crossing is None
    md = RunTable({"a | b": rr})._repr_markdown_()
    assert md.count("\n") == 2 and "a \\| b" in md and "—" in md
    assert "<table" in RunTable({"x": rr})._repr_html_()
    short = simulate_vector(EX1, 0.3, 0.1, 155.0, 0.2)
    with pytest.raises(ValueError, match="same times"):
        compare_runs(e, short)
