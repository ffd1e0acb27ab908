"""Proposition 2 (local_min): where the minimum z_min of the rational potential sits when D is
close to D1 (the inverted state, z = -1) or to D0 (the upright state, z = +1).

With k = sqrt(gamma + alpha^2 - 1), the proposition measures the distance of D from D1 and D0 by
a number delta with the units of lambda:

* near D1: ``D = D1 + sign * delta / (R (1 + alpha) k)``, so that ``(a - b)^2 = delta^2``;
* near D0: ``D = D0 - sign * delta / (R (1 - alpha) k)``, so that ``(a + b)^2 = delta^2``.

``sign=+1`` is the paper's upper sign (D1 + ..., D0 - ...): it moves D into the interval (D1, D0),
and it is the sign for which the paper prints ab. ``sign=-1`` moves D beyond D1 or D0.

* :func:`delta_minus` is delta_-(eps, lambda), the positive root of (delta-1-1);
* :func:`delta_plus` is delta_+(eps, lambda) = min(delta_1, delta_2) of Proposition 2(ii);
* :func:`window_D1`, :func:`window_D0` are the D windows delta_-/(R(1+alpha)k), delta_+/(R(1-alpha)k);
* :func:`delta_minus_sharp`, :func:`delta_plus_sharp` are the largest delta for which the minimum
  stays in the eps-interval, for either sign (from p(-1+eps) = 0 and p(1-eps) = 0 exactly);
* :func:`delta_by_bisection` finds that largest delta from :func:`tippetop.z_min` alone, without
  the polynomial p(z), as an independent check.

All functions need a rational top (``TippeTop.rational``), 1e-15 <= eps < 1 and
lambda_thres < lam <= 1e50 (the hypotheses of Proposition 2); they broadcast over NumPy arrays of eps
and lam. A top spun the other way (lambda < 0) is the mirror image (D, lambda) -> (-D, -lambda) of one
with lambda > 0, since V(z, -D, -lambda) = V(z, D, lambda) (see :func:`tippetop.potential`): its
delta windows are those of -lambda around -D1 and -D0.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .integrals import boundary_values
from .mett import beta_param, z_min
from .model import TippeTop, check_top
from .validate import MAX_MAGNITUDE, ArgumentError, check_lam, choice, real, reals

__all__ = [
    "D_near_D0",
    "D_near_D1",
    "Proposition2Numbers",
    "delta_by_bisection",
    "delta_minus",
    "delta_minus_sharp",
    "delta_one",
    "delta_plus",
    "delta_plus_sharp",
    "delta_two",
    "g_for_lambda",
    "proposition2_numbers",
    "rho",
    "window_D0",
    "window_D1",
]

FloatArray = NDArray[np.float64]


# ----------------------------------------------------------------------------- validation
#: the smallest eps accepted: 1/eps^2 enters the quadratics, and an eps-interval narrower than 1e-15
#: is below the float spacing of z = cos(theta) near the poles (1.1e-16), so it cannot be resolved
EPS_MIN = 1e-15


def _check_top(top: TippeTop, what: str) -> None:
    check_top(top)
    top.require_rational(what)


def _check_eps(eps: ArrayLike, name: str = "eps") -> FloatArray:
    """eps in [EPS_MIN, 1) (Proposition 2, 'small eps')."""
    return reals(name, eps, EPS_MIN, 1.0, hi_open=True)


def _check_sign(sign: int) -> int:
    if isinstance(sign, bool | np.bool_) or not isinstance(sign, numbers.Integral) or sign not in (1, -1):
        raise ArgumentError("sign", "+1 (the paper's upper sign) or -1 (the lower sign)", sign)
    return int(sign)


def _check_delta(delta: ArrayLike) -> FloatArray:
    return reals("delta", delta, 0.0, MAX_MAGNITUDE)


def _out(x: FloatArray) -> FloatArray:
    """0-d arrays come back as NumPy floats, arrays as arrays."""
    return x[()] if x.ndim == 0 else x


# ----------------------------------------------------------------------------- the quadratics
def _smallest_positive_root(A: FloatArray, B: FloatArray, C: FloatArray) -> FloatArray:
    """Smallest delta > 0 with A delta^2 + B delta = C, for C > 0; +inf where there is none.

    Written without cancellation: for B > 0 it is 2C / (B + sqrt(B^2 + 4AC)) whatever the sign of A."""
    A, B, C = np.broadcast_arrays(np.asarray(A, float), np.asarray(B, float), np.asarray(C, float))
    disc = B * B + 4.0 * A * C
    sq = np.sqrt(np.where(disc >= 0, disc, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        r_pos_b = 2.0 * C / (B + sq)  # B > 0 (any A): the smallest positive root
        r_neg_b = (sq - B) / (2.0 * A)  # B <= 0, A > 0: the one positive root
    root = np.where(B > 0, np.where(disc >= 0, r_pos_b, np.inf), np.where(A > 0, r_neg_b, np.inf))
    return root


def _coefficients_minus(top: TippeTop, eps: FloatArray, lam: FloatArray, sign: int):
    """A, B, C of (delta-1) written as A delta^2 + B delta < C, for D = D1 + sign delta/(R(1+alpha)k).

    sign=+1 is the printed (delta-1); sign=-1 flips the linear term (see the chapter)."""
    al, ga = top.alpha, top.gamma
    beta = beta_param(top)
    A = al + (1.0 - eps) * (1.0 + al) ** 2 / eps**2
    B = sign * al * (1.0 - al) * ga * lam
    C = (al * ga * lam) ** 2 - 0.5 * beta * (2.0 - eps) ** 2 * (1.0 + al) ** 2
    return A, B, C


def _coefficients_plus(top: TippeTop, eps: FloatArray, lam: FloatArray, sign: int):
    """A, B, C of (delta+1) written as A delta^2 + B delta < C, for D = D0 - sign delta/(R(1-alpha)k).

    sign=+1 is the printed (delta+1); sign=-1 flips the linear term."""
    al, ga = top.alpha, top.gamma
    beta = beta_param(top)
    A = (1.0 - eps) * (1.0 - al) ** 2 / eps**2 - al
    B = sign * al * ga * lam * (1.0 + al)
    C = (al * ga * lam) ** 2 + 0.5 * beta * (2.0 - eps) ** 2 * (1.0 - al) ** 2
    return A, B, C


def _prepare(top: TippeTop, eps: ArrayLike, lam: ArrayLike, what: str):
    _check_top(top, what)
    return _check_eps(eps), check_lam(lam, lam_thres=top.lambda_thres)


# ----------------------------------------------------------------------------- Proposition 2
def delta_minus(top: TippeTop, eps: ArrayLike, lam: ArrayLike) -> FloatArray:
    """delta_-(eps, lambda), the positive root of eq. (delta-1-1), Proposition 2(i).

    For 0 < delta < delta_- the minimum of V lies in [-1, -1 + eps] for D = D1 +- delta/(R(1+alpha)k).
    The right-hand side of (delta-1-1) is positive for lam > lambda_thres (gamma_alpha_estimate) and
    the left-hand side has positive coefficients, so the root exists and is unique.

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at z = -1, one value or an array; finite real number(s) in [1e-15, 1).
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].

    Returns
    -------
    numpy.ndarray
        delta_- (kg m^3/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    e, lam_ = _prepare(top, eps, lam, "delta_minus (Proposition 2)")
    A, B, C = _coefficients_minus(top, e, lam_, +1)
    if np.any(~(C > 0)):  # cannot happen for lam > lambda_thres; kept as the stated hypothesis
        raise ValueError("delta_minus: the r.h.s. of (delta-1-1) is not positive, so no positive root exists")
    return _out(_smallest_positive_root(A, B, C))


def delta_one(top: TippeTop, lam: ArrayLike) -> FloatArray:
    """delta_1 = gamma (1 + alpha) lambda of Proposition 2(ii).

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].

    Returns
    -------
    numpy.ndarray
        delta_1 (kg m^3/s), the shape of ``lam``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    _check_top(top, "delta_one (Proposition 2)")
    lam_ = check_lam(lam, lam_thres=top.lambda_thres)
    return _out(top.gamma * (1.0 + top.alpha) * lam_)


def delta_two(top: TippeTop, eps: ArrayLike, lam: ArrayLike) -> FloatArray:
    """delta_2, the positive root of the equality in eq. (delta-plus-1) (the paper's delta+1),
    Proposition 2(ii); where the quadratic has two positive roots (eps not small) the smaller one,
    below which (delta+1) holds. Raises ``ValueError`` where no positive root exists.

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at z = 1, one value or an array; finite real number(s) in [1e-15, 1).
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].

    Returns
    -------
    numpy.ndarray
        delta_2 (kg m^3/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    e, lam_ = _prepare(top, eps, lam, "delta_two (Proposition 2)")
    A, B, C = _coefficients_plus(top, e, lam_, +1)
    root = _smallest_positive_root(A, B, C)
    if np.any(~np.isfinite(root)):
        e_b, l_b = np.broadcast_arrays(e, lam_)
        bad = ~np.isfinite(root)
        raise ValueError(
            "delta_two: the equation of Proposition 2(ii) has no positive root for "
            f"eps={float(e_b[bad].flat[0])!r}, lam={float(l_b[bad].flat[0])!r}"
        )
    return _out(root)


def delta_plus(top: TippeTop, eps: ArrayLike, lam: ArrayLike) -> FloatArray:
    """delta_+(eps, lambda) = min(delta_1, delta_2) of Proposition 2(ii), eq. (delta-plus-1).

    For 0 < delta < delta_+ the minimum of V lies in [1 - eps, 1] for D = D0 -+ delta/(R(1-alpha)k).

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at z = 1, one value or an array; finite real number(s) in [1e-15, 1).
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].

    Returns
    -------
    numpy.ndarray
        delta_+ (kg m^3/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    return _out(np.minimum(np.asarray(delta_one(top, lam)), np.asarray(delta_two(top, eps, lam))))


def delta_minus_sharp(top: TippeTop, eps: ArrayLike, lam: ArrayLike, sign: int = 1) -> FloatArray:
    """The largest delta with z_min in [-1, -1 + eps] for all smaller delta > 0, at
    D = D1 + sign delta/(R(1+alpha)k): the positive root of p(-1 + eps) = 0 (delta-1 with equality).

    For sign=+1 this is delta_- of (delta-1-1) itself (the bound is sharp); for sign=-1 the linear
    term of (delta-1) changes sign and the root is larger than delta_-.

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at z = -1, one value or an array; finite real number(s) in [1e-15, 1).
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].
    sign : {1, -1}, optional
        +1 for the paper's upper sign, -1 for the lower; +1 (the paper's upper sign) or -1 (the lower sign).

    Returns
    -------
    numpy.ndarray
        delta (kg m^3/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    sign = _check_sign(sign)
    e, lam_ = _prepare(top, eps, lam, "delta_minus_sharp (Proposition 2)")
    A, B, C = _coefficients_minus(top, e, lam_, sign)
    return _out(_smallest_positive_root(A, B, C))


def delta_plus_sharp(top: TippeTop, eps: ArrayLike, lam: ArrayLike, sign: int = 1) -> FloatArray:
    """The largest delta with z_min in [1 - eps, 1] for all smaller delta > 0, at
    D = D0 - sign delta/(R(1-alpha)k): the smallest positive root of p(1 - eps) = 0 (delta+1 with
    equality); +inf when p(1 - eps) < 0 for every delta > 0 (possible for sign=-1 when eps is not small).

    For sign=+1 this is delta_2 (and delta_+ = delta_2, see the chapter).

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at z = 1, one value or an array; finite real number(s) in [1e-15, 1).
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].
    sign : {1, -1}, optional
        +1 for the paper's upper sign, -1 for the lower; +1 (the paper's upper sign) or -1 (the lower sign).

    Returns
    -------
    numpy.ndarray
        delta (kg m^3/s), +inf where there is no positive root; the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    sign = _check_sign(sign)
    e, lam_ = _prepare(top, eps, lam, "delta_plus_sharp (Proposition 2)")
    A, B, C = _coefficients_plus(top, e, lam_, sign)
    return _out(_smallest_positive_root(A, B, C))


# ----------------------------------------------------------------------------- D windows
def _k(top: TippeTop) -> float:
    return float(np.sqrt(top.kappa))


def D_near_D1(top: TippeTop, lam: float, delta: ArrayLike, sign: int = 1) -> FloatArray:
    """D = D1 + sign delta / (R (1 + alpha) sqrt(gamma + alpha^2 - 1)), Proposition 2(i).

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].
    delta : array_like
        The distance delta (kg m^3/s), one value or an array; finite real number(s) in [0, 1e50].
    sign : {1, -1}, optional
        +1 for the paper's upper sign, -1 for the lower; +1 (the paper's upper sign) or -1 (the lower sign).

    Returns
    -------
    numpy.ndarray
        D (kg m^2/s), the shape of ``delta``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    _check_top(top, "D_near_D1 (Proposition 2)")
    sign, d = _check_sign(sign), _check_delta(delta)
    bv = boundary_values(top, lam)
    return _out(bv.D1 + sign * d / (top.R * (1.0 + top.alpha) * _k(top)))


