"""The SymPy derivation of Section 2 (tippetop.symbolic.eom): (TT_equ) -> (TT_equ_red) -> (ddth3)-(nu_y3),
(equ_for_g_n); the balance laws of lambda, E, D, E~; the rolling sphere (rTT_equ)."""

import math

import numpy as np
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import tippetop as tt
from tippetop.dynamics import rhs as euler_rhs
from tippetop.symbolic import SYM, eom

S = eom.ACCELERATIONS


def test_vanishes_is_a_certificate_that_can_fail():
    assert eom.vanishes(eom.s**2 + eom.c**2 - 1)
    assert eom.vanishes((1 - eom.c**2) / eom.s - eom.s)
    assert not eom.vanishes(eom.s)
    assert not eom.vanishes(eom.s**2 - eom.c**2)


def test_contact_kinematics():
    assert all(v == 0 for v in eom.contact_rate().values())


def test_reduced_equations_are_projections_of_newton_euler():
    red = eom.reduced_residuals()
    assert red["check"] == [0, 0, 0]
    assert len(red["angular"]) == 3 and len(red["horizontal"]) == 2


def test_derived_system_equals_printed():
    es = eom.euler_system()
    printed = eom.printed_system()
    for q in S:
        assert eom.difference(es.rhs[q], printed[q]) == 0, q
    assert eom.difference(es.g_n, eom.printed_normal_force()) == 0
    # the 5x5 system is solvable exactly where sin(theta) != 0
    assert eom.vanishes(es.determinant - SYM.I1**2 * SYM.I3 * SYM.m**2 * eom.s)


def test_a_misprint_would_be_detected():
    es = eom.euler_system()
    printed = eom.printed_system()
    wrong = printed[S[0]].subs(SYM.alpha * eom.c, -SYM.alpha * eom.c)  # (1 - alpha c) -> (1 + alpha c)
    assert eom.difference(es.rhs[S[0]], wrong) != 0
    wrong_gn = eom.printed_normal_force().subs(SYM.mu, -SYM.mu)
    assert eom.difference(es.g_n, wrong_gn) != 0
    # the first printed expression of D (no I3 in the middle term) is not I3 omega3 sqrt(d)
    m, R, I1, I3, a = SYM.m, SYM.R, SYM.I1, SYM.I3, SYM.alpha
    s, c = eom.s, eom.c
    printed_sq = I3 * I1 + m * R**2 * (a - c) ** 2 + m * R**2 * I1 * s**2
    d_times_I3sq = I3 * I1 + m * R**2 * I3 * (a - c) ** 2 + m * R**2 * I1 * s**2
    assert not eom.vanishes(printed_sq - d_times_I3sq)


def test_jellett_conserved_for_any_normal_force():
    for system in (eom.printed_system(), eom.euler_system().rhs):
        r = eom.jellett_rate(system)
        assert r["difference"] == 0 and r["rate"] == 0


def test_energy_balance_and_sign():
    r = eom.energy_rate()
    assert r["rate_minus_power"] == 0 and r["power_difference"] == 0
    # F.v_A = -mu g_n |v_A|^2 <= 0 for mu >= 0, g_n >= 0, from the frame's vectors (not from
    # r["friction_power"], which is that formula typed in)
    f = eom.frame()
    power = (f.F.T * f.v_A)[0, 0]
    assert eom.vanishes(power + SYM.mu * SYM.g_n * (SYM.nu_x**2 + SYM.nu_y**2))
    assert not eom.vanishes(power + SYM.g_n * (SYM.nu_x**2 + SYM.nu_y**2))  # the factor mu is needed


def test_energy_balance_needs_the_normal_force():
    # with g_n left free (not the value fixed by the contact) the balance fails: the test can fail
    r = eom.energy_rate(normal_force=SYM.g_n)
    assert r["rate_minus_power"] != 0


def test_routh_rate_both_printed_forms():
    r = eom.routh_rate()
    assert r["rate_minus_first"] == 0 and r["rate_minus_second"] == 0


def test_modified_energy_form_and_rate():
    r = eom.modified_energy_rate()
    assert r["form_difference"] == 0 and r["rate_minus_printed"] == 0


def test_rolling_sphere():
    rs = eom.rolling_system()
    assert all(e == 0 for e in rs.form_check)
    assert rs.rates == {"E": 0, "lambda": 0, "D": 0}
    assert set(rs.rhs) == {S[0], S[1], S[2]}


_STATE = (SYM.m, SYM.R, SYM.alpha, SYM.I1, SYM.I3, SYM.g, SYM.mu, eom.s, eom.c, SYM.theta_dot, SYM.phi_dot,
          SYM.omega3, SYM.nu_x, SYM.nu_y)
_F = None


def _derived_numeric():
    global _F
    if _F is None:
        es = eom.euler_system()
        exprs = [es.along(es.rhs[q]) for q in S] + [es.g_n]
        _F = sp.lambdify(_STATE, exprs, "math")
    return _F


@settings(derandomize=True, deadline=None, max_examples=40)
@given(
    top=st.sampled_from([tt.TippeTop.example1(), tt.TippeTop.cohen()]),
    mu=st.floats(0.0, 1.0),
    theta=st.floats(0.05, math.pi - 0.05),
    thd=st.floats(-10.0, 10.0),
    phd=st.floats(-200.0, 200.0),
    w3=st.floats(-200.0, 200.0),
    nx=st.floats(-0.5, 0.5),
    ny=st.floats(-0.5, 0.5),
)
def test_library_rhs_matches_derivation(top, mu, theta, thd, phd, w3, nx, ny):
    f = _derived_numeric()
    vals = f(top.m, top.R, top.alpha, top.I1, top.I3, top.g, mu, math.sin(theta), math.cos(theta),
             thd, phd, w3, nx, ny)
    dy, gn = euler_rhs(top, mu, (theta, 0.0, thd, phd, w3, nx, ny))
    if abs(gn) > 1e6:  # next to a pole of g_n the comparison is meaningless
        return
    lib = [dy[2], dy[3], dy[4], dy[5], dy[6], gn]
    scale = [abs(x) for x in lib]
    assert np.allclose(vals, lib, rtol=1e-9, atol=1e-9 * max(scale + [1.0]))


def test_canonical_form_and_latex_display():
    es = eom.euler_system()
    for q in S:
        assert eom.vanishes(eom.canonical(es.rhs[q]) - es.rhs[q])
        assert not eom.canonical(es.rhs[q]).has(eom.s**2)
    tex = eom.latex_rhs(S[0], es.rhs[S[0]])
    assert tex.startswith(r"\begin{aligned}") and "g_{n}" in tex


def test_display_lines_recombine_to_the_derived_expression():
    # the split display is a certificate too: sum(lines) / denominator is the derived right-hand side
    es = eom.euler_system()
    for expr in [es.rhs[q] for q in S] + [es.g_n]:
        den, lines = eom.display_lines(expr, width=52)
        assert eom.vanishes(sp.Add(*lines) / den - expr)
        assert len(lines) >= 1
    # the long ones are broken: g_n and nu_x_dot need several lines at this width
    assert len(eom.display_lines(es.g_n, width=52)[1]) >= 2
    tex = eom.latex_rhs(SYM.g_n, es.g_n)
    assert r"\Delta &=" in tex and tex.count(r"\\") >= 2


def test_display_width_estimate():
    assert eom._width(r"\sin {\theta}") == 4  # sin + theta
    assert eom._width("a + b") == 4.5
    assert eom._width(r"R^{2}") == 1.5
