"""The diagnostics of a run (tippetop.diagnostics): the METT residual along a run, the printed rates
d/dt D and d/dt E~ of Section 3, and their check against the run (rate_check, RateCheck)."""

import math
from types import SimpleNamespace

import mpmath as mp
import numpy as np
import pytest
from independent import V_printed

import tippetop as tt
from tippetop import TippeTop

EX1 = TippeTop.example1()
#: the fields of a run that the diagnostics read
FIELDS = ("top", "mu", "t", "theta", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y", "state", "routh", "jellett",
          "modified_energy", "friction")


@pytest.fixture(scope="module")
def run():
    """Example 1, mu = 0.3, rolling and gliding, sampled every 2e-4 s for 0.3 s."""
    return tt.simulate(EX1, 0.3, 0.1, 155.0, 0.3, dt_out=2e-4)


def _stand_in(run, **override):
    """A duck-typed copy of ``run`` (the fields the diagnostics read) with some fields replaced."""
    return SimpleNamespace(**({k: getattr(run, k) for k in FIELDS} | override))


# ---------------------------------------------------------------- mett_residual
def test_mett_residual_is_round_off_along_a_run_and_shows_a_planted_error(run):
    """Along a run the METT holds, so the residual is round-off; with E~ raised by a known amount at each
    sample, the residual is that amount, sample by sample."""
    E = run.modified_energy
    assert np.max(np.abs(tt.mett_residual(run))) < 1e-13 * np.max(E)
    planted = 1e-3 * np.max(E) * np.sin(40.0 * run.t)
    got = tt.mett_residual(_stand_in(run, modified_energy=E + planted))
    assert np.max(np.abs(got - planted)) < 1e-13 * np.max(E)
    assert np.max(np.abs(got)) > 1e-4 * np.max(E)


def test_mett_residual_uses_each_samples_D_and_lambda_in_the_printed_V(run):
    """With theta_dot = 0, lambda(t) spread by +-5 % over the samples and E~ set to the printed V of (MErTT3)
    at each sample's own D(t), lambda(t) (30-digit mpmath, from the top's raw parameters), the residual
    vanishes to round-off; the same E~ with lambda(t) of the run is seen to differ."""
    idx = np.arange(0, run.t.size, 50)
    z, D = np.cos(run.theta[idx]), run.routh[idx]
    lam = run.jellett[idx] * (1 + 0.05 * np.linspace(-1.0, 1.0, idx.size))
    with mp.workdps(30):
        V = np.array([float(V_printed(EX1, zi, Di, li)) for zi, Di, li in zip(z, D, lam)])
    fields = {k: getattr(run, k)[idx] for k in FIELDS if k not in ("top", "mu", "state", "friction")}
    base = _stand_in(run, **(fields | {"state": run.state[:, idx], "theta_dot": 0.0 * z, "modified_energy": V}))
    assert np.max(np.abs(tt.mett_residual(_stand_in(base, jellett=lam)))) < 1e-12 * np.max(V)
    assert np.max(np.abs(tt.mett_residual(base))) > 1e-4 * np.max(V)


def test_mett_residual_of_a_negative_lambda_is_the_mirror_image(run):
    """V(z, -D, -lambda) = V(z, D, lambda): the run with D and lambda negated has the same residual
    (the potential alone refuses lambda <= 0)."""
    mirror = _stand_in(run, routh=-run.routh, jellett=-run.jellett)
    assert np.max(np.abs(tt.mett_residual(mirror) - tt.mett_residual(run))) <= 1e-14 * np.max(run.modified_energy)
    with pytest.raises(ValueError, match="lam must be"):
        tt.potential(EX1, np.cos(run.theta[:3]), -run.routh[:3], -run.jellett[:3])


# ---------------------------------------------------------------- printed_rates
def _rate_along_the_flow(run, quantity, i, h=1e-5):
    """d/dt of quantity(state) at sample i: a central difference along the equations of motion, the
    state moved by +-h times tippetop.rhs (not the sampled run, not the printed rate)."""
    y = run.state[:, i]
    f = np.array(tt.rhs(run.top, run.mu, y)[0])
    return (quantity(y + h * f) - quantity(y - h * f)) / (2 * h)


def test_printed_rates_are_the_rates_of_D_and_E_tilde_along_the_equations_of_motion(run):
    """The printed d/dt D and d/dt E~ against the derivative of D(theta, omega3) (routh) and
    E~(theta, theta_dot, phi_dot, omega3) (modified_energy) along the flow of (ddth3)-(nu_y3), at 30
    samples of a gliding run."""
    top = run.top
    dD, dE = tt.printed_rates(run)
    assert dD.shape == dE.shape == run.t.shape

    def D_of(y):
        return float(tt.routh(top, y[0], y[4]))

    def E_of(y):
        return float(tt.modified_energy(top, y[0], y[2], y[3], y[4]))

    idx = np.linspace(0, run.t.size - 1, 30).astype(int)
    refD = np.array([_rate_along_the_flow(run, D_of, i) for i in idx])
    refE = np.array([_rate_along_the_flow(run, E_of, i) for i in idx])
    assert np.max(np.abs(dD[idx] - refD)) < 1e-7 * np.max(np.abs(refD))
    assert np.max(np.abs(dE[idx] - refE)) < 1e-7 * np.max(np.abs(refE))
    assert np.max(np.abs(refD)) > 0 and np.max(np.abs(refE)) > 0


