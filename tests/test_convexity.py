"""Proposition 1 (rational_convex): the Sturm proof symbolically, q(z) > 0 and the convexity and unique
minimum of V over random a, b and random rational tops; the algebraic-potential scan."""

import itertools
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from tops import random_rational_top

import tippetop as tt
from tippetop import TippeTop
from tippetop.symbolic import SYM as S
from tippetop.symbolic import convexity as C


def test_second_derivative_is_2q_over_cube():
    assert C.second_derivative_residual() == 0


def test_sturm_values_are_the_printed_ones():
    values = C.sturm_values()
    assert list(values) == ["q0", "q1", "q2", "q3"]
    for k, (m1, p1) in C.PRINTED_VALUES.items():
        assert sp.simplify(values[k][0] - m1) == 0 and sp.simplify(values[k][1] - p1) == 0


def test_sign_changes_equal_at_both_ends():
    v = C.sturm_values()
    assert C.sign_changes(v, 1) == (1, 1)
    assert C.sign_changes(v, -1) == (2, 2)
    with pytest.raises(ValueError, match="sign of ab"):
        C.sign_changes(v, 0)


def test_sturm_sequence_agrees_with_sympys_own():
    """The module's sequence against SymPy's ``sturm`` (an independent implementation): the same
    polynomials up to factors free of z (SymPy normalises over Q(a, b), so the factors' signs depend on
    a, b; the sign counts are compared at numeric a, b in the next test)."""
    ours = C.sturm_sequence()
    theirs = sp.sturm(sp.Poly(C.q_expr(), S.z, domain=sp.QQ.frac_field(S.a, S.b)))
    assert len(theirs) == len(ours)
    for mine, other in zip(ours, theirs):
        ratio = sp.cancel(sp.together(mine / other.as_expr()))
        assert not ratio.has(S.z) and ratio != 0


@settings(derandomize=True, deadline=None, max_examples=40)
@given(p=st.integers(-50, 50), q=st.integers(-50, 50))
def test_sign_counts_at_numeric_a_b(p, q):
    """Sign changes of SymPy's Sturm sequence of q evaluated at z = -1 and z = 1 for integer a, b (no
    symbolic sign reasoning): the counts that Step 4 of the proof reads off, 1 for ab > 0, 2 for ab < 0."""
    assume(p * q != 0 and abs(p) != abs(q))
    poly = sp.Poly(C.q_expr().subs({S.a: p, S.b: q}), S.z)
    seq = sp.sturm(poly)

    def changes(x):
        signs = [sp.sign(f.eval(x)) for f in seq]
        signs = [s for s in signs if s != 0]
        return sum(1 for u, w in itertools.pairwise(signs) if u != w)

    expected = 1 if p * q > 0 else 2
    assert changes(-1) == changes(1) == expected


def test_printed_recursion_does_not_terminate_in_a_constant():
    seq = C.sturm_sequence_as_printed()
    assert sp.simplify(seq[2] + seq[1]) == 0 and seq[3] == 0


def test_special_cases_are_convex():
    cases = C.special_cases()
    z = S.z
    assert sp.simplify(cases["a = b"][1] - 4 * S.a**2 / (1 - z) ** 3) == 0
    assert sp.simplify(cases["a = -b"][1] - 4 * S.a**2 / (1 + z) ** 3) == 0
    assert sp.simplify(cases["a = 0"][0] - S.b**2 * (3 * z**2 + 1)) == 0
    assert sp.simplify(cases["b = 0"][0] - S.a**2 * (3 * z**2 + 1)) == 0


def test_upright_limit():
    assert C.upright_curvature_limit_generic() == 0


