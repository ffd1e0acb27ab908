"""Checks of tippetop.minimum that the mutation run (benchmarks/mutation.py) showed missing:
rho, g_for_lambda and proposition2_numbers had no test in tests/test_minimum.py.

rho is checked through what it claims to mean (the r.h.s. of (delta-1), built here from beta_param
and lambda_thres, vanishes at lambda = sqrt(rho)(2 - eps) lambda_thres), not by retyping it;
g_for_lambda by building the top with that g and asking it for lambda_thres.
"""

import math

import numpy as np
import pytest
from tops import random_rational_top

import tippetop as tt
from tippetop import TippeTop

EX1 = TippeTop.example1()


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
