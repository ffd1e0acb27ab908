"""Proposition 2 (local_min): delta_-, delta_+, the D windows, their sharpness, both signs."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from tops import random_rational_top

import tippetop as tt
from tippetop import TippeTop
from tippetop.symbolic import SYM
from tippetop.symbolic import minimum as sm

EX1 = TippeTop.example1()
LAM1 = 2 * EX1.lambda_thres


# ------------------------------------------------------------------ the roots solve their equations
@pytest.mark.parametrize("eps", [1e-3, 0.01, 0.1, 0.5, 0.99])
def test_delta_minus_solves_delta_1_1(eps):
    """(delta-1-1) written out by hand from the paper, independently of the library's coefficients."""
    d = float(tt.delta_minus(EX1, eps, LAM1))
    al, ga, beta = EX1.alpha, EX1.gamma, tt.beta_param(EX1)
    lhs = al * (1 - al) * ga * LAM1 * d + al * d**2 + d**2 / eps**2 * (1 - eps) * (1 + al) ** 2
    rhs = al**2 * ga**2 * LAM1**2 - beta / 2 * (2 - eps) ** 2 * (1 + al) ** 2
    assert d > 0
    assert lhs == pytest.approx(rhs, rel=1e-12)


@pytest.mark.parametrize("eps", [1e-3, 0.01, 0.1, 0.5, 0.99])
def test_delta_two_solves_delta_plus_1(eps):
    d = float(tt.delta_two(EX1, eps, LAM1))
    al, ga, beta = EX1.alpha, EX1.gamma, tt.beta_param(EX1)
    lhs = d**2 / eps**2 * (1 - eps) * (1 - al) ** 2 + al * ga * LAM1 * d * (1 + al) - al * d**2
    rhs = al**2 * ga**2 * LAM1**2 + beta / 2 * (2 - eps) ** 2 * (1 - al) ** 2
    assert d > 0
    assert lhs == pytest.approx(rhs, rel=1e-12)
    # below the root the inequality (delta+1) holds
    d2 = 0.9 * d
    assert d2**2 / eps**2 * (1 - eps) * (1 - al) ** 2 + al * ga * LAM1 * d2 * (1 + al) - al * d2**2 < rhs


def test_delta_two_takes_the_smaller_root_when_the_quadratic_is_concave():
    eps = 0.95  # (1-eps)(1-alpha)^2/eps^2 < alpha: negative delta^2 coefficient
    al = EX1.alpha
    assert (1 - eps) * (1 - al) ** 2 / eps**2 - al < 0
    d = float(tt.delta_two(EX1, eps, LAM1))
    # and it is the first delta where z_min leaves [1 - eps, 1]
    assert d == pytest.approx(float(tt.delta_by_bisection(EX1, eps, LAM1, "D0", +1)), rel=1e-8)


def test_vectorised_over_eps_and_lam():
    eps = np.array([0.01, 0.1, 0.3])
    lam = np.array([[1.5], [3.0]]) * EX1.lambda_thres
    out = tt.delta_minus(EX1, eps, lam)
    assert out.shape == (2, 3)
    assert out[1, 2] == float(tt.delta_minus(EX1, 0.3, 3.0 * EX1.lambda_thres))
    assert isinstance(tt.delta_plus(EX1, 0.1, LAM1), float)


# ------------------------------------------------------------------ the D windows
def test_D_near_D1_and_D0_give_a_minus_b_and_a_plus_b_equal_delta():
    delta = 1e-8
    for sign in (1, -1):
        D = tt.D_near_D1(EX1, LAM1, delta, sign)
        a, b = tt.a_param(EX1, D, LAM1), tt.b_param(EX1, D, LAM1)
        assert float(a - b) == pytest.approx(-sign * delta, rel=1e-6)
        D = tt.D_near_D0(EX1, LAM1, delta, sign)
        a, b = tt.a_param(EX1, D, LAM1), tt.b_param(EX1, D, LAM1)
        assert float(a + b) == pytest.approx(sign * delta, rel=1e-6)


