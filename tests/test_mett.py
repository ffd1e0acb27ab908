"""The METT potential (MErTT3), (rational_pot), (defn_of_fz), a, b, beta, z_min, turning points, the METT
along a run and the convexity of Proposition 1."""

import math
import re

import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from cpu_limit import cpu_limited
from hypothesis import given, settings
from hypothesis import strategies as st
from independent import V_printed, dV_printed, turning_points_numpy, z_min_numpy
from tops import random_rational_top

import tippetop as tt
from tippetop import TippeTop

EX1 = TippeTop.example1()  # gamma = 131/140
COHEN = TippeTop.cohen()  # gamma = 1
SPINDLY = TippeTop(m=0.02, R=0.02, alpha=0.35, I1=1.25 * 3.2e-6, I3=3.2e-6)  # gamma = 1.25
# non-convex near the upright pole (tests/test_convexity.py): alpha = 0.7, gamma = 1.4, sigma = 2.5
NONCONVEX = TippeTop(m=0.02, R=0.02, alpha=0.7, I1=1.4 * 0.02 * 0.02**2 / 2.5, I3=0.02 * 0.02**2 / 2.5)


def _lam(top):
    return 2.0 * top.lambda_thres


def test_algebraic_and_rational_potential_agree_for_example1():
    lam = _lam(EX1)
    bv = tt.boundary_values(EX1, lam)
    z = np.linspace(-1 + 1e-9, 1 - 1e-9, 2001)
    D = np.linspace(bv.D1, bv.D0, 41)[:, None]
    Va, Vr = tt.potential(EX1, z, D, lam), tt.rational_potential(EX1, z, D, lam)
    assert np.max(np.abs(Va - Vr) / np.abs(Vr)) < 1e-10


def _sympy_numeric(top, lam, D):
    from tippetop.symbolic import SYM as S

    return {S.m: top.m, S.R: top.R, S.g: top.g, S.alpha: top.alpha, S.I1: top.I1, S.I3: top.I3,
            S.gamma: top.gamma, S.sigma: top.sigma, S.lam: lam, S.D: D}


def test_potential_equals_the_printed_formula_in_high_precision():
    """The library's pole-stable V against the printed (MErTT3) V of tippetop.symbolic.mett, evaluated
    in 30-digit mpmath (a different formula and a different precision), also next to the poles."""
    from tippetop.symbolic import SYM as S
    from tippetop.symbolic.mett import V_expr, d_expr

    lam = _lam(COHEN)
    D = 3e-4
    V = sp.lambdify(S.z, V_expr(sp.sqrt(d_expr())).subs(_sympy_numeric(COHEN, lam, D)), "mpmath")
    z = np.array([-1 + 1e-7, -0.9, -0.3, 0.0, 0.4, 0.9, 1 - 1e-7])
    with mp.workdps(30):
        ref = np.array([float(V(mp.mpf(float(zi)))) for zi in z])
    assert np.allclose(tt.potential(COHEN, z, D, lam), ref, rtol=1e-12, atol=0)


def test_potential_broadcasts_over_lambda():
    z = np.array([0.1, 0.2, 0.3])
    lam = np.array([1.0, 2.0, 3.0]) * EX1.lambda_thres
    v = tt.potential(EX1, z, 1e-4, lam)
    assert np.allclose(v, [float(tt.potential(EX1, zi, 1e-4, li)) for zi, li in zip(z, lam)], rtol=1e-15)


def test_f_of_z_and_constant_reproduce_V():
    """The printed constant plus f(z)/(2 I3 R^2 gamma^2 k) with the library's f against (rational_pot)
    as SymPy has it, evaluated in 30-digit mpmath."""
    from tippetop.symbolic import SYM as S
    from tippetop.symbolic.mett import rational_potential_expr

    lam = _lam(EX1)
    z = np.linspace(-0.95, 0.95, 50)
    D = 2e-4
    k = EX1.kappa
    const = EX1.m * EX1.g * EX1.R + (EX1.R**2 * D**2 * k - (1 - EX1.gamma) * lam**2) / (2 * EX1.R**2 * EX1.I1 * k)
    V = const + tt.f_of_z(EX1, z, D, lam) / (2 * EX1.I3 * EX1.R**2 * EX1.gamma**2 * k)
    Vr = sp.lambdify(S.z, rational_potential_expr().subs(_sympy_numeric(EX1, lam, D)), "mpmath")
    with mp.workdps(30):
        ref = np.array([float(Vr(mp.mpf(float(zi)))) for zi in z])
    assert np.allclose(V, ref, rtol=1e-12, atol=0)


