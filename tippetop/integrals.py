"""Integrals and energy functions of a state: Jellett's lambda, Routh's D, the energy E
(Energy3) with gliding included, the modified energy E~ (modified_energy3), and the
boundary values D0, D1, E~0, E~1 of the asymptotic spinning states (Section 3).

Every function is vectorised over NumPy arrays of the state variables.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .model import TippeTop, check_top
from .validate import MAX_MAGNITUDE, check_lam, reals

__all__ = [
    "BoundaryValues",
    "boundary_values",
    "d_of_z",
    "energy",
    "jellett",
    "modified_energy",
    "routh",
]

FloatArray = NDArray[np.float64]


def _finite(**arrays: ArrayLike) -> list[FloatArray]:
    """The named state arrays as float arrays; ``ArgumentError`` naming the first one that is not
    real or not finite, or beyond MAX_MAGNITUDE = 1e50 in magnitude (squares of it must stay finite)."""
    return [reals(name, value, -MAX_MAGNITUDE, MAX_MAGNITUDE) for name, value in arrays.items()]


def d_of_z(top: TippeTop, z: ArrayLike) -> FloatArray:
    """d(z) = gamma + sigma (alpha - z)^2 + sigma gamma (1 - z^2), Routh's integral (Section 3).

    Defined for z = cos(theta) in [-1, 1] (the poles included: D0 and D1 use d(+-1)); other z,
    or NaN, raise ``ArgumentError``.

    Parameters
    ----------
    top : TippeTop
        The top.
    z : array_like
        z = cos(theta), one value or an array; finite real number(s) in [-1, 1].

    Returns
    -------
    numpy.ndarray
        d(z), the shape of ``z``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    z = reals("z", z, -1.0, 1.0)
    return top.gamma + top.sigma * (top.alpha - z) ** 2 + top.sigma * top.gamma * (1.0 - z * z)


def jellett(top: TippeTop, theta: ArrayLike, phi_dot: ArrayLike, omega3: ArrayLike) -> FloatArray:
    """Jellett's integral lambda = -L.a = R I1 phi_dot sin^2(theta) - R I3 omega3 (alpha - cos theta).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination theta (rad); finite real number(s) in [-1e50, 1e50].
    phi_dot : array_like
        Rate phi_dot (rad/s); finite real number(s) in [-1e50, 1e50].
    omega3 : array_like
        Spin omega3 about the symmetry axis (rad/s); finite real number(s) in [-1e50, 1e50].

    Returns
    -------
    numpy.ndarray
        lambda (kg m^3/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    theta, phi_dot, omega3 = _finite(theta=theta, phi_dot=phi_dot, omega3=omega3)
    s, c = np.sin(theta), np.cos(theta)
    return top.R * top.I1 * phi_dot * s * s - top.R * top.I3 * omega3 * (top.alpha - c)


def routh(top: TippeTop, theta: ArrayLike, omega3: ArrayLike) -> FloatArray:
    """Routh's function D = I3 omega3 sqrt(d(cos theta)) (Section 3).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination theta (rad); finite real number(s) in [-1e50, 1e50].
    omega3 : array_like
        Spin omega3 about the symmetry axis (rad/s); finite real number(s) in [-1e50, 1e50].

    Returns
    -------
    numpy.ndarray
        D (kg m^2/s), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    theta, omega3 = _finite(theta=theta, omega3=omega3)
    return top.I3 * omega3 * np.sqrt(d_of_z(top, np.cos(theta)))


def _omega_cross_a(top: TippeTop, theta, theta_dot, phi_dot, omega3):
    """Components of omega x a in the (1, 2, 3) frame; a = R (sin th, 0, alpha - cos th)."""
    s, c = np.sin(theta), np.cos(theta)
    w1, w2, w3 = -phi_dot * s, theta_dot, omega3
    a1, a3 = top.R * s, top.R * (top.alpha - c)
    return (w2 * a3, w3 * a1 - w1 * a3, -w2 * a1)