def test_windows_are_the_D_offsets_where_a_minus_b_is_delta_and_z_min_leaves():
    """The D windows of Example 1, checked without their formula: at D = D1 + window, |a - b| of
    (a_def), (b_def) is delta_- (and |a + b| is delta_+ at D0 - window); and for the paper's sign the
    window is where z_min (from dV/dz) leaves the eps-interval."""
    eps = 0.1
    w1, w0 = float(tt.window_D1(EX1, eps, LAM1)), float(tt.window_D0(EX1, eps, LAM1))
    bv = tt.boundary_values(EX1, LAM1)
    for D in (bv.D1 + w1, bv.D1 - w1):
        d = float(tt.a_param(EX1, D, LAM1) - tt.b_param(EX1, D, LAM1))
        assert abs(d) == pytest.approx(float(tt.delta_minus(EX1, eps, LAM1)), rel=1e-9)
    for D in (bv.D0 - w0, bv.D0 + w0):
        d = float(tt.a_param(EX1, D, LAM1) + tt.b_param(EX1, D, LAM1))
        assert abs(d) == pytest.approx(float(tt.delta_plus(EX1, eps, LAM1)), rel=1e-9)
    assert float(tt.z_min(EX1, bv.D1 + 0.999 * w1, LAM1)) <= -1 + eps < float(tt.z_min(EX1, bv.D1 + 1.001 * w1, LAM1))
    assert float(tt.z_min(EX1, bv.D0 - 0.999 * w0, LAM1)) >= 1 - eps > float(tt.z_min(EX1, bv.D0 - 1.001 * w0, LAM1))


# ------------------------------------------------------------------ independent roots (mpmath, 40 digits)
def _mp_quadratic_roots(top, eps, lam, sign, pole):
    """The positive roots in delta of the paper's printed quadratics, (delta-1-1) near D1 and the
    equality in (delta+1) near D0, with the linear term's sign flipped for sign=-1, written out
    here from the paper and solved with mpmath at 40 digits (not the library's coefficients)."""
    with mpmath.workdps(40):
        al, ga, la, e = (mpmath.mpf(x) for x in (top.alpha, top.gamma, lam, eps))
        beta = 2 * mpmath.mpf(top.m) * top.g * mpmath.mpf(top.R) ** 3 * al * top.I3 * ga**2 * (ga + al**2 - 1)
        if pole == "D1":
            A = al + (1 - e) * (1 + al) ** 2 / e**2
            B = sign * al * (1 - al) * ga * la
            C = al**2 * ga**2 * la**2 - beta / 2 * (2 - e) ** 2 * (1 + al) ** 2
        else:
            A = (1 - e) * (1 - al) ** 2 / e**2 - al
            B = sign * al * ga * la * (1 + al)
            C = al**2 * ga**2 * la**2 + beta / 2 * (2 - e) ** 2 * (1 - al) ** 2
        roots = mpmath.polyroots([A, B, -C], maxsteps=200, extraprec=200)
        return sorted(float(mpmath.re(r)) for r in roots if abs(mpmath.im(r)) < 1e-30 and mpmath.re(r) > 0)


def _mp_p_root_near_D1(top, eps, lam, sign):
    """The delta where p(-1+eps) = 0 at D = D1 + sign delta/(R(1+alpha)k), found by mpmath bisection
    on p(z) = 2(az+b)(bz+a) - beta(1-z^2)^2 itself, with a, b, D1 written out from the paper."""
    with mpmath.workdps(40):
        al, ga, la, e, R = (mpmath.mpf(x) for x in (top.alpha, top.gamma, lam, eps, top.R))
        k = mpmath.sqrt(ga + al**2 - 1)
        beta = 2 * mpmath.mpf(top.m) * top.g * R**3 * al * top.I3 * ga**2 * (ga + al**2 - 1)
        D1 = -la * (1 + al - ga) / (R * (1 + al) * k)

        def p_at(delta):
            D = D1 + sign * delta / (R * (1 + al) * k)
            a, b = -(1 - ga) * la - R * D * k, al * la + al * R * D * k
            z = -1 + e
            return 2 * (a * z + b) * (b * z + a) - beta * (1 - z**2) ** 2

        lo, hi = mpmath.mpf(0), la
        assert p_at(lo) > 0
        while p_at(hi) > 0:
            hi *= 2
        for _ in range(120):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if p_at(mid) > 0 else (lo, mid)
        return float((lo + hi) / 2)


TOPS = [EX1, TippeTop.rational(m=0.1, R=0.05, alpha=0.6, I3=0.5 * 0.1 * 0.05**2),
        TippeTop.rational(m=0.3, R=0.01, alpha=0.15, I3=0.9 * 0.3 * 0.01**2)]


