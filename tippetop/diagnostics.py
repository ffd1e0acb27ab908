"""Diagnostics of a run: the METT residual along a run (``mett_residual``), the paper's printed rates
d/dt D and d/dt E~ of Section 3 (``printed_rates``) and their check against the run (``rate_check``,
:class:`RateCheck`). Each reads the fields of :mod:`tippetop.runs` it names.

They take a run, so they live above ``dynamics`` and ``potential`` (which is the potential alone and
imports no run code); ``import tippetop`` star-imports them, so ``tippetop.rate_check`` etc. work.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .dynamics import rhs
from .integrals import d_of_z
from .mett import g_of_z, potential
from .runs import GlidingRun, SampledRun, check_run
from .validate import MAX_MAGNITUDE, ArgumentError, reals

__all__ = ["RateCheck", "mett_residual", "printed_rates", "rate_check"]

FloatArray = NDArray[np.float64]


#: the fields each function reads from its run (:func:`tippetop.runs.check_run` checks them)
_RESIDUAL_FIELDS = ("top", "theta", "theta_dot", "jellett", "routh", "modified_energy")
_RATES_FIELDS = ("top", "mu", "theta", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y", "state")
_CHECK_FIELDS = ("t", "routh", "modified_energy")


def mett_residual(traj: SampledRun) -> FloatArray:
    """E~(t) - g(cos theta) theta_dot^2 - V(cos theta, D(t), lambda(t)) along a run (the METT of Section 3),
    each sample with its own D(t) = routh and lambda(t) = jellett. A run with lambda < 0 (omega3(0) < 0)
    is evaluated through the mirror symmetry V(z, -D, -lambda) = V(z, D, lambda) (see :func:`potential`).

    Parameters
    ----------
    traj : SampledRun
        The run: one with the fields ``top``, ``theta``, ``theta_dot``, ``jellett``, ``routh``,
        ``modified_energy`` (any :class:`~tippetop.runs.SampledRun`).

    Returns
    -------
    numpy.ndarray
        The residual (J) at each sample.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_run(traj, _RESIDUAL_FIELDS)
    z = np.cos(traj.theta)
    top = traj.top
    s = np.where(traj.jellett < 0, -1.0, 1.0)
    V = potential(top, z, s * traj.routh, s * traj.jellett)
    return traj.modified_energy - g_of_z(top, z) * traj.theta_dot**2 - V


