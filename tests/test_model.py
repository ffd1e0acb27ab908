"""TippeTop: validation, presets and the thresholds of the abstract and Section 3.1."""

import math

import numpy as np
import pytest

from tippetop import TippeTop
from tippetop.checks import agrees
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
