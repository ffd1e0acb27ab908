"""Checks of tippetop.integrals that the mutation run (benchmarks/mutation.py) showed missing.

The existing energy checks used theta_dot = 2, where theta_dot**2 and 2*theta_dot coincide, so a
squared rate turned into a doubled one went unnoticed. Here E~ and E are compared, over drawn states,
with their vector definitions evaluated by NumPy cross and dot products (not the library's expanded
scalar formula).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tippetop as tt

TOPS = [tt.TippeTop.example1(), tt.TippeTop.cohen()]


def _vectors(top, theta, thd, phd, w3):
    """omega, L = I omega and a = R (sin th, 0, alpha - cos th) in the (1, 2, 3) frame (Section 2)."""
    s, c = math.sin(theta), math.cos(theta)
    w = np.array([-phd * s, thd, w3])
    L = np.array([top.I1, top.I1, top.I3]) * w
    a = top.R * np.array([s, 0.0, top.alpha - c])
    return w, L, a


rates = st.floats(-30.0, 30.0)


@settings(derandomize=True, deadline=None, max_examples=80)
@given(top=st.sampled_from(TOPS), theta=st.floats(0.01, 3.13), thd=rates, phd=rates, w3=st.floats(-300.0, 300.0))
def test_modified_energy_is_its_vector_definition(top, theta, thd, phd, w3):
    """E~ = 1/2 m (omega x a)^2 + 1/2 omega.L + m g R (1 - alpha cos theta) (modified_energy3)."""
    w, L, a = _vectors(top, theta, thd, phd, w3)
    wxa = np.cross(w, a)
    E = 0.5 * top.m * wxa @ wxa + 0.5 * w @ L + top.m * top.g * top.R * (1 - top.alpha * math.cos(theta))
    assert float(tt.modified_energy(top, theta, thd, phd, w3)) == pytest.approx(E, rel=1e-12)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(top=st.sampled_from(TOPS), theta=st.floats(0.01, 3.13), thd=rates, phd=rates, w3=st.floats(-300.0, 300.0),
       nx=st.floats(-0.5, 0.5), ny=st.floats(-0.5, 0.5))
def test_energy_with_gliding_is_its_vector_definition(top, theta, thd, phd, w3, nx, ny):
    """E = 1/2 m (v_A - omega x a)^2 + 1/2 omega.L + m g s.z with v_A = (nu_x cos th, nu_y, nu_x sin th)."""
    w, L, a = _vectors(top, theta, thd, phd, w3)
    s, c = math.sin(theta), math.cos(theta)
    sdot = np.array([nx * c, ny, nx * s]) - np.cross(w, a)
    E = 0.5 * top.m * sdot @ sdot + 0.5 * w @ L + top.m * top.g * top.R * (1 - top.alpha * c)
    assert float(tt.energy(top, theta, thd, phd, w3, nx, ny)) == pytest.approx(E, rel=1e-12, abs=1e-15)


def test_kinetic_energy_scales_with_the_square_of_each_rate():
    """With gravity removed (E~ minus its value at rest), doubling every rate quadruples E~: the kinetic
    terms are quadratic forms of the rates, not linear in any of them."""
    top = TOPS[0]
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
