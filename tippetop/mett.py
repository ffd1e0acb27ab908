"""The main equation for the tippe top (METT), numerically: the effective potential V(z, D, lambda) of
(MErTT3) in its algebraic form, the rational form (rational_pot), g(z), f(z) of (defn_of_fz) with a, b,
beta of (a_def), (b_def), (beta_def), the minimiser z_min and the turning points z1 < z2 of V = E~;
the second derivative of V and the cubic q(z) of Proposition 1 (rational_convex), and a numerical
scan of the convexity of the algebraic potential, which the paper leaves open. Its symbolic twin,
the derivation of the METT, is :mod:`tippetop.symbolic.mett`.

Here z = cos(theta) in (-1, 1). Functions are vectorised: z, D, lambda (and E~) broadcast against
each other as NumPy arrays (``z_min`` and ``turning_points`` take one lambda).

The function V is ``tippetop.potential`` (and ``tippetop.mett.potential``):
``tippetop.potential(top, z, D, lam)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .integrals import boundary_values, d_of_z
from .model import TippeTop, check_top
from .validate import MAX_MAGNITUDE, ArgumentError, check_lam, integer, real, reals
from .validate import size as bounded_size

__all__ = [
    "ConvexityScan",
    "a_param",
    "b_param",
    "beta_param",
    "boundary_values",
    "convexity_q",
    "convexity_scan",
    "convexity_sweep",
    "count_minima",
    "d_of_z",
    "f_of_z",
    "g_of_z",
    "potential",
    "potential_d2z",
    "potential_dz",
    "rational_potential",
    "turning_points",
    "u_d2z_scaled",
    "upright_curvature_D0",
    "z_min",
]

FloatArray = NDArray[np.float64]

#: bisection steps: 2**-70 * 2 is far below the float spacing near +-1.
_BISECT_STEPS = 70


def _check_z(z: ArrayLike, name: str = "z") -> FloatArray:
    """z = cos(theta) in the open interval (-1, 1)."""
    return reals(name, z, -1.0, 1.0, lo_open=True, hi_open=True)


def _check_z_closed(z: ArrayLike, name: str = "z") -> FloatArray:
    """z = cos(theta) in the closed interval [-1, 1]."""
    return reals(name, z, -1.0, 1.0)


def _check_D(D: ArrayLike, name: str = "D") -> FloatArray:
    """|D| <= MAX_MAGNITUDE (or another quantity of the same kind, named ``name``)."""
    return reals(name, D, -MAX_MAGNITUDE, MAX_MAGNITUDE)


def g_of_z(top: TippeTop, z: ArrayLike) -> FloatArray:
    """g(z) = 1/2 I3 (sigma ((alpha - z)^2 + 1 - z^2) + gamma), the coefficient of theta_dot^2 in (MErTT3).

    A polynomial, so the poles z = +-1 are allowed: z must lie in [-1, 1].

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in [-1, 1].

    Returns
    -------
    numpy.ndarray
        g(z) (kg m^2), the shape of ``z``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    z = _check_z_closed(z)
    return 0.5 * top.I3 * (top.sigma * ((top.alpha - z) ** 2 + 1.0 - z * z) + top.gamma)


def _pole_D(top: TippeTop, lam: FloatArray) -> tuple[FloatArray, FloatArray]:
    """D0 and D1 of Section 3 (the same formulas as :func:`boundary_values`), vectorised over lam."""
    a, R = top.alpha, top.R
    D0 = lam * np.sqrt(d_of_z(top, 1.0)) / (R * (1.0 - a))
    D1 = -lam * np.sqrt(d_of_z(top, -1.0)) / (R * (1.0 + a))
    return D0, D1


def _N(top: TippeTop, z: FloatArray, D: FloatArray, lam: FloatArray) -> FloatArray:
    """N(z) = lam sqrt(d(z)) + R D (alpha - z), the numerator whose square sits over 1 - z^2 in V.

    Written about the nearer pole so that N(+-1) = R(1 -+ alpha)(+-)(D0 - D) or (D - D1) is exact
    and no cancellation spoils z_min close to the poles."""
    a, R, s, gam = top.alpha, top.R, top.sigma, top.gamma
    D0, D1 = _pole_D(top, lam)
    sd = np.sqrt(d_of_z(top, z))
    right = R * (1 - a) * (D0 - D) + (1 - z) * (
        lam * (s * (2 * a - 1 - z) + s * gam * (1 + z)) / (sd + np.sqrt(d_of_z(top, 1.0))) + R * D
    )
    left = R * (1 + a) * (D - D1) + (1 + z) * (
        lam * (-s * (2 * a + 1 - z) + s * gam * (1 - z)) / (sd + np.sqrt(d_of_z(top, -1.0))) - R * D
    )
    return np.where(z >= 0, right, left)