def test_printed_rates_match_the_run_and_a_wrong_rate_does_not(run):
    """rate_check of the printed rates along the run is at the sampling error (five-point differences and
    Simpson integrals of the samples); with the phi_dot nu_x term dropped from d/dt D it is not."""
    rc = tt.rate_check(run)
    assert isinstance(rc, tt.RateCheck)
    assert max(rc.deriv_D, rc.deriv_E) < 1e-6 and max(rc.integral_D, rc.integral_E) < 1e-7
    dD, dE = tt.printed_rates(run)
    wrong = tt.rate_check(run, (dD - EX1.gamma * EX1.m * EX1.R * np.sin(run.theta) / np.sqrt(
        tt.d_of_z(EX1, np.cos(run.theta))) * run.phi_dot * run.nu_x, dE))
    assert wrong.deriv_D > 1e-3


@pytest.fixture(scope="module")
def coulomb_gliding():
    """Example 1 under Coulomb's law, mu = 0.01, omega3(0) = 40 rad/s from the rolling start: it glides
    for the first 0.85 s (sampled every 2e-4 s for 0.8 s)."""
    return tt.simulate(EX1, 0.01, 0.1, 40.0, 0.8, dt_out=2e-4, friction="coulomb")


def test_printed_rates_of_a_coulomb_run_are_its_own_laws(coulomb_gliding):
    """Along a gliding Coulomb run the printed rates, with nu_x', nu_y' of the run's law, match five-point
    differences and Simpson integrals of its sampled D(t), E~(t) as closely as a viscous run's do; the same
    formulas with the viscous law's nu_x', nu_y' are off by the rates' own size."""
    run = coulomb_gliding
    assert run.info["phases"] == ((0.0, 0.8, "gliding"),)
    rc = tt.rate_check(run)
    assert max(rc.deriv_D, rc.deriv_E) < 1e-6 and max(rc.integral_D, rc.integral_E) < 1e-7
    viscous = tt.rate_check(_stand_in(run, friction="viscous"))
    assert min(viscous.deriv_D, viscous.deriv_E, viscous.integral_D, viscous.integral_E) > 0.1


def test_printed_rates_vanish_while_a_coulomb_run_rolls():
    """Spun in place under Coulomb's law the top glides for 0.04 s, then rolls: there v_A' = 0, the printed
    rates are 0 and the sampled D and E~ are constant (to round-off); while it glides they are not 0."""
    nx, ny = tt.nu_at_rest(EX1, 0.1, 155.0)
    run = tt.simulate(EX1, 0.3, 0.1, 155.0, 0.2, nu_x0=nx, nu_y0=ny, dt_out=1e-3, friction="coulomb")
    (_, t1, first), (_, _, then) = run.info["phases"]
    assert (first, then) == ("gliding", "rolling")
    dD, dE = tt.printed_rates(run)
    rolls = run.t > t1
    assert np.all(dD[rolls] == 0) and np.all(dE[rolls] == 0)
    assert np.min(np.abs(dE[~rolls])) > 0
    for y in (run.routh, run.modified_energy):
        assert np.ptp(y[rolls]) < 1e-9 * np.ptp(y)


# ---------------------------------------------------------------- rate_check on functions with known derivatives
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


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("fn", [tt.mett_residual, tt.printed_rates, tt.rate_check])
@pytest.mark.parametrize("traj", [None, 1.5, "run", SimpleNamespace(t=np.arange(10.0), routh=np.ones(10))])
def test_diagnostics_refuse_what_is_not_a_run(fn, traj):
    """Anything without the fields the function reads is refused by the name traj, with the fields it lacks."""
    with pytest.raises(ValueError, match=r"^traj must be a run with the fields [a-z_0-9, ]+; got traj=.*; \w+ has no "):
        fn(traj)


@pytest.mark.parametrize("rates, msg", [
    ((np.zeros(41),), r"^rates must be None or a pair \(dD/dt, dE~/dt\) of arrays of the run's length; got rates="),
    (np.zeros((2, 41)), r"^rates must be None or a pair"),
    ((np.zeros(40), np.zeros(41)), r"^rates must be a pair of arrays of shape \(41,\); got rates="),
    ((np.zeros(41), np.full(41, np.nan)), r"^rates must be finite real number\(s\) in \[.*\]; got rates="),
    ((np.zeros(41), ["a"] * 41), r"^rates must be"),
], ids=["one-array", "an-array-not-a-pair", "wrong-length", "nan", "strings"])
def test_rate_check_names_bad_rates(rates, msg):
    run, _ = _fake_run(41)
    with pytest.raises(ValueError, match=msg):
        tt.rate_check(run, rates)
