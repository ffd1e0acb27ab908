"""Section 5.1: the period of nutation and its bounds (Propositions 3 and 4).

* :func:`eps_param` (epsilon = 2 beta / b^2) and :func:`w_param` (w = a / b), the variables of the
  expansions (k2_est3), (sqrtz2z3);
* :func:`h1`, :func:`h2`, :func:`h3`, :func:`k_squared`, :func:`z2z3_roots`: the functions of
  (z1, w, epsilon) of (k2_3)-(sqrtz2z3) and Proposition 4, top-independent;
* :func:`nutation_period`: the period T of (Integral_for_period), by quadrature or in closed form
  through the roots z1, z2, z3 of (z2z3_equ) (period_integral);
* :func:`T_max` and :func:`T_upp`: the bounds of Propositions 3 (T_epsilon) and 4 (T_upp);
* :func:`run_periods` and :func:`smooth_plane_offset`: the nutation periods along a simulated run
  against the rolling (frozen) and the smooth-plane top, and what sets the gap to the latter;

z = cos(theta). Everything broadcasts over NumPy arrays (D, E~, z1, w, epsilon).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .dynamics import check_mu, simulate
from .integrals import boundary_values, modified_energy, routh
from .mett import (
    a_param,
    b_param,
    beta_param,
    g_of_z,
    potential,
    potential_dz,
    rational_potential,
    turning_points,
    z_min,
)
from .model import TippeTop, check_top
from .runs import DenseRun, SampledRun, check_run
from .validate import MAX_MAGNITUDE, ArgumentError, check_lam, choice, integer, real, reals
from .validate import size as bounded_size

__all__ = [
    "DELTA_PROP4",
    "EPS_MAX_PROP4",
    "T_UPP_CONSTANT",
    "Extremum",
    "RunPeriods",
    "SmoothPlaneOffset",
    "T_max",
    "T_max_factor",
    "T_upp",
    "eps_param",
    "gliding_relaxation_rates",
    "h1",
    "h2",
    "h3",
    "k_squared",
    "mean_value_point",
    "nutation_period",
    "period_roots",
    "prop4_extrema",
    "run_periods",
    "smooth_plane_integrals",
    "smooth_plane_offset",
    "smooth_plane_period",
    "smooth_plane_roots",
    "theta_maxima",
    "w_param",
    "z2z3_roots",
    "z_min_normalised",
]

FloatArray = NDArray[np.float64]

#: delta of Proposition 4: w = a/b ranges over [-1 + delta, 1 - delta].
DELTA_PROP4 = 1e-4
#: Proposition 4 assumes epsilon = 2 beta / b^2 < 0.9.
EPS_MAX_PROP4 = 0.9
#: the constant of T_upp = 21.95 R I3 gamma (alpha + 1 - gamma) / b as printed (Proposition 4).
T_UPP_CONSTANT = 21.95


# --------------------------------------------------------------------------- validation helpers
def _first(x: FloatArray, mask: FloatArray) -> float:
    return float(np.asarray(x)[mask].flat[0])


def _check_D_window(top: TippeTop, D: ArrayLike, lam: float, what: str) -> FloatArray:
    """D as an array, or ValueError unless D1 < D < D0 everywhere (the hypothesis of Prop. 3)."""
    bv = boundary_values(top, lam)
    return reals("D", D, bv.D1, bv.D0, lo_open=True, hi_open=True,
                 hint=f"{what} needs D in the open interval (D1, D0) = ({bv.D1!r}, {bv.D0!r}) for lam={lam!r} "
                      "(Proposition 3)")


def _check_b_positive(top: TippeTop, D: ArrayLike, lam: float, what: str) -> FloatArray:
    b = b_param(top, D, lam)
    bad = ~(b > 0)
    if np.any(bad):
        Dmin = -lam / (top.R * math.sqrt(top.kappa))
        raise ValueError(
            f"{what} needs b = alpha lam + alpha R D sqrt(gamma+alpha^2-1) > 0, i.e. D > {Dmin!r}; "
            f"got D={_first(np.broadcast_to(np.asarray(D, float), b.shape), bad)!r} (b={_first(b, bad)!r})"
        )
    return b


def _check_w(w: ArrayLike) -> FloatArray:
    return reals("w", w, -1.0, 1.0, lo_open=True, hi_open=True, hint="w = a/b lies in (-1, 1) exactly when D1 < D < D0")


def _check_z1_closed(z1: ArrayLike) -> FloatArray:
    return reals("z1", z1, -1.0, 1.0)


def _check_z1_open(z1: ArrayLike) -> FloatArray:
    return reals("z1", z1, -1.0, 1.0, lo_open=True, hi_open=True)


#: the range accepted for eps = 2 beta / b^2 in the functions of (z1, w, eps): 1/eps and eps^2 enter them
EPS_RANGE = (1e-100, 1e100)


def _check_eps(eps: ArrayLike) -> FloatArray:
    return reals("eps", eps, *EPS_RANGE, hint="eps = 2 beta / b^2 > 0")




# --------------------------------------------------------------------------- epsilon and w
def eps_param(top: TippeTop, D: ArrayLike, lam: float) -> FloatArray:
    """epsilon = 2 beta / b^2, the small parameter of Section 5.1 (epsilon_estimate); needs b > 0.

    Parameters
    ----------
    top : TippeTop
        A rational top.
    D : array_like
        Routh's integral D.
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    numpy.ndarray
        epsilon at each D.

    Raises
    ------
    ValueError
        A non-rational top, b <= 0, or bad input.
    """
    check_top(top)
    top.require_rational("eps = 2 beta/b^2")
    b = _check_b_positive(top, D, lam, "eps = 2 beta/b^2")
    return 2.0 * beta_param(top) / (b * b)


def w_param(top: TippeTop, D: ArrayLike, lam: float) -> FloatArray:
    """w = a / b (k2_est3); w in (-1, 1) exactly when D1 < D < D0 (Fig. 2); needs b > 0.

    Parameters
    ----------
    top : TippeTop
        A rational top.
    D : array_like
        Routh's integral D.
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    numpy.ndarray
        w at each D.

    Raises
    ------
    ValueError
        A non-rational top, b <= 0, or bad input.
    """
    check_top(top)
    top.require_rational("w = a/b")
    b = _check_b_positive(top, D, lam, "w = a/b")
    return a_param(top, D, lam) / b


# --------------------------------------------------------------------------- functions of (z1, w, eps)
def _S(z1: FloatArray, w: FloatArray) -> FloatArray:
    """1 + w^2 + 2 w z1 = (w + z1)^2 + 1 - z1^2 > 0 for |w| < 1."""
    return (w + z1) ** 2 + (1.0 - z1) * (1.0 + z1)


def h1(z1: ArrayLike, w: ArrayLike) -> FloatArray:
    """h1(z1, w) = -(1 + z1 w)(w + z1)(1 - z1^2) / (1 + w^2 + 2 w z1)^2, the factor at epsilon in (k2_est3).

    Parameters
    ----------
    z1 : array_like
        The left turning point in [-1, 1].
    w : array_like
        w = a/b in (-1, 1).

    Returns
    -------
    numpy.ndarray
        h1, broadcast over ``z1`` and ``w``.

    Raises
    ------
    ValueError
        A value outside its range.
    """
    z1, w = _check_z1_closed(z1), _check_w(w)
    return -(1.0 + z1 * w) * (w + z1) * (1.0 - z1) * (1.0 + z1) / _S(z1, w) ** 2


def h2(z1: ArrayLike, w: ArrayLike) -> FloatArray:
    """h2(z1, w) = (1 - z1^2)((1 + w^2) z1 + 2 w) / (2 (1 + w^2 + 2 w z1)^2), the factor at epsilon in (sqrtz2z3).

    Parameters
    ----------
    z1 : array_like
        The left turning point in [-1, 1].
    w : array_like
        w = a/b in (-1, 1).

    Returns
    -------
    numpy.ndarray
        h2, broadcast over ``z1`` and ``w``.

    Raises
    ------
    ValueError
        A value outside its range.
    """
    z1, w = _check_z1_closed(z1), _check_w(w)
    return (1.0 - z1) * (1.0 + z1) * ((1.0 + w * w) * z1 + 2.0 * w) / (2.0 * _S(z1, w) ** 2)


def _disc(z1: FloatArray, w: FloatArray, eps: FloatArray) -> FloatArray:
    """1 + A^2 eps^2 - 2 B eps: (z2 - z3)^2 eps^2 A^2 / 4 with A = (1-z1^2)/(1+w^2+2wz1) (sqrtz2z3)."""
    S = _S(z1, w)
    A = (1.0 - z1) * (1.0 + z1) / S
    B = (1.0 - z1) * (1.0 + z1) * ((1.0 + w * w) * z1 + 2.0 * w) / S**2
    return 1.0 + (A * eps) ** 2 - 2.0 * B * eps


def h3(z1: ArrayLike, w: ArrayLike, eps: ArrayLike) -> FloatArray:
    """h3(z1, w, eps) = (1 + A^2 eps^2 - 2 B eps)^(-1/4) of Proposition 4 (sqrtz2z3), with
    A = (1-z1^2)/(1+w^2+2wz1), B = (1-z1^2)((1+w^2)z1+2w)/(1+w^2+2wz1)^2.

    Raises ``ValueError`` where the bracket is <= 0 (then z2 = z3 or complex roots).

    Parameters
    ----------
    z1 : array_like
        The left turning point in [-1, 1].
    w : array_like
        w = a/b in (-1, 1).
    eps : array_like
        epsilon = 2 beta / b^2 in [1e-100, 1e100].

    Returns
    -------
    numpy.ndarray
        h3, broadcast over the arguments.

    Raises
    ------
    ValueError
        The bracket is <= 0, or a value outside its range.
    """
    z1, w, eps = _check_z1_closed(z1), _check_w(w), _check_eps(eps)
    d = _disc(z1, w, eps)
    bad = ~(d > 0)
    if np.any(bad):
        raise ValueError(
            "h3 needs 1 + A^2 eps^2 - 2 B eps > 0 (distinct real roots z2 != z3 of (z2z3_equ)); "
            f"got {_first(d, bad)!r}"
        )
    return d**-0.25


def z2z3_roots(z1: ArrayLike, w: ArrayLike, eps: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The roots (z2, z3), z3 < z2, of the quadratic (z2z3_equ) divided by b^2:
    z^2 + 2(1+w^2+2wz1)/(eps(1-z1^2)) z - 1 + 2((1+w^2)z1+2w)/(eps(1-z1^2)) = 0.

    z3 is the root with the larger modulus; z2 = c/z3 (Vieta) avoids cancellation.

    Parameters
    ----------
    z1 : array_like
        The left turning point in (-1, 1).
    w : array_like
        w = a/b in (-1, 1).
    eps : array_like
        epsilon = 2 beta / b^2 in [1e-100, 1e100].

    Returns
    -------
    z2, z3 : numpy.ndarray
        The roots, z3 < z2, broadcast over the arguments.

    Raises
    ------
    ValueError
        No two distinct real roots, or a value outside its range.
    """
    z1, w, eps = _check_z1_open(z1), _check_w(w), _check_eps(eps)
    w1 = (1.0 - z1) * (1.0 + z1)
    p = 2.0 * _S(z1, w) / (eps * w1)
    q = -1.0 + 2.0 * ((1.0 + w * w) * z1 + 2.0 * w) / (eps * w1)
    disc = p * p - 4.0 * q
    bad = ~(disc > 0)
    if np.any(bad):
        raise ValueError(f"(z2z3_equ) has no two distinct real roots here (discriminant {_first(disc, bad)!r} <= 0)")
    z3 = -0.5 * (p + np.sqrt(disc))  # p > 0
    return q / z3, z3


