"""Checks of tippetop.model that the mutation run (benchmarks/mutation.py) showed missing.

Each test states its claim; each compares with an independent computation (exact rationals, a SymPy
integral, the constructor's own validation seen from outside) or pins configuration, said as such.
"""

from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from tippetop import TippeTop
from tippetop.model import check_finite

GOOD = {"m": 0.02, "R": 0.02, "alpha": 0.3, "I3": 3.2e-6}


def _solid_sphere_moment(m, R):
    """I = integral of rho (x^2 + y^2) over a uniform ball of mass m and radius R, by SymPy, in
    spherical coordinates: an independent derivation of 2/5 m R^2."""
    r, th, ph = sp.symbols("r theta phi", nonnegative=True)
    rho = sp.Rational(m) / (sp.Rational(4, 3) * sp.pi * sp.Rational(R) ** 3)
    integrand = rho * (r * sp.sin(th)) ** 2 * r**2 * sp.sin(th)
    return sp.integrate(integrand, (r, 0, sp.Rational(R)), (th, 0, sp.pi), (ph, 0, 2 * sp.pi))


def test_example1_configuration_is_the_papers():
    """Configuration (Example 1 of the paper, exact): m = 0.02 kg, R = 0.02 m, alpha = 0.3,
    I3 = 2/5 m R^2 (a uniform ball's moment, by a SymPy integral), g = 9.81."""
    top = TippeTop.example1()
    assert (top.m, top.R, top.alpha, top.g) == (0.02, 0.02, 0.3, 9.81)
    assert top.I3 == pytest.approx(float(_solid_sphere_moment(Fraction("0.02"), Fraction("0.02"))), rel=1e-15)


def test_cohen_configuration_is_a_uniform_ball():
    """Configuration (Cohen's top, Fig. 3 c-d, exact): m = 0.015 kg, R = 0.025 m, alpha = 0.2, and
    I1 = I3 = the uniform ball's moment 2/5 m R^2 (SymPy integral)."""
    top = TippeTop.cohen()
    assert (top.m, top.R, top.alpha) == (0.015, 0.025, 0.2)
    ball = float(_solid_sphere_moment(Fraction("0.015"), Fraction("0.025")))
    assert top.I1 == pytest.approx(ball, rel=1e-15)
    assert top.I3 == pytest.approx(ball, rel=1e-15)


def test_rational_I1_in_exact_arithmetic():
    """TippeTop.rational's I1 solves sigma (gamma + alpha^2 - 1) = 1 - gamma: solved here in exact
    rationals for I1 (linear in I1) and compared."""
    m, R, a, I3 = Fraction("0.02"), Fraction("0.03"), Fraction("0.45"), Fraction("2.5e-6")
    sigma = m * R * R / I3
    # sigma (I1/I3 + a^2 - 1) = 1 - I1/I3  =>  I1 (sigma + 1)/I3 = 1 + sigma (1 - a^2)
    I1 = I3 * (1 + sigma * (1 - a * a)) / (1 + sigma)
    top = TippeTop.rational(m=float(m), R=float(R), alpha=float(a), I3=float(I3))
    assert top.I1 == pytest.approx(float(I1), rel=1e-14)


def test_rational_keeps_g_and_defaults_to_9_81():
    """The preset passes g through (lambda_thres scales as sqrt(g)) and defaults to the constructor's 9.81."""
    base = TippeTop.rational(**GOOD)
    assert base.g == TippeTop(m=1.0, R=1.0, alpha=0.5, I1=1.0, I3=1.0).g == 9.81
    moon = TippeTop.rational(**GOOD, g=1.62)
    assert moon.g == 1.62
    assert moon.lambda_thres / base.lambda_thres == pytest.approx((1.62 / 9.81) ** 0.5, rel=1e-14)


@pytest.mark.parametrize("name", ["m", "R", "I3"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_rational_names_a_bad_parameter(name, value):
    """Bad input to TippeTop.rational gets a ValueError naming that parameter and its value."""
    kw = dict(GOOD, **{name: value})
    with pytest.raises(ValueError, match=rf"^{name} must be a finite real number in \[1e-20, 1e\+20\]; got {name}="):
        TippeTop.rational(**kw)


@pytest.mark.parametrize("alpha", [1.0, 1.5, 1.99, 0.0, -0.5])
def test_rational_names_a_bad_alpha(alpha):
    """alpha outside (0, 1) is refused by name, also where the formula's I1 would come out negative
    (alpha^2 > 1 + I3/(m R^2) for alpha = 1.99 here), which would otherwise blame I1."""
    kw = dict(GOOD, alpha=alpha, I3=1e-7)
    with pytest.raises(ValueError, match=r"^alpha must be a finite real number in \(0, 1\)"):
        TippeTop.rational(**kw)


def test_parameters_are_stored_as_floats():
    """The constructor stores every parameter as a float (exact inputs such as Fractions are converted)."""
    top = TippeTop(m=Fraction(1, 50), R=Fraction(1, 50), alpha=Fraction(3, 10), I1=Fraction(3, 10**6),
                   I3=Fraction(32, 10**7), g=Fraction(981, 100))
    for name in ("m", "R", "alpha", "I1", "I3", "g"):
        assert type(getattr(top, name)) is float, name
    assert top.alpha == 0.3


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
def test_check_finite_refuses_nan_and_inf(value):
    with pytest.raises(ValueError, match=r"^mu must be a finite (real )?number; got mu="):
        check_finite("mu", value)


@pytest.mark.parametrize("value", [0, -3.5, 1e300, np.float32(2.5), np.array(2.5)])
def test_check_finite_returns_a_float(value):
    out = check_finite("mu", value)
    assert type(out) is float and out == float(value)


@pytest.mark.parametrize("value", ["2.5", None, 1 + 2j, [2.5], True])
def test_check_finite_refuses_non_reals_naming_the_argument(value):
    """A string (even a numeric one), None, a complex number, a list or a bool is not a real number
    (issue 15): an ArgumentError, which is both a TypeError and a ValueError, names the argument."""
    with pytest.raises(TypeError, match=r"^mu must be a finite real number; got mu="):
        check_finite("mu", value)


def test_require_invertible_refuses_outside_one_minus_alpha_one_plus_alpha():
    """require_invertible raises exactly outside 1 - alpha < gamma < 1 + alpha, naming that interval."""
    a = 0.25
    for gamma, ok in [(0.74, False), (0.76, True), (1.0, True), (1.24, True), (1.26, False)]:
        top = TippeTop(m=0.02, R=0.02, alpha=a, I1=gamma * 1e-5, I3=1e-5)
        if ok:
            top.require_invertible("inversion")
        else:
            with pytest.raises(ValueError, match=r"^inversion needs a top that can invert, 1-alpha < gamma < 1\+alpha"
                               r" = \(0\.75, 1\.25\); got gamma="):
                top.require_invertible("inversion")