def test_a_b_beta_against_the_printed_definitions():
    from tippetop.symbolic import SYM as S
    from tippetop.symbolic.mett import rational_ab

    lam = _lam(EX1)
    D = -1.5e-4
    p = {key: float(expr.subs(_sympy_numeric(EX1, lam, D)).evalf(30)) for key, expr in rational_ab().items()}
    assert float(tt.a_param(EX1, D, lam)) == pytest.approx(p["a"], rel=1e-13)
    assert float(tt.b_param(EX1, D, lam)) == pytest.approx(p["b"], rel=1e-13)
    assert tt.beta_param(EX1) == pytest.approx(p["beta"], rel=1e-13)
    del S


@pytest.mark.parametrize("fn", [tt.rational_potential, tt.f_of_z, tt.a_param, tt.b_param])
def test_rational_only_functions_refuse_algebraic_top(fn):
    args = (COHEN, 0.1, 1e-4, 1e-5) if fn in (tt.rational_potential, tt.f_of_z) else (COHEN, 1e-4, 1e-5)
    with pytest.raises(ValueError, match="needs a rational top"):
        fn(*args)
    with pytest.raises(ValueError, match="needs a rational top"):
        tt.beta_param(COHEN)


@pytest.mark.parametrize("z", [1.0, -1.0, 1.5, float("nan")])
def test_bad_z(z):
    with pytest.raises(ValueError, match=r"z must be finite real number\(s\) in \(-1, 1\)"):
        tt.potential(EX1, z, 1e-4, 1e-5)
    with pytest.raises(ValueError, match=r"z must be finite real number\(s\) in \(-1, 1\)"):
        tt.potential_d2z(EX1, z, 1e-4, 1e-5)


def test_g_of_z_allows_poles_but_not_beyond():
    assert np.isfinite(tt.g_of_z(EX1, [-1.0, 1.0])).all()
    with pytest.raises(ValueError, match=r"in \[-1, 1\]; got z=1.2"):
        tt.g_of_z(EX1, 1.2)


@pytest.mark.parametrize("lam", [0.0, -1e-5, float("nan"), float("inf")])
def test_bad_lambda(lam):
    with pytest.raises(ValueError, match="lam must be (a )?finite real number"):
        tt.potential(EX1, 0.1, 1e-4, lam)
    with pytest.raises(ValueError, match="lam must be (a )?finite real number"):
        tt.z_min(EX1, 1e-4, lam)
    with pytest.raises(ValueError, match="lam must be (a )?finite real number"):
        tt.potential(EX1, [0.1, 0.2], 1e-4, [1e-5, lam])


def test_bad_D():
    with pytest.raises(ValueError, match="D must be finite"):
        tt.potential(EX1, 0.1, float("nan"), 1e-5)


def test_potential_dz_and_d2z_match_finite_differences():
    lam = _lam(COHEN)
    z = np.linspace(-0.9, 0.9, 37)
    D = 2e-4
    h = 1e-5
    fd1 = (tt.potential(COHEN, z + h, D, lam) - tt.potential(COHEN, z - h, D, lam)) / (2 * h)
    fd2 = (tt.potential(COHEN, z + h, D, lam) - 2 * tt.potential(COHEN, z, D, lam) + tt.potential(COHEN, z - h, D, lam)) / h**2
    assert np.allclose(tt.potential_dz(COHEN, z, D, lam), fd1, rtol=1e-7)
    assert np.allclose(tt.potential_d2z(COHEN, z, D, lam), fd2, rtol=1e-4)


def test_potential_d2z_matches_sympy():
    from tippetop.symbolic import SYM as S
    from tippetop.symbolic.mett import V_expr, d_expr

    V = V_expr(sp.sqrt(d_expr()))
    top = COHEN
    subs = {S.m: top.m, S.R: top.R, S.g: top.g, S.alpha: top.alpha, S.I1: top.I1, S.I3: top.I3,
            S.gamma: top.gamma, S.sigma: top.sigma, S.lam: 7e-6, S.D: 3e-4}
    V2 = sp.lambdify(S.z, sp.diff(V.subs(subs), S.z, 2), "mpmath")
    for z in (-0.99, -0.3, 0.2, 0.97):
        assert float(tt.potential_d2z(top, z, 3e-4, 7e-6)) == pytest.approx(float(V2(mp.mpf(z))), rel=1e-10)


# ---------------------------------------------------------------- z_min against an mpmath minimiser


