"""Checks of tippetop.oscillation that the mutation run (benchmarks/mutation.py) showed missing.

On synthetic runs (duck-typed: the arrays a Trajectory carries) with a lambda that drifts from
sample to sample, so that the homogeneity shortcut of _potential_per_sample is actually exercised,
compared with tippetop.potential called sample by sample with each sample's own lambda; and the
symbolic g(z) of Section 5 against (MErTT3) with the rational sigma.
"""

from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp

import tippetop as tt
from tippetop import TippeTop
from tippetop import oscillation as O

TOP = TippeTop.example1()


def _run(n=9, drift=1e-3):
    lam0 = 2.0 * TOP.lambda_thres
    bv = tt.boundary_values(TOP, lam0)
    theta = np.linspace(0.3, 2.8, n)
    lam = lam0 * (1 + drift * np.linspace(-1, 1, n) ** 2)  # lam[0] = lam0 (1 + drift)
    D = bv.D1 + np.linspace(0.2, 0.8, n) * (bv.D0 - bv.D1)
    theta_dot = np.linspace(-3.0, 4.0, n)
    z = np.cos(theta)
    E = np.array([float(tt.g_of_z(TOP, zi) * td**2 + tt.potential(TOP, zi, Di, li))
                  for zi, td, Di, li in zip(z, theta_dot, D, lam)])
    return SimpleNamespace(top=TOP, t=np.linspace(0, 1, n), theta=theta, theta_dot=theta_dot, routh=D,
                           jellett=lam, modified_energy=E)


def test_potential_per_sample_is_V_with_each_samples_lambda():
    run = _run()
    z = np.cos(run.theta)
    ref = [float(tt.potential(TOP, zi, Di, li)) for zi, Di, li in zip(z, run.routh, run.jellett)]
    assert np.allclose(O._potential_per_sample(TOP, z, run), ref, rtol=1e-13, atol=0)


def test_relative_mett_residual_with_and_without_the_samples_lambda():
    """E~ built from each sample's lambda: the default residual is round-off; with lambda frozen at
    its t = 0 value it is the drift's effect, V(lam0) - V(lam_i), computed here sample by sample."""
    run = _run()
    assert np.max(np.abs(tt.relative_mett_residual(run))) < 1e-13
    z = np.cos(run.theta)
    lam0 = run.jellett[0]
    expected = [(float(tt.potential(TOP, zi, Di, lam0)) - float(tt.potential(TOP, zi, Di, li))) / Ei
                for zi, Di, li, Ei in zip(z, run.routh, run.jellett, run.modified_energy)]
    got = tt.relative_mett_residual(run, lam_per_sample=False)
    assert np.allclose(got, expected, rtol=1e-6, atol=1e-15)
    assert np.max(np.abs(got)) > 1e-6  # the drift is visible, so the two modes differ


def test_run_lambda_is_lambda_over_the_threshold():
    run = SimpleNamespace(top=TOP, jellett=np.array([3.0, 3.1]) * TOP.lambda_thres)
    assert tt.run_lambda(run) == pytest.approx(3.0, rel=1e-15)


def test_g_rational_symbolic_agrees_with_the_general_g():
    """Section 5's g(z) is (MErTT3)'s g(z) with sigma = (1 - gamma)/(gamma + alpha^2 - 1), and g' = -I3 sigma alpha."""
    g_general, g_paper, dg_gap = O.g_rational_symbolic()
    assert sp.simplify(g_general - g_paper) == 0
    assert sp.simplify(dg_gap) == 0
    # and the general g is the library's numerical g_of_z (another code path) at a rational top
    (z,) = [s for s in g_general.free_symbols if s.name == "z"]
    syms = {s.name: s for s in g_general.free_symbols}
    val = g_general.subs({syms["I_3"]: TOP.I3, syms["alpha"]: TOP.alpha, syms["gamma"]: TOP.gamma, z: 0.37})
    assert float(val) == pytest.approx(float(tt.g_of_z(TOP, 0.37)), rel=1e-12)


def test_g_dz_is_the_slope_of_g():
    z = np.array([-0.5, 0.5])
    g = tt.g_of_z(TOP, z)
    assert tt.g_dz(TOP) == pytest.approx(float(g[1] - g[0]), rel=1e-12)
