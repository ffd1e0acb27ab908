"""Section 5.1: nutation period (quadrature and closed form), k^2, h1-h3, T_max, T_upp."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tippetop as tt
from tippetop import TippeTop
from tippetop import period as P
from tippetop.validate import ArgumentError

TOP = TippeTop.example1()
LAM = 2 * TOP.lambda_thres
BV = tt.boundary_values(TOP, LAM)


def _states(fracs, n_D=7):
    """States (E~, D) with E~ = V_min + frac (V_min - m g R (1 - alpha)), D inside (D1, D0)."""
    D = np.linspace(BV.D1, BV.D0, n_D + 2)[1:-1]
    zm = tt.z_min(TOP, D, LAM)
    vmin = tt.rational_potential(TOP, zm, D, LAM)
    base = TOP.m * TOP.g * TOP.R * (1 - TOP.alpha)
    E = vmin[None, :] + np.asarray(fracs)[:, None] * (vmin - base)[None, :]
    return E, np.broadcast_to(D, E.shape)


# ----------------------------------------------------------------------------- epsilon, w
def test_w_is_minus_one_at_D0_and_one_at_D1():
    assert tt.w_param(TOP, BV.D0, LAM) == pytest.approx(-1.0, abs=1e-12)
    assert tt.w_param(TOP, BV.D1, LAM) == pytest.approx(1.0, abs=1e-12)


def test_epsilon_estimate_holds_inside_the_window():
    D = np.linspace(BV.D1, BV.D0, 201)[1:-1]
    eps = tt.eps_param(TOP, D, LAM)
    C = LAM / TOP.lambda_thres
    bound = 2 * tt.beta_param(TOP) * (1 + TOP.alpha) ** 2 / (LAM * TOP.alpha * TOP.gamma) ** 2
    assert np.all(eps < bound) and bound < 1 / C**2 < 1


def test_eps_and_w_reject_b_not_positive():
    Dbad = -LAM / (TOP.R * math.sqrt(TOP.kappa)) - 1e-6
    with pytest.raises(ValueError, match="b = alpha lam"):
        tt.eps_param(TOP, Dbad, LAM)
    with pytest.raises(ValueError, match="b = alpha lam"):
        tt.w_param(TOP, [0.0, Dbad], LAM)


def test_non_rational_top_is_refused():
    cohen = TippeTop.cohen()
    for f in (tt.eps_param, tt.w_param, tt.T_max, tt.T_upp):
        with pytest.raises(ValueError, match="rational top"):
            f(cohen, 1e-4, 5e-6)


# ----------------------------------------------------------------------------- h1, h2, h3, k^2
def test_h1_critical_values():
    s = 1 / math.sqrt(3)
    assert tt.h1(s, 0.0) == pytest.approx(-2 / (3 * math.sqrt(3)), rel=1e-14)
    assert tt.h1(-s, 0.0) == pytest.approx(2 / (3 * math.sqrt(3)), rel=1e-14)


def test_k2_expansion_leading_term():
    z1, w = np.linspace(-0.9, 0.9, 7)[:, None], np.linspace(-0.8, 0.8, 5)[None, :]
    for eps in (1e-4, 1e-5):
        k2 = tt.k_squared(z1, w, eps)
        # (k2_est3): k^2 = h1 eps + O(eps^2)
        assert np.max(np.abs(k2 - tt.h1(z1, w) * eps)) < 50 * eps**2


def test_sqrtz2z3_expansion():
    z1, w = np.linspace(-0.9, 0.9, 7)[:, None], np.linspace(-0.8, 0.8, 5)[None, :]
    eps = 1e-4
    z2, z3 = tt.z2z3_roots(z1, w, eps)
    lead = np.sqrt(eps / 2 * (1 - z1**2) / (1 + w**2 + 2 * w * z1))
    assert np.max(np.abs(1 / np.sqrt(z2 - z3) / lead - 1 - tt.h2(z1, w) * eps)) < 50 * eps**2
    assert np.allclose(1 / np.sqrt(z2 - z3), lead * tt.h3(z1, w, eps), rtol=1e-13)


def test_h_functions_reject_bad_arguments():
    with pytest.raises(ValueError, match="w = a/b"):
        tt.h1(0.0, 1.0)
    with pytest.raises(ValueError, match=r"z1 must be finite real number\(s\) in \[-1, 1\]"):
        tt.h2(1.5, 0.0)
    with pytest.raises(ValueError, match="eps"):
        tt.h3(0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"z1 must be finite real number\(s\) in \(-1, 1\)"):
        tt.z2z3_roots(1.0, 0.0, 0.1)


def test_k2_sign_tells_left_turning_point():
    w, eps = np.array([-0.5, 0.0, 0.7]), 0.3
    zm = tt.z_min_normalised(w, eps)
    assert np.all(tt.k_squared(zm - 0.05, w, eps) > 0)
    assert np.all(tt.k_squared(zm + 0.05, w, eps) < 0)


def test_z_min_normalised_matches_the_potential():
    D = np.linspace(BV.D1, BV.D0, 9)[1:-1]
    zm = tt.z_min_normalised(tt.w_param(TOP, D, LAM), tt.eps_param(TOP, D, LAM))
    assert np.allclose(zm, tt.z_min(TOP, D, LAM), atol=1e-12)


# h3 and the Proposition 4 quantities (h3, C1, k^2, C1 K(k^2)) tied to the roots of (z2z3_equ): the roots
# from numpy.roots of the quadratic as printed, K from mpmath, so a changed A = (1 - z1^2)/S (e.g.
# (1 - z1)^2/S) is caught.
POINTS = [(-0.6, 0.3, 0.2), (0.4, -0.5, 0.05), (0.1, 0.8, 0.5), (-0.2, -0.9, 0.7)]  # (z1, w, eps)


def _roots(z1, w, eps):
    """z2 > z3 from numpy.roots of z^2 + 2(1+w^2+2wz1)/(eps(1-z1^2)) z - 1 + 2((1+w^2)z1+2w)/(eps(1-z1^2))."""
    w1 = 1 - z1 * z1
    r = np.roots([1.0, 2 * (1 + w * w + 2 * w * z1) / (eps * w1), -1 + 2 * ((1 + w * w) * z1 + 2 * w) / (eps * w1)])
    z3, z2 = np.sort(r.real)
    return z2, z3


@pytest.mark.parametrize("z1, w, eps", POINTS)
def test_h3_is_the_root_gap_of_z2z3_equ(z1, w, eps):
    """(sqrtz2z3): 1 + A^2 eps^2 - 2 B eps = (z2 - z3)^2 eps^2 A^2 / 4, A = (1 - z1^2)/(1 + w^2 + 2 w z1)."""
    z2, z3 = _roots(z1, w, eps)
    A = (1 - z1 * z1) / (1 + w * w + 2 * w * z1)
    expected = ((z2 - z3) ** 2 * eps**2 * A**2 / 4) ** -0.25
    assert float(tt.h3(z1, w, eps)) == pytest.approx(expected, rel=1e-10)
    assert float(P._prop4_fun("h3", np.array(z1), np.array(w), np.array(eps))) == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize("z1, w, eps", POINTS)
def test_prop4_quantities_from_the_roots(z1, w, eps):
    """C1 = 1/sqrt((z2 - z3) eps), k^2 = (z2 - z1)/(z2 - z3), C1 K(k^2) with K from mpmath."""
    z2, z3 = _roots(z1, w, eps)
    args = (np.array(z1), np.array(w), np.array(eps))
    C1 = 1 / np.sqrt((z2 - z3) * eps)
    k2 = (z2 - z1) / (z2 - z3)
    assert float(P._prop4_fun("C1", *args)) == pytest.approx(C1, rel=1e-10)
    assert float(P._prop4_fun("k2", *args)) == pytest.approx(k2, rel=1e-9, abs=1e-12)
    assert float(tt.k_squared(z1, w, eps)) == pytest.approx(k2, rel=1e-9, abs=1e-12)
    if 0 <= k2 < 1:
        assert float(P._prop4_fun("C1K", *args)) == pytest.approx(C1 * float(mp.ellipk(k2)), rel=1e-9)


def test_prop4_fun_refuses_an_unknown_quantity():
    with pytest.raises(ValueError, match="quantity must be 'h3', 'C1', 'k2' or 'C1K'; got 'T'"):
        P._prop4_fun("T", np.array(0.1), np.array(0.2), np.array(0.3))


# ----------------------------------------------------------------------------- the period
def test_roots_factorise_the_cubic():
    E, D = _states([0.01, 0.3, 1.0])
    z1, z2, z3 = tt.period_roots(TOP, E, D, LAM)
    assert np.all((z3 < -1) & (-1 < z1) & (z1 < z2) & (z2 < 1))
    _, z2b = tt.turning_points(TOP, E, D, LAM)
    assert np.allclose(z2, z2b, atol=1e-12)
    # (equz1z2z3): (1 - z^2)(E~ - V) = m g R alpha (z1 - z)(z2 - z)(z3 - z)
    z = 0.5 * (z1 + z2)
    lhs = (1 - z**2) * (E - tt.rational_potential(TOP, z, D, LAM))
    rhs = TOP.m * TOP.g * TOP.R * TOP.alpha * (z1 - z) * (z2 - z) * (z3 - z)
    assert np.allclose(lhs, rhs, rtol=1e-9)


@pytest.mark.parametrize("frac", [1e-4, 1e-2, 0.3, 1.0, 3.0])
def test_quadrature_matches_elliptic_form(frac):
    E, D = _states([frac])
    Tq = tt.nutation_period(TOP, E, D, LAM)
    Te = tt.nutation_period(TOP, E, D, LAM, method="elliptic")
    assert np.max(np.abs(Tq / Te - 1)) < 1e-10


def test_small_amplitude_limit_is_the_harmonic_period():
    E, D = _states([1e-7])
    zm = tt.z_min(TOP, D, LAM)
    h = 1e-4
    V2 = (tt.rational_potential(TOP, zm + h, D, LAM) - 2 * tt.rational_potential(TOP, zm, D, LAM)
          + tt.rational_potential(TOP, zm - h, D, LAM)) / h**2
    # theta-oscillator E~ = g theta_dot^2 + V: omega^2 = V_theta_theta / (2 g), V_theta_theta = V_zz sin^2 at the minimum
    T0 = 2 * np.pi * np.sqrt(2 * tt.g_of_z(TOP, zm) / ((1 - zm**2) * V2))
    Te = tt.nutation_period(TOP, E, D, LAM, method="elliptic")
    assert np.max(np.abs(Te / T0 - 1)) < 1e-5


def test_mean_value_point_lies_between_turning_points():
    E, D = _states([0.01, 1.0, 5.0])
    zs = tt.mean_value_point(TOP, E, D, LAM)
    z1, z2 = tt.turning_points(TOP, E, D, LAM)
    assert np.all((z1 <= zs) & (zs <= z2))


def test_quadrature_works_for_the_algebraic_cohen_top():
    cohen = TippeTop.cohen()
    lam = 1.5 * cohen.lambda_thres
    bv = tt.boundary_values(cohen, lam)
    D = 0.5 * (bv.D0 + bv.D1)
    zm = tt.z_min(cohen, D, lam)
    E = tt.potential(cohen, zm, D, lam) * 1.01
    T = tt.nutation_period(cohen, E, D, lam)
    assert np.isfinite(T) and T > 0
    with pytest.raises(ValueError, match="rational top"):
        tt.nutation_period(cohen, E, D, lam, method="elliptic")


def test_period_rejects_energy_at_or_below_minimum():
    D = 0.5 * (BV.D0 + BV.D1)
    vmin = float(tt.rational_potential(TOP, tt.z_min(TOP, D, LAM), D, LAM))
    for method in ("quadrature", "elliptic"):
        with pytest.raises(ValueError, match="E_tilde > V"):
            tt.nutation_period(TOP, vmin, D, LAM, method=method)
    with pytest.raises(ValueError, match="method must be"):
        tt.nutation_period(TOP, vmin * 1.1, D, LAM, method="simpson")


def test_elliptic_rejects_D_outside_window():
    D = BV.D0 * 1.001
    E = float(tt.rational_potential(TOP, tt.z_min(TOP, D, LAM), D, LAM)) * 1.01
    with pytest.raises(ValueError, match="w = a/b"):
        tt.nutation_period(TOP, E, D, LAM, method="elliptic")
    assert tt.nutation_period(TOP, E, D, LAM) > 0  # the integral itself needs no window


# ----------------------------------------------------------------------------- T_max, T_upp
def test_T_max_formula_and_vectorisation():
    D = np.linspace(BV.D1, BV.D0, 11)[1:-1]
    b = tt.b_param(TOP, D, LAM)
    expected = 2 * np.pi * TOP.R * TOP.I3 * TOP.gamma * (TOP.alpha + 1 - TOP.gamma) / b
    assert np.allclose(tt.T_max(TOP, D, LAM), expected, rtol=1e-15)
    assert tt.T_max(TOP, D.reshape(3, 3), LAM).shape == (3, 3)
    # T_max = sqrt(2) pi sqrt(g(-1) eps / (m g R alpha)) (Proposition 3)
    eps = tt.eps_param(TOP, D, LAM)
    alt = 2 * np.pi * np.sqrt(tt.g_of_z(TOP, -1.0) * eps / (2 * TOP.m * TOP.g * TOP.R * TOP.alpha))
    assert np.allclose(tt.T_max(TOP, D, LAM), alt, rtol=1e-13)


def test_T_upp_is_the_printed_formula_from_the_raw_parameters():
    # T_upp = 21.95 R I3 gamma (alpha + 1 - gamma) / b with b of (b_def), written out here from m, R, alpha,
    # I1, I3 (not through the library's factor or b_param)
    D = np.linspace(BV.D1, BV.D0, 11)[1:-1]
    gam = TOP.I1 / TOP.I3
    b = TOP.alpha * LAM + TOP.alpha * TOP.R * D * np.sqrt(gam + TOP.alpha**2 - 1)
    printed = 21.95 * TOP.R * TOP.I3 * gam * (TOP.alpha + 1 - gam) / b
    assert np.allclose(tt.T_upp(TOP, D, LAM), printed, rtol=1e-13)
    assert np.allclose(tt.T_upp(TOP, D, LAM, constant=19.5), printed * 19.5 / 21.95, rtol=1e-13)


@pytest.mark.parametrize("f", [tt.T_max, tt.T_upp])
def test_bounds_reject_D_outside_window(f):
    for D in (BV.D0, BV.D1, [0.0, BV.D0 * 1.01], float("nan")):
        with pytest.raises(ValueError, match=r"\(D1, D0\)"):
            f(TOP, D, LAM)
    with pytest.raises(ValueError, match="lam"):
        f(TOP, 0.0, -1.0)


def test_T_upp_rejects_the_failed_hypotheses():
    # w within 1e-4 of -1: D very close to D0
    D = BV.D0 - 1e-5 * (BV.D0 - BV.D1)
    assert abs(tt.w_param(TOP, D, LAM)) > 1 - 1e-4
    with pytest.raises(ValueError, match="w = a/b in"):
        tt.T_upp(TOP, D, LAM)
    # eps >= 0.9: for this top eps < 4 rho / C^2 = 0.246 / C^2, so take lambda = 0.4 lambda_thres
    lam = 0.4 * TOP.lambda_thres
    bv = tt.boundary_values(TOP, lam)
    D = bv.D1 + 0.01 * (bv.D0 - bv.D1)
    assert tt.eps_param(TOP, D, lam) >= 0.9 and abs(tt.w_param(TOP, D, lam)) < 1 - 1e-4
    with pytest.raises(ValueError, match="eps = 2 beta/b\\^2 < 0.9"):
        tt.T_upp(TOP, D, lam)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(
    C=st.floats(1.06, 20.0),
    u=st.floats(0.02, 0.98),
    frac=st.floats(1e-3, 10.0),
)
def test_period_below_T_upp_for_admissible_states(C, u, frac):
    """Proposition 4 for Example 1's top: T < T_upp whenever its hypotheses hold."""
    lam = C * TOP.lambda_thres
    bv = tt.boundary_values(TOP, lam)
    D = bv.D1 + u * (bv.D0 - bv.D1)
    if not (abs(tt.w_param(TOP, D, lam)) <= 1 - 1e-4 and tt.eps_param(TOP, D, lam) < 0.9):
        return
    zm = tt.z_min(TOP, D, lam)
    vmin = float(tt.rational_potential(TOP, zm, D, lam))
    E = vmin + frac * (vmin - TOP.m * TOP.g * TOP.R * (1 - TOP.alpha))
    T = tt.nutation_period(TOP, E, D, lam, method="elliptic")
    assert T < tt.T_upp(TOP, D, lam)