def _zmin_mp(top, D, lam):
    """Minimiser of V by bisection on the sign of the printed V'(z) in 60-digit arithmetic (exact derivative)."""
    with mp.workdps(60):
        lo, hi = mp.mpf(-1), mp.mpf(1)
        for _ in range(220):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if dV_printed(top, mid, D, lam) < 0 else (lo, mid)
        return (lo + hi) / 2


@pytest.mark.parametrize("top", [EX1, COHEN], ids=["example1", "cohen"])
@pytest.mark.parametrize("where", ["D0-1e-3", "D0-1e-7", "D0-1e-9", "D0+1e-9", "mid", "D1+1e-9", "D1+1e-7", "D1-1e-9"])
def test_z_min_agrees_with_mpmath_to_1e_12(top, where):
    lam = _lam(top)
    bv = tt.boundary_values(top, lam)
    pole, rel = where[:2], float(where[2:]) if where != "mid" else 0.0
    D = {"D0": bv.D0 * (1 + rel), "D1": bv.D1 * (1 - rel)}.get(pole, 0.5 * (bv.D0 + bv.D1))
    zm = float(tt.z_min(top, D, lam))
    ref = _zmin_mp(top, D, lam)
    assert abs(zm - float(ref)) < 1e-12
    if where in ("D0-1e-9", "D1+1e-9"):
        assert 1 - abs(zm) < 1e-6  # the case the issue asks for: z_min within 1e-6 of a pole


def test_z_min_moves_from_upright_to_inverted():
    lam = _lam(EX1)
    bv = tt.boundary_values(EX1, lam)
    frac = np.concatenate([[1e-6], np.linspace(0, 1, 201)[1:-1], [1 - 1e-6]])
    zm = tt.z_min(EX1, bv.D0 - frac * (bv.D0 - bv.D1), lam)
    assert np.all(np.diff(zm) < 0)
    assert zm[0] > 0.99 and zm[-1] < -0.99


def test_z_min_refuses_the_poles():
    lam = _lam(EX1)
    bv = tt.boundary_values(EX1, lam)
    with pytest.raises(ValueError, match="D != D0 and D != D1"):
        tt.z_min(EX1, bv.D0, lam)


def test_z_min_refuses_several_minima(monkeypatch):
    """For an algebraic top z_min first counts the minima; two minima give a ValueError (no such
    top turned up in the Proposition 1 sweep, so the count is faked here)."""
    import tippetop.mett as P

    monkeypatch.setattr(P, "count_minima", lambda top, D, lam, n=1024: np.full(np.shape(D), 2))
    with pytest.raises(ValueError, match="unique minimum; for this algebraic top V.* has 2 local minima"):
        tt.z_min(COHEN, 1e-4, _lam(COHEN))
    # a rational top is not counted (Proposition 1): z_min still answers, and answers right
    assert abs(float(tt.z_min(EX1, 1e-4, _lam(EX1))) - float(_zmin_mp(EX1, 1e-4, _lam(EX1)))) < 1e-12


def test_count_minima_is_one_for_cohen():
    lam = _lam(COHEN)
    bv = tt.boundary_values(COHEN, lam)
    D = np.linspace(bv.D1, bv.D0, 51)[1:-1]
    assert np.all(tt.count_minima(COHEN, D, lam) == 1)
    with pytest.raises(ValueError, match=r"n must be an integer in \[8, "):
        tt.count_minima(COHEN, D, lam, n=3)


def test_turning_points_bracket_z_min_and_solve_V_equals_E():
    lam = _lam(EX1)
    D = 1e-4
    zm = float(tt.z_min(EX1, D, lam))
    E = float(tt.potential(EX1, zm, D, lam)) * (1 + 1e-3)
    z1, z2 = tt.turning_points(EX1, E, D, lam)
    assert -1 < z1 < zm < z2 < 1
    assert np.allclose(tt.potential(EX1, np.array([z1, z2]), D, lam), E, rtol=1e-12)
    with pytest.raises(ValueError, match="turning_points needs E_tilde > V"):
        tt.turning_points(EX1, float(tt.potential(EX1, zm, D, lam)) * (1 - 1e-9), D, lam)


@settings(derandomize=True, deadline=None, max_examples=40)
@given(alpha=st.floats(0.05, 0.95), s=st.floats(0.02, 0.98), frac=st.floats(0.001, 0.999), c=st.floats(1.01, 5.0))
def test_z_min_is_the_grid_minimum_for_random_rational_tops(alpha, s, frac, c):
    top = random_rational_top(alpha, s)
    lam = c * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = bv.D0 - frac * (bv.D0 - bv.D1)
    zm = float(tt.z_min(top, D, lam))
    z = np.cos(np.linspace(1e-4, math.pi - 1e-4, 4001))
    assert float(tt.potential(top, zm, D, lam)) <= float(np.min(tt.potential(top, z, D, lam))) * (1 + 1e-13)