@pytest.mark.parametrize("top", TOPS, ids=["example1", "alpha0.6", "alpha0.15"])
@pytest.mark.parametrize(("eps", "C"), [(1e-3, 1.2), (0.1, 2.0), (0.5, 5.0), (0.95, 1.05)])
@pytest.mark.parametrize("sign", [1, -1])
def test_bounds_are_the_roots_of_the_printed_quadratics_and_of_p(top, eps, C, sign):
    """delta_- (sign +1), delta_minus_sharp and delta_plus_sharp against the mpmath roots of the
    paper's quadratics, and the D1 bounds against the root of p(-1+eps) itself."""
    lam = C * top.lambda_thres
    (r1,) = _mp_quadratic_roots(top, eps, lam, sign, "D1")
    assert float(tt.delta_minus_sharp(top, eps, lam, sign)) == pytest.approx(r1, rel=1e-12)
    assert r1 == pytest.approx(_mp_p_root_near_D1(top, eps, lam, sign), rel=1e-12)
    if sign == 1:
        assert float(tt.delta_minus(top, eps, lam)) == pytest.approx(r1, rel=1e-12)
    r0 = _mp_quadratic_roots(top, eps, lam, sign, "D0")
    got = float(tt.delta_plus_sharp(top, eps, lam, sign))
    if r0:
        assert got == pytest.approx(r0[0], rel=1e-12)  # the smallest positive root
        if sign == 1:
            assert float(tt.delta_two(top, eps, lam)) == pytest.approx(r0[0], rel=1e-12)
    else:
        assert math.isinf(got)


# ------------------------------------------------------------------ the hypothesis property test
# I3 = c m R^2. gamma + alpha^2 - 1 = alpha^2 c/(1 + c) is computed with cancellation, and
# TippeTop.is_rational (tolerance 1e-12) rejects some rational tops when it is below ~1e-3
# (alpha = 0.05, c = 0.1: reported to the foundation); alpha >= 0.1, c >= 0.2 keep it >= 1.6e-3.
tops = st.builds(
    lambda m, R, alpha, c: TippeTop.rational(m=m, R=R, alpha=alpha, I3=c * m * R * R),
    m=st.floats(0.005, 0.5),
    R=st.floats(0.005, 0.1),
    alpha=st.floats(0.1, 0.95),
    c=st.floats(0.2, 1.0),
)


@settings(derandomize=True, deadline=None, max_examples=150)
@given(top=tops, eps=st.floats(1e-3, 0.999), C=st.floats(1.001, 20.0), frac=st.floats(0.01, 0.99),
       sign=st.sampled_from([1, -1]))
def test_z_min_in_the_eps_interval_below_the_bounds_for_both_signs(top, eps, C, frac, sign):
    """Proposition 2 for both signs of +-: for delta = frac * delta_-+ the minimum of V found by
    tippetop.z_min (dV/dz of the algebraic potential, not p(z)) lies in the eps-interval; and
    for the paper's sign the bounds are sharp: 1 % above them the minimum is outside."""
    lam = C * top.lambda_thres
    dm = float(tt.delta_minus(top, eps, lam))
    dp = float(tt.delta_plus(top, eps, lam))
    zl = float(tt.z_min(top, tt.D_near_D1(top, lam, frac * dm, sign), lam))
    zr = float(tt.z_min(top, tt.D_near_D0(top, lam, frac * dp, sign), lam))
    assert -1.0 <= zl <= -1.0 + eps
    assert 1.0 - eps <= zr <= 1.0
    if sign == 1:
        assert float(tt.z_min(top, tt.D_near_D1(top, lam, 1.01 * dm, 1), lam)) > -1.0 + eps
        assert float(tt.z_min(top, tt.D_near_D0(top, lam, 1.01 * dp, 1), lam)) < 1.0 - eps


@settings(derandomize=True, deadline=None, max_examples=60)
@given(top=tops, eps=st.floats(1e-3, 0.99), C=st.floats(1.001, 20.0))
def test_delta_plus_is_delta_two_and_the_lower_sign_bounds_are_larger(top, eps, C):
    """delta_1 is never the minimum in delta_+ (delta_2 < 2 alpha gamma lambda/(1+alpha) < delta_1),
    delta_- is the root of the printed quadratic (mpmath) and the lower sign allows more."""
    lam = C * top.lambda_thres
    d2 = float(tt.delta_two(top, eps, lam))
    assert d2 < 2 * top.alpha * top.gamma * lam / (1 + top.alpha) < float(tt.delta_one(top, lam))
    assert float(tt.delta_plus(top, eps, lam)) == d2
    # the sharp bounds are the mpmath roots of the printed quadratics (not the library's helpers)
    (upper,) = _mp_quadratic_roots(top, eps, lam, 1, "D1")
    (lower,) = _mp_quadratic_roots(top, eps, lam, -1, "D1")
    assert float(tt.delta_minus(top, eps, lam)) == pytest.approx(upper, rel=1e-11)
    assert lower > upper
    assert float(tt.delta_minus_sharp(top, eps, lam, -1)) == pytest.approx(lower, rel=1e-11)
    assert d2 == pytest.approx(_mp_quadratic_roots(top, eps, lam, 1, "D0")[0], rel=1e-11)
    assert float(tt.delta_plus_sharp(top, eps, lam, -1)) > d2


