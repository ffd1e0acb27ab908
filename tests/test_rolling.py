"""The purely rolling top (tippetop.rolling): its integrals are constant, its energy is the modified
energy, the METT holds along it, its nutation period is the frozen-potential period T(E~, D) of
(Integral_for_period), and the gliding top tends to it as the friction coefficient grows."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import tippetop as tt
from tippetop.rolling import rolling_rhs, simulate_rolling

TOP = tt.TippeTop.example1()


@pytest.fixture(scope="module")
def run():
    return simulate_rolling(TOP, 0.1, 155.0, 0.3, dt_out=1e-5)


def test_run_ends_at_t_end(run):
    assert run.t.size == 30001 and run.t[-1] == 0.3


def test_integrals_are_constant(run):
    for name in ("jellett", "routh", "energy", "modified_energy"):
        x = getattr(run, name)
        assert np.ptp(x) / abs(x[0]) < 1e-12, name
    # v_A = 0: the energy is the modified energy (modified_energy3)
    assert np.max(np.abs(run.energy - run.modified_energy)) < 1e-13 * run.energy[0]
    assert np.all(run.normal_force > 0)


def test_mett_holds(run):
    lam = float(np.mean(run.jellett))
    z = np.cos(run.theta)
    lhs = tt.g_of_z(TOP, z) * run.theta_dot**2 + tt.potential(TOP, z, run.routh, lam)
    assert np.max(np.abs(lhs - run.modified_energy)) < 1e-13 * run.modified_energy[0]


def test_period_is_the_frozen_period(run):
    p = tt.run_periods(run)
    assert p.measured.size >= 8
    # the maxima are located by linear interpolation of theta_dot between samples 10 us apart, which
    # limits the measured periods to about 1e-10 relative (at 0.1 ms sampling it is 4e-8)
    np.testing.assert_allclose(p.measured, p.frozen, rtol=1e-9)


def test_gliding_tends_to_rolling_as_mu_grows():
    ratios = []
    for mu in (3.0, 30.0, 100.0):
        p = tt.run_periods(tt.simulate(TOP, mu, 0.1, 155.0, 0.2, dt_out=1e-4))
        ratios.append(float(np.median(p.ratio)))
    assert ratios[0] > ratios[1] > ratios[2] > 1.0
    assert ratios[2] - 1.0 < 2e-3


def test_rhs_shapes_and_batch():
    y0 = tt.vector_state_from_euler(TOP, [0.1, 0.5], 0.0, 0.0, [0.0, 1.0], [155.0, 100.0], 0.0, 0.0)[:6]
    dy, gn = rolling_rhs(TOP, y0)
    assert dy.shape == (6, 2) and gn.shape == (2,)
    for i in range(2):
        dyi, gni = rolling_rhs(TOP, y0[:, i])
        np.testing.assert_allclose(dyi, dy[:, i], rtol=1e-14, atol=1e-14)
        assert gni == pytest.approx(gn[i], rel=1e-14)


def test_bad_input():
    with pytest.raises(ValueError, match=r"theta0 must be a finite real number in \(0, 3\.14159\); got theta0=0\.0"):
        simulate_rolling(TOP, 0.0, 155.0, 1.0)
    with pytest.raises(ValueError, match=r"omega3_0 must be a finite real number in \[-1e\+06, 1e\+06\]; got omega3_0=nan"):
        simulate_rolling(TOP, 0.1, float("nan"), 1.0)
    with pytest.raises(ValueError, match=r"t_end must be"):
        simulate_rolling(TOP, 0.1, 155.0, -1.0)
    with pytest.raises(ValueError, match=r"y must have shape \(6,\) or \(6, n\)"):
        rolling_rhs(TOP, np.zeros(7))


@settings(derandomize=True, deadline=None, max_examples=25)
@given(top=st.sampled_from([TOP, tt.TippeTop.cohen()]), theta0=st.floats(0.1, 3.0), theta_dot0=st.floats(-5.0, 5.0),
       phi_dot0=st.floats(-50.0, 50.0), omega3_0=st.floats(-200.0, 200.0))
def test_integrals_of_rolling_hold_for_any_state(top, theta0, theta_dot0, phi_dot0, omega3_0):
    """Jellett's lambda, Routh's D and the energy are integrals of the rolling top for any start (a
    check of the derivation: the code imposes none of them), also for Cohen's algebraic top."""
    try:
        r = simulate_rolling(top, theta0, omega3_0, 0.05, theta_dot0, phi_dot0, dt_out=1e-3)
    except tt.SimulationError:
        assume(False)  # the top would jump at once (g_n <= 0): not a rolling motion
    # |lambda| <= R (1 + alpha) |L| <= R (1 + alpha) max(I1, I3) |omega| and |D| <= I3 |omega| sqrt(max d):
    # compare their drift with these sizes. The integration (rtol 1e-11) keeps them to about 1e-9 of
    # them in the most violent starts (a top falling over from theta 2 with little spin); an error in
    # the equations would show as a drift of order 1.
    w_max = float(np.max(np.linalg.norm(r.y[3:6], axis=0)))
    scale_lam = top.R * (1 + top.alpha) * max(top.I1, top.I3) * w_max
    scale_D = top.I3 * w_max * float(np.sqrt(np.max(tt.d_of_z(top, np.linspace(-1.0, 1.0, 201)))))
    assert np.ptp(r.jellett) < 1e-8 * scale_lam
    assert np.ptp(r.routh) < 1e-8 * scale_D
    assert np.ptp(r.energy) < 1e-9 * r.energy[0]
    np.testing.assert_allclose(r.energy, r.modified_energy, rtol=1e-12)