# ---------------------------------------------------------------- the METT along a run


@pytest.fixture(scope="module")
def run():
    return tt.simulate(EX1, 0.3, 0.1, 155.0, 0.3, dt_out=2e-4)


def _E_tilde_from_vectors(run):
    """E~ = 1/2 m (omega x a)^2 + 1/2 omega.L + m g s.z from the space-frame vectors of each state."""
    top = run.top
    Y = tt.vector_state_from_euler(top, run.theta, run.phi, run.theta_dot, run.phi_dot, run.omega3, run.nu_x, run.nu_y)
    e3, w = Y[0:3], Y[3:6]
    a = top.R * (top.alpha * e3 - np.array([0.0, 0.0, 1.0])[:, None])
    wxa = np.cross(w, a, axis=0)
    L = top.I1 * w + (top.I3 - top.I1) * np.sum(w * e3, axis=0) * e3
    return 0.5 * top.m * np.sum(wxa**2, axis=0) + 0.5 * np.sum(w * L, axis=0) + top.m * top.g * top.R * (1 - top.alpha * e3[2])


def test_mett_holds_along_a_rolling_and_gliding_run(run):
    """A consistency check of the formulas (the METT is an identity in the state): the library's E~
    and its g theta_dot^2 + V against E~ computed from the vectors omega x a and L."""
    assert np.max(np.abs(run.nu_x)) > 1e-3  # the run glides
    Ev = _E_tilde_from_vectors(run)
    assert np.allclose(run.modified_energy, Ev, rtol=1e-14, atol=0)
    z = np.cos(run.theta)
    r = Ev - tt.g_of_z(EX1, z) * run.theta_dot**2 - tt.potential(EX1, z, run.routh, run.jellett)
    assert np.max(np.abs(r)) < 1e-13 * np.max(Ev)


def test_boundary_values_are_V_at_the_poles():
    lam = _lam(EX1)
    bv = tt.boundary_values(EX1, lam)
    eps = 1e-9
    assert float(tt.potential(EX1, 1 - eps, bv.D0, lam)) == pytest.approx(bv.E0, rel=1e-7)
    assert float(tt.potential(EX1, -1 + eps, bv.D1, lam)) == pytest.approx(bv.E1, rel=1e-7)


def _upright_u2_mp(top, z):
    """u_t''(z) at t = R D0 / lambda in 50-digit mpmath (numerical derivative of the definition)."""
    with mp.workdps(50):
        al, ga, si = mp.mpf(top.alpha), mp.mpf(top.gamma), mp.mpf(top.sigma)

        def d(x):
            return ga + si * (al - x) ** 2 + si * ga * (1 - x * x)

        t0 = mp.sqrt(d(1)) / (1 - al)
        return mp.diff(lambda x: (mp.sqrt(d(x)) + t0 * (al - x)) ** 2 / (1 - x * x), mp.mpf(z), 2)


@pytest.mark.parametrize("name", ["example1", "cohen", "nonconvex"])
def test_upright_curvature_is_the_limit_of_u2(name):
    """upright_curvature_D0 (a closed form) against u'' of the definition 1e-12 below the pole, in 50
    digits (u'' approaches its limit linearly in 1 - z): positive for rational Example 1 and Cohen's
    top, negative for the counterexample of the Proposition 1 chapter."""
    I3 = 0.02**3 / 2.5
    top = {"example1": EX1, "cohen": COHEN,
           "nonconvex": TippeTop(m=0.02, R=0.02, alpha=0.7, I1=1.4 * I3, I3=I3)}[name]
    ref = float(_upright_u2_mp(top, mp.mpf(1) - mp.mpf("1e-12")))
    assert tt.upright_curvature_D0(top) == pytest.approx(ref, rel=1e-9)
    assert (ref < 0) == (name == "nonconvex")


# ---------------------------------------------------------------- (Energy3), (modified_energy3), (MErTT3)


