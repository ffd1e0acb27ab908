"""Checks of tippetop.potential that the mutation run (benchmarks/mutation.py) showed missing.

- dV/dz was checked only on Cohen's top, whose gamma = I1/I3 is 1, so gamma^2, gamma^3 and
  1/gamma^2 were the same number there: here it is compared, on tops with gamma != 1, with the
  derivative of the printed V taken by mpmath in 40-digit arithmetic.
- q(z) of Proposition 1 is compared with the SymPy second derivative of (az + b)^2/(1 - z^2).
- convexity_scan is compared with u_t''(z) differentiated by SymPy and evaluated on the same grid,
  and convexity_sweep with the tops it says it builds.
- rate_check's input rules and its difference and Simpson estimates, on functions whose derivative
  is known in closed form.
"""

import math
import re
from types import SimpleNamespace

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import tippetop as tt
from tippetop import TippeTop

EX1 = TippeTop.example1()  # gamma = 131/140
COHEN = TippeTop.cohen()  # gamma = 1
SPINDLY = TippeTop(m=0.02, R=0.02, alpha=0.35, I1=1.25 * 3.2e-6, I3=3.2e-6)  # gamma = 1.25
# non-convex near the upright pole (tests/test_convexity.py): alpha = 0.7, gamma = 1.4, sigma = 2.5
NONCONVEX = TippeTop(m=0.02, R=0.02, alpha=0.7, I1=1.4 * 0.02 * 0.02**2 / 2.5, I3=0.02 * 0.02**2 / 2.5)


def _V_mp(top, z, D, lam):
    """The printed V of (MErTT3), lam sqrt(d) + R D (alpha - z) in the numerator, in mpmath."""
    m, R, a, I1, I3, g = (mp.mpf(x) for x in (top.m, top.R, top.alpha, top.I1, top.I3, top.g))
    gam, sig = I1 / I3, m * R**2 / I3
    d = gam + sig * (a - z) ** 2 + sig * gam * (1 - z * z)
    N = lam * mp.sqrt(d) + R * D * (a - z)
    return m * g * R * (1 - a * z) + N**2 / (2 * I3 * R**2 * gam**2 * (1 - z * z)) + (R**2 * D**2 - sig * lam**2) / (
        2 * R**2 * I1)


@pytest.mark.parametrize("top", [EX1, SPINDLY], ids=["example1", "gamma-1.25"])
@pytest.mark.parametrize("z", [-0.95, -0.4, 0.1, 0.7, 0.98])
def test_potential_dz_is_the_derivative_of_V_at_40_digits(top, z):
    """dV/dz agrees with mpmath's derivative of the printed V (40 digits) to 1e-11 relative."""
    lam = 2.0 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = 0.3 * bv.D0 + 0.7 * bv.D1
    with mp.workdps(40):
        ref = mp.diff(lambda x: _V_mp(top, x, mp.mpf(D), mp.mpf(lam)), mp.mpf(z))
    assert float(tt.potential_dz(top, z, D, lam)) == pytest.approx(float(ref), rel=1e-11)


@pytest.mark.parametrize("top", [EX1, SPINDLY], ids=["example1", "gamma-1.25"])
def test_potential_d2z_is_the_second_derivative_of_V_at_40_digits(top):
    lam = 1.5 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = 0.6 * bv.D0 + 0.4 * bv.D1
    for z in (-0.9, 0.0, 0.85):
        with mp.workdps(40):
            ref = mp.diff(lambda x: _V_mp(top, x, mp.mpf(D), mp.mpf(lam)), mp.mpf(z), 2)
        assert float(tt.potential_d2z(top, z, D, lam)) == pytest.approx(float(ref), rel=1e-9)


def test_convexity_q_is_the_second_derivative_of_the_rational_term():
    """d^2/dz^2 (az + b)^2/(1 - z^2) = 2 q(z)/(1 - z^2)^3 (rational_convex), checked at exact rationals."""
    a, b, z = sp.symbols("a b z")
    d2 = sp.diff((a * z + b) ** 2 / (1 - z**2), z, 2)
    for av, bv, zv in [(sp.Rational(3, 7), sp.Rational(-5, 4), sp.Rational(1, 3)), (-2, sp.Rational(1, 9), -0.5),
                       (sp.Rational(7, 2), 3, sp.Rational(-9, 10)), (1, -1, 0)]:
        expected = d2.subs({a: av, b: bv, z: zv}) * (1 - sp.Rational(zv) ** 2) ** 3 / 2
        got = float(tt.convexity_q(float(av), float(bv), float(zv)))
        assert got == pytest.approx(float(expected), rel=1e-13, abs=1e-13)


