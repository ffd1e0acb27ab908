"""Independent reference computations for the tests: code that shares nothing with the library."""

from __future__ import annotations

from collections.abc import Callable

import mpmath as mp


def bisect(f: Callable[[float], float], lo: float, hi: float, n: int = 200) -> float:
    """Plain bisection of a sign change of f on [lo, hi] (independent of the library's root finding)."""
    flo = f(lo)
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        if (f(mid) < 0) == (flo < 0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def V_formula(m, R, a, I1, I3, g, z, D, lam, sqrt=mp.sqrt):
    """V(z, D, lambda) of the Main Equation (MErTT3) as printed, in the arithmetic of its arguments
    (mpmath numbers, or SymPy symbols with ``sqrt=sympy.sqrt``):
    m g R (1 - alpha z) + (lambda sqrt(d(z)) + R D (alpha - z))^2 / (2 I3 R^2 gamma^2 (1 - z^2))
    + (R^2 D^2 - sigma lambda^2) / (2 R^2 I1), with d(z) = gamma + sigma (alpha - z)^2 + sigma gamma (1 - z^2),
    gamma = I1/I3, sigma = m R^2/I3, built from the raw parameters (m, R, alpha = ``a``, I1, I3, g)."""
    gam, sig = I1 / I3, m * R**2 / I3
    d = gam + sig * (a - z) ** 2 + sig * gam * (1 - z * z)
    N = lam * sqrt(d) + R * D * (a - z)
    return m * g * R * (1 - a * z) + N**2 / (2 * I3 * R**2 * gam**2 * (1 - z * z)) + (R**2 * D**2 - sig * lam**2) / (
        2 * R**2 * I1)


def V_printed(top, z, D, lam):
    """:func:`V_formula` (the printed V of (MErTT3)) for the top's raw parameters, in mpmath at the
    caller's precision."""
    m, R, a, I1, I3, g = (mp.mpf(x) for x in (top.m, top.R, top.alpha, top.I1, top.I3, top.g))
    return V_formula(m, R, a, I1, I3, g, mp.mpf(z), mp.mpf(D), mp.mpf(lam))


def dV_printed(top, z, D, lam):
    """dV/dz of :func:`V_printed`, differentiated by hand (exact, no numerical derivative), in mpmath:
    -m g R alpha + (2 N N' (1 - z^2) + 2 z N^2) / (2 I3 R^2 gamma^2 (1 - z^2)^2) with
    N = lambda sqrt(d) + R D (alpha - z), N' = lambda d'/(2 sqrt(d)) - R D, d' = -2 sigma (alpha - z) - 2 sigma gamma z."""
    m, R, a, I1, I3, g = (mp.mpf(x) for x in (top.m, top.R, top.alpha, top.I1, top.I3, top.g))
    z, D, lam = mp.mpf(z), mp.mpf(D), mp.mpf(lam)
    gam, sig = I1 / I3, m * R**2 / I3
    d = gam + sig * (a - z) ** 2 + sig * gam * (1 - z * z)
    dp = -2 * sig * (a - z) - 2 * sig * gam * z
    N = lam * mp.sqrt(d) + R * D * (a - z)
    Np = lam * dp / (2 * mp.sqrt(d)) - R * D
    w = 1 - z * z
    return -m * g * R * a + (2 * N * Np * w + 2 * z * N**2) / (2 * I3 * R**2 * gam**2 * w * w)