@settings(derandomize=True, deadline=None, max_examples=6)
@given(top=tops, C=st.floats(1.001, 20.0), sign=st.sampled_from([1, -1]))
def test_sharp_bounds_agree_with_bisection_on_z_min(top, C, sign):
    lam = C * top.lambda_thres
    eps = np.array([0.005, 0.05, 0.3])
    for pole, sharp in (("D1", tt.delta_minus_sharp), ("D0", tt.delta_plus_sharp)):
        expect = sharp(top, eps, lam, sign)
        got = tt.delta_by_bisection(top, eps, lam, pole, sign)
        fin = np.isfinite(expect)
        assert np.array_equal(fin, np.isfinite(got))
        np.testing.assert_allclose(got[fin], expect[fin], rtol=1e-7)


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("eps", [0.0, 1.0, -0.1, 1.5, float("nan")])
def test_eps_outside_zero_one(eps):
    with pytest.raises(ValueError, match=r"eps must be finite real number\(s\) in \[1e-15, 1\).*got eps="):
        tt.delta_minus(EX1, eps, LAM1)
    with pytest.raises(ValueError, match=r"eps must be finite real number"):
        tt.delta_plus(EX1, [0.1, eps], LAM1)


@pytest.mark.parametrize("C", [1.0, 0.5, -1.0, float("nan"), float("inf")])
def test_lambda_not_above_threshold(C):
    with pytest.raises(ValueError, match=r"^lam must be .*got lam=.*Proposition 2 assumes lambda > lambda_thres = "):
        tt.delta_minus(EX1, 0.1, C * EX1.lambda_thres)
    with pytest.raises(ValueError, match=r"lambda > lambda_thres"):
        tt.window_D0(EX1, 0.1, C * EX1.lambda_thres)


@pytest.mark.parametrize("fn", [tt.delta_minus, tt.delta_plus, tt.window_D1, tt.window_D0])
def test_needs_a_rational_top(fn):
    with pytest.raises(ValueError, match="needs a rational top"):
        fn(TippeTop.cohen(), 0.1, 2 * TippeTop.cohen().lambda_thres)


def test_bad_sign_delta_pole():
    with pytest.raises(ValueError, match=r"sign must be \+1 .* or -1 .*got sign=0"):
        tt.delta_minus_sharp(EX1, 0.1, LAM1, 0)
    with pytest.raises(ValueError, match=r"delta must be finite real number\(s\) in \[0, .*got delta=-1"):
        tt.D_near_D1(EX1, LAM1, -1e-8)
    with pytest.raises(ValueError, match=r"pole must be one of 'D1', 'D0'"):
        tt.delta_by_bisection(EX1, 0.1, LAM1, "north")


def test_lower_sign_bound_near_D0_is_infinite_at_large_eps():
    # no positive root needs lam below the threshold, which delta_two refuses first; for the lower
    # sign at large eps the quadratic has no positive root and delta_plus_sharp is +inf: z_min
    # (from dV/dz) stays in [1 - eps, 1] however far D moves above D0 (it tends to alpha).
    assert math.isinf(float(tt.delta_plus_sharp(EX1, 0.9, LAM1, -1)))
    assert _mp_quadratic_roots(EX1, 0.9, LAM1, -1, "D0") == []
    far = tt.D_near_D0(EX1, LAM1, np.geomspace(1e-12, 1e3, 60) * LAM1, -1)
    assert np.all(tt.z_min(EX1, far, LAM1) >= 1 - 0.9)