def D_near_D0(top: TippeTop, lam: float, delta: ArrayLike, sign: int = 1) -> FloatArray:
    """D = D0 - sign delta / (R (1 - alpha) sqrt(gamma + alpha^2 - 1)), Proposition 2(ii).

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].
    delta : array_like
        The distance delta (kg m^3/s), one value or an array; finite real number(s) in [0, 1e50].
    sign : {1, -1}, optional
        +1 for the paper's upper sign, -1 for the lower; +1 (the paper's upper sign) or -1 (the lower sign).

    Returns
    -------
    numpy.ndarray
        D (kg m^2/s), the shape of ``delta``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    _check_top(top, "D_near_D0 (Proposition 2)")
    sign, d = _check_sign(sign), _check_delta(delta)
    bv = boundary_values(top, lam)
    return _out(bv.D0 - sign * d / (top.R * (1.0 - top.alpha) * _k(top)))


def window_D1(top: TippeTop, eps: ArrayLike, lam: ArrayLike) -> FloatArray:
    """Half-width delta_- / (R (1 + alpha) sqrt(gamma + alpha^2 - 1)) of the D window around D1,
    in units of D (kg m^2 s^-1): for |D - D1| below it, z_min lies in [-1, -1 + eps] (main_example).

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at z = -1, one value or an array; finite real number(s) in [1e-15, 1).
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].

    Returns
    -------
    numpy.ndarray
        The half-width (kg m^2/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    return _out(np.asarray(delta_minus(top, eps, lam)) / (top.R * (1.0 + top.alpha) * _k(top)))


def window_D0(top: TippeTop, eps: ArrayLike, lam: ArrayLike) -> FloatArray:
    """Half-width delta_+ / (R (1 - alpha) sqrt(gamma + alpha^2 - 1)) of the D window around D0,
    in units of D: for |D - D0| below it, z_min lies in [1 - eps, 1] (Proposition 2(ii)).

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at z = 1, one value or an array; finite real number(s) in [1e-15, 1).
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in
        (lambda_thres, 1e50].

    Returns
    -------
    numpy.ndarray
        The half-width (kg m^2/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    return _out(np.asarray(delta_plus(top, eps, lam)) / (top.R * (1.0 - top.alpha) * _k(top)))


# ----------------------------------------------------------------------------- independent check
_BISECT = 45
_GROW = 64


def delta_by_bisection(top: TippeTop, eps: ArrayLike, lam: float, pole: str = "D1", sign: int = 1) -> FloatArray:
    """The largest delta keeping z_min (from :func:`tippetop.z_min`, i.e. from dV/dz, not from p(z))
    in the eps-interval at the pole ``pole`` ("D1": [-1, -1+eps]; "D0": [1-eps, 1]) on side ``sign``,
    found by bisection in delta; +inf when the minimum stays inside up to delta = 2^64 gamma lambda.

    For sign=+1 the bracket is (0, the delta at which D reaches the other pole); for sign=-1 it is
    grown by doubling from gamma lambda. Resolution 2^-45 of the bracket. Vectorised over eps.

    Parameters
    ----------
    top : TippeTop
        The top.
    eps : array_like
        Width eps of the interval at the pole, one value or an array; finite real number(s) in [1e-15, 1).
    lam : float
        Jellett's integral lambda (kg m^3/s); finite real number(s) in (lambda_thres, 1e50].
    pole : {"D1", "D0"}, optional
        The pole: "D1" (z near -1) or "D0" (z near 1); one of 'D1', 'D0'.
    sign : {1, -1}, optional
        +1 for the paper's upper sign, -1 for the lower; +1 (the paper's upper sign) or -1 (the lower sign).

    Returns
    -------
    numpy.ndarray
        delta (kg m^3/s), +inf where the minimum stays in the interval; the shape of ``eps``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    choice("pole", pole, ("D1", "D0"))
    sign = _check_sign(sign)
    e, lam_ = _prepare(top, eps, lam, "delta_by_bisection (Proposition 2)")
    if lam_.ndim != 0:
        raise ValueError(f"lam must be a single number here; got an array of shape {lam_.shape}")
    lam_f = float(lam_)
    al, ga = top.alpha, top.gamma

    def inside(delta: FloatArray) -> NDArray[np.bool_]:
        if pole == "D1":
            return z_min(top, D_near_D1(top, lam_f, delta, sign), lam_f) <= -1.0 + e
        return z_min(top, D_near_D0(top, lam_f, delta, sign), lam_f) >= 1.0 - e

    if sign == 1:  # D1 -> D0 is delta = 2 alpha gamma lam/(1-alpha); D0 -> D1 is 2 alpha gamma lam/(1+alpha)
        reach = 2 * al * ga * lam_f / ((1 - al) if pole == "D1" else (1 + al))
        hi = np.full(e.shape, reach * (1 - 1e-9))
        if np.any(inside(hi)):
            raise ValueError("delta_by_bisection: z_min is still in the eps-interval next to the other pole")
    else:
        hi = np.full(e.shape, ga * lam_f)
        for _ in range(_GROW):
            grow = inside(hi)
            if not np.any(grow):
                break
            hi = np.where(grow, 2 * hi, hi)
        else:
            hi = np.where(inside(hi), np.inf, hi)
    lo = np.zeros(e.shape)
    finite = np.isfinite(hi)
    hi_f = np.where(finite, hi, 1.0)
    for _ in range(_BISECT):
        mid = 0.5 * (lo + hi_f)
        ins = inside(mid)
        lo = np.where(ins, mid, lo)
        hi_f = np.where(ins, hi_f, mid)
    return _out(np.where(finite, 0.5 * (lo + hi_f), np.inf))