def test_printed_energies_equal_their_vector_definitions_and_a_wrong_one_does_not():
    """E from 1/2 m s_dot^2 (s_dot = -omega x a, rolling) and E~ from 1/2 m (omega x a)^2, both with
    1/2 omega.L + m g s.z built from the vectors of Section 2, against the printed right-hand sides;
    a printed form with the sign of phi_dot flipped must fail; the METT follows from the derived E~."""
    from tippetop.symbolic import SYM as S
    from tippetop.symbolic import mett

    assert mett.energy3_residual() == 0
    assert mett.modified_energy3_residual() == 0
    assert mett.total_energy_split_residual() == 0
    assert mett.energy3_residual(mett.energy3().subs(S.phi_dot, -S.phi_dot)) != 0
    assert mett.separation_residual(mett.modified_energy3_vector()) == 0
    assert mett.separation_residual(mett.energy3_vector() + S.m * S.g * S.R) != 0

# ---------------------------------------------------------------- V', V'' and convexity on tops with gamma != 1
# dV/dz against the derivative of the printed V taken by mpmath in 40-digit arithmetic, on tops with
# gamma != 1 (Cohen's gamma = 1 makes gamma^2, gamma^3 and 1/gamma^2 the same number); q(z) of Proposition 1
# against the SymPy second derivative of (az + b)^2/(1 - z^2); convexity_scan against u_t''(z) differentiated
# by SymPy on the same grid, and convexity_sweep against the tops it says it builds.
@pytest.mark.parametrize("top", [EX1, SPINDLY], ids=["example1", "gamma-1.25"])
@pytest.mark.parametrize("z", [-0.95, -0.4, 0.1, 0.7, 0.98])
def test_potential_dz_is_the_derivative_of_V_at_40_digits(top, z):
    """dV/dz agrees with mpmath's derivative of the printed V (40 digits) to 1e-11 relative."""
    lam = 2.0 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = 0.3 * bv.D0 + 0.7 * bv.D1
    with mp.workdps(40):
        ref = mp.diff(lambda x: V_printed(top, x, D, lam), mp.mpf(z))
    assert float(tt.potential_dz(top, z, D, lam)) == pytest.approx(float(ref), rel=1e-11)


@pytest.mark.parametrize("top", [EX1, SPINDLY, COHEN], ids=["example1", "gamma-1.25", "cohen"])
def test_the_hand_derivative_of_the_printed_V_is_its_mpmath_derivative(top):
    """The reference dV/dz of tests/independent.py (differentiated by hand) against mpmath's numerical
    derivative of the reference V, 40 digits: the z_min reference rests on it."""
    lam = 2.0 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    for frac, z in [(0.1, -0.9), (0.5, 0.2), (0.9, 0.97)]:
        D = bv.D0 - frac * (bv.D0 - bv.D1)
        with mp.workdps(40):
            ref = mp.diff(lambda x, D=D: V_printed(top, x, D, lam), mp.mpf(z))
            assert float(dV_printed(top, z, D, lam)) == pytest.approx(float(ref), rel=1e-25)


@pytest.mark.parametrize("top", [EX1, SPINDLY], ids=["example1", "gamma-1.25"])
def test_potential_d2z_is_the_second_derivative_of_V_at_40_digits(top):
    lam = 1.5 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = 0.6 * bv.D0 + 0.4 * bv.D1
    for z in (-0.9, 0.0, 0.85):
        with mp.workdps(40):
            ref = mp.diff(lambda x: V_printed(top, x, D, lam), mp.mpf(z), 2)
        assert float(tt.potential_d2z(top, z, D, lam)) == pytest.approx(float(ref), rel=1e-9)


def test_convexity_q_is_the_second_derivative_of_the_rational_term():
    """d^2/dz^2 (az + b)^2/(1 - z^2) = 2 q(z)/(1 - z^2)^3 (rational_convex), checked at exact rationals."""
    a, b, z = sp.symbols("a b z")
    d2 = sp.diff((a * z + b) ** 2 / (1 - z**2), z, 2)
    for av, bv, zv in [(sp.Rational(3, 7), sp.Rational(-5, 4), sp.Rational(1, 3)), (-2, sp.Rational(1, 9), -0.5),
                       (sp.Rational(7, 2), 3, sp.Rational(-9, 10)), (1, -1, 0)]:
        expected = d2.subs({a: av, b: bv, z: zv}) * (1 - sp.Rational(zv) ** 2) ** 3 / 2
        got = float(tt.convexity_q(float(av), float(bv), float(zv)))
        assert got == pytest.approx(float(expected), rel=1e-13, abs=1e-13)


def _u2_sympy():
    """u_t''(z) for u_t = (sqrt(d(z)) + t (alpha - z))^2/(1 - z^2), by SymPy, as a NumPy function."""
    z, t, al, ga, si = sp.symbols("z t alpha gamma sigma")
    d = ga + si * (al - z) ** 2 + si * ga * (1 - z**2)
    u = (sp.sqrt(d) + t * (al - z)) ** 2 / (1 - z**2)
    return sp.lambdify((z, t, al, ga, si), sp.diff(u, z, 2), "numpy")


