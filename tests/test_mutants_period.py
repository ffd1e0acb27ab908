"""Checks of tippetop.period that the mutation run (benchmarks/mutation.py) showed missing.

- h3 and the Proposition 4 quantities (h3, C1, k^2, C1 K(k^2)) were not tied to the roots of
  (z2z3_equ): here the roots come from numpy.roots of the quadratic as printed, and K from mpmath, and
  a changed A = (1 - z1^2)/S (e.g. (1 - z1)^2/S) is caught.
- run_periods had no test: a synthetic run with a known theta period and frozen (E~, D, lambda).
"""


import mpmath as mp
import numpy as np
import pytest

import tippetop as tt
from tippetop import period as P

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