def printed_rates(traj: GlidingRun) -> tuple[FloatArray, FloatArray]:
    """The right-hand sides the paper prints for d/dt D and d/dt E~ (Section 3), along a run:
    gamma m R sin(theta)/sqrt(d(cos theta)) (phi_dot nu_x + nu_y') and m v_A'.(omega x a), with
    v_A' = (nu_x' - phi_dot nu_y) x-hat + (nu_y' + phi_dot nu_x) y-hat and nu_x', nu_y' from the
    run's equations of motion under its friction law ``friction``: (nu_x3), (nu_y3) for the viscous
    law; for Coulomb's, the same with mu / |v_A| in place of mu while the top glides, and
    nu_x' = nu_y' = 0 (so both rates vanish) while it rolls. The two printed rates follow from the
    Newton-Euler equations with any friction force in the plane of the table, so they hold under
    either law.

    Parameters
    ----------
    traj : GlidingRun
        The run: one with the fields ``top``, ``mu``, ``theta``, ``theta_dot``, ``phi_dot``, ``omega3``,
        ``nu_x``, ``nu_y`` and the Euler-angle ``state`` (7, n) of :class:`~tippetop.Trajectory`, whose
        rates the equations of motion give; its friction law is its field ``friction`` ("viscous" or
        "coulomb"; a run without the field is taken as viscous).

    Returns
    -------
    dD_dt : numpy.ndarray
        The printed dD/dt at each sample (kg m^2/s^2).
    dE_dt : numpy.ndarray
        The printed dE~/dt at each sample (W).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_run(traj, _RATES_FIELDS)
    top = traj.top
    Y = traj.state
    friction = getattr(traj, "friction", "viscous")
    rates = np.array([rhs(top, traj.mu, Y[:, i], friction)[0] for i in range(Y.shape[1])]).T
    nx_dot, ny_dot = rates[5], rates[6]
    th, thd, phd, w3, nx, ny = traj.theta, traj.theta_dot, traj.phi_dot, traj.omega3, traj.nu_x, traj.nu_y
    s, c = np.sin(th), np.cos(th)
    R, a = top.R, top.alpha
    vy_dot = ny_dot + phd * nx
    vx_dot = nx_dot - phd * ny
    dD = top.gamma * top.m * R * s / np.sqrt(d_of_z(top, c)) * vy_dot
    # omega x a = (th_dot R (alpha - c), R s (omega3 + phi_dot (alpha - c)), -th_dot R s) in (1, 2, 3);
    # x-hat = cos th 1-hat + sin th 3-hat, y-hat = 2-hat
    dE = top.m * (vx_dot * thd * R * (a * c - 1) + vy_dot * R * s * (w3 + phd * (a - c)))
    return dD, dE


@dataclass(frozen=True)
class RateCheck:
    """Relative discrepancies between D(t), E~(t) of a run and the printed d/dt D, d/dt E~
    (:func:`printed_rates`): ``deriv_*`` compares a five-point central difference of the samples
    with the printed rate (relative to max |rate|); ``integral_*`` compares D(t) - D(0) and
    E~(t) - E~(0) with the cumulative Simpson integral of the printed rate (relative to the range of
    D and E~). Both are limited by the sampling step h: O(h^4) errors.

    Parameters
    ----------
    deriv_D : float
        Central differences of D vs the printed dD/dt, relative.
    deriv_E : float
        Central differences of E~ vs the printed dE~/dt, relative.
    integral_D : float
        D(t) - D(0) vs the integral of the printed rate, relative.
    integral_E : float
        E~(t) - E~(0) vs the integral of the printed rate, relative.
    """

    deriv_D: float
    deriv_E: float
    integral_D: float
    integral_E: float


def rate_check(traj: SampledRun, rates: tuple[FloatArray, FloatArray] | None = None) -> RateCheck:
    """:class:`RateCheck` of a run sampled at a uniform step (``simulate``'s ``dt_out``), for the printed
    rates or for the given ``rates`` (dD/dt, dE~/dt) arrays (e.g. a deliberately wrong formula).

    Parameters
    ----------
    traj : SampledRun
        The run: one with the fields ``t``, ``routh``, ``modified_energy``, and those of
        :func:`printed_rates` when ``rates`` is None.
    rates : tuple of numpy.ndarray, optional
        (dD/dt, dE~/dt) arrays of the run's length (default the printed rates); None or a pair (dD/dt, dE~/dt)
        of arrays of the run's length.

    Returns
    -------
    RateCheck
        The discrepancies.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    from scipy.integrate import cumulative_simpson

    check_run(traj, _CHECK_FIELDS if rates is not None else _RATES_FIELDS + _CHECK_FIELDS)
    t = traj.t
    if t.size < 9:
        raise ValueError(f"rate_check needs at least 9 samples; got {t.size}")
    h = np.diff(t)
    if not np.allclose(h, h[0], rtol=1e-9, atol=0):
        raise ValueError("rate_check needs uniformly sampled times (simulate with t_end a multiple of dt_out)")
    h0 = float(h[0])
    if rates is not None:
        if not (isinstance(rates, tuple | list) and len(rates) == 2):
            raise ArgumentError("rates", "None or a pair (dD/dt, dE~/dt) of arrays of the run's length", rates)
        rates = tuple(reals("rates", r, -MAX_MAGNITUDE, MAX_MAGNITUDE) for r in rates)
        if any(r.shape != t.shape for r in rates):
            raise ArgumentError("rates", f"a pair of arrays of shape {t.shape}", [r.shape for r in rates])
    dD, dE = printed_rates(traj) if rates is None else rates

    def d5(y):
        return (y[:-4] - 8 * y[1:-3] + 8 * y[3:-1] - y[4:]) / (12 * h0)

    out = []
    for y, r in ((traj.routh, dD), (traj.modified_energy, dE)):
        out.append(float(np.max(np.abs(d5(y) - r[2:-2])) / np.max(np.abs(r))))
    for y, r in ((traj.routh, dD), (traj.modified_energy, dE)):
        integral = cumulative_simpson(r, x=t, initial=0.0)
        out.append(float(np.max(np.abs(y - y[0] - integral)) / np.ptp(y)))
    return RateCheck(*out)