def k_squared(z1: ArrayLike, w: ArrayLike, eps: ArrayLike) -> FloatArray:
    """k^2 = (z2 - z1)/(z2 - z3) of (period_integral), (k2_3), with z2, z3 from (z2z3_equ).

    Positive exactly when z1 is the left turning point (z1 < z_min); negative when the quadratic's
    root in (-1, 1) lies left of z1.

    Parameters
    ----------
    z1 : array_like
        The left turning point in (-1, 1).
    w : array_like
        w = a/b in (-1, 1).
    eps : array_like
        epsilon = 2 beta / b^2 in [1e-100, 1e100].

    Returns
    -------
    numpy.ndarray
        k^2, broadcast over the arguments.

    Raises
    ------
    ValueError
        No two distinct real roots z2, z3, or a value outside its range.
    """
    z2, z3 = z2z3_roots(z1, w, eps)
    return (z2 - np.asarray(z1, float)) / (z2 - z3)


def z_min_normalised(w: ArrayLike, eps: ArrayLike) -> FloatArray:
    """The minimiser of f(z)/b^2 = (wz + 1)^2/(1 - z^2) - (eps/2) z on (-1, 1): the root of
    p(z)/b^2 = 2(wz + 1)(z + w) - (eps/2)(1 - z^2)^2 (Section 4.1), by vectorised bisection.

    Parameters
    ----------
    w : array_like
        w = a/b in (-1, 1).
    eps : array_like
        epsilon = 2 beta / b^2 in [1e-100, 1e100].

    Returns
    -------
    numpy.ndarray
        The minimiser, broadcast over ``w`` and ``eps``.

    Raises
    ------
    ValueError
        A value outside its range.
    """
    w, eps = _check_w(w), _check_eps(eps)
    w, eps = np.broadcast_arrays(w, eps)
    lo, hi = np.full(w.shape, -1.0), np.full(w.shape, 1.0)
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        neg = 2.0 * (w * mid + 1.0) * (mid + w) - 0.5 * eps * ((1.0 - mid) * (1.0 + mid)) ** 2 < 0
        lo, hi = np.where(neg, mid, lo), np.where(neg, hi, mid)
    return 0.5 * (lo + hi)


# --------------------------------------------------------------------------- the period
def _factor(top: TippeTop) -> float:
    """R I3 gamma (alpha + 1 - gamma), the numerator of T_max / (2 pi) and of T_upp / 21.95."""
    return top.R * top.I3 * top.gamma * (top.alpha + 1.0 - top.gamma)


def T_max_factor(top: TippeTop) -> float:
    """R I3 gamma (alpha + 1 - gamma), so that T_max = 2 pi T_max_factor / b (Proposition 3, Example 2).

    Parameters
    ----------
    top : TippeTop
        A rational top.

    Returns
    -------
    float
        R I3 gamma (alpha + 1 - gamma), kg m^3.

    Raises
    ------
    ValueError
        A non-rational top.
    """
    check_top(top)
    top.require_rational("T_max")
    return _factor(top)