# ----------------------------------------------------------------------------- explorer, extrema, runs
def test_explorer_draws_and_rejects_bad_values():
    from tippetop.widgets.period import PeriodExplorer

    ex = PeriodExplorer(eps=0.5, w=0.2)
    ex.draw(eps=0.9, w=0.9999)
    assert "max h3" in ex.figure.axes[0].get_title()
    with pytest.raises(ValueError, match="eps"):
        ex.draw(eps=1.2, w=0.0)
    with pytest.raises(ValueError, match="w"):
        ex.draw(eps=0.5, w=1.0)


def test_prop4_extrema_attain_their_values():
    ext = {(e.quantity, e.region): e for e in tt.prop4_extrema(n=41)}
    e = ext[("k2", "admissible")]
    assert tt.k_squared(e.z1, e.w, e.eps) == pytest.approx(e.value, rel=1e-12)
    assert e.z1 < tt.z_min_normalised(e.w, e.eps)
    h = ext[("h3", "R_delta")]
    assert float(tt.h3(h.z1, h.w, h.eps)) == pytest.approx(h.value, rel=1e-12)
    with pytest.raises(ValueError, match="delta"):
        tt.prop4_extrema(delta=0.0)


def test_theta_maxima_of_a_cosine():
    t = np.linspace(0, 10, 10001)
    tm = tt.theta_maxima(t, -np.sin(2 * np.pi * t / 0.7))  # theta = cos(2 pi t / 0.7)
    assert np.allclose(np.diff(tm), 0.7, atol=1e-6)