def modified_energy(
    top: TippeTop, theta: ArrayLike, theta_dot: ArrayLike, phi_dot: ArrayLike, omega3: ArrayLike
) -> FloatArray:
    """The modified energy E~ = 1/2 m (omega x a)^2 + 1/2 omega.L + m g s.z, evaluated by the scalar
    formula the paper prints in (modified_energy3) (the test suite compares it with the
    vector form built from omega, a and L; ``book/equations.md`` proves the two equal in SymPy).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination theta (rad); finite real number(s) in [-1e50, 1e50].
    theta_dot : array_like
        Rate theta_dot (rad/s); finite real number(s) in [-1e50, 1e50].
    phi_dot : array_like
        Rate phi_dot (rad/s); finite real number(s) in [-1e50, 1e50].
    omega3 : array_like
        Spin omega3 about the symmetry axis (rad/s); finite real number(s) in [-1e50, 1e50].

    Returns
    -------
    numpy.ndarray
        E~ (J), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    theta, theta_dot, phi_dot, omega3 = _finite(theta=theta, theta_dot=theta_dot, phi_dot=phi_dot, omega3=omega3)
    s, c = np.sin(theta), np.cos(theta)
    rot = 0.5 * (top.I1 * phi_dot**2 * s**2 + top.I1 * theta_dot**2 + top.I3 * omega3**2)
    pot = top.m * top.g * top.R * (1.0 - top.alpha * c)
    ax = top.alpha - c
    glide_free = (
        0.5
        * top.m
        * top.R**2
        * (ax**2 * (theta_dot**2 + phi_dot**2 * s**2) + s**2 * (theta_dot**2 + omega3**2 + 2.0 * omega3 * phi_dot * ax))
    )
    return rot + pot + glide_free


def energy(
    top: TippeTop,
    theta: ArrayLike,
    theta_dot: ArrayLike,
    phi_dot: ArrayLike,
    omega3: ArrayLike,
    nu_x: ArrayLike,
    nu_y: ArrayLike,
) -> FloatArray:
    """The total energy E = 1/2 m (v_A - omega x a)^2 + 1/2 omega.L + m g s.z (Section 3), gliding
    included; it equals (Energy3) when v_A = 0.

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination theta (rad); finite real number(s) in [-1e50, 1e50].
    theta_dot : array_like
        Rate theta_dot (rad/s); finite real number(s) in [-1e50, 1e50].
    phi_dot : array_like
        Rate phi_dot (rad/s); finite real number(s) in [-1e50, 1e50].
    omega3 : array_like
        Spin omega3 about the symmetry axis (rad/s); finite real number(s) in [-1e50, 1e50].
    nu_x : array_like
        Gliding velocity of the contact point along x-hat (m/s); finite real number(s) in [-1e50, 1e50].
    nu_y : array_like
        Gliding velocity of the contact point along y-hat (m/s); finite real number(s) in [-1e50, 1e50].

    Returns
    -------
    numpy.ndarray
        E (J), the arguments broadcast.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    theta, theta_dot, phi_dot, omega3, nu_x, nu_y = _finite(
        theta=theta, theta_dot=theta_dot, phi_dot=phi_dot, omega3=omega3, nu_x=nu_x, nu_y=nu_y
    )
    s, c = np.sin(theta), np.cos(theta)
    wa1, wa2, wa3 = _omega_cross_a(top, theta, theta_dot, phi_dot, omega3)
    # v_A = nu_x cos th 1 + nu_y 2 + nu_x sin th 3
    v_dot_wa = nu_x * c * wa1 + nu_y * wa2 + nu_x * s * wa3
    v2 = nu_x**2 + nu_y**2
    return modified_energy(top, theta, theta_dot, phi_dot, omega3) + 0.5 * top.m * (v2 - 2.0 * v_dot_wa)


@dataclass(frozen=True)
class BoundaryValues:
    """D0, D1, E~0 (``E0``) and E~1 (``E1``): the values of D and E~ in the upright (theta = 0)
    and inverted (theta = pi) spinning states with the same Jellett integral lambda (Section 3).

    Parameters
    ----------
    lam : float
        Jellett's integral lambda (kg m^3/s).
    D0 : float
        D of the upright spinning state (kg m^2/s).
    D1 : float
        D of the inverted spinning state (kg m^2/s).
    E0 : float
        E~0, E~ of the upright spinning state (J).
    E1 : float
        E~1, E~ of the inverted spinning state (J).
    """

    lam: float
    D0: float
    D1: float
    E0: float
    E1: float


def boundary_values(top: TippeTop, lam: float) -> BoundaryValues:
    """D0 = lam sqrt(d(1))/(R(1-alpha)), D1 = -lam sqrt(d(-1))/(R(1+alpha)),
    E~0 = lam^2/(2 R^2 I3 (1-alpha)^2) + m g R (1-alpha), E~1 = lam^2/(2 R^2 I3 (1+alpha)^2) + m g R (1+alpha).

    0 < lam <= 1e50. A run with lambda < 0 (omega3(0) < 0) is the mirror image of one with -lambda:
    its D0 and D1 are those of -lambda with the sign changed, E~0 and E~1 are the same.

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda (kg m^3/s); a finite real number in (0, 1e50].

    Returns
    -------
    BoundaryValues
        D0, D1, E~0 and E~1 for this lambda.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    lam = check_lam(lam, scalar=True,
                    hint="for lambda < 0 (a top spun the other way) use -lam and change the sign of D0, D1")
    a, R = top.alpha, top.R
    d1 = float(d_of_z(top, 1.0))
    dm1 = float(d_of_z(top, -1.0))
    D0 = lam * np.sqrt(d1) / (R * (1.0 - a))
    D1 = -lam * np.sqrt(dm1) / (R * (1.0 + a))
    mgR = top.m * top.g * R
    E0 = lam**2 / (2 * R**2 * top.I3 * (1 - a) ** 2) + mgR * (1 - a)
    E1 = lam**2 / (2 * R**2 * top.I3 * (1 + a) ** 2) + mgR * (1 + a)
    return BoundaryValues(lam=lam, D0=float(D0), D1=float(D1), E0=float(E0), E1=float(E1))