@pytest.mark.parametrize("top", [EX1, TippeTop.cohen(), SPINDLY, NONCONVEX],
                         ids=["example1", "cohen", "gamma-1.25", "nonconvex"])
def test_convexity_scan_is_the_grid_minimum_of_the_sympy_curvature(top):
    n_D, n_z = 9, 48
    lam = 2.0 * top.lambda_thres
    scan = tt.convexity_scan(top, lam, n_D=n_D, n_z=n_z)
    bv = tt.boundary_values(top, lam)
    frac = np.linspace(0.0, 1.0, n_D)
    t = top.R * (bv.D0 - frac * (bv.D0 - bv.D1)) / lam
    z = np.cos(np.pi * (np.arange(n_z) + 0.5) / n_z)  # the interior theta grid, in any order
    u2 = _u2_sympy()(z[None, :], t[:, None], top.alpha, top.gamma, top.sigma)
    i, j = np.unravel_index(np.argmin(u2), u2.shape)
    assert scan.min_curvature == pytest.approx(u2[i, j], rel=1e-8)
    assert scan.worst_t == pytest.approx(t[i], rel=1e-12) and scan.worst_z == pytest.approx(z[j], rel=1e-12)
    assert scan.worst_D_fraction == pytest.approx(frac[i], abs=1e-15)
    assert 0 < scan.roundoff < 1e-6 * np.max(np.abs(u2))
    assert scan.convex == bool(np.all(u2 > 0)) and scan.nonconvex == bool(np.any(u2 < 0))
    assert scan.nonconvex == (top is NONCONVEX)  # both outcomes of the flags are exercised
    assert (scan.alpha, scan.gamma, scan.sigma, scan.lam) == (top.alpha, top.gamma, top.sigma, lam)
    # the minima counted on the interior D values, by sign changes of the SymPy dV/dz on a fine grid
    zz = np.cos(np.linspace(np.pi, 0, 4001))[1:-1]
    Dm = (bv.D0 - frac[1:-1] * (bv.D0 - bv.D1))[:, None]
    dV = tt.potential_dz(top, zz[None, :], Dm, lam)
    n_min = np.sum((dV[:, :-1] < 0) & (dV[:, 1:] >= 0), axis=1)
    assert scan.max_minima == n_min.max() and scan.unique_min == bool(np.all(n_min == 1))


def test_convexity_sweep_scans_the_tops_it_names():
    """Each entry is the scan of the top with gamma = 1 - alpha + 2 alpha s, I3 = m R^2/sigma."""
    alphas, fracs, sigma, c = [0.2, 0.7], [0.25, 0.9], 2.5, 1.7
    out = tt.convexity_sweep(alphas, fracs, sigma, lam_over_thres=c, n_D=5, n_z=32)
    assert len(out) == 4
    for scan, (alpha, s) in zip(out, [(a, s) for a in alphas for s in fracs]):
        gamma = 1 - alpha + 2 * alpha * s
        assert scan.alpha == alpha and scan.gamma == pytest.approx(gamma, rel=1e-14)
        assert scan.sigma == pytest.approx(sigma, rel=1e-14)
        I3 = 0.02 * 0.02**2 / sigma
        top = TippeTop(m=0.02, R=0.02, alpha=alpha, I1=gamma * I3, I3=I3)
        assert scan.lam == pytest.approx(c * top.lambda_thres, rel=1e-14)
        assert scan == tt.convexity_scan(top, scan.lam, n_D=5, n_z=32)


@pytest.mark.parametrize("kw, msg", [({"sigma": 0.0}, "sigma must be"), ({"lam_over_thres": -1.0}, "lam_over_thres must"),
                                     ({"gamma_fractions": [0.5, 1.0]}, r"gamma_fractions must be finite real number\(s\) in \(0, 1\); got gamma_fractions=1.0")])
def test_convexity_sweep_bad_input(kw, msg):
    args = {"alphas": [0.3], "gamma_fractions": [0.5], "sigma": 2.0} | kw
    with pytest.raises(ValueError, match=msg):
        tt.convexity_sweep(**args)


# ---------------------------------------------------------------- V next to the poles, turning points, refusals
def _V_ref(top, z, D, lam, dps=50):
    with mp.workdps(dps):
        return V_printed(top, z, D, lam)