# ----------------------------------------------------------------------------- the top on a smooth plane
def test_smooth_plane_reduction_is_certified_and_fails_with_friction():
    from tippetop.symbolic import period as P

    assert all(v == 0 for v in P.smooth_plane_reduction().values())
    with_mu = P.smooth_plane_reduction(tt.symbolic.SYM.mu)
    assert with_mu["dE_s"] != 0 and with_mu["dL_z"] != 0 and with_mu["dL_3"] != 0  # negative control


@pytest.mark.parametrize(("theta0", "omega3_0"), [(0.1, 155.0), (0.7, 100.0), (1.2, 60.0)])
def test_smooth_plane_period_is_the_period_of_a_mu_0_run(theta0, omega3_0):
    # independent: the quadrature of the 1-D reduction against the maxima of a simulated mu = 0 run
    run = tt.simulate(TOP, 0.0, theta0, omega3_0, 0.5)
    tm, _ = run.extrema("max")
    Ts = float(tt.smooth_plane_period(TOP, *tt.smooth_plane_integrals(TOP, theta0, 0.0, 0.0, omega3_0)))
    assert np.max(np.abs(np.diff(tm) / Ts - 1)) < 1e-8
    rp = tt.run_periods(run)
    assert rp.located and np.max(np.abs(rp.smooth_ratio - 1)) < 1e-8
    # and the mu = 0 run keeps E_s, L_z, L_3
    Es, Lz, L3 = tt.smooth_plane_integrals(TOP, run.theta, run.theta_dot, run.phi_dot, run.omega3)
    assert max(np.ptp(Es) / Es[0], np.ptp(Lz) / abs(Lz[0]), np.ptp(L3) / abs(L3[0])) < 1e-9