def period_roots(
    top: TippeTop, E_tilde: ArrayLike, D: ArrayLike, lam: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The roots z3 < -1 < z1 < z2 < 1 of (1 - z^2)(E~ - V), eq. (equz1z2z3).

    z1 is the left turning point of :func:`tippetop.turning_points`; z2 and z3 solve (z2z3_equ)
    for that z1. Needs a rational top, b > 0 and w = a/b in (-1, 1) (D1 < D < D0).

    Parameters
    ----------
    top : TippeTop
        A rational top.
    E_tilde : array_like
        The modified energy E~ > V(z_min, D, lambda).
    D : array_like
        Routh's integral D in (D1, D0), broadcast with ``E_tilde``.
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    z1, z2, z3 : numpy.ndarray
        The roots.

    Raises
    ------
    ValueError
        A non-rational top, E~ <= V(z_min, D, lambda), D outside (D1, D0), or bad input.
    """
    check_top(top)
    top.require_rational("period_roots (z2z3_equ)")
    z1, _ = turning_points(top, E_tilde, D, lam)
    D = np.broadcast_to(np.asarray(D, float), z1.shape)
    eps, w = eps_param(top, D, lam), w_param(top, D, lam)
    bad = ~(np.abs(w) < 1.0)
    if np.any(bad):  # named as the caller's D and lam, not as the derived w
        raise ArgumentError("D", "", D, f"D must lie in (D1, D0) of lam, where w = a/b is in (-1, 1); got "
                            f"D={_first(D, bad)!r} with lam={_first(np.broadcast_to(np.asarray(lam, float), w.shape), bad)!r}"
                            f" (w={_first(w, bad)!r})")
    z2, z3 = z2z3_roots(z1, w, eps)
    return z1, z2, z3


def _quadrature(top: TippeTop, E: FloatArray, D: FloatArray, lam: float, z1: FloatArray, z2: FloatArray,
                nodes: int) -> FloatArray:
    """Midpoint rule in psi for z = zc - h cos psi on [0, pi] (spectrally accurate: the integrand is
    smooth and periodic once the inverse square roots at z1, z2 are absorbed by dz = h sin psi dpsi)."""
    psi = (np.arange(nodes) + 0.5) * (np.pi / nodes)
    zc, hz = 0.5 * (z1 + z2), 0.5 * (z2 - z1)
    z = zc[..., None] - hz[..., None] * np.cos(psi)
    Vfun = rational_potential if top.is_rational else potential
    gap = E[..., None] - Vfun(top, z, D[..., None], lam)
    bad = ~(gap > 0)
    if np.any(bad):
        raise ValueError(
            "nutation_period: E_tilde - V(z) <= 0 inside (z1, z2) at a quadrature node; the state is too close to "
            f"the potential's minimum for double precision (E_tilde - V = {_first(gap, bad)!r})"
        )
    F = 2.0 * np.sqrt(g_of_z(top, z)) * hz[..., None] * np.sin(psi) / np.sqrt((1.0 - z) * (1.0 + z) * gap)
    return F.sum(axis=-1) * (np.pi / nodes)


def _polish(top: TippeTop, E: FloatArray, D: FloatArray, lam: float, z: FloatArray) -> FloatArray:
    """Two Newton steps on E~ - V(z) = 0 with the same V as the quadrature uses, so that the
    endpoints are roots of the very function integrated (bisection elsewhere uses another form of V)."""
    Vfun = rational_potential if top.is_rational else potential
    for _ in range(2):
        step = (Vfun(top, z, D, lam) - E) / potential_dz(top, z, D, lam)
        z = np.clip(z - step, np.nextafter(-1.0, 0.0), np.nextafter(1.0, 0.0))
    return z


def nutation_period(
    top: TippeTop,
    E_tilde: ArrayLike,
    D: ArrayLike,
    lam: float,
    method: Literal["quadrature", "elliptic"] = "quadrature",
    *,
    nodes: int = 8,
) -> FloatArray:
    """The period T of theta(t) in the frozen potential V(z, D, lam) at modified energy E~,
    eq. (Integral_for_period): T = 2 int_{z1}^{z2} sqrt(g(z)) dz / sqrt((1 - z^2)(E~ - V(z))).

    ``method="quadrature"``: the integral itself, with z = (z1+z2)/2 - (z2-z1)/2 cos(psi) removing
    the inverse-square-root singularities and the midpoint rule in psi, starting with ``nodes``
    points and doubling until two successive values agree to 1e-13 relative (or the change stops
    falling: the rounding floor); works for any top
    (algebraic potential). Its accuracy is limited by rounding in E~ - V near the turning points:
    about n * 1e-16 |E~| / (E~ - V(z_min)) relative with n nodes.

    ``method="elliptic"``: the closed form of (period_integral) with the roots z1, z2, z3 of
    (z2z3_equ), k^2 = (z2 - z1)/(z2 - z3) and the exact sqrt(g(z)) under the integral (g is linear,
    g(z) = G1 (c - z)): T = 4 sqrt(g(z2)) / sqrt(m g R alpha (z2 - z3)) [R_F(0, 1-k^2, 1+n)
    + n/3 R_J(0, 1-k^2, 1+n, 1)], n = G1 (z2 - z1)/g(z2); for n = 0 the bracket is K(k^2).
    Needs a rational top and D1 < D < D0.

    Vectorised over E~ and D. Raises ``ValueError`` when E~ <= V(z_min, D, lam). ``nodes`` in
    [4, 10**5]; the quadrature doubles it up to 9 times, so nodes * 512 * (number of (E~, D) pairs)
    is bounded by MAX_SAMPLES = 10**7.

    lam > 0: a run with lambda < 0 has the period of its mirror (E~, -D, -lam), since V(z, -D, -lam)
    = V(z, D, lam) (see :func:`tippetop.potential`).

    Parameters
    ----------
    top : TippeTop
        The top (rational for ``method="elliptic"``).
    E_tilde : array_like
        The modified energy E~ > V(z_min, D, lambda).
    D : array_like
        Routh's integral D, broadcast with ``E_tilde``.
    lam : float
        Jellett's integral lambda > 0.
    method : {"quadrature", "elliptic"}, optional
        The quadrature (default) or the closed form.
    nodes : int, optional
        Starting number of quadrature nodes in [4, 10**5] (default 8).

    Returns
    -------
    numpy.ndarray
        The period T, s, broadcast over ``E_tilde`` and ``D``.

    Raises
    ------
    ValueError
        E~ <= V(z_min, D, lambda), E~ - V <= 0 at a quadrature node, too many nodes, or bad input.
    """
    check_top(top)
    choice("method", method, ("quadrature", "elliptic"))
    lam = check_lam(lam, scalar=True)
    if method == "elliptic":
        from scipy.special import elliprf, elliprj  # here, not at import: scipy.special costs 0.1 s to import

        z1, z2, z3 = period_roots(top, E_tilde, D, lam)
        G1 = 0.5 * float(g_of_z(top, -1.0) - g_of_z(top, 1.0))
        gz2 = g_of_z(top, z2)
        n = G1 * (z2 - z1) / gz2
        k2 = (z2 - z1) / (z2 - z3)
        bracket = elliprf(0.0, 1.0 - k2, 1.0 + n) + n / 3.0 * elliprj(0.0, 1.0 - k2, 1.0 + n, 1.0)
        mgRa = top.m * top.g * top.R * top.alpha
        return 4.0 * np.sqrt(gz2 / (mgRa * (z2 - z3))) * bracket
    nodes = integer("nodes", nodes, 4, 10**5)
    n_pairs = np.broadcast_shapes(np.shape(E_tilde), np.shape(D))
    bounded_size("nodes", nodes * 512 * max(math.prod(n_pairs), 1),
                 hint="the quadrature doubles nodes up to 9 times for each (E_tilde, D) pair: lower nodes "
                      "(8 converges for smooth orbits) or pass fewer pairs at once")
    z1, z2 = turning_points(top, E_tilde, D, lam)
    E, D = np.broadcast_arrays(np.asarray(E_tilde, float), np.asarray(D, float))
    z1, z2 = _polish(top, E, D, lam, z1), _polish(top, E, D, lam, z2)
    n = int(nodes)
    T = _quadrature(top, E, D, lam, z1, z2, n)
    # Spectral convergence in psi: double n until the change is < 1e-13 relative, or stops falling
    # fast (a factor < 4 per doubling), which means rounding noise is reached: nodes crowd the
    # turning points, where E~ - V is known only to ~1 ulp of V, and that noise grows with n.
    result, done = T.copy(), np.zeros(T.shape, dtype=bool)
    change_prev = np.full(T.shape, np.inf)
    for _ in range(9):
        n *= 2
        T2 = _quadrature(top, E, D, lam, z1, z2, n)
        change = np.abs(T2 - T) / np.abs(T2)
        conv = ~done & (change <= 1e-13)
        noisy = ~done & ~conv & (change > 0.25 * change_prev)
        result = np.where(conv, T2, np.where(noisy, T, result))
        done |= conv | noisy
        if np.all(done):
            break
        T, change_prev = np.where(done, T, T2), change
    return np.where(done, result, T)


def mean_value_point(top: TippeTop, E_tilde: ArrayLike, D: ArrayLike, lam: float) -> FloatArray:
    """The z* in [z1, z2] of the mean value theorem in (period_integral):
    T = 4 sqrt(g(z*)) K(k^2) / sqrt(m g R alpha (z2 - z3)); needs a rational top and D1 < D < D0.

    Parameters
    ----------
    top : TippeTop
        A rational top.
    E_tilde : array_like
        The modified energy E~ > V(z_min, D, lambda).
    D : array_like
        Routh's integral D in (D1, D0), broadcast with ``E_tilde``.
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    numpy.ndarray
        z*.

    Raises
    ------
    ValueError
        As :func:`period_roots`.
    """
    from scipy.special import ellipk

    T = nutation_period(top, E_tilde, D, lam, method="elliptic")
    z1, z2, z3 = period_roots(top, E_tilde, D, lam)
    k2 = (z2 - z1) / (z2 - z3)
    mgRa = top.m * top.g * top.R * top.alpha
    gstar = (T * np.sqrt(mgRa * (z2 - z3)) / (4.0 * ellipk(k2))) ** 2
    G1 = 0.5 * float(g_of_z(top, -1.0) - g_of_z(top, 1.0))
    g1 = g_of_z(top, z1)
    return z1 + (g1 - gstar) / G1


# --------------------------------------------------------------------------- the bounds
def T_max(top: TippeTop, D: ArrayLike, lam: float) -> FloatArray:
    """T_max = 2 pi R I3 gamma (alpha + 1 - gamma) / b, the bound of Proposition 3 (T_epsilon) on the
    leading factor of the period, vectorised over D.

    Raises ``ValueError`` for a non-rational top, lam <= 0, or D outside (D1, D0).

    Parameters
    ----------
    top : TippeTop
        A rational top.
    D : array_like
        Routh's integral D in (D1, D0).
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    numpy.ndarray
        T_max, s, at each D.

    Raises
    ------
    ValueError
        A non-rational top, lam <= 0, or D outside (D1, D0).
    """
    check_top(top)
    top.require_rational("T_max (Proposition 3)")
    lam = check_lam(lam, scalar=True)
    D = _check_D_window(top, D, lam, "T_max (Proposition 3)")
    return 2.0 * np.pi * _factor(top) / b_param(top, D, lam)


def T_upp(top: TippeTop, D: ArrayLike, lam: float, *, constant: float = T_UPP_CONSTANT) -> FloatArray:
    """T_upp = 21.95 R I3 gamma (alpha + 1 - gamma) / b, the bound of Proposition 4 (T_upp) on the
    period, vectorised over D; ``constant`` replaces 21.95 (e.g. by the sharper constant of the chapter).

    Raises ``ValueError`` for a non-rational top, lam <= 0, D outside (D1, D0), or where the
    hypotheses of Proposition 4 fail: w = a/b outside [-1 + 1e-4, 1 - 1e-4] or eps = 2 beta/b^2 >= 0.9.

    Parameters
    ----------
    top : TippeTop
        A rational top.
    D : array_like
        Routh's integral D in (D1, D0).
    lam : float
        Jellett's integral lambda > 0.
    constant : float, optional
        The constant in (0, 1e6] (default ``T_UPP_CONSTANT`` = 21.95).

    Returns
    -------
    numpy.ndarray
        T_upp, s, at each D.

    Raises
    ------
    ValueError
        A non-rational top, lam <= 0, D outside (D1, D0), or the hypotheses of Proposition 4 fail.
    """
    check_top(top)
    top.require_rational("T_upp (Proposition 4)")
    lam = check_lam(lam, scalar=True)
    constant = real("constant", constant, 0.0, 1e6, lo_open=True)
    D = _check_D_window(top, D, lam, "T_upp (Proposition 4)")
    b = b_param(top, D, lam)
    w = a_param(top, D, lam) / b
    bad = ~(np.abs(w) <= 1.0 - DELTA_PROP4)
    if np.any(bad):
        raise ValueError(
            f"T_upp (Proposition 4) needs w = a/b in [-1+delta, 1-delta] with delta={DELTA_PROP4}; got w={_first(w, bad)!r} "
            f"at D={_first(np.broadcast_to(D, w.shape), bad)!r}"
        )
    eps = 2.0 * beta_param(top) / (b * b)
    bad = ~(eps < EPS_MAX_PROP4)
    if np.any(bad):
        raise ValueError(
            f"T_upp (Proposition 4) needs eps = 2 beta/b^2 < {EPS_MAX_PROP4} (lam > 1.054 lam_thres suffices); "
            f"got eps={_first(eps, bad)!r} at D={_first(np.broadcast_to(D, eps.shape), bad)!r}, lam={lam!r}"
        )
    return constant * _factor(top) / b


# --------------------------------------------------------------------------- Proposition 4's constants
@dataclass(frozen=True)
class Extremum:
    """A supremum over (a part of) R_delta x (0, eps_max] found by grid search and local refinement.

    ``value`` is attained at ``(z1, w, eps)`` (so it is a certified lower bound of the sup, up to
    float rounding); ``grid_value`` is the best grid value; ``local_gap`` is the largest excess over
    ``value`` found on a fine local grid around the point (<= 0 up to rounding means a local max).

    Parameters
    ----------
    quantity : {"h3", "C1", "k2", "C1K"}
        The function maximised (see :func:`prop4_extrema`).
    region : {"R_delta", "admissible"}
        The part of R_delta searched.
    value : float
        The supremum found.
    z1, w, eps : float
        The point where ``value`` is attained.
    grid_value : float
        The best value on the grid.
    local_gap : float
        The largest excess over ``value`` on the local grid around the point.
    """

    quantity: str
    region: str
    value: float
    z1: float
    w: float
    eps: float
    grid_value: float
    local_gap: float


def _prop4_fun(name: str, z1: FloatArray, w: FloatArray, eps: FloatArray) -> FloatArray:
    from scipy.special import ellipk

    S = _S(z1, w)
    A = (1.0 - z1) * (1.0 + z1) / S
    h = _disc(z1, w, eps) ** -0.25
    if name == "h3":
        return h
    C1 = np.sqrt(A / 2.0) * h
    if name == "C1":  # 1 / sqrt((z2 - z3) eps)
        return C1
    w1 = (1.0 - z1) * (1.0 + z1)
    p = 2.0 * S / (eps * w1)
    q = -1.0 + 2.0 * ((1.0 + w * w) * z1 + 2.0 * w) / (eps * w1)
    z3 = -0.5 * (p + np.sqrt(p * p - 4.0 * q))
    k2 = (q / z3 - z1) / (q / z3 - z3)
    if name == "k2":
        return k2
    if name == "C1K":
        return C1 * ellipk(np.clip(k2, 0.0, 1.0))
    raise ValueError(f"quantity must be 'h3', 'C1', 'k2' or 'C1K'; got {name!r}")


def prop4_extrema(
    delta: float = DELTA_PROP4, eps_max: float = EPS_MAX_PROP4, n: int = 161
) -> list[Extremum]:
    """Suprema of h3, 1/sqrt((z2 - z3) eps) (``C1``), k^2 and C1 K(k^2) (``C1K``) over
    R_delta = [-1, 1] x [-1 + delta, 1 - delta] with 0 < eps <= eps_max (Proposition 4).

    ``region="R_delta"`` is the whole rectangle, as the paper states it; ``"admissible"`` keeps only
    z1 < z_min(w, eps), where z1 is a left turning point and k^2 > 0 (z1 = -1 + u (z_min + 1),
    u in [0, 1]). Method: a grid of (n + 80) x (n + 80) x 10 points (u and w graded towards their ends),
    then L-BFGS-B from the 4 best grid points, then a local grid of 21^3 points of half-width two
    grid steps around the result to measure ``local_gap``.

    Parameters
    ----------
    delta : float, optional
        delta of R_delta in (0, 0.5) (default ``DELTA_PROP4``).
    eps_max : float, optional
        The largest epsilon in (0, 1] (default ``EPS_MAX_PROP4``).
    n : int, optional
        Grid points per side in [2, 900] (default 161).

    Returns
    -------
    list of Extremum
        The suprema, for each region and quantity.

    Raises
    ------
    ValueError
        A value outside its range.
    """
    from scipy.optimize import minimize

    delta = real("delta", delta, 0.0, 0.5, lo_open=True, hi_open=True)
    eps_max = real("eps_max", eps_max, 0.0, 1.0, lo_open=True)
    n = integer("n", n, 2, 900)  # the grid has (n + 80)^2 x 10 points: 9.7e6 at most
    wlo, whi = -1.0 + delta, 1.0 - delta
    tail = 1.0 - delta * np.logspace(0.0, np.log10(0.5 / delta), 40)
    wg = np.unique(np.concatenate([np.linspace(wlo, whi, n), tail, -tail]))
    ends = 0.5 * delta * np.logspace(0.0, np.log10(0.25 / delta), 40)
    ug = np.unique(np.concatenate([np.linspace(0.0, 1.0, n), ends, 1.0 - ends]))
    eg = np.linspace(eps_max / 10, eps_max, 10)
    out: list[Extremum] = []
    for region in ("R_delta", "admissible"):
        for name in ("h3", "C1", "k2", "C1K"):
            if region == "R_delta" and name in ("k2", "C1K"):
                continue  # k^2 is a modulus only where z1 is a left turning point

            def to_z1(u, w, e, region=region):
                if region == "R_delta":
                    return -1.0 + 2.0 * u
                return -1.0 + u * (z_min_normalised(w, e) + 1.0)

            U, W, Ee = np.meshgrid(ug, wg, eg, indexing="ij")
            with np.errstate(invalid="ignore", divide="ignore"):
                F = _prop4_fun(name, to_z1(U, W, Ee), W, Ee)
            F = np.where(np.isfinite(F), F, -np.inf)
            best = np.argsort(F.ravel())[::-1][:4]
            cands = []
            for j in best:
                x0 = np.array([U.flat[j], W.flat[j], Ee.flat[j]])

                def neg(x, name=name, to_z1=to_z1):
                    with np.errstate(invalid="ignore", divide="ignore"):
                        v = _prop4_fun(name, to_z1(x[0], x[1], x[2]), np.asarray(x[1]), np.asarray(x[2]))
                    return -float(v) if np.isfinite(v) else 1e300

                r = minimize(neg, x0, method="L-BFGS-B", bounds=[(0.0, 1.0), (wlo, whi), (eps_max / 10, eps_max)],
                             options={"ftol": 1e-15, "gtol": 1e-12, "maxiter": 500})
                cands.append((-r.fun, r.x))
            val, x = max(cands, key=lambda c: c[0])
            hu, hw, he = 1.0 / n, 2.0 / n, eg[1] - eg[0]
            lu = np.clip(x[0] + np.linspace(-2 * hu, 2 * hu, 21), 0.0, 1.0)
            lw = np.clip(x[1] + np.linspace(-2 * hw, 2 * hw, 21), wlo, whi)
            le = np.clip(x[2] + np.linspace(-2 * he, 2 * he, 21), eps_max / 10, eps_max)
            LU, LW, LE = np.meshgrid(lu, lw, le, indexing="ij")
            with np.errstate(invalid="ignore", divide="ignore"):
                FL = _prop4_fun(name, to_z1(LU, LW, LE), LW, LE)
            gap = float(np.nanmax(FL) - val)
            z1 = float(to_z1(x[0], np.asarray(x[1]), np.asarray(x[2])))
            out.append(Extremum(name, region, float(val), z1, float(x[1]), float(x[2]), float(F.max()), gap))
    return out


# --------------------------------------------------------------------------- the top on a smooth plane
def smooth_plane_integrals(
    top: TippeTop, theta: ArrayLike, theta_dot: ArrayLike, phi_dot: ArrayLike, omega3: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(E_s, L_z, L_3): the integrals of the top on a smooth plane (mu = 0) at the state given.

    For mu = 0 the only force besides gravity is the vertical g_n, so the horizontal momentum is
    conserved (and drops out), and so are, about the centre of mass, L_z = I1 phi_dot sin^2 theta +
    I3 omega3 cos theta (the torque of g_n is horizontal) and L_3 = I3 omega3 (it is perpendicular
    to the symmetry axis too); E_s = 1/2 I1 (theta_dot^2 + phi_dot^2 sin^2 theta) + 1/2 m R^2
    alpha^2 sin^2 theta theta_dot^2 + m g R (1 - alpha cos theta) is the energy without the
    horizontal motion of the centre of mass and without the constant 1/2 I3 omega3^2
    (:func:`tippetop.symbolic.period.smooth_plane_reduction` certifies these along (ddth3)-(dot_om3)
    at mu = 0).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination, rad.
    theta_dot : array_like
        theta_dot, rad/s.
    phi_dot : array_like
        phi_dot, rad/s.
    omega3 : array_like
        omega3, rad/s.

    Returns
    -------
    E_s, L_z, L_3 : numpy.ndarray
        The three integrals, broadcast over the arguments.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    check_top(top)
    th, thd, phd, w3 = (reals(k, v, -MAX_MAGNITUDE, MAX_MAGNITUDE) for k, v in
                        (("theta", theta), ("theta_dot", theta_dot), ("phi_dot", phi_dot), ("omega3", omega3)))
    s, c = np.sin(th), np.cos(th)
    E = (0.5 * top.I1 * (thd**2 + phd**2 * s * s) + 0.5 * top.m * top.R**2 * top.alpha**2 * s * s * thd**2
         + top.m * top.g * top.R * (1.0 - top.alpha * c))
    return E, top.I1 * phd * s * s + top.I3 * w3 * c, top.I3 * w3 * np.ones_like(E)


def _smooth_cubic(top: TippeTop, E: FloatArray, Lz: FloatArray, L3: FloatArray) -> FloatArray:
    """Coefficients (c3, c2, c1, c0) of P(z) = (1 - z^2)(E_s - m g R (1 - alpha z)) - (L_z - L_3 z)^2 / (2 I1)."""
    mgR, a, I1 = top.m * top.g * top.R, top.alpha, top.I1
    return np.stack([np.full(E.shape, -mgR * a), -(E - mgR) - L3**2 / (2 * I1), mgR * a + Lz * L3 / I1,
                     (E - mgR) - Lz**2 / (2 * I1)])


def smooth_plane_roots(top: TippeTop, E_s: ArrayLike, L_z: ArrayLike, L_3: ArrayLike
                       ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The roots z3 < -1 <= z1 < z2 <= 1 of P(z) = (1 - z^2)(E_s - m g R (1 - alpha z)) - (L_z - L_3 z)^2/(2 I1),
    the smooth-plane top's analogue of (equz1z2z3): theta nutates between arccos z2 and arccos z1.

    Raises ``ValueError`` where P has no two roots in [-1, 1] with P > 0 between them (no nutation).

    Parameters
    ----------
    top : TippeTop
        The top.
    E_s : array_like
        The energy E_s.
    L_z : array_like
        L_z, broadcast with ``E_s``.
    L_3 : array_like
        L_3, broadcast with ``E_s``.

    Returns
    -------
    z1, z2, z3 : numpy.ndarray
        The roots.

    Raises
    ------
    ValueError
        No nutation, or bad input.
    """
    check_top(top)
    E, Lz, L3 = np.broadcast_arrays(*(reals(k, v, -MAX_MAGNITUDE, MAX_MAGNITUDE) for k, v in
                                      (("E_s", E_s), ("L_z", L_z), ("L_3", L_3))))
    C = _smooth_cubic(top, E, Lz, L3)
    comp = np.zeros(E.shape + (3, 3))
    comp[..., 0, :] = -np.moveaxis(C[1:], 0, -1) / C[0][..., None]
    comp[..., 1, 0] = comp[..., 2, 1] = 1.0
    r = np.linalg.eigvals(comp)
    bad = np.any(np.abs(r.imag) > 1e-9 * (1 + np.abs(r.real)), axis=-1)
    r = np.sort(r.real, axis=-1)
    z3, z1, z2 = r[..., 0], r[..., 1], r[..., 2]
    for _ in range(2):  # Newton polish of the two turning points
        for z in (z1, z2):
            P = ((C[0] * z + C[1]) * z + C[2]) * z + C[3]
            dP = (3 * C[0] * z + 2 * C[1]) * z + C[2]
            z -= P / dP
    # P(-1), P(1) = -(L_z +- L_3)^2 / (2 I1) <= 0: z1, z2 lie in [-1, 1] up to rounding
    bad |= ~((z3 < z1) & (z1 >= -1 - 1e-9) & (z1 < z2) & (z2 <= 1 + 1e-9))
    z1, z2 = np.clip(z1, -1.0, 1.0), np.clip(z2, -1.0, 1.0)
    if np.any(bad):
        raise ValueError(f"smooth_plane_roots: no nutation for E_s={_first(E, bad)!r}, L_z={_first(Lz, bad)!r}, "
                         f"L_3={_first(L3, bad)!r} (P(z) needs two roots in [-1, 1] and a third below -1)")
    return z1, z2, z3


def smooth_plane_period(top: TippeTop, E_s: ArrayLike, L_z: ArrayLike, L_3: ArrayLike) -> FloatArray:
    """The nutation period of the top on a smooth plane (mu = 0) with integrals E_s, L_z, L_3
    (:func:`smooth_plane_integrals`): T_s = 2 int_{z1}^{z2} sqrt(M(z)/2) dz / sqrt(P(z)), with
    M(z) = I1 + m R^2 alpha^2 (1 - z^2) and the cubic P of :func:`smooth_plane_roots`.

    This is the 1-D reduction 1/2 M theta_dot^2 + (L_z - L_3 cos theta)^2/(2 I1 sin^2 theta) + m g R
    (1 - alpha cos theta) = E_s of the smooth-plane top, integrated exactly as the frozen period is:
    P = m g R alpha (z - z1)(z2 - z)(z - z3), and z = (z1+z2)/2 - (z2-z1)/2 cos psi leaves the smooth
    integrand sqrt(M/2) / sqrt(m g R alpha (z - z3)) on [0, pi] (midpoint rule, doubled from 32 nodes
    until two values agree to 1e-13). Vectorised; ``ValueError`` where there is no nutation.

    Parameters
    ----------
    top : TippeTop
        The top.
    E_s : array_like
        The energy E_s.
    L_z : array_like
        L_z, broadcast with ``E_s``.
    L_3 : array_like
        L_3, broadcast with ``E_s``.

    Returns
    -------
    numpy.ndarray
        T_s, s.

    Raises
    ------
    ValueError
        No nutation, or bad input.
    """
    z1, z2, z3 = smooth_plane_roots(top, E_s, L_z, L_3)
    mgRa = top.m * top.g * top.R * top.alpha

    def quad(n):
        psi = (np.arange(n) + 0.5) * (np.pi / n)
        z = 0.5 * (z1 + z2)[..., None] - 0.5 * (z2 - z1)[..., None] * np.cos(psi)
        M = top.I1 + top.m * top.R**2 * top.alpha**2 * (1.0 - z) * (1.0 + z)
        return 2.0 * np.sum(np.sqrt(0.5 * M / (mgRa * (z - z3[..., None]))), axis=-1) * (np.pi / n)

    n, T = 32, quad(32)
    for _ in range(6):
        n *= 2
        T2 = quad(n)
        if np.all(np.abs(T2 - T) <= 1e-13 * np.abs(T2)):
            return T2
        T = T2
    return T


def gliding_relaxation_rates(top: TippeTop, mu: float, theta: ArrayLike, normal_force: ArrayLike
                             ) -> tuple[FloatArray, FloatArray]:
    """(gamma_x, gamma_y) in 1/s: the rates at which friction damps the gliding velocity, the
    coefficients of -nu_x in (nu_x3) and of -nu_y in (nu_y3):
    gamma_x = mu g_n (I1 + m R^2 (1 - alpha cos theta)^2) / (m I1),
    gamma_y = mu g_n (I1 I3 + m R^2 I3 (alpha - cos theta)^2 + m R^2 I1 sin^2 theta) / (m I1 I3).
    mu in [0, 1e6], |theta| and normal_force (>= 0) up to 1e50.

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        Friction coefficient in [0, 1e6].
    theta : array_like
        Inclination, rad.
    normal_force : array_like
        g_n >= 0, N, broadcast with ``theta``.

    Returns
    -------
    gamma_x, gamma_y : numpy.ndarray
        The rates, 1/s.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    check_top(top)
    mu = real("mu", mu, 0.0, 1e6)
    th = reals("theta", theta, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    s, c = np.sin(th), np.cos(th)
    mg = mu * reals("normal_force", normal_force, 0.0, MAX_MAGNITUDE)
    m, R, a, I1, I3 = top.m, top.R, top.alpha, top.I1, top.I3
    gx = mg / (m * I1) * (I1 + m * R * R * (1 - a * c) ** 2)
    gy = mg / (m * I1 * I3) * (I1 * I3 + m * R * R * I3 * (a - c) ** 2 + m * R * R * I1 * s * s)
    return gx, gy


# --------------------------------------------------------------------------- along a simulated run
@dataclass(frozen=True)
class RunPeriods:
    """Nutation periods along a run, one per nutation: ``t_start``, ``t_end`` are successive maxima
    of theta and ``t`` their midpoints, ``measured`` = t_end - t_start; ``frozen`` is T(E~, D) of
    (Integral_for_period), the period of the rolling top with the potential frozen at the nutation's
    mean D and E~ (``D``, ``E_tilde``), and ``smooth`` the period of the top on a smooth plane
    (:func:`smooth_plane_period`) with the nutation's mean E_s, L_z, L_3. ``located`` says whether
    the maxima were located on the integrator's dense output (else linearly interpolated between
    samples, for a trajectory without one). ``E_tilde_swing`` is the range of E~ over the nutation's
    quadrature nodes in units of its nutation energy E~ - V(z_min(D), D, lambda) at the means.

    Parameters
    ----------
    t_start, t_end : numpy.ndarray
        The maxima of theta that begin and end each nutation, s.
    measured : numpy.ndarray
        t_end - t_start, s.
    frozen : numpy.ndarray
        T(E~, D) of (Integral_for_period) at each nutation's means, s.
    smooth : numpy.ndarray
        The smooth-plane period at each nutation's mean E_s, L_z, L_3, s.
    D, E_tilde : numpy.ndarray
        Each nutation's mean Routh integral D and modified energy E~ (J).
    lam : float
        Jellett's integral lambda of the run.
    located : bool
        Whether the maxima were located on the dense output.
    E_tilde_swing : numpy.ndarray, optional
        The range of E~ over each nutation's nodes in units of its nutation energy (None if not computed).
    """

    t_start: FloatArray
    t_end: FloatArray
    measured: FloatArray
    frozen: FloatArray
    smooth: FloatArray
    D: FloatArray
    E_tilde: FloatArray
    lam: float
    located: bool
    E_tilde_swing: FloatArray | None = None

    @property
    def t(self) -> FloatArray:
        """Midpoints of the nutations."""
        return 0.5 * (self.t_start + self.t_end)

    @property
    def ratio(self) -> FloatArray:
        """measured / frozen for each nutation: 1 where the frozen (rolling) potential describes the run."""
        return self.measured / self.frozen

    def between(self, t0: float, t1: float) -> RunPeriods:
        """The nutations whose midpoint lies in [t0, t1).

        Parameters
        ----------
        t0, t1 : float
            The window, s.

        Returns
        -------
        RunPeriods
            Those nutations.
        """
        sel = (self.t >= t0) & (self.t < t1)
        return RunPeriods(self.t_start[sel], self.t_end[sel], self.measured[sel], self.frozen[sel], self.smooth[sel],
                          self.D[sel], self.E_tilde[sel], self.lam, self.located,
                          None if self.E_tilde_swing is None else self.E_tilde_swing[sel])

    @property
    def smooth_ratio(self) -> FloatArray:
        """measured / smooth for each nutation: 1 where the run nutates as the top on a smooth plane."""
        return self.measured / self.smooth

    def settled_offset(self, t_end: float, *, level: float = 0.9, after: float = 1.0) -> tuple[float, FloatArray]:
        """(t_s, offsets): where the offset ``smooth_ratio - 1`` has settled before ``t_end``, and its values from
        there. t_s is the first nutation midpoint at which the offset reaches ``level`` (in (0, 1]) times its
        median over the nutations with midpoints in [``after``, ``t_end``); ``offsets`` are those of the
        nutations with midpoints in [t_s, t_end). Raises ``ValueError`` if no nutation lies in [after, t_end).

        Parameters
        ----------
        t_end : float
            The end of the window, s.
        level : float, optional
            In (0, 1] (default 0.9).
        after : float, optional
            The start of the median's window, < ``t_end``, s (default 1).

        Returns
        -------
        t_s : float
            Where the offset has settled, s.
        offsets : numpy.ndarray
            The offsets from there.

        Raises
        ------
        ValueError
            No nutation with a smooth-plane period in [after, t_end), or a value outside its range.
        """
        level = real("level", level, 0.0, 1.0, lo_open=True)
        t_end = real("t_end", t_end, -MAX_MAGNITUDE, MAX_MAGNITUDE)
        after = real("after", after, -MAX_MAGNITUDE, t_end, hi_open=True)
        sel = self.t < t_end
        off, t = self.smooth_ratio[sel] - 1.0, self.t[sel]
        late = off[t >= after]
        if late.size == 0 or not np.all(np.isfinite(late)):
            raise ValueError(f"settled_offset: no nutation with a smooth-plane period has its midpoint in [after, t_end) = "
                             f"[{after!r}, {t_end!r})")
        k = int(np.argmax(off >= level * float(np.median(late))))
        return float(t[k]), off[k:]


def theta_maxima(t: ArrayLike, theta_dot: ArrayLike) -> FloatArray:
    """Times of the maxima of theta from samples: theta_dot changes sign from + to -, linearly
    interpolated (for sampled signals without dense output; runs of :func:`tippetop.simulate` use
    :meth:`tippetop.dynamics.Trajectory.extrema`).

    Parameters
    ----------
    t : array_like
        Sample times, 1-d, s.
    theta_dot : array_like
        theta_dot at ``t``, rad/s.

    Returns
    -------
    numpy.ndarray
        The times of the maxima, s.

    Raises
    ------
    ValueError
        ``theta_dot`` is not of the shape of ``t``, or bad input.
    """
    t = reals("t", t, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    v = reals("theta_dot", theta_dot, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    if t.ndim != 1 or t.shape != v.shape:
        raise ArgumentError("theta_dot", f"a 1-d array of the shape of t, {t.shape}", v)
    i = np.flatnonzero((v[:-1] > 0) & (v[1:] <= 0))
    return t[i] + v[i] * (t[i + 1] - t[i]) / (v[i] - v[i + 1])


def _frozen_or_nan(top: TippeTop, E: FloatArray, D: FloatArray, lam: float) -> FloatArray:
    try:
        return nutation_period(top, E, D, lam)
    except ValueError:
        pass
    out = np.full(E.shape, np.nan)
    for i in range(E.size):  # a nutation whose mean state sits at the potential's minimum has no frozen orbit
        try:
            out[i] = float(nutation_period(top, E[i], D[i], lam))
        except ValueError:
            pass
    return out


def _smooth_or_nan(top: TippeTop, E: FloatArray, Lz: FloatArray, L3: FloatArray) -> FloatArray:
    try:
        return smooth_plane_period(top, E, Lz, L3)
    except ValueError:
        out = np.full(E.shape, np.nan)
        for i in range(E.size):
            try:
                out[i] = float(smooth_plane_period(top, E[i], Lz[i], L3[i]))
            except ValueError:
                pass
        return out


#: the fields run_periods and smooth_plane_offset read from their run (:func:`tippetop.runs.check_run`)
_PERIODS_FIELDS = ("top", "t", "theta", "theta_dot", "phi_dot", "omega3", "jellett")
_OFFSET_FIELDS = ("top", "t", "info", "at", "extrema", "dense")


def _gauss_nodes(a: FloatArray, b: FloatArray, nodes: int) -> tuple[FloatArray, FloatArray]:
    """Gauss-Legendre nodes (one row per interval [a, b]) and the weights of the mean over an interval."""
    x, wq = np.polynomial.legendre.leggauss(int(nodes))
    return 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * x, 0.5 * wq


def _states_at(traj: DenseRun, tq: FloatArray) -> tuple[FloatArray, ...]:
    """(theta, theta_dot, phi_dot, omega3) of a run at the times ``tq``, from its dense output."""
    Y = traj.at(tq.ravel())
    return tuple(Y[k].reshape(tq.shape) for k in (0, 2, 3, 4))


def run_periods(traj: SampledRun, *, nodes: int = 16, swing: bool = True) -> RunPeriods:
    """Measured, frozen (rolling) and smooth-plane nutation periods along a run (any run with the fields
    ``top``, ``t``, ``theta``, ``theta_dot``, ``phi_dot``, ``omega3``, ``jellett``: a
    :class:`tippetop.Trajectory`, :class:`tippetop.VectorTrajectory`, :class:`tippetop.RollingTrajectory`, ...).

    The maxima of theta are located on the run's dense output when it has one (else interpolated
    between samples); the means of D, E~ (and E_s, L_z, L_3) over each nutation are Gauss-Legendre
    means with ``nodes`` points of the dense output (or of the linearly interpolated samples).
    ``swing=False`` skips ``E_tilde_swing`` (None then), which needs z_min at every nutation.
    ``nodes`` in [2, 200].

    A run with lambda < 0 (omega3(0) < 0) is measured through its mirror image: the frozen period and
    the swing use (-D, -lambda), since V(z, -D, -lambda) = V(z, D, lambda); ``D`` and ``lam`` of the
    result keep the run's own signs.

    Parameters
    ----------
    traj : SampledRun
        The run: one with the fields ``top``, ``t``, ``theta``, ``theta_dot``, ``phi_dot``, ``omega3``,
        ``jellett`` (any :class:`~tippetop.runs.SampledRun`), and the dense output's ``extrema`` and ``at``
        when its ``dense`` is not None (a :class:`~tippetop.Trajectory` with its dense output).
    nodes : int, optional
        Gauss-Legendre nodes per nutation in [2, 200] (default 16).
    swing : bool, optional
        Compute ``E_tilde_swing`` (default True).

    Returns
    -------
    RunPeriods
        The periods, one per nutation.

    Raises
    ------
    ValueError
        Fewer than two maxima of theta, ``traj`` is not a run, or bad input.
    """
    nodes = integer("nodes", nodes, 2, 200)
    check_run(traj, _PERIODS_FIELDS)
    located = getattr(traj, "dense", None) is not None
    if located:
        check_run(traj, ("extrema", "at"), what="a run whose dense output has the methods extrema, at")
    tm = traj.extrema("max")[0] if located else theta_maxima(traj.t, traj.theta_dot)
    if tm.size < 2:
        raise ArgumentError("traj", "a run with at least two maxima of theta (one whole nutation)", traj,
                            hint=f"run_periods found {tm.size}")
    a, b = tm[:-1], tm[1:]
    tq, wq = _gauss_nodes(a, b, nodes)
    top = traj.top
    if located:
        th, thd, phd, w3 = _states_at(traj, tq)
        D = routh(top, th, w3)
        Et = modified_energy(top, th, thd, phd, w3)
        Es, Lz, L3 = smooth_plane_integrals(top, th, thd, phd, w3)
    else:
        # no dense output: the quantities are computed at the samples and then interpolated (a quantity
        # that is constant along the run stays exactly constant, which interpolating the state would not do)
        ts = np.asarray(traj.t, float)
        th_s, thd_s, phd_s, w3_s = (np.asarray(getattr(traj, n), float)
                                    for n in ("theta", "theta_dot", "phi_dot", "omega3"))
        D, Et, Es, Lz, L3 = (np.interp(tq, ts, q) for q in (
            routh(top, th_s, w3_s), modified_energy(top, th_s, thd_s, phd_s, w3_s),
            *smooth_plane_integrals(top, th_s, thd_s, phd_s, w3_s)))

    def mean(v):
        return v @ wq

    lam = float(np.mean(traj.jellett))
    Dm, Em = mean(D), mean(Et)
    sign = -1.0 if lam < 0 else 1.0  # the mirror symmetry (D, lam) -> (-D, -lam)
    Dp, lp = sign * Dm, sign * lam
    swing_v = None
    if swing:
        swing_v = np.ptp(Et, axis=-1) / (Em - potential(top, z_min(top, Dp, lp), Dp, lp))
    return RunPeriods(t_start=a, t_end=b, measured=b - a, frozen=_frozen_or_nan(top, Em, Dp, lp),
                      smooth=_smooth_or_nan(top, mean(Es), mean(Lz), mean(L3)), D=Dm, E_tilde=Em, lam=lam,
                      located=located, E_tilde_swing=swing_v)


@dataclass(frozen=True)
class SmoothPlaneOffset:
    """What sets the gap between a gliding run's nutation period and the smooth-plane period T_s
    (:func:`smooth_plane_offset`): restarts of the run from its state at the maximum of theta at
    time ``t`` with the friction coefficients ``mu``, each with the offset measured / T_s - 1 of its
    first nutation (``offset``), and ``spread``, the relative range (max - min)/mean of T_s over the
    run's nutation from ``t`` (T_s of the integrals at each quadrature node).

    Parameters
    ----------
    t : float
        The time of the maximum of theta the restarts start from, s.
    mu : numpy.ndarray
        The restarts' friction coefficients.
    offset : numpy.ndarray
        measured / T_s - 1 of each restart's first nutation.
    spread : float
        (max - min)/mean of T_s over the run's nutation from ``t``.
    """

    t: float
    mu: FloatArray
    offset: FloatArray
    spread: float


def smooth_plane_offset(traj: DenseRun, t: float, mus: ArrayLike, *, nodes: int = 16) -> SmoothPlaneOffset:
    """Split the offset measured / T_s - 1 of a gliding run's nutation into its possible causes.

    ``traj`` is a run of :func:`tippetop.simulate` with dense output; the nutation is the one from the
    first located maximum of theta at or after ``t`` to the next. From the state there the run is
    restarted with each friction coefficient of ``mus`` (in [0, 1e6]; the run's friction law) until
    three of its nutations have passed, and ``offset`` is measured / T_s - 1 of each restart's first
    nutation (its length from the start, a maximum, to the next located maximum; T_s of the nutation's
    mean E_s, L_z, L_3 as in :func:`run_periods`). At mu = 0 that is the smooth-plane top, whose
    period is T_s; how the offset grows with mu is what the friction term contributes within one
    nutation. ``spread`` bounds the other cause, the slow change of E_s, L_z, L_3 that T_s freezes at
    their means: T_s over the ``nodes`` Gauss-Legendre nodes of the run's nutation ranges over
    ``spread`` times its mean.

    Parameters
    ----------
    traj : DenseRun
        A run with the fields ``top``, ``t``, ``info``, the dense output's ``at`` and ``extrema`` and a
        ``dense`` that is not None: a :class:`~tippetop.Trajectory` of :func:`~tippetop.simulate` with its
        dense output (see :class:`~tippetop.runs.DenseRun`).
    t : float
        The nutation starts at the first located maximum of theta at or after ``t``, s.
    mus : array_like
        Friction coefficients of the restarts in [0, 1e6], at most 100.
    nodes : int, optional
        Gauss-Legendre nodes in [2, 200] (default 16).

    Returns
    -------
    SmoothPlaneOffset
        The offsets and the spread.

    Raises
    ------
    ValueError
        A restart without a maximum within three nutations, or bad input.
    """
    nodes = integer("nodes", nodes, 2, 200)
    check_run(traj, _OFFSET_FIELDS)
    if getattr(traj, "dense", None) is None:
        raise ArgumentError("traj", "a run of tippetop.simulate with dense output", traj,
                            hint="its dense is None: re-run it with simulate(..., dense=True)")
    tm = traj.extrema("max")[0]
    t = real("t", t, float(traj.t[0]), float(tm[-2]) if tm.size >= 2 else float(traj.t[0]),
             hint="the nutation from t needs two located maxima of theta at or after t")
    mu_a = np.atleast_1d(reals("mus", mus, 0.0, 1e6, max_size=100))
    k = int(np.searchsorted(tm, t))
    a, b = tm[k], tm[k + 1]
    top = traj.top
    law = getattr(traj, "friction", "viscous")
    tq, _ = _gauss_nodes(np.array([a]), np.array([b]), nodes)
    T_nodes = smooth_plane_period(top, *smooth_plane_integrals(top, *_states_at(traj, tq)))
    spread = float(np.ptp(T_nodes) / np.mean(T_nodes))
    th, _phi, thd, phd, w3, nx, ny = (float(v) for v in traj.at(a))
    offsets = []
    for mu in mu_a:
        r = simulate(top, check_mu(float(mu)), th, w3, 3 * (b - a), thd, phd, nx, ny, friction=law,
                     rtol=traj.info.get("rtol", 1e-10), atol=traj.info.get("atol", 1e-12))
        m = r.extrema("max")[0]
        m = m[m > 0.5 * (b - a)]  # the start is a maximum itself; the next one ends the nutation
        if m.size == 0:
            raise ValueError(f"mus: the restart with mu={float(mu)!r} has no maximum of theta within three nutations "
                             f"of the run ({3 * (b - a)!r} s): it does not nutate there")
        end = float(m[0])
        q, wq = _gauss_nodes(np.array([0.0]), np.array([end]), nodes)
        Es, Lz, L3 = (v @ wq for v in smooth_plane_integrals(top, *_states_at(r, q)))
        offsets.append(end / float(smooth_plane_period(top, Es, Lz, L3)[0]) - 1.0)
    return SmoothPlaneOffset(float(a), mu_a, np.array(offsets), spread)
