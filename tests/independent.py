"""Independent reference computations for the tests: code that shares nothing with the library."""

from __future__ import annotations

from collections.abc import Callable

import mpmath as mp
import numpy as np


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


# ------------------------------------------------------------------ z_min and turning points in NumPy
#: the halvings of every bracket, as many as the library's bisections make
BISECT_STEPS = 70


def bisect_vectorised(fun, lo, hi, steps: int = BISECT_STEPS):
    """Bisection of fun(lo) <= 0 <= fun(hi) for NumPy arrays of brackets [lo, hi], all halved together
    ``steps`` times (a bracket that no longer moves stays put); the midpoint of the last brackets."""
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        neg = fun(mid) < 0
        lo = np.where(neg, mid, lo)
        hi = np.where(neg, hi, mid)
    return 0.5 * (lo + hi)


def _N_pole_exact(top, z, D, lam):
    """(N(z), sqrt d(z)) for N = lam sqrt(d(z)) + R D (alpha - z), written about the nearer pole,
    N = R (1 - alpha) (D0 - D) + (1 - z)(...) for z >= 0 and R (1 + alpha)(D - D1) + (1 + z)(...)
    below, so that no digits cancel close to z = +-1; from the top's parameters alone, in NumPy."""
    a, R, s, gam = top.alpha, top.R, top.sigma, top.gamma

    def sqrt_d(x):
        return np.sqrt(gam + s * (a - x) ** 2 + s * gam * (1.0 - x * x))

    sd, sd1, sdm1 = sqrt_d(z), sqrt_d(np.float64(1.0)), sqrt_d(np.float64(-1.0))
    D0, D1 = lam * sd1 / (R * (1.0 - a)), -lam * sdm1 / (R * (1.0 + a))
    right = R * (1 - a) * (D0 - D) + (1 - z) * (lam * (s * (2 * a - 1 - z) + s * gam * (1 + z)) / (sd + sd1) + R * D)
    left = R * (1 + a) * (D - D1) + (1 + z) * (lam * (-s * (2 * a + 1 - z) + s * gam * (1 - z)) / (sd + sdm1) - R * D)
    return np.where(z >= 0, right, left), sd


def z_min_numpy(top, D, lam):
    """z_min(D, lambda): the sign change from - to + on [-1, 1] of
    h(z) = 2 I3 R^2 gamma^2 (1 - z^2)^2 dV/dz = 2 N N' (1 - z^2) + 2 z N^2 - 2 I3 R^2 gamma^2 m g R alpha (1 - z^2)^2,
    N' = lam d'(z) / (2 sqrt d) - R D, by :func:`bisect_vectorised`; D an array inside (D1, D0)."""
    D = np.asarray(D, dtype=float)
    a, R, s, gam = top.alpha, top.R, top.sigma, top.gamma
    c = 2 * top.I3 * R**2 * gam**2 * top.m * top.g * R * a

    def h(z):
        N, sd = _N_pole_exact(top, z, D, lam)
        Np = lam * (-2 * s * (a - z) - 2 * s * gam * z) / (2 * sd) - R * D
        w = (1 - z) * (1 + z)
        return 2 * N * Np * w + 2 * z * N**2 - c * w * w

    return bisect_vectorised(h, np.full(D.shape, -1.0), np.full(D.shape, 1.0))


def turning_points_numpy(top, E, D, lam):
    """z1 < z2 with V = E~: the zeros of G(z) = 2 I3 R^2 gamma^2 (1 - z^2)(V - E~) on [-1, z_min] and
    [z_min, 1] (G >= 0 at the poles, < 0 at z_min) by :func:`bisect_vectorised`; E~ and D arrays
    with E~ > V(z_min)."""
    E, D = np.broadcast_arrays(np.asarray(E, dtype=float), np.asarray(D, dtype=float))
    zm = z_min_numpy(top, D, lam)
    R = top.R
    k = 2 * top.I3 * R**2 * top.gamma**2
    mgR = top.m * top.g * R
    const = (R**2 * D**2 - top.sigma * lam**2) / (2 * R**2 * top.I1)

    def G(z):
        return k * (1 - z) * (1 + z) * (mgR * (1 - top.alpha * z) + const - E) + _N_pole_exact(top, z, D, lam)[0] ** 2

    z1 = bisect_vectorised(lambda z: -G(z), np.full(D.shape, -1.0), zm)
    z2 = bisect_vectorised(G, zm, np.full(D.shape, 1.0))
    return z1, z2