def test_smooth_plane_roots_bound_the_motion_and_bad_input():
    z1, z2, z3 = tt.smooth_plane_roots(TOP, *tt.smooth_plane_integrals(TOP, 0.7, 3.0, 10.0, 100.0))
    assert z3 < -1 <= z1 < np.cos(0.7) < z2 <= 1
    E, Lz, L3 = tt.smooth_plane_integrals(TOP, 0.7, 0.0, 0.0, 100.0)
    with pytest.raises(ValueError, match="no nutation"):
        tt.smooth_plane_roots(TOP, E - 1.0, Lz, L3)


def test_gliding_relaxation_rates_are_the_friction_coefficients_of_nu():
    # independent: d(nu_x_dot)/d(nu_x) and d(nu_y_dot)/d(nu_y) of the printed (nu_x3), (nu_y3) in SymPy, g_n held
    import sympy as sp

    from tippetop.symbolic import SYM, eom

    sysm = eom.printed_system()
    vals = {SYM.m: TOP.m, SYM.R: TOP.R, SYM.alpha: TOP.alpha, SYM.I1: TOP.I1, SYM.I3: TOP.I3, SYM.mu: 0.3,
            SYM.g_n: 0.19, eom.s: math.sin(0.5), eom.c: math.cos(0.5)}
    kx = float(sp.diff(sysm[eom.nu_x_dot], SYM.nu_x).subs(vals))
    ky = float(sp.diff(sysm[eom.nu_y_dot], SYM.nu_y).subs(vals))
    gx, gy = tt.gliding_relaxation_rates(TOP, 0.3, 0.5, 0.19)
    assert kx == pytest.approx(-gx, rel=1e-12) and ky == pytest.approx(-gy, rel=1e-12)