# ----------------------------------------------------------------------------- Example 1 helpers
def rho(top: TippeTop) -> float:
    """rho(alpha, gamma) = (gamma + alpha^2 - 1)(1 + alpha - gamma)/(alpha^2 (1 + alpha)^2) of
    eq. (gamma_alpha_estimate); < 1/4 on the rational range. The r.h.s. of (delta-1) is positive
    exactly when lambda > sqrt(rho) (2 - eps) lambda_thres.

    Parameters
    ----------
    top : TippeTop
        The top.

    Returns
    -------
    float
        rho (dimensionless).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    _check_top(top, "rho (gamma_alpha_estimate)")
    al, ga = top.alpha, top.gamma
    return float(top.kappa * (1 + al - ga) / (al**2 * (1 + al) ** 2))


def g_for_lambda(top: TippeTop, lam: ArrayLike, C: float = 2.0) -> FloatArray:
    """The gravity g for which C lambda_thres equals ``lam`` (lambda_thres is proportional to sqrt(g)),
    the other parameters of ``top`` fixed: g = top.g (lam / (C lambda_thres))^2.

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : array_like
        Jellett's integral lambda (kg m^3/s), one value or an array; finite real number(s) in (0, 1e50].
    C : float, optional
        The ratio lambda / lambda_thres; a finite real number in [1e-6, 1e6].

    Returns
    -------
    numpy.ndarray
        g (m/s^2), the shape of ``lam``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    C = real("C", C, 1e-6, 1e6)
    x = check_lam(lam, hint="")
    return _out(top.g * (x / (C * top.lambda_thres)) ** 2)