def _N_dz(top: TippeTop, z: FloatArray, D: FloatArray, lam: FloatArray) -> FloatArray:
    """dN/dz = lam d'(z) / (2 sqrt d(z)) - R D."""
    dprime = -2 * top.sigma * (top.alpha - z) - 2 * top.sigma * top.gamma * z
    return lam * dprime / (2 * np.sqrt(d_of_z(top, z))) - top.R * D


def _const(top: TippeTop, D: FloatArray, lam: FloatArray) -> FloatArray:
    """(R^2 D^2 - sigma lam^2) / (2 R^2 I1), the z-independent term of V."""
    return (top.R**2 * D**2 - top.sigma * lam**2) / (2 * top.R**2 * top.I1)


def potential(top: TippeTop, z: ArrayLike, D: ArrayLike, lam: ArrayLike) -> FloatArray:
    """V(z, D, lambda) of (MErTT3), algebraic in z through sqrt(d(z)):
    m g R (1 - alpha z) + (lam sqrt(d) + R D (alpha - z))^2 / (2 I3 R^2 gamma^2 (1 - z^2))
    + (R^2 D^2 - sigma lam^2) / (2 R^2 I1).

    z in (-1, 1), |D| <= 1e50, 0 < lam <= 1e50; all three broadcast. The numerator is evaluated in a form
    that is exact at the poles (see ``_N``), so V keeps its digits close to z = +-1.

    Mirror symmetry: N = lam sqrt(d) + R D (alpha - z) is linear in (D, lam) jointly and the last
    term has D^2 and lam^2, so V(z, -D, -lam) = V(z, D, lam) (and so are z_min, turning points and
    periods): a top spun the other way (lambda < 0, from omega3(0) < 0) is handled by passing
    (-D, -lam); the test suite checks it symbolically.

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in (-1, 1).
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        V (J), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    z, D, lam = _check_z(z), _check_D(D), check_lam(lam)
    N = _N(top, z, D, lam)
    return (
        top.m * top.g * top.R * (1 - top.alpha * z)
        + N**2 / (2 * top.I3 * top.R**2 * top.gamma**2 * (1 - z) * (1 + z))
        + _const(top, D, lam)
    )


def potential_dz(top: TippeTop, z: ArrayLike, D: ArrayLike, lam: ArrayLike) -> FloatArray:
    """dV/dz of (MErTT3): -m g R alpha + (2 N N' (1 - z^2) + 2 z N^2) / (2 I3 R^2 gamma^2 (1 - z^2)^2).

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in (-1, 1).
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        dV/dz (J), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    z, D, lam = _check_z(z), _check_D(D), check_lam(lam)
    N, Np = _N(top, z, D, lam), _N_dz(top, z, D, lam)
    w = (1 - z) * (1 + z)
    return -top.m * top.g * top.R * top.alpha + (2 * N * Np * w + 2 * z * N**2) / (
        2 * top.I3 * top.R**2 * top.gamma**2 * w**2
    )


def _u_d2z_terms(top: TippeTop, z: FloatArray, t: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Numerator of u_t''(z) (1 - z^2)^3 and the sum of the moduli of its terms (for round-off bounds)."""
    a, s, gam = top.alpha, top.sigma, top.gamma
    d = d_of_z(top, z)
    sd = np.sqrt(d)
    dp = -2 * s * (a - z) - 2 * s * gam * z
    dpp = 2 * s * (1 - gam)
    ones = np.ones_like(t)
    # N / lam, with D / lam = t / R, written about the nearer pole as _N does
    N = _N(top, z, t / top.R, ones)
    Np = dp / (2 * sd) - t
    Npp = dpp / (2 * sd) - dp**2 / (4 * d * sd)
    w = (1 - z) * (1 + z)
    terms = (2 * w * w * Np**2, 2 * w * w * N * Npp, 2 * w * N**2, 8 * z * w * N * Np, 8 * z * z * N**2)
    return sum(terms), sum(np.abs(x) for x in terms)


def u_d2z_scaled(top: TippeTop, z: ArrayLike, t: ArrayLike) -> FloatArray:
    """u_t''(z) for u_t(z) = (sqrt(d(z)) + t (alpha - z))^2 / (1 - z^2), with t = R D / lambda.

    V'' = lambda^2 u_t''(z) / (2 I3 R^2 gamma^2) (the gravity term of V is linear in z), so the
    convexity of V(z, D, lambda) depends on the top only through (alpha, gamma, sigma) and on
    D and lambda only through t = R D / lambda. Vectorised over z in (-1, 1) and finite t.

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in (-1, 1).
    t : array_like
        t = R D / lambda, one value or an array; finite real number(s) in [-1e50, 1e50].

    Returns
    -------
    numpy.ndarray
        u_t''(z), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    z, t = _check_z(z), _check_D(t, "t")
    num, _ = _u_d2z_terms(top, z, t)
    return num / ((1 - z) * (1 + z)) ** 3


def potential_d2z(top: TippeTop, z: ArrayLike, D: ArrayLike, lam: ArrayLike) -> FloatArray:
    """d^2V/dz^2 of (MErTT3) for the algebraic potential (for a rational top it is the second
    derivative of (rational_pot)): lam^2 u_t''(z) / (2 I3 R^2 gamma^2) with t = R D / lam.

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in (-1, 1).
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        d^2V/dz^2 (J), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    z, D, lam = _check_z(z), _check_D(D), check_lam(lam)
    # lam^2 u_t''(z) is a quadratic form in (lam, R D): evaluated so (N, N', N'' times lam), never
    # through t = R D / lam, which overflows for small lam (lam = 1e-300, D = 1e-5: t^2 = 4e590)
    a, s, gam = top.alpha, top.sigma, top.gamma
    d = d_of_z(top, z)
    sd = np.sqrt(d)
    dp = -2 * s * (a - z) - 2 * s * gam * z
    N, Np = _N(top, z, D, lam), _N_dz(top, z, D, lam)
    Npp = lam * (2 * s * (1 - gam) / (2 * sd) - dp**2 / (4 * d * sd))
    w = (1 - z) * (1 + z)
    num = 2 * w * w * Np**2 + 2 * w * w * N * Npp + 2 * w * N**2 + 8 * z * w * N * Np + 8 * z * z * N**2
    return num / w**3 / (2 * top.I3 * top.R**2 * top.gamma**2)


def rational_potential(top: TippeTop, z: ArrayLike, D: ArrayLike, lam: ArrayLike) -> FloatArray:
    """V(z, D, lambda) in the rational form (rational_pot); needs a rational top (Section 3.1).

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in (-1, 1).
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        V (J), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    top.require_rational("rational_potential")
    z, D, lam = _check_z(z), _check_D(D), check_lam(lam)
    k, g_, R = top.kappa, top.gamma, top.R
    num = (lam * (top.alpha - (1 - g_) * z) + R * D * np.sqrt(k) * (top.alpha - z)) ** 2
    return (
        top.m * top.g * R * (1 - top.alpha * z)
        + num / (2 * top.I3 * R**2 * g_**2 * k * (1 - z) * (1 + z))
        + (R**2 * D**2 * k - (1 - g_) * lam**2) / (2 * R**2 * top.I1 * k)
    )


def a_param(top: TippeTop, D: ArrayLike, lam: float) -> FloatArray:
    """a = -(1 - gamma) lam - R D sqrt(gamma + alpha^2 - 1), eq. (a_def); needs a rational top.

    Parameters
    ----------
    top : TippeTop
        The top.
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        a (kg m^3/s), the shape of ``D``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    top.require_rational("a (a_def)")
    D, lam = _check_D(D), check_lam(lam, scalar=True)
    return -(1 - top.gamma) * lam - top.R * D * np.sqrt(top.kappa)


def b_param(top: TippeTop, D: ArrayLike, lam: float) -> FloatArray:
    """b = alpha lam + alpha R D sqrt(gamma + alpha^2 - 1), eq. (b_def); needs a rational top.

    Parameters
    ----------
    top : TippeTop
        The top.
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        b (kg m^3/s), the shape of ``D``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    top.require_rational("b (b_def)")
    D, lam = _check_D(D), check_lam(lam, scalar=True)
    return top.alpha * lam + top.alpha * top.R * D * np.sqrt(top.kappa)


def beta_param(top: TippeTop) -> float:
    """beta = 2 m g R^3 alpha I3 gamma^2 (gamma + alpha^2 - 1), eq. (beta_def); needs a rational top.

    Parameters
    ----------
    top : TippeTop
        The top.

    Returns
    -------
    float
        beta.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    top.require_rational("beta (beta_def)")
    return 2 * top.m * top.g * top.R**3 * top.alpha * top.I3 * top.gamma**2 * top.kappa


def f_of_z(top: TippeTop, z: ArrayLike, D: ArrayLike, lam: float) -> FloatArray:
    """f(z) = -beta z + (a z + b)^2 / (1 - z^2), eq. (defn_of_fz); needs a rational top.

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in (-1, 1).
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        f(z), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    z = _check_z(z)
    a, b = a_param(top, D, lam), b_param(top, D, lam)
    return -beta_param(top) * z + (a * z + b) ** 2 / ((1 - z) * (1 + z))


def _h(top: TippeTop, z: FloatArray, D: FloatArray, lam: ArrayLike) -> FloatArray:
    """2 I3 R^2 gamma^2 (1 - z^2)^2 dV/dz: smooth on [-1, 1], equal to 2 N(+-1)^2 at the poles
    (the analogue of the paper's p(z) for the algebraic potential)."""
    N, Np = _N(top, z, D, lam), _N_dz(top, z, D, lam)
    w = (1 - z) * (1 + z)
    c = 2 * top.I3 * top.R**2 * top.gamma**2 * top.m * top.g * top.R * top.alpha
    return 2 * N * Np * w + 2 * z * N**2 - c * w * w


# --------------------------------------------------------------------------- the compiled bisections
# z_min and turning_points bisect h(z) of ``_h`` and G(z) = 2 I3 R^2 gamma^2 (1 - z^2) (V - E~), both
# with N(z) of ``_N``, in compiled loops over the D values: the NumPy form of the same halvings
# spends most of its time checking the arguments of d(z) at every halving (a run's band: 4 x 70
# calls). Every function below is ``_N``, ``_N_dz``, ``_h`` and ``_const`` operation for operation
# in the same order, so a NumPy bisection of those gives the same bits (the test suite has one).
# Compiled on first call (numba caches the machine code on disk); the callers check every argument.
_KERNEL = {"cache": True, "nogil": True, "error_model": "numpy"}


@numba.njit(**_KERNEL)
def _n_and_sd(c: FloatArray, z: float, D: float) -> tuple[float, float]:
    """(N(z), sqrt d(z)) of ``_N`` for the constants c = (alpha, R, sigma, gamma, lam, D0, D1,
    sqrt d(1), sqrt d(-1), ...) of ``_constants``."""
    a, R, s, gam, lam, D0, D1, sd1, sdm1 = c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]
    sd = math.sqrt(gam + s * ((a - z) * (a - z)) + s * gam * (1.0 - z * z))
    if z >= 0:
        N = R * (1 - a) * (D0 - D) + (1 - z) * (lam * (s * (2 * a - 1 - z) + s * gam * (1 + z)) / (sd + sd1) + R * D)
    else:
        N = R * (1 + a) * (D - D1) + (1 + z) * (lam * (-s * (2 * a + 1 - z) + s * gam * (1 - z)) / (sd + sdm1) - R * D)
    return N, sd


@numba.njit(**_KERNEL)
def _h_nb(c: FloatArray, z: float, D: float) -> float:
    """``_h``: 2 I3 R^2 gamma^2 (1 - z^2)^2 dV/dz; c[9] = 2 I3 R^2 gamma^2 m g R alpha."""
    a, R, s, gam, lam = c[0], c[1], c[2], c[3], c[4]
    N, sd = _n_and_sd(c, z, D)
    dprime = -2 * s * (a - z) - 2 * s * gam * z
    Np = lam * dprime / (2 * sd) - R * D
    w = (1 - z) * (1 + z)
    return 2 * N * Np * w + 2 * z * (N * N) - c[9] * w * w


@numba.njit(**_KERNEL)
def _g_nb(c: FloatArray, z: float, D: float, const: float, E: float) -> float:
    """G(z) = 2 I3 R^2 gamma^2 (1 - z^2) (V - E~), >= 0 at the poles and < 0 at z_min;
    c[10] = 2 I3 R^2 gamma^2, c[11] = m g R, ``const`` the term ``_const`` of V."""
    N, _ = _n_and_sd(c, z, D)
    return c[10] * (1 - z) * (1 + z) * (c[11] * (1 - c[0] * z) + const - E) + N * N


@numba.njit(**_KERNEL)
def _bisect_nb(c: FloatArray, lo: FloatArray, hi: FloatArray, D: FloatArray, const: FloatArray, E: FloatArray,
               which: int, steps: int) -> FloatArray:
    """Bisection of h(z) (``which`` 0), -G(z) (1) or G(z) (2) for f(lo) <= 0 <= f(hi) on the brackets
    [lo, hi] (overwritten), ``steps`` halvings, all brackets halved together (independent lanes,
    which the CPU overlaps); the midpoint of the last brackets. Stops early once no bracket moves:
    a bracket whose midpoint equals one of its ends is a fixed point of the halving, so the result
    is that of all ``steps``."""
    for _ in range(steps):
        moved = False
        for i in range(D.size):
            a, b = lo[i], hi[i]
            mid = 0.5 * (a + b)
            if mid != a and mid != b:
                moved = True
            if which == 0:
                f = _h_nb(c, mid, D[i])
            elif which == 1:
                f = -_g_nb(c, mid, D[i], const[i], E[i])
            else:
                f = _g_nb(c, mid, D[i], const[i], E[i])
            if f < 0:
                lo[i] = mid
            else:
                hi[i] = mid
        if not moved:
            break
    return 0.5 * (lo + hi)


def _constants(top: TippeTop, lam: float) -> FloatArray:
    """The constants of the compiled N(z), h(z), G(z), computed by the expressions of ``_N`` and ``_h``."""
    D0, D1 = _pole_D(top, lam)
    return np.array([top.alpha, top.R, top.sigma, top.gamma, lam, D0, D1, np.sqrt(d_of_z(top, 1.0)),
                     np.sqrt(d_of_z(top, -1.0)),
                     2 * top.I3 * top.R**2 * top.gamma**2 * top.m * top.g * top.R * top.alpha,
                     2 * top.I3 * top.R**2 * top.gamma**2, top.m * top.g * top.R], dtype=float)


def z_min(top: TippeTop, D: ArrayLike, lam: float) -> FloatArray:
    """The minimiser of V(z, D, lambda) over (-1, 1) (Propositions 1 and 2), vectorised over D.

    It is the sign change of (1 - z^2)^2 dV/dz, which is -2 N(-1)^2 < 0 at z = -1 and
    2 N(1)^2 > 0 at z = 1; found by bisection to float resolution, with N written so that it
    loses no digits near the poles. Raises ``ValueError`` at D = D0 or D = D1, where the minimum
    sits on the pole itself. Uniqueness is Proposition 1 for a rational top; for an algebraic
    top, where the paper proves nothing, the sign changes of dV/dz are first counted on a grid
    (:func:`count_minima`) and a ``ValueError`` is raised if V has more than one local minimum.

    Parameters
    ----------
    top : TippeTop
        The top.
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].

    Returns
    -------
    numpy.ndarray
        z_min, the shape of ``D``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    D, lam = _check_D(D), check_lam(lam, scalar=True)
    bv = boundary_values(top, lam)
    at_pole = (D == bv.D0) | (D == bv.D1)
    if np.any(at_pole):
        raise ValueError(
            f"z_min needs D != D0 and D != D1 (D0={bv.D0!r}, D1={bv.D1!r}): there the minimum of V "
            f"is on the pole z = +-1; got D={float(D[at_pole].flat[0])!r}"
        )
    if not top.is_rational:
        n_min = count_minima(top, D, lam)
        if np.any(n_min != 1):
            i = np.flatnonzero(np.ravel(n_min != 1))[0]
            raise ValueError(
                f"z_min needs a potential with a unique minimum; for this algebraic top V(z, D, lam) has "
                f"{int(np.ravel(n_min)[i])} local minima at D={np.ravel(D)[i]!r}, lam={lam!r}"
            )
    flat = np.ascontiguousarray(D, dtype=float).ravel()
    lo, hi = np.full(flat.size, -1.0), np.full(flat.size, 1.0)
    return _bisect_nb(_constants(top, lam), lo, hi, flat, flat, flat, 0, _BISECT_STEPS).reshape(D.shape)


def turning_points(
    top: TippeTop, E_tilde: ArrayLike, D: ArrayLike, lam: float, zm: ArrayLike | None = None
) -> tuple[FloatArray, FloatArray]:
    """The turning points z1 < z2 with V(z_{1,2}, D, lambda) = E~ (Sections 5 and 5.1),
    vectorised over E~ and D. Raises ``ValueError`` when E~ <= V(z_min, D, lambda).

    Each is found by bisection to float resolution of (1 - z^2) (V - E~), which is >= 0 at the
    poles and < 0 at z_min, on [-1, z_min] and on [z_min, 1].

    Parameters
    ----------
    top : TippeTop
        The top.
    E_tilde : array_like
        The modified energy E~ (J), one value or an array; finite real number(s) in [-1e50, 1e50].
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].
    zm : array_like or None, optional
        ``z_min(top, D, lam)`` when the caller has it already (it is then not computed again, and
        the checks of :func:`z_min` on D, the poles and the number of minima, are the caller's);
        finite real number(s) in (-1, 1) that broadcast to the shape of E~ and D broadcast. None
        (the default): computed by :func:`z_min`.

    Returns
    -------
    z1 : numpy.ndarray
        The lower turning point, the arguments broadcast.
    z2 : numpy.ndarray
        The upper turning point.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    D, lam = _check_D(D), check_lam(lam, scalar=True)
    E = _check_D(E_tilde, "E_tilde")
    zm = z_min(top, D, lam) if zm is None else _check_z(zm, "zm")
    E, D = np.broadcast_arrays(E, D)
    try:
        fits = np.broadcast_shapes(zm.shape, D.shape) == D.shape
    except ValueError:
        fits = False
    if not fits:
        raise ArgumentError("zm", f"z_min(top, D, lam) of a shape that broadcasts to {D.shape}, the shape of "
                                  f"E_tilde and D broadcast (its shape is {zm.shape})", zm)
    zm = np.broadcast_to(zm, D.shape)
    vmin = potential(top, zm, D, lam)
    low = ~(E > vmin)
    if np.any(low):
        i = np.flatnonzero(low.ravel())[0]
        raise ValueError(
            f"turning_points needs E_tilde > V(z_min, D, lam) = {vmin.ravel()[i]!r}; got "
            f"E_tilde={E.ravel()[i]!r} (at D={D.ravel()[i]!r})"
        )
    E, D, const, zm = (np.ascontiguousarray(x, dtype=float).ravel() for x in (E, D, _const(top, D, lam), zm))
    c, shape = _constants(top, lam), vmin.shape
    z1 = _bisect_nb(c, np.full(D.size, -1.0), zm.copy(), D, const, E, 1, _BISECT_STEPS)
    z2 = _bisect_nb(c, zm.copy(), np.full(D.size, 1.0), D, const, E, 2, _BISECT_STEPS)
    return z1.reshape(shape), z2.reshape(shape)


# ---------------------------------------------------------------- Proposition 1 and beyond


def convexity_q(a: ArrayLike, b: ArrayLike, z: ArrayLike) -> FloatArray:
    """q(z) = 2ab z^3 + 3(a^2 + b^2) z^2 + 6ab z + a^2 + b^2 of the proof of Proposition 1
    (rational_convex): d^2/dz^2 (az + b)^2/(1 - z^2) = 2 q(z)/(1 - z^2)^3. z in [-1, 1]; a, b finite.

    Parameters
    ----------
    a : array_like
        The coefficient a of az + b; finite real number(s) in [-1e50, 1e50].
    b : array_like
        The coefficient b of az + b; finite real number(s) in [-1e50, 1e50].
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in [-1, 1].

    Returns
    -------
    numpy.ndarray
        q(z), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    z, a, b = _check_z_closed(z), _check_D(a, "a"), _check_D(b, "b")
    return 2 * a * b * z**3 + 3 * (a * a + b * b) * z**2 + 6 * a * b * z + a * a + b * b


def _theta_grid(n: int) -> FloatArray:
    """z = cos(theta) on n interior points of a uniform theta grid: dense near the poles."""
    return np.cos(np.pi * (np.arange(n) + 0.5) / n)[::-1]


def count_minima(top: TippeTop, D: ArrayLike, lam: float, n: int = 1024) -> NDArray[np.int_]:
    """The number of local minima of V(., D, lambda) on (-1, 1): sign changes from - to + of
    (1 - z^2)^2 dV/dz on ``n`` points z = cos(theta), theta uniform in (0, pi), with the pole
    values -2 N(-1)^2 and 2 N(1)^2 added at the ends. Vectorised over D (one lambda), in blocks of
    D of at most 2**20 grid values each, so memory stays bounded (about 50 MB) for any number of D
    values (at most MAX_SAMPLES = 10**7); n in [8, 10**6].

    Parameters
    ----------
    top : TippeTop
        The top.
    D : array_like
        Routh's integral D (kg m^2/s), one value or an array; finite real number(s) in [-1e50, 1e50].
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].
    n : int, optional
        Number of grid points z; an integer in [8, 1000000].

    Returns
    -------
    numpy.ndarray
        The number of local minima at each D, the shape of ``D``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    D, lam = _check_D(D), check_lam(lam, scalar=True)
    n = integer("n", n, 8, 10**6)
    z = np.concatenate([[-1.0], _theta_grid(n), [1.0]])
    flat = D.reshape(-1)
    out = np.empty(flat.shape, dtype=np.int_)
    block = max(1, 2**20 // (n + 2))
    for i in range(0, flat.size, block):
        h = _h(top, z, flat[i:i + block, None], lam)
        out[i:i + block] = np.sum((h[:, :-1] < 0) & (h[:, 1:] >= 0), axis=-1)
    return out.reshape(D.shape)


@dataclass(frozen=True)
class ConvexityScan:
    """Result of :func:`convexity_scan` for one top.

    ``min_curvature`` is min over the grid of u_t''(z) (V'' up to the positive factor
    lambda^2 / (2 I3 R^2 gamma^2)); ``roundoff`` bounds its rounding error there; ``convex`` is
    True when u_t'' > roundoff at every grid point, ``nonconvex`` when u_t'' < -roundoff at some
    point (both False: undecided at this resolution). ``worst_t``, ``worst_z`` locate the minimum
    (t = R D / lambda), ``worst_D_fraction`` is (D0 - D)/(D0 - D1) there. ``max_minima`` is the
    largest number of local minima of V over the D grid for lambda = ``lam``; ``unique_min`` is
    True when it is 1.

    Parameters
    ----------
    alpha : float
        alpha of the top.
    gamma : float
        gamma = I1/I3 of the top.
    sigma : float
        sigma = m R^2/I3 of the top.
    lam : float
        Jellett's integral lambda of the scan (kg m^3/s).
    min_curvature : float
        min over the grid of u_t''(z).
    roundoff : float
        Bound of the rounding error of u_t'' on the grid.
    worst_t : float
        t = R D/lambda where the minimum is.
    worst_z : float
        z where the minimum is.
    worst_D_fraction : float
        (D - D1)/(D0 - D1) where the minimum is, in [0, 1].
    convex : bool
        u_t'' > roundoff at every grid point.
    nonconvex : bool
        u_t'' < -roundoff at some grid point.
    max_minima : int
        The most local minima of V at one D of the grid.
    unique_min : bool
        V has one local minimum at every D of the grid.
    """

    alpha: float
    gamma: float
    sigma: float
    lam: float
    min_curvature: float
    roundoff: float
    worst_t: float
    worst_z: float
    worst_D_fraction: float
    convex: bool
    nonconvex: bool
    max_minima: int
    unique_min: bool


def convexity_scan(top: TippeTop, lam: float, n_D: int = 81, n_z: int = 1024) -> ConvexityScan:
    """Numerical scan of the convexity of the algebraic V(z, D, lambda) of (MErTT3) (the paper proves
    it only for the rational form, Proposition 1): u_t''(z) on ``n_D`` values of D from D1 to D0
    (the inversion range) times ``n_z`` values z = cos(theta), and the number of local minima of V.

    A grid scan, not a proof: it can miss a non-convex spot between grid points.
    n_D in [2, 10**5], n_z in [8, 10**6], n_D n_z <= MAX_SAMPLES = 10**7.

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].
    n_D : int, optional
        Number of values of D from D1 to D0; an integer in [2, 100000].
    n_z : int, optional
        Number of values of z = cos(theta); an integer in [8, 1000000].

    Returns
    -------
    ConvexityScan
        The scan's minimum curvature, its place and the counts of minima.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    lam = check_lam(lam, scalar=True)
    n_D, n_z = integer("n_D", n_D, 2, 10**5), integer("n_z", n_z, 8, 10**6)
    bounded_size("n_D", n_D * n_z, hint="n_D * n_z is the grid size: lower n_D or n_z")
    bv = boundary_values(top, lam)
    frac = np.linspace(0.0, 1.0, n_D)
    D = bv.D0 - frac * (bv.D0 - bv.D1)
    t = top.R * D / lam
    z = _theta_grid(n_z)
    num, size = _u_d2z_terms(top, z[None, :], t[:, None])
    w3 = ((1 - z) * (1 + z)) ** 3
    u2 = num / w3
    err = 64 * np.finfo(float).eps * size / w3
    i, j = np.unravel_index(np.argmin(u2), u2.shape)
    inner = frac[1:-1]  # z_min sits on a pole at D0 and D1 themselves
    n_min = count_minima(top, bv.D0 - inner * (bv.D0 - bv.D1), lam, n_z) if inner.size else np.array([1])
    return ConvexityScan(
        alpha=top.alpha, gamma=top.gamma, sigma=top.sigma, lam=lam,
        min_curvature=float(u2[i, j]), roundoff=float(err[i, j]), worst_t=float(t[i]), worst_z=float(z[j]),
        worst_D_fraction=float(frac[i]),
        convex=bool(np.all(u2 > err)), nonconvex=bool(np.any(u2 < -err)),
        max_minima=int(n_min.max()), unique_min=bool(np.all(n_min == 1)),
    )


def convexity_sweep(
    alphas: ArrayLike, gamma_fractions: ArrayLike, sigma: float, lam_over_thres: float = 2.0,
    n_D: int = 41, n_z: int = 512,
) -> list[ConvexityScan]:
    """:func:`convexity_scan` for a family of tops: each alpha in ``alphas`` (in (0, 1)), each
    gamma = 1 - alpha + 2 alpha s for s in ``gamma_fractions`` (in (0, 1), so 1 - alpha < gamma <
    1 + alpha), the given sigma = m R^2 / I3, and lambda = ``lam_over_thres`` * lambda_thres.
    The tops have Example 1's m and R (convexity depends only on alpha, gamma, sigma, R D/lambda).

    Parameters
    ----------
    alphas : array_like
        The values of alpha; finite real number(s) in (0, 1).
    gamma_fractions : array_like
        The values of s, gamma = 1 - alpha + 2 alpha s; finite real number(s) in (0, 1).
    sigma : float
        sigma = m R^2/I3 of every top; a finite real number in [1e-6, 1e6].
    lam_over_thres : float, optional
        lambda / lambda_thres of every top; a finite real number in (0, 1e6].
    n_D : int, optional
        Number of values of D per top; an integer in [2, 100000].
    n_z : int, optional
        Number of values of z per top; an integer in [8, 1000000].

    Returns
    -------
    list
        One scan per (alpha, s), alpha varying slowest.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    n_D, n_z = integer("n_D", n_D, 2, 10**5), integer("n_z", n_z, 8, 10**6)
    sigma = real("sigma", sigma, 1e-6, 1e6)
    c = real("lam_over_thres", lam_over_thres, 0.0, 1e6, lo_open=True)
    fr = reals("gamma_fractions", gamma_fractions, 0.0, 1.0, lo_open=True, hi_open=True, max_size=10_000)
    al = reals("alphas", alphas, 0.0, 1.0, lo_open=True, hi_open=True, max_size=10_000)
    bounded_size("alphas", al.size * fr.size * n_D * n_z, hint="the sweep scans len(alphas) * len(gamma_fractions) "
         "grids of n_D * n_z points: pass fewer values or smaller grids")
    m, R = 0.02, 0.02
    I3 = m * R * R / sigma
    out = []
    for alpha in al.ravel():
        for s in fr.ravel():
            gamma = 1 - alpha + 2 * alpha * s
            top = TippeTop(m=m, R=R, alpha=float(alpha), I1=gamma * I3, I3=I3)
            out.append(convexity_scan(top, c * top.lambda_thres, n_D=n_D, n_z=n_z))
    return out


def upright_curvature_D0(top: TippeTop) -> float:
    """lim_{z -> 1} u_t''(z) at D = D0 (t = R D0/lambda): N'(1)(N'(1)/2 - N''(1)) with lambda = 1, the
    curvature of the algebraic V at the upright pole up to the factor lambda^2/(2 I3 R^2 gamma^2).
    Zero N'' for a rational top makes it N'(1)^2/2 > 0; where it is negative, V is not convex
    near z = 1 for D close to D0 (Proposition 1 chapter, beyond the paper).

    Parameters
    ----------
    top : TippeTop
        The top.

    Returns
    -------
    float
        The limit (dimensionless).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    a, s, gam = top.alpha, top.sigma, top.gamma
    d1 = float(d_of_z(top, 1.0))
    dp = -2 * s * (a - 1) - 2 * s * gam
    dpp = 2 * s * (1 - gam)
    t0 = np.sqrt(d1) / (1 - a)
    N1 = dp / (2 * np.sqrt(d1)) - t0
    N2 = dpp / (2 * np.sqrt(d1)) - dp**2 / (4 * d1**1.5)
    return float(N1 * (N1 / 2 - N2))
