"""TippeTop: validation, presets and the thresholds of the abstract and Section 3.1."""

import math
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from tippetop import TippeTop
from tippetop.checks import agrees
from tippetop.model import check_finite
from tippetop.plotting.model import drawn_geometry, figure1
from tippetop.widgets.model import TopExplorer


def test_example1_is_rational_with_gamma_131_over_140():
    top = TippeTop.example1()
    assert top.is_rational
    assert math.isclose(top.gamma, 131 / 140, rel_tol=1e-14)
    assert top.in_rational_range and top.can_invert


def test_cohen_is_not_rational_but_can_invert():
    top = TippeTop.cohen()
    assert top.gamma == 1.0
    assert not top.is_rational
    assert top.can_invert


def test_rational_sigma_formula():
    top = TippeTop.rational(m=0.1, R=0.03, alpha=0.5, I3=3e-5)
    assert math.isclose(top.sigma, (1 - top.gamma) / (top.gamma + top.alpha**2 - 1), rel_tol=1e-12)


def test_lambda_thres_against_the_printed_number_and_its_scaling():
    # Example 1 prints lambda = 2 lambda_thres = 6.88e-6; the digits need g = 9.82 (erratum 4):
    # an independent number, not the formula retyped
    top = TippeTop.example1()
    top_982 = TippeTop.rational(top.m, top.R, top.alpha, top.I3, g=9.82)
    assert agrees(2 * top_982.lambda_thres, "6.88e-6") and not agrees(2 * top.lambda_thres, "6.88e-6")
    # homogeneity: lambda_thres ~ sqrt(g), ~ k for (m, I1, I3) -> k (m, I1, I3) (gamma fixed)
    g4 = TippeTop(top.m, top.R, top.alpha, top.I1, top.I3, g=4 * top.g)
    assert g4.lambda_thres == pytest.approx(2 * top.lambda_thres, rel=1e-14)
    k3 = TippeTop(3 * top.m, top.R, top.alpha, 3 * top.I1, 3 * top.I3)
    assert k3.lambda_thres == pytest.approx(3 * top.lambda_thres, rel=1e-14)
    # it diverges as gamma -> 1 + alpha, where inversion stops being possible
    near = TippeTop(top.m, top.R, top.alpha, (1 + top.alpha - 1e-10) * top.I3, top.I3)
    assert near.lambda_thres > 1e4 * top.lambda_thres