def _u2_sympy():
    """u_t''(z) for u_t = (sqrt(d(z)) + t (alpha - z))^2/(1 - z^2), by SymPy, as a NumPy function."""
    z, t, al, ga, si = sp.symbols("z t alpha gamma sigma")
    d = ga + si * (al - z) ** 2 + si * ga * (1 - z**2)
    u = (sp.sqrt(d) + t * (al - z)) ** 2 / (1 - z**2)
    return sp.lambdify((z, t, al, ga, si), sp.diff(u, z, 2), "numpy")


@pytest.mark.parametrize("top", [EX1, TippeTop.cohen(), SPINDLY, NONCONVEX],
                         ids=["example1", "cohen", "gamma-1.25", "nonconvex"])
def test_convexity_scan_is_the_grid_minimum_of_the_sympy_curvature(top):
    n_D, n_z = 9, 48
    lam = 2.0 * top.lambda_thres
    scan = tt.convexity_scan(top, lam, n_D=n_D, n_z=n_z)
    bv = tt.boundary_values(top, lam)
    frac = np.linspace(0.0, 1.0, n_D)
    t = top.R * (bv.D0 - frac * (bv.D0 - bv.D1)) / lam
    z = np.cos(np.pi * (np.arange(n_z) + 0.5) / n_z)  # the interior theta grid, in any order
    u2 = _u2_sympy()(z[None, :], t[:, None], top.alpha, top.gamma, top.sigma)
    i, j = np.unravel_index(np.argmin(u2), u2.shape)
    assert scan.min_curvature == pytest.approx(u2[i, j], rel=1e-8)
    assert scan.worst_t == pytest.approx(t[i], rel=1e-12) and scan.worst_z == pytest.approx(z[j], rel=1e-12)
    assert scan.worst_D_fraction == pytest.approx(frac[i], abs=1e-15)
    assert 0 < scan.roundoff < 1e-6 * np.max(np.abs(u2))
    assert scan.convex == bool(np.all(u2 > 0)) and scan.nonconvex == bool(np.any(u2 < 0))
    assert scan.nonconvex == (top is NONCONVEX)  # both outcomes of the flags are exercised
    assert (scan.alpha, scan.gamma, scan.sigma, scan.lam) == (top.alpha, top.gamma, top.sigma, lam)
    # the minima counted on the interior D values, by sign changes of the SymPy dV/dz on a fine grid
    zz = np.cos(np.linspace(np.pi, 0, 4001))[1:-1]
    Dm = (bv.D0 - frac[1:-1] * (bv.D0 - bv.D1))[:, None]
    dV = tt.potential_dz(top, zz[None, :], Dm, lam)
    n_min = np.sum((dV[:, :-1] < 0) & (dV[:, 1:] >= 0), axis=1)
    assert scan.max_minima == n_min.max() and scan.unique_min == bool(np.all(n_min == 1))


def test_convexity_sweep_scans_the_tops_it_names():
    """Each entry is the scan of the top with gamma = 1 - alpha + 2 alpha s, I3 = m R^2/sigma."""
    alphas, fracs, sigma, c = [0.2, 0.7], [0.25, 0.9], 2.5, 1.7
    out = tt.convexity_sweep(alphas, fracs, sigma, lam_over_thres=c, n_D=5, n_z=32)
    assert len(out) == 4
    for scan, (alpha, s) in zip(out, [(a, s) for a in alphas for s in fracs]):
        gamma = 1 - alpha + 2 * alpha * s
        assert scan.alpha == alpha and scan.gamma == pytest.approx(gamma, rel=1e-14)
        assert scan.sigma == pytest.approx(sigma, rel=1e-14)
        I3 = 0.02 * 0.02**2 / sigma
        top = TippeTop(m=0.02, R=0.02, alpha=alpha, I1=gamma * I3, I3=I3)
        assert scan.lam == pytest.approx(c * top.lambda_thres, rel=1e-14)
        assert scan == tt.convexity_scan(top, scan.lam, n_D=5, n_z=32)


@pytest.mark.parametrize("kw, msg", [({"sigma": 0.0}, "sigma must be"), ({"lam_over_thres": -1.0}, "lam_over_thres must"),
                                     ({"gamma_fractions": [0.5, 1.0]}, r"gamma_fractions must be finite real number\(s\) in \(0, 1\); got gamma_fractions=1.0")])