# ------------------------------------------------------------------ the symbolic proof
@pytest.mark.parametrize("sign", [1, -1])
def test_p_at_the_eps_points_is_a_positive_multiple_of_the_conditions(sign):
    S = SYM
    p = sm.p_expr()
    a1, b1 = sm.ab_near_D1(sign)
    lhs, rhs = sm.delta_minus_condition(sign)
    pm = p.subs({S.a: a1, S.b: b1}).subs(S.z, -1 + S.eps)
    assert sp.simplify(pm - 2 * S.eps**2 / (1 + S.alpha) ** 2 * (rhs - lhs)) == 0
    assert sp.simplify(a1 * b1 - sm.ab_D1_formula(sign)) == 0
    a0, b0 = sm.ab_near_D0(sign)
    lhs, rhs = sm.delta_plus_condition(sign)
    pp = p.subs({S.a: a0, S.b: b0}).subs(S.z, 1 - S.eps)
    assert sp.simplify(pp - 2 * S.eps**2 / (1 - S.alpha) ** 2 * (lhs - rhs)) == 0
    assert sp.simplify(a0 * b0 - sm.ab_D0_formula(sign)) == 0


def test_rho_below_a_quarter_certificate():
    lhs, square, t = sm.rho_quarter_certificate()
    assert sp.simplify(lhs - square) == 0
    # the base 1 + alpha - 2 t alpha is > 1 - alpha > 0 for t < 1: 1/4 - rho > 0 strictly
    base = 1 + SYM.alpha - 2 * t * SYM.alpha
    assert sp.expand(base.subs(t, 1) - (1 - SYM.alpha)) == 0


# ------------------------------------------------------------------ rho, g_for_lambda, the Proposition 2 record
# rho is checked through what it claims to mean (the r.h.s. of (delta-1), built from beta_param and
# lambda_thres, vanishes at lambda = sqrt(rho)(2 - eps) lambda_thres), not by retyping it; g_for_lambda by
# building the top with that g and asking it for lambda_thres.
def _rhs_delta_1(top, lam, eps):
    """The r.h.s. of (delta-1): (alpha gamma lambda)^2 - beta/2 (2 - eps)^2 (1 + alpha)^2."""
    al, ga = top.alpha, top.gamma
    return (al * ga * lam) ** 2 - 0.5 * tt.beta_param(top) * (2 - eps) ** 2 * (1 + al) ** 2


@pytest.mark.parametrize("alpha, s", [(0.3, 0.5), (0.1, 0.2), (0.8, 0.9), (0.55, 0.05)])
@pytest.mark.parametrize("eps", [0.01, 0.5, 0.99])
def test_rho_is_where_the_rhs_of_delta_1_changes_sign(alpha, s, eps):
    top = random_rational_top(alpha, s)
    rho = tt.rho(top)
    assert 0 < rho < 0.25
    lam_star = math.sqrt(rho) * (2 - eps) * top.lambda_thres
    scale = (top.alpha * top.gamma * lam_star) ** 2
    assert abs(_rhs_delta_1(top, lam_star, eps)) < 1e-12 * scale
    assert _rhs_delta_1(top, lam_star * (1 + 1e-6), eps) > 0 > _rhs_delta_1(top, lam_star * (1 - 1e-6), eps)


def test_rho_needs_a_rational_top():
    with pytest.raises(ValueError, match=r"^rho \(gamma_alpha_estimate\) needs a rational top"):
        tt.rho(TippeTop.cohen())


@pytest.mark.parametrize("C", [1.0, 2.0, 3.5])
def test_g_for_lambda_makes_lambda_C_times_the_threshold(C):
    """With g = g_for_lambda(top, lam, C), the same top under that gravity has C lambda_thres = lam."""
    for lam in (1e-6, 4e-5):
        g = float(tt.g_for_lambda(EX1, lam, C))
        moved = TippeTop(m=EX1.m, R=EX1.R, alpha=EX1.alpha, I1=EX1.I1, I3=EX1.I3, g=g)
        assert C * moved.lambda_thres == pytest.approx(lam, rel=1e-13)
    assert float(tt.g_for_lambda(EX1, 2.0 * EX1.lambda_thres)) == pytest.approx(EX1.g, rel=1e-14)  # C = 2 default
    lams = np.array([1e-6, 2e-6])
    assert np.allclose(tt.g_for_lambda(EX1, lams, C), [float(tt.g_for_lambda(EX1, x, C)) for x in lams], rtol=1e-15)


@pytest.mark.parametrize("lam", [0.0, -1e-6, float("nan")])
def test_g_for_lambda_bad_lambda(lam):
    with pytest.raises(ValueError, match=r"^lam must be (a )?finite real number.*; got lam="):
        tt.g_for_lambda(EX1, lam)
    with pytest.raises(ValueError, match=r"^lam must be (a )?finite real number"):
        tt.g_for_lambda(EX1, [1e-6, lam])


