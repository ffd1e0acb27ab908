"""Integrals of a state (Jellett, Routh, E, E~), the boundary values, and the printed-digit checks."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tippetop as tt
from tippetop.checks import Comparison, agrees, printed_tolerance

TOP = tt.TippeTop.example1()


def test_jellett_is_minus_L_dot_a():
    theta, thd, phd, w3 = 0.7, 1.3, -4.0, 120.0
    s, c = math.sin(theta), math.cos(theta)
    L = np.array([-TOP.I1 * phd * s, TOP.I1 * thd, TOP.I3 * w3])
    a = TOP.R * np.array([s, 0.0, TOP.alpha - c])
    assert tt.jellett(TOP, theta, phd, w3) == pytest.approx(-L @ a, rel=1e-14)


def test_routh_with_dimensionally_consistent_form():
    theta, w3 = 1.1, 80.0
    c, s = math.cos(theta), math.sin(theta)
    m, R, I1, I3, a = TOP.m, TOP.R, TOP.I1, TOP.I3, TOP.alpha
    D = w3 * math.sqrt(I3 * I1 + m * R**2 * I3 * (a - c) ** 2 + m * R**2 * I1 * s**2)
    assert tt.routh(TOP, theta, w3) == pytest.approx(D, rel=1e-14)


def _vectors(top, theta, thd, phd, w3, nx=0.0, ny=0.0):
    """omega, a, L, v_A in (1, 2, 3) components, built as vectors (Section 2), for the direct formulas."""
    s, c = math.sin(theta), math.cos(theta)
    w = np.array([-phd * s, thd, w3])
    a = top.R * np.array([s, 0.0, top.alpha - c])
    L = np.array([top.I1, top.I1, top.I3]) * w
    vA = np.array([nx * c, ny, nx * s])
    return w, a, L, vA


@settings(derandomize=True, deadline=None, max_examples=60)
@given(top=st.sampled_from([TOP, tt.TippeTop.cohen()]), theta=st.floats(0.0, math.pi), thd=st.floats(-10, 10),
       phd=st.floats(-200, 200), w3=st.floats(-200, 200), nx=st.floats(-0.5, 0.5), ny=st.floats(-0.5, 0.5))
def test_energies_against_the_vector_formulas(top, theta, thd, phd, w3, nx, ny):
    # E~ = 1/2 m (w x a)^2 + 1/2 w.L + m g s.z and E = 1/2 m (v_A - w x a)^2 + ..., with numpy's cross
    # product, against the library's scalar formulas (modified_energy3) and energy()
    w, a, L, vA = _vectors(top, theta, thd, phd, w3, nx, ny)
    pot = top.m * top.g * top.R * (1 - top.alpha * math.cos(theta))  # s.z = -a.z by the contact condition
    wxa = np.cross(w, a)
    Et = 0.5 * top.m * wxa @ wxa + 0.5 * w @ L + pot
    sdot = vA - wxa
    E = 0.5 * top.m * sdot @ sdot + 0.5 * w @ L + pot
    assert float(tt.modified_energy(top, theta, thd, phd, w3)) == pytest.approx(Et, rel=1e-12)
    assert float(tt.energy(top, theta, thd, phd, w3, nx, ny)) == pytest.approx(E, rel=1e-12)


def test_energy_exceeds_modified_energy_by_the_gliding_terms():
    # E - E~ = 1/2 m |v_A|^2 - m v_A.(w x a), computed here from the vectors
    theta, thd, phd, w3, nx, ny = 0.9, 2.0, 5.0, 100.0, 0.03, -0.02
    w, a, _L, vA = _vectors(TOP, theta, thd, phd, w3, nx, ny)
    gap = 0.5 * TOP.m * vA @ vA - TOP.m * vA @ np.cross(w, a)
    diff = float(tt.energy(TOP, theta, thd, phd, w3, nx, ny) - tt.modified_energy(TOP, theta, thd, phd, w3))
    assert diff == pytest.approx(gap, rel=1e-9)


def test_vectorised_over_arrays():
    th = np.linspace(0.1, 3.0, 7)
    out = tt.modified_energy(TOP, th, 0.0 * th, 1.0 + th, 50.0 + th)
    assert out.shape == th.shape
    assert np.allclose(out, [tt.modified_energy(TOP, x, 0.0, 1.0 + x, 50.0 + x) for x in th])


@settings(derandomize=True, deadline=None, max_examples=60)
@given(lam=st.floats(1e-7, 1e-4), alpha=st.floats(0.05, 0.95), I3=st.floats(0.2, 0.6))
def test_boundary_values_are_the_spinning_states(lam, alpha, I3):
    m, R = 0.02, 0.02
    I3 = I3 * m * R**2  # I3 drawn as a multiple of m R^2
    top = tt.TippeTop(m=m, R=R, alpha=alpha, I1=0.9 * I3, I3=I3)
    bv = tt.boundary_values(top, lam)
    # upright spin theta -> 0: lambda = R I3 w3 (1 - alpha); inverted: lambda = R I3 w3' (alpha + 1) with w3' < 0
    w_up = lam / (top.R * top.I3 * (1 - alpha))
    w_dn = -lam / (top.R * top.I3 * (1 + alpha))
    assert bv.D0 == pytest.approx(float(tt.routh(top, 0.0, w_up)), rel=1e-12)
    assert bv.D1 == pytest.approx(float(tt.routh(top, math.pi, w_dn)), rel=1e-12)
    assert bv.E0 == pytest.approx(float(tt.modified_energy(top, 0.0, 0.0, 0.0, w_up)), rel=1e-12)
    assert bv.E1 == pytest.approx(float(tt.modified_energy(top, math.pi, 0.0, 0.0, w_dn)), rel=1e-12)


@pytest.mark.parametrize("lam", [0.0, -1e-6, float("nan"), float("inf")])
def test_boundary_values_bad_lambda(lam):
    with pytest.raises(ValueError, match="lam must be (a )?finite real number"):
        tt.boundary_values(TOP, lam)


def test_printed_tolerance_and_agreement():
    assert printed_tolerance("6.88e-6") == pytest.approx(5e-9)
    assert printed_tolerance("0.0497") == pytest.approx(5e-5)
    assert printed_tolerance("131") == pytest.approx(0.5)
    assert agrees(6.876e-6, "6.88e-6") and not agrees(6.874e-6, "6.88e-6")
    assert agrees(-6.2e-4, "-6e-4") and not agrees(-6.6e-4, "-6e-4")


@pytest.mark.parametrize("bad", ["abc", "", "nan", "inf"])
def test_printed_must_be_a_number(bad):
    with pytest.raises(ValueError, match="printed must be"):
        printed_tolerance(bad)


def test_comparison_table():
    c = Comparison("t")
    assert c.add("x", "1.5", 1.52)
    assert not c.add("y", "1.5", 1.6)
    assert c.add("z", None, 3.0)
    assert not c.all_agree and c.failures() == ["y"]
    assert "differs" in c._repr_markdown_() and "<table" in c._repr_html_()


@pytest.mark.parametrize("z", [1.0000001, -1.5, float("nan")])
def test_d_of_z_outside_the_poles(z):
    with pytest.raises(ValueError, match=r"z must be finite real number\(s\) in \[-1, 1\]"):
        tt.d_of_z(TOP, z)


def test_d_of_z_at_the_poles_and_perfect_square_for_rational_top():
    z = np.array([-1.0, -0.3, 0.0, 0.8, 1.0])
    k = TOP.gamma + TOP.alpha**2 - 1
    assert np.allclose(tt.d_of_z(TOP, z), (TOP.alpha - (1 - TOP.gamma) * z) ** 2 / k, rtol=1e-13)


@pytest.mark.parametrize(
    "fun, args, bad",
    [
        (tt.jellett, (0.5, 1.0, 100.0), 1),
        (tt.routh, (0.5, 100.0), 0),
        (tt.modified_energy, (0.5, 0.0, 1.0, 100.0), 3),
        (tt.energy, (0.5, 0.0, 1.0, 100.0, 0.0, 0.0), 5),
    ],
)
@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_state_functions_refuse_non_finite_input(fun, args, bad, value):
    args = list(args)
    args[bad] = value
    with pytest.raises(ValueError, match=r"must be finite real number\(s\) in \[-1e\+50, 1e\+50\]; got"):
        fun(TOP, *args)


# ------------------------------------------------------------------ E~ and E over drawn states
# The rates are drawn (not theta_dot = 2, where theta_dot**2 and 2*theta_dot coincide) and compared with the
# vector definitions by NumPy cross and dot products, not the library's expanded scalar formula.
TOPS = [TOP, tt.TippeTop.cohen()]
RATES = st.floats(-30.0, 30.0)


@settings(derandomize=True, deadline=None, max_examples=80)
@given(top=st.sampled_from(TOPS), theta=st.floats(0.01, 3.13), thd=RATES, phd=RATES, w3=st.floats(-300.0, 300.0))
def test_modified_energy_is_its_vector_definition(top, theta, thd, phd, w3):
    """E~ = 1/2 m (omega x a)^2 + 1/2 omega.L + m g R (1 - alpha cos theta) (modified_energy3)."""
    w, a, L, _ = _vectors(top, theta, thd, phd, w3)
    wxa = np.cross(w, a)
    E = 0.5 * top.m * wxa @ wxa + 0.5 * w @ L + top.m * top.g * top.R * (1 - top.alpha * math.cos(theta))
    assert float(tt.modified_energy(top, theta, thd, phd, w3)) == pytest.approx(E, rel=1e-12)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(top=st.sampled_from(TOPS), theta=st.floats(0.01, 3.13), thd=RATES, phd=RATES, w3=st.floats(-300.0, 300.0),
       nx=st.floats(-0.5, 0.5), ny=st.floats(-0.5, 0.5))
def test_energy_with_gliding_is_its_vector_definition(top, theta, thd, phd, w3, nx, ny):
    """E = 1/2 m (v_A - omega x a)^2 + 1/2 omega.L + m g s.z with v_A = (nu_x cos th, nu_y, nu_x sin th)."""
    w, a, L, _ = _vectors(top, theta, thd, phd, w3)
    s, c = math.sin(theta), math.cos(theta)
    sdot = np.array([nx * c, ny, nx * s]) - np.cross(w, a)
    E = 0.5 * top.m * sdot @ sdot + 0.5 * w @ L + top.m * top.g * top.R * (1 - top.alpha * c)
    assert float(tt.energy(top, theta, thd, phd, w3, nx, ny)) == pytest.approx(E, rel=1e-12, abs=1e-15)


def test_kinetic_energy_scales_with_the_square_of_each_rate():
    """With gravity removed (E~ minus its value at rest), doubling every rate quadruples E~: the kinetic
    terms are quadratic forms of the rates, not linear in any of them."""
    top = TOP
    for theta in (0.4, 1.7, 2.9):
        rest = float(tt.modified_energy(top, theta, 0.0, 0.0, 0.0))
        for rates_ in [(3.0, 0.0, 0.0), (0.0, 5.0, 0.0), (0.0, 0.0, 70.0), (1.3, -4.0, 90.0)]:
            k1 = float(tt.modified_energy(top, theta, *rates_)) - rest
            k2 = float(tt.modified_energy(top, theta, *(2 * r for r in rates_))) - rest
            assert k2 == pytest.approx(4 * k1, rel=1e-12), (theta, rates_)


def test_boundary_values_carry_their_lambda():
    """The record of the spinning states names the lambda it was computed for."""
    top = TOPS[1]
    for lam in (1e-6, 3.7e-5):
        bv = tt.boundary_values(top, lam)
        assert bv.lam == lam