@pytest.mark.parametrize("top", [EX1, TippeTop.cohen()], ids=["example1", "cohen"])
@pytest.mark.parametrize("pole", ["upright", "inverted"])
def test_potential_keeps_its_digits_next_to_the_poles(top, pole):
    """V at z = +-(1 - 1e-9) with D within 1e-9 of the matching pole value agrees with the printed V
    in 50-digit arithmetic to 1e-12 relative (the numerator is written about the nearer pole)."""
    lam = 2.0 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    z, D = (1 - 1e-9, bv.D0 * (1 - 1e-9)) if pole == "upright" else (-1 + 1e-9, bv.D1 * (1 - 1e-9))
    ref = float(_V_ref(top, z, D, lam))
    assert float(tt.potential(top, z, D, lam)) == pytest.approx(ref, rel=1e-12)


def _turning_points_mp(top, E, D, lam):
    """z1 < z2 with V = E~ by bisection in 50-digit arithmetic on the printed V, either side of z_min."""
    with mp.workdps(50):
        zm = mp.mpf(float(tt.z_min(top, D, lam)))

        def root(lo, hi, sign):
            for _ in range(200):
                mid = (lo + hi) / 2
                if sign * (V_printed(top, mid, D, lam) - mp.mpf(E)) > 0:
                    lo = mid
                else:
                    hi = mid
            return float((lo + hi) / 2)

        return root(mp.mpf(-1) + mp.mpf(10) ** -30, zm, 1), root(mp.mpf(1) - mp.mpf(10) ** -30, zm, 1)


@pytest.mark.parametrize("frac", [0.05, 0.5, 0.95])
def test_turning_points_agree_with_a_50_digit_bisection(frac):
    """Across the inversion range D1 < D < D0 (z_min from near +1 to near -1)."""
    top = EX1
    lam = 2.0 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = bv.D0 - frac * (bv.D0 - bv.D1)
    zm = float(tt.z_min(top, D, lam))
    E = float(tt.potential(top, zm, D, lam)) * (1 + 2e-3)
    z1, z2 = tt.turning_points(top, E, D, lam)
    r1, r2 = _turning_points_mp(top, E, D, lam)
    assert abs(float(z1) - r1) < 1e-10 and abs(float(z2) - r2) < 1e-10


def test_turning_points_refuse_E_at_or_below_the_minimum():
    """E~ = V(z_min) exactly has no two turning points; the message names the first offending E~ and its D."""
    lam = 2.0 * EX1.lambda_thres
    D = np.array([1e-4, 2e-4])
    zm = tt.z_min(EX1, D, lam)
    vmin = tt.potential(EX1, zm, D, lam)
    with pytest.raises(ValueError, match="turning_points needs E_tilde > V"):
        tt.turning_points(EX1, float(vmin[0]), 1e-4, lam)
    E = np.array([vmin[0] * 1.01, vmin[1] * 0.99])
    with pytest.raises(ValueError, match=re.escape(f"= {vmin[1]!r}; got E_tilde={E[1]!r} (at D={D[1]!r})")):
        tt.turning_points(EX1, E, D, lam)


def test_turning_points_bad_input_named():
    lam = 2.0 * EX1.lambda_thres
    with pytest.raises(ValueError, match=r"^E_tilde must be finite real number\(s\) in .*; got E_tilde=nan$"):
        tt.turning_points(EX1, np.array([1.0, float("nan")]), 1e-4, lam)
    with pytest.raises(ValueError, match=r"^lam must be (a )?finite real number"):
        tt.turning_points(EX1, 1.0, 1e-4, -lam)
    with pytest.raises(ValueError, match=r"^lam must be (a )?finite real number"):
        tt.count_minima(EX1, 1e-4, 0.0)