def test_g_for_lambda_bad_C():
    with pytest.raises(ValueError, match=r"^C must be a finite real number in"):
        tt.g_for_lambda(EX1, 1e-6, C=0.0)


def test_proposition2_numbers_are_the_named_quantities():
    """Each field of the record is the quantity it names, for the lambda and eps it was asked for."""
    lam, eps, eps_t = 2.5 * EX1.lambda_thres, 0.2, 0.02
    p = tt.proposition2_numbers(EX1, lam, eps=eps, eps_tight=eps_t)
    bv = tt.boundary_values(EX1, lam)
    assert (p.lam, p.eps, p.eps_tight) == (lam, eps, eps_t)
    assert p.C == pytest.approx(2.5, rel=1e-14)
    assert (p.D1, p.D0) == (bv.D1, bv.D0)
    assert p.delta_minus == float(tt.delta_minus(EX1, eps, lam))
    assert p.delta_plus == float(tt.delta_plus(EX1, eps, lam))
    assert p.window_D1 == float(tt.window_D1(EX1, eps, lam))
    assert p.window_D0 == float(tt.window_D0(EX1, eps, lam))
    assert p.window_D1_tight == float(tt.window_D1(EX1, eps_t, lam))
    assert p.tightening == pytest.approx(p.window_D1 / p.window_D1_tight, rel=1e-15) and p.tightening > 1
    # the windows are the deltas in units of D: D at the window's edge is D_near_D1 at delta_-
    assert float(tt.D_near_D1(EX1, lam, p.delta_minus)) - bv.D1 == pytest.approx(p.window_D1, rel=1e-12)
    assert bv.D0 - float(tt.D_near_D0(EX1, lam, p.delta_plus)) == pytest.approx(p.window_D0, rel=1e-12)


def test_delta_by_bisection_wants_one_lambda():
    with pytest.raises(ValueError, match=r"^lam must be a single number here; got an array of shape \(2,\)"):
        tt.delta_by_bisection(EX1, 0.1, np.array([2.0, 3.0]) * EX1.lambda_thres)


def test_defaults_are_the_papers_choices():
    """Configuration: the sharp deltas default to the paper's upper sign (+1), and Example 1's
    numbers to eps = 0.1, eps_tight = 0.01; scalars come back as NumPy floats, not 0-d arrays."""
    lam = 2.0 * EX1.lambda_thres
    assert tt.delta_minus_sharp(EX1, 0.1, lam) == tt.delta_minus_sharp(EX1, 0.1, lam, +1)
    assert tt.delta_plus_sharp(EX1, 0.1, lam) == tt.delta_plus_sharp(EX1, 0.1, lam, +1)
    p = tt.proposition2_numbers(EX1, lam)
    assert (p.eps, p.eps_tight) == (0.1, 0.01)
    for value in (tt.delta_minus(EX1, 0.1, lam), tt.delta_one(EX1, lam), tt.window_D0(EX1, 0.1, lam)):
        assert type(value) is np.float64


# ------------------------------------------------------------------ figures and explorer
def test_window_figure_and_explorer():
    from matplotlib.figure import Figure

    from tippetop.plotting.minimum import figure_windows
    from tippetop.widgets.minimum import WindowExplorer

    fig = figure_windows(EX1, eps=0.05, C=3.0)
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    ex = WindowExplorer(EX1, eps=0.1, C=2.0)
    out = ex.update(eps=0.02, C=1.5)
    assert out is ex.figure and len(ex.figure.axes) == 3
    assert ex.png().startswith(b"\x89PNG")
    import base64
    import io

    import PIL.Image

    static = PIL.Image.open(io.BytesIO(base64.b64decode(ex._repr_mimebundle_()["image/png"])))
    assert static.info["Tippetop-Data"] == "axes=3 empty=0"  # the site's picture says it plots data
    with pytest.raises(ValueError, match=r"C must be a finite real number in \(1, 1e\+06\]; got C=0.9; C = lambda/lambda_thres"):
        ex.draw(eps=0.1, C=0.9)
    with pytest.raises(ValueError, match=r"eps must be finite real number"):
        ex.draw(eps=1.2, C=2.0)
    with pytest.raises(ValueError, match="needs a rational top"):
        WindowExplorer(TippeTop.cohen())