ints = st.integers(-10**6, 10**6)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(p=ints, q=ints, r=st.integers(1, 1000), s=st.integers(1, 1000))
def test_q_has_no_root_in_closed_interval_exactly(p, q, r, s):
    """Exact Sturm count (SymPy count_roots on rational a, b): no root of q in [-1, 1] unless a = b = 0."""
    a, b = Fraction(p, r), Fraction(q, s)
    if a == 0 and b == 0:
        return
    poly = sp.Poly(C.q_expr().subs({S.a: sp.Rational(a.numerator, a.denominator),
                                    S.b: sp.Rational(b.numerator, b.denominator)}), S.z)
    n = poly.count_roots(-1, 1)
    if a == b or a == -b:  # q = 2a^2 (1 + z)^3 or 2a^2 (1 - z)^3: a root on the boundary only
        ra = sp.Rational(a.numerator, a.denominator)
        assert poly == sp.Poly(2 * ra**2 * (1 + (1 if a == b else -1) * S.z) ** 3, S.z)
    else:
        assert n == 0


@settings(derandomize=True, deadline=None, max_examples=60)
@given(a=st.floats(-1e3, 1e3), b=st.floats(-1e3, 1e3))
def test_q_positive_on_grid(a, b):
    if abs(a) + abs(b) < 1e-6:
        return
    z = np.linspace(-1, 1, 2001)[1:-1]
    q = tt.convexity_q(a, b, z)
    assert np.all(q > 0)


@settings(derandomize=True, deadline=None, max_examples=30)
@given(alpha=st.floats(0.05, 0.95), s=st.floats(0.02, 0.98), c=st.floats(1.01, 5.0),
       tD=st.floats(-3.0, 3.0))
def test_rational_V_convex_with_one_minimum(alpha, s, c, tD):
    """Random rational tops and random D (also outside (D1, D0)): V'' > 0 on a theta grid, one minimum."""
    top = random_rational_top(alpha, s)
    lam = c * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = 0.5 * (bv.D0 + bv.D1) + tD * (bv.D0 - bv.D1)
    # at D = D0 or D1 (a = -b or a = b) the minimum sits on a pole, not in (-1, 1): excluded as in the paper
    assume(min(abs(D - bv.D0), abs(D - bv.D1)) > 1e-6 * (bv.D0 - bv.D1))
    z = np.cos(np.linspace(1e-3, np.pi - 1e-3, 2001))
    assert np.all(tt.potential_d2z(top, z, D, lam) > 0)
    assert int(tt.count_minima(top, D, lam)) == 1


def test_cohen_algebraic_potential_is_convex_on_the_inversion_range():
    top = TippeTop.cohen()
    scan = tt.convexity_scan(top, 2 * top.lambda_thres)
    assert scan.convex and scan.unique_min and not scan.nonconvex


def test_a_nonconvex_algebraic_top_is_found_and_matches_the_upright_criterion():
    m = R = 0.02
    I3 = m * R * R / 2.5
    top = TippeTop(m=m, R=R, alpha=0.7, I1=1.4 * I3, I3=I3)
    assert tt.upright_curvature_D0(top) < 0
    # u'' from the definition in 40-digit mpmath at the scan's worst point
    import mpmath as mp

    with mp.workdps(40):
        al, ga, si = mp.mpf(top.alpha), mp.mpf(top.gamma), mp.mpf(top.sigma)

        def d(x):
            return ga + si * (al - x) ** 2 + si * ga * (1 - x * x)

        t0 = mp.sqrt(d(1)) / (1 - al)
        u2 = mp.diff(lambda x: (mp.sqrt(d(x)) + t0 * (al - x)) ** 2 / (1 - x * x), mp.mpf("0.999"), 2)
    assert u2 < 0
    assert float(tt.u_d2z_scaled(top, 0.999, float(t0))) == pytest.approx(float(u2), rel=1e-8)
    scan = tt.convexity_scan(top, 2 * top.lambda_thres)
    assert scan.nonconvex and scan.worst_D_fraction == 0.0 and scan.worst_z > 0.99
    assert scan.unique_min


def test_scan_bad_input():
    with pytest.raises(ValueError, match="gamma_fractions must be finite real number"):
        tt.convexity_sweep([0.3], [1.0], 2.5)
    with pytest.raises(ValueError, match="sigma must be a finite real number in"):
        tt.convexity_sweep([0.3], [0.5], 0.0)
    with pytest.raises(ValueError, match="a must be finite"):
        tt.convexity_q(float("nan"), 1.0, 0.0)