@pytest.mark.parametrize("name", ["m", "R", "I1", "I3", "g"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_positive_parameters_name_the_parameter(name, value):
    kw = {"m": 0.02, "R": 0.02, "alpha": 0.3, "I1": 3e-6, "I3": 3.2e-6, "g": 9.81}
    kw[name] = value
    with pytest.raises(ValueError, match=rf"{name} must be a finite real number in \[1e-20, 1e\+20\]; got {name}="):
        TippeTop(**kw)


@pytest.mark.parametrize("alpha", [0.0, 1.0, -0.2, 1.5, float("nan")])
def test_bad_alpha(alpha):
    with pytest.raises(ValueError, match=r"alpha must be a finite real number in \(0, 1\)"):
        TippeTop(m=0.02, R=0.02, alpha=alpha, I1=3e-6, I3=3.2e-6)


def test_rational_only_formulas_refuse_other_tops():
    with pytest.raises(ValueError, match="needs a rational top"):
        TippeTop.cohen().require_rational("test")


def test_lambda_thres_undefined_beyond_one_plus_alpha():
    top = TippeTop(m=0.02, R=0.02, alpha=0.1, I1=2.0, I3=1.0)
    assert not top.can_invert
    with pytest.raises(ValueError, match="gamma < 1 \\+ alpha"):
        _ = top.lambda_thres


def test_immutable():
    top = TippeTop.example1()
    with pytest.raises(AttributeError):
        top.m = 1.0


def test_rational_constructor_always_gives_a_rational_top():
    # gamma + alpha^2 - 1 is small for small alpha: the test must not reject what rational() built
    import numpy as np

    for alpha in np.linspace(0.01, 0.99, 40):
        for c in np.linspace(0.05, 2.0, 40):
            top = TippeTop.rational(m=0.02, R=0.02, alpha=float(alpha), I3=float(c) * 0.02 * 0.02**2)
            assert top.is_rational, (alpha, c)


def test_perturbed_I1_is_not_rational():
    top = TippeTop.example1()
    assert not TippeTop(top.m, top.R, top.alpha, top.I1 * (1 + 1e-9), top.I3).is_rational


# ------------------------------------------------------------------ presets, TippeTop.rational, check_finite
# Each test compares with an independent computation (exact rationals, a SymPy integral, the constructor's
# own validation seen from outside) or pins configuration, said as such.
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
    """A string (even a numeric one), None, a complex number, a list or a bool is not a real number:
    an ArgumentError, which is both a TypeError and a ValueError, names the argument."""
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


def _geometry_errors(drawn, alpha, theta):
    """Deviations of the drawn Fig. 1 from the geometry of Section 2 computed from alpha, theta (units of R)."""
    e3 = np.array([math.sin(theta), math.cos(theta)])
    z = np.array([0.0, 1.0])

    def unit(arrow):
        v = arrow[1] - arrow[0]
        return v / np.linalg.norm(v)

    O, CM, A = drawn["O"], drawn["CM"], drawn["A"]
    return {
        "A on the table": float(np.abs(drawn["ground"][:, 1] - A[1]).max()),
        "sphere": float(np.abs(drawn["sphere_centre"] - O).max() + np.abs(drawn["sphere_radius"] - 1.0).max()),
        "O above A": float(np.abs(O - A - z).max()),
        "3 at theta": float(np.abs(unit(drawn["e3"]) - e3).max()),
        "1 perpendicular": abs(float(unit(drawn["e1"]) @ e3)),
        "CM": float(np.abs(CM - (O - alpha * e3)).max()),
        "a from CM to A": float(np.abs(drawn["a"] - np.vstack([CM, A])).max()),
        "a formula": float(np.abs(drawn["a"][1] - drawn["a"][0] - (alpha * e3 - z)).max()),
    }


@pytest.mark.parametrize("theta", [0.0, 0.3, 1.2, math.pi / 2, 2.5, math.pi])
@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.8])
def test_figure1_draws_the_geometry_of_section_2(alpha, theta):
    top = TippeTop(m=0.02, R=0.02, alpha=alpha, I1=3e-6, I3=3.2e-6)
    errors = _geometry_errors(drawn_geometry(figure1(top, theta).axes[0]), alpha, theta)
    assert max(errors.values()) < 1e-12, errors


@pytest.mark.parametrize("gid,shift", [("CM", (0.0, 0.05)), ("A", (0.02, 0.0)), ("O", (0.0, -0.03))])
def test_figure1_check_fails_on_a_wrong_drawing(gid, shift):
    # negative control: move one drawn point and the geometry check must see it
    fig = figure1(TippeTop.example1(), 0.6)
    (dot,) = [p for p in fig.axes[0].patches if p.get_gid() == gid]
    dot.center = tuple(np.asarray(dot.center) + np.asarray(shift))
    errors = _geometry_errors(drawn_geometry(fig.axes[0]), 0.3, 0.6)
    assert max(errors.values()) > 0.01


def test_figure1_check_fails_with_cm_on_the_wrong_side():
    # a drawing with CM above O (alpha of the wrong sign) fails; so does reading it at the wrong theta
    top = TippeTop.example1()
    drawn = drawn_geometry(figure1(top, 0.6).axes[0])
    assert max(_geometry_errors(drawn, -top.alpha, 0.6).values()) > 0.1
    assert max(_geometry_errors(drawn, top.alpha, -0.6).values()) > 0.1


def test_explorer_draws_the_same_geometry():
    ex = TopExplorer(TippeTop.example1(), theta=2.2)
    errors = _geometry_errors(drawn_geometry(ex.figure.axes[0]), 0.3, 2.2)
    assert max(errors.values()) < 1e-12