@dataclass(frozen=True)
class Proposition2Numbers:
    """The numbers Example 1 (main_example) prints or implies, for one top, lambda and eps.

    Parameters
    ----------
    lam : float
        Jellett's integral lambda (kg m^3/s).
    C : float
        lambda / lambda_thres.
    D1 : float
        D1 (kg m^2/s).
    D0 : float
        D0 (kg m^2/s).
    eps : float
        The eps of the windows.
    delta_minus : float
        delta_-(eps, lambda) (kg m^3/s).
    window_D1 : float
        Half-width of the D window around D1 (kg m^2/s).
    delta_plus : float
        delta_+(eps, lambda) (kg m^3/s).
    window_D0 : float
        Half-width of the D window around D0 (kg m^2/s).
    eps_tight : float
        The smaller eps.
    window_D1_tight : float
        Half-width of the D window around D1 at ``eps_tight`` (kg m^2/s).
    """

    lam: float
    C: float
    D1: float
    D0: float
    eps: float
    delta_minus: float
    window_D1: float
    delta_plus: float
    window_D0: float
    eps_tight: float
    window_D1_tight: float

    @property
    def tightening(self) -> float:
        """window_D1(eps) / window_D1(eps_tight): the factor by which the window shrinks."""
        return self.window_D1 / self.window_D1_tight