def test_convexity_sweep_bad_input(kw, msg):
    args = {"alphas": [0.3], "gamma_fractions": [0.5], "sigma": 2.0} | kw
    with pytest.raises(ValueError, match=msg):
        tt.convexity_sweep(**args)


def _fake_run(n, h=0.01, jitter=0.0):
    """A duck-typed run: D(t) = sin t, E~(t) = exp(t/2) on n samples, optionally non-uniform."""
    t = h * np.arange(n, dtype=float)
    if jitter:
        t[n // 2] += jitter * h
    return SimpleNamespace(t=t, routh=np.sin(t), modified_energy=np.exp(t / 2)), (np.cos(t), 0.5 * np.exp(t / 2))


def test_rate_check_of_exact_rates_is_at_the_discretisation_error():
    """Given the exact derivatives, the five-point difference and the Simpson integral are O(h^4)."""
    run, rates = _fake_run(101)
    rc = tt.rate_check(run, rates)
    assert max(rc.deriv_D, rc.deriv_E, rc.integral_D, rc.integral_E) < 1e-8
    wrong = (1.01 * rates[0], rates[1] + 0.01)
    bad = tt.rate_check(run, wrong)
    # the error at the 5-point stencil's centres (t[2:-2]) relative to the largest given rate
    t = run.t
    assert bad.deriv_D == pytest.approx(0.01 * np.cos(t[2]) / 1.01, rel=1e-6)
    assert bad.deriv_E == pytest.approx(0.01 / np.max(wrong[1]), rel=1e-6)
    assert bad.integral_D > 1e-4 and bad.integral_E > 1e-4


def test_rate_check_input_rules():
    """At least 9 samples, uniformly spaced to 1e-9 relative."""
    tt.rate_check(*_fake_run(9))
    with pytest.raises(ValueError, match="^rate_check needs at least 9 samples; got 8$"):
        tt.rate_check(*_fake_run(8))
    with pytest.raises(ValueError, match="^rate_check needs uniformly sampled times"):
        tt.rate_check(*_fake_run(41, jitter=1e-7))
    tt.rate_check(*_fake_run(41, jitter=1e-11))  # within the 1e-9 tolerance
    run, rates = _fake_run(41)
    run.t = run.t + 1000.0  # spacing uniform, absolute times large: still accepted
    tt.rate_check(run, rates)
    assert math.isfinite(tt.rate_check(run, rates).deriv_D)


def test_rate_check_integral_errors_are_relative_to_the_range():
    """With rates wrong by 1 % (D) and by +0.01 (E~), the Simpson integrals drift by 0.01 sin t and
    0.01 t: relative to the ranges sin 1 and e^(1/2) - 1 of D and E~ over t in [0, 1]."""
    run, rates = _fake_run(101)
    bad = tt.rate_check(run, (1.01 * rates[0], rates[1] + 0.01))
    assert bad.integral_D == pytest.approx(0.01, rel=1e-6)
    assert bad.integral_E == pytest.approx(0.01 / (math.exp(0.5) - 1), rel=1e-6)


def _V_ref(top, z, D, lam, dps=50):
    with mp.workdps(dps):
        return _V_mp(top, mp.mpf(z), mp.mpf(D), mp.mpf(lam))


@pytest.mark.parametrize("top", [EX1, TippeTop.cohen()], ids=["example1", "cohen"])
@pytest.mark.parametrize("pole", ["upright", "inverted"])
def test_potential_keeps_its_digits_next_to_the_poles(top, pole):
    """V at z = +-(1 - 1e-9) with D within 1e-9 of the matching pole value agrees with the printed V
    in 50-digit arithmetic to 1e-12 relative (the numerator is written about the nearer pole)."""
    lam = 2.0 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    z, D = (1 - 1e-9, bv.D0 * (1 - 1e-9)) if pole == "upright" else (-1 + 1e-9, bv.D1 * (1 - 1e-9))
    ref = float(_V_ref(top, z, D, lam))
    assert float(tt.potential(top, z, D, lam)) == pytest.approx(ref, rel=1e-12)


def _turning_points_mp(top, E, D, lam):
    """z1 < z2 with V = E~ by bisection in 50-digit arithmetic on the printed V, either side of z_min."""
    with mp.workdps(50):
        zm = mp.mpf(float(tt.z_min(top, D, lam)))

        def root(lo, hi, sign):
            for _ in range(200):
                mid = (lo + hi) / 2
                if sign * (_V_mp(top, mid, mp.mpf(D), mp.mpf(lam)) - mp.mpf(E)) > 0:
                    lo = mid
                else:
                    hi = mid
            return float((lo + hi) / 2)

        return root(mp.mpf(-1) + mp.mpf(10) ** -30, zm, 1), root(mp.mpf(1) - mp.mpf(10) ** -30, zm, 1)


@pytest.mark.parametrize("frac", [0.05, 0.5, 0.95])
def test_turning_points_agree_with_a_50_digit_bisection(frac):
    """Across the inversion range D1 < D < D0 (z_min from near +1 to near -1)."""
    top = EX1
    lam = 2.0 * top.lambda_thres
    bv = tt.boundary_values(top, lam)
    D = bv.D0 - frac * (bv.D0 - bv.D1)
    zm = float(tt.z_min(top, D, lam))
    E = float(tt.potential(top, zm, D, lam)) * (1 + 2e-3)
    z1, z2 = tt.turning_points(top, E, D, lam)
    r1, r2 = _turning_points_mp(top, E, D, lam)
    assert abs(float(z1) - r1) < 1e-10 and abs(float(z2) - r2) < 1e-10


def test_turning_points_refuse_E_at_or_below_the_minimum():
    """E~ = V(z_min) exactly has no two turning points; the message names the first offending E~ and its D."""
    lam = 2.0 * EX1.lambda_thres
    D = np.array([1e-4, 2e-4])
    zm = tt.z_min(EX1, D, lam)
    vmin = tt.potential(EX1, zm, D, lam)
    with pytest.raises(ValueError, match="turning_points needs E_tilde > V"):
        tt.turning_points(EX1, float(vmin[0]), 1e-4, lam)
    E = np.array([vmin[0] * 1.01, vmin[1] * 0.99])
    with pytest.raises(ValueError, match=re.escape(f"= {vmin[1]!r}; got E_tilde={E[1]!r} (at D={D[1]!r})")):
        tt.turning_points(EX1, E, D, lam)


def test_turning_points_bad_input_named():
    lam = 2.0 * EX1.lambda_thres
    with pytest.raises(ValueError, match=r"^E_tilde must be finite real number\(s\) in .*; got E_tilde=nan$"):
        tt.turning_points(EX1, np.array([1.0, float("nan")]), 1e-4, lam)
    with pytest.raises(ValueError, match=r"^lam must be (a )?finite real number"):
        tt.turning_points(EX1, 1.0, 1e-4, -lam)
    with pytest.raises(ValueError, match=r"^lam must be (a )?finite real number"):
        tt.count_minima(EX1, 1e-4, 0.0)


def test_count_minima_smallest_grid_is_8():
    lam = 2.0 * tt.TippeTop.cohen().lambda_thres
    assert int(tt.count_minima(tt.TippeTop.cohen(), 1e-4, lam, n=8)) == 1
    with pytest.raises(ValueError, match=r"n must be an integer in \[8, 1000000\]; got n=7"):
        tt.count_minima(tt.TippeTop.cohen(), 1e-4, lam, n=7)


def test_z_min_names_the_D_with_several_minima(monkeypatch):
    import importlib

    P = importlib.import_module("tippetop.potential")
    monkeypatch.setattr(P, "count_minima", lambda top, D, lam, n=1024: np.where(np.asarray(D) > 1.5e-4, 2, 1))
    lam = 2.0 * COHEN.lambda_thres
    with pytest.raises(ValueError, match=r"has 2 local minima at D=np.float64\(0.0002\)|has 2 local minima at D=0.0002"):
        tt.z_min(COHEN, np.array([1e-4, 2e-4]), lam)


@pytest.mark.parametrize("fn, args, subject", [
    (tt.rational_potential, (0.1, 1e-4, 1e-5), "rational_potential"), (tt.f_of_z, (0.1, 1e-4, 1e-5), "a (a_def)"),
    (tt.a_param, (1e-4, 1e-5), "a (a_def)"), (tt.b_param, (1e-4, 1e-5), "b (b_def)"), (tt.beta_param, (), "beta (beta_def)"),
])
def test_rational_only_functions_name_themselves(fn, args, subject):
    """The refusal names the formula that needs a rational top."""
    with pytest.raises(ValueError, match=rf"^{subject.replace('(', '[(]').replace(')', '[)]')} needs a rational top"):
        fn(COHEN, *args)