def test_run_periods_located_maxima_agree_with_a_scipy_run_with_events():
    from scipy.integrate import solve_ivp

    run = tt.simulate(TOP, 0.3, 0.1, 155.0, 1.0)
    rp = tt.run_periods(run)

    def maxima(_t, y):
        return y[2]

    maxima.direction = -1
    sol = solve_ivp(lambda _t, y: tt.rhs(TOP, 0.3, y)[0], (0, 1.0), [0.1, 0, 0, 0, 155.0, 0, 0], method="DOP853",
                    rtol=1e-12, atol=1e-14, events=maxima)
    tm = sol.t_events[0]
    tm = tm[tm > 0]  # SciPy reports theta_dot(0) = 0 of the start at rest; the library does not count it
    assert tm.size == rp.measured.size + 1
    assert np.max(np.abs(np.diff(tm) - rp.measured)) < 1e-8


def test_smooth_plane_offset_splits_the_gap_into_friction_and_drift():
    """Restarted from a state of a gliding run, the top without friction nutates with T_s of that state, the
    restart at the run's own mu repeats the run's nutation, and the offset grows with mu; the integrals' drift
    within the nutation moves T_s far less than friction does."""
    run = tt.simulate(TOP, 0.3, 0.1, 155.0, 0.6)
    rp = tt.run_periods(run, swing=False)
    off = tt.smooth_plane_offset(run, 0.4, [0.0, 0.15, 0.3])
    i = int(np.argmin(np.abs(rp.t_start - off.t)))
    assert rp.t_start[i] == pytest.approx(off.t, abs=1e-12) and off.t >= 0.4
    assert abs(off.offset[0]) < 1e-8
    assert off.offset[2] == pytest.approx(rp.smooth_ratio[i] - 1, abs=1e-7)
    assert 0 < off.offset[1] < off.offset[2]
    assert 0 < off.spread < 0.05 * off.offset[2]
    with pytest.raises(ArgumentError, match="traj must be a run of tippetop.simulate with dense output"):
        tt.smooth_plane_offset(tt.simulate(TOP, 0.3, 0.1, 155.0, 0.2, dense=False), 0.05, 0.3)
    with pytest.raises(ArgumentError, match="t must be"):
        tt.smooth_plane_offset(run, 0.59, 0.3)
    with pytest.raises(ArgumentError, match="mus must be"):
        tt.smooth_plane_offset(run, 0.4, -0.1)