@pytest.mark.parametrize("top", [EX1, COHEN, SPINDLY], ids=["example1", "cohen", "spindly"])
@pytest.mark.parametrize("omega3", [60.0, 155.0, 300.0])
def test_z_min_and_turning_points_are_a_numpy_bisection_to_the_bit(top, omega3):
    """The compiled bisections of z_min and turning_points give the bits of a plain NumPy bisection of
    the same functions (tests/independent.py), across the inversion range, close to both poles and
    at E~ from just above V(z_min) to far above it; the shape of a scalar D is kept."""
    lam = top.R * top.I3 * omega3 * (math.cos(0.1) - top.alpha)
    bv = tt.boundary_values(top, lam)
    D = np.concatenate([np.linspace(bv.D1, bv.D0, 103)[1:-1], bv.D0 - np.array([1e-9, 1e-13]) * (bv.D0 - bv.D1),
                        bv.D1 + np.array([1e-9, 1e-13]) * (bv.D0 - bv.D1)])
    zm = tt.z_min(top, D, lam)
    assert np.array_equal(zm, z_min_numpy(top, D, lam))
    assert 1 - zm.max() < 1e-6 and 1 + zm.min() < 1e-6  # some z_min close to each pole
    V = tt.potential(top, zm, D, lam)
    E = V[None, :] + np.array([1e-12, 1e-6, 1e-2, 0.5, 4.0])[:, None] * np.abs(V)[None, :]
    z1, z2 = tt.turning_points(top, E, D, lam)
    r1, r2 = turning_points_numpy(top, E, D, lam)
    assert z1.shape == z2.shape == E.shape
    assert np.array_equal(z1, r1) and np.array_equal(z2, r2)
    g1, g2 = tt.turning_points(top, E, D, lam, zm=zm)  # z_min given, broadcast against E~
    assert np.array_equal(g1, z1) and np.array_equal(g2, z2)
    assert tt.z_min(top, D[3], lam).shape == () and tt.turning_points(top, E[0, 3], D[3], lam)[0].shape == ()


def test_importing_mett_compiles_nothing(tmp_path):
    """The compiled bisections are compiled on first call, not at import (a fresh numba cache)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    code = ("import numba, tippetop.mett as m; "
            "print(sum(len(f.signatures) for f in vars(m).values() if isinstance(f, numba.core.registry.CPUDispatcher)), "
            "sum(isinstance(f, numba.core.registry.CPUDispatcher) for f in vars(m).values()))")
    root = str(Path(tt.__file__).resolve().parents[1])  # this checkout's tippetop
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path),
               PYTHONPATH=os.pathsep.join([root, *filter(None, [os.environ.get("PYTHONPATH")])]))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True,
                         preexec_fn=cpu_limited(120, grace=5))
    compiled, dispatchers = map(int, out.stdout.split())
    assert dispatchers >= 4 and compiled == 0


def test_turning_points_check_a_given_z_min():
    lam = 2.0 * EX1.lambda_thres
    D = np.array([1e-4, 2e-4])
    zm = tt.z_min(EX1, D, lam)
    E = tt.potential(EX1, zm, D, lam) * (1 + 1e-3)
    with pytest.raises(ValueError, match=r"^zm must be finite real number\(s\) in \(-1, 1\); got zm=1\.0$"):
        tt.turning_points(EX1, E, D, lam, zm=1.0)
    with pytest.raises(ValueError, match=r"^zm must be z_min\(top, D, lam\) of a shape that broadcasts to \(2,\), "):
        tt.turning_points(EX1, E, D, lam, zm=np.append(zm, 0.0))
    with pytest.raises(ValueError, match="turning_points needs E_tilde > V"):  # E~ below V at the zm given
        tt.turning_points(EX1, E, D, lam, zm=zm[::-1] * 0.5)


def test_count_minima_smallest_grid_is_8():
    lam = 2.0 * tt.TippeTop.cohen().lambda_thres
    assert int(tt.count_minima(tt.TippeTop.cohen(), 1e-4, lam, n=8)) == 1
    with pytest.raises(ValueError, match=r"n must be an integer in \[8, 1000000\]; got n=7"):
        tt.count_minima(tt.TippeTop.cohen(), 1e-4, lam, n=7)


def test_z_min_names_the_D_with_several_minima(monkeypatch):
    import importlib

    P = importlib.import_module("tippetop.mett")
    monkeypatch.setattr(P, "count_minima", lambda top, D, lam, n=1024: np.where(np.asarray(D) > 1.5e-4, 2, 1))
    lam = 2.0 * COHEN.lambda_thres
    with pytest.raises(ValueError, match=r"has 2 local minima at D=np.float64\(0.0002\)|has 2 local minima at D=0.0002"):
        tt.z_min(COHEN, np.array([1e-4, 2e-4]), lam)


@pytest.mark.parametrize("fn, args, subject", [
    (tt.rational_potential, (0.1, 1e-4, 1e-5), "rational_potential"), (tt.f_of_z, (0.1, 1e-4, 1e-5), "a (a_def)"),
    (tt.a_param, (1e-4, 1e-5), "a (a_def)"), (tt.b_param, (1e-4, 1e-5), "b (b_def)"), (tt.beta_param, (), "beta (beta_def)"),
])
def test_rational_only_functions_name_themselves(fn, args, subject):
    """The refusal names the formula that needs a rational top."""
    with pytest.raises(ValueError, match=rf"^{subject.replace('(', '[(]').replace(')', '[)]')} needs a rational top"):
        fn(COHEN, *args)