def proposition2_numbers(top: TippeTop, lam: float, eps: float = 0.1, eps_tight: float = 0.01) -> Proposition2Numbers:
    """Example 1's quantities (main_example): D1, D0, delta_-, the D1 window, delta_+, the D0 window
    at ``eps``, and the D1 window at ``eps_tight``.

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda (kg m^3/s), above lambda_thres; a finite real number.
    eps : float, optional
        The eps of the windows, in (0, 1); a finite real number.
    eps_tight : float, optional
        The smaller eps of the tight D1 window, in (0, 1); a finite real number.

    Returns
    -------
    Proposition2Numbers
        The numbers.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    _check_top(top, "proposition2_numbers")
    lam = float(check_lam(real("lam", lam), lam_thres=top.lambda_thres))
    eps, eps_tight = float(_check_eps(real("eps", eps))), float(_check_eps(real("eps_tight", eps_tight), "eps_tight"))
    bv = boundary_values(top, lam)
    return Proposition2Numbers(
        lam=float(lam), C=float(lam) / top.lambda_thres, D1=bv.D1, D0=bv.D0, eps=float(eps),
        delta_minus=float(delta_minus(top, eps, lam)), window_D1=float(window_D1(top, eps, lam)),
        delta_plus=float(delta_plus(top, eps, lam)), window_D0=float(window_D0(top, eps, lam)),
        eps_tight=float(eps_tight), window_D1_tight=float(window_D1(top, eps_tight, lam)),
    )
