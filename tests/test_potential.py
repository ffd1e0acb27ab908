"""The METT potential (MErTT3), (rational_pot), (defn_of_fz), a, b, beta, z_min, turning points and the
printed rates of Section 3."""

import math

import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from tops import random_rational_top

import tippetop as tt
from tippetop import TippeTop

EX1 = TippeTop.example1()
COHEN = TippeTop.cohen()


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
    """Minimiser of V by bisection on (1 - z^2)^2 V'(z) in 60-digit arithmetic (exact derivative)."""
    with mp.workdps(60):
        m, R, a, I1, I3, g = (mp.mpf(x) for x in (top.m, top.R, top.alpha, top.I1, top.I3, top.g))
        gam, sig, D, lam = I1 / I3, m * R**2 / I3, mp.mpf(D), mp.mpf(lam)

        def h(z):
            d = gam + sig * (a - z) ** 2 + sig * gam * (1 - z * z)
            dp = -2 * sig * (a - z) - 2 * sig * gam * z
            N = lam * mp.sqrt(d) + R * D * (a - z)
            Np = lam * dp / (2 * mp.sqrt(d)) - R * D
            w = 1 - z * z
            return (2 * N * Np * w + 2 * z * N**2) / (2 * I3 * R**2 * gam**2) - m * g * R * a * w * w

        lo, hi = mp.mpf(-1), mp.mpf(1)
        for _ in range(220):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if h(mid) < 0 else (lo, mid)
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
    assert np.max(np.abs(tt.mett_residual(run))) < 1e-13 * np.max(Ev)


def test_printed_rates_match_the_run_and_a_wrong_rate_does_not(run):
    rc = tt.rate_check(run)
    assert max(rc.deriv_D, rc.deriv_E) < 1e-6 and max(rc.integral_D, rc.integral_E) < 1e-7
    dD, dE = tt.printed_rates(run)
    wrong = tt.rate_check(run, (dD - EX1.gamma * EX1.m * EX1.R * np.sin(run.theta) / np.sqrt(
        tt.d_of_z(EX1, np.cos(run.theta))) * run.phi_dot * run.nu_x, dE))
    assert wrong.deriv_D > 1e-3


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