def test_settled_offset_of_an_exponential_approach():
    """Offsets 0.008 (1 - exp(-t/0.15)) reach 90 % of their late median (0.008 to 1e-3 relative) first after
    t = 0.15 ln 10 (to the nutation spacing)."""
    t0 = np.arange(0.0, 3.0, 0.01)
    t1 = t0 + 0.01
    mid = 0.5 * (t0 + t1)
    smooth = np.full(mid.shape, 0.037)
    off = 0.008 * (1 - np.exp(-mid / 0.15))
    nan = np.full(mid.shape, np.nan)
    rp = tt.RunPeriods(t0, t1, smooth * (1 + off), nan, smooth, nan, nan, 1.0, True)
    t_s, steady = rp.settled_offset(2.5)
    assert t_s == pytest.approx(0.15 * math.log(10), abs=0.01) and t_s >= 0.15 * math.log(10) * (1 - 1e-3)
    assert steady.size == np.count_nonzero((mid >= t_s) & (mid < 2.5)) and steady.min() >= 0.9 * 0.008 * (1 - 1e-3)
    with pytest.raises(ValueError, match="no nutation"):
        rp.settled_offset(1.005)  # midpoints 0.995 and 1.005: none in [1, 1.005)
    with pytest.raises(ArgumentError, match="after must be"):
        rp.settled_offset(0.5)
    with pytest.raises(ArgumentError, match="level must be"):
        rp.settled_offset(2.5, level=0.0)
