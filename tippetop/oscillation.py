"""Section 5: the oscillation of theta(t) within the deforming potential V(cos theta, D(t), lambda).

The METT (METTsection5) and its dynamical system (dyn_sys_theta) for frozen D and E~; along a
simulated run, the nutational band theta_-(t) <= theta(t) <= theta_+(t) cut out of the potential
by V(cos theta_pm, D(t), lambda) = E~(t), the METT residual, the sign changes of theta_dot, and
measures of the inversion time, with the runs of Fig. 3 (quadplot) and scans over mu and
lambda/lambda_thres.

Definitions of the measured times, all located on the integrator's dense output (the run's own
7th-order interpolant, :class:`tippetop.DenseOutput`), to float resolution in t on the interpolant
and to the integrator's accuracy against the exact solution; sampled output is for plotting only:

* ``t_min``: the time of the lowest minimum of theta (a located zero of theta_dot) before theta
  first reaches pi/2, where theta "starts to rise" (t = 0 if theta is lowest there);
* ``t_D0``: the first time D(t) <= D0: the minimiser arccos z_min(D(t), lambda) of the potential
  is then at the north pole, and it moves south afterwards (0 if D(0) <= D0);
* ``t_half``: the first time theta(t) >= pi/2;
* ``t_inverted``: the first time theta(t) >= pi - margin (``margin`` = 0.1 rad by default, the
  mirror image of theta(0) = 0.1 rad of Fig. 3);
* ``duration = t_inverted - t_min``: the time of inversion "from the moment when theta(t) starts
  to rise" of Section 5; ``duration_D0 = t_inverted - t_D0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from itertools import pairwise

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .dynamics import RunSettings, SimulationError, Start, Trajectory, check_mu, simulate
from .integrals import boundary_values, routh
from .mett import g_of_z, potential, potential_dz, turning_points, z_min
from .model import TippeTop, check_top
from .runs import DenseRun, SampledRun, check_run
from .validate import MAX_MAGNITUDE, MAX_RUN_SAMPLES, ArgumentError, integer, real, reals

__all__ = [
    "BAND_ROUNDOFF",
    "FIG3_MU",
    "FIG3_OMEGA3",
    "FIG3_THETA0",
    "FIG3_T_END",
    "InversionRow",
    "InversionTimes",
    "NotInverted",
    "Orbit",
    "band_at",
    "band_crossing",
    "band_violation",
    "closed_orbit",
    "dyn_sys_theta",
    "figure3_runs",
    "g_dz",
    "g_rational_symbolic",
    "inversion_scan",
    "inversion_times",
    "mett_energy",
    "mett_symbolic",
    "nutational_band",
    "omega3_for_lambda",
    "relative_mett_residual",
    "run_lambda",
    "simulate_until_inverted",
    "states_at",
    "theta_dot_sign_changes",
    "theta_dot_zeros",
]

FloatArray = NDArray[np.float64]

#: Fig. 3 (quadplot): mu, theta(0) and the end of the plotted time span (seconds).
FIG3_MU = 0.3
FIG3_THETA0 = 0.1
FIG3_T_END = 12.0
#: omega3(0) of Fig. 3: Example 1's top (plots a, b) and Cohen's (plots c, d), in rad/s.
FIG3_OMEGA3 = {"example1": 155.0, "cohen": 100.0}
#: the longest run (s) that simulate_until_inverted, inversion_scan and figure3_runs accept
T_MAX_LIMIT = 1e4
#: the most runs one inversion_scan may ask for
MAX_RUNS = 10_000


# --------------------------------------------------------------------------- frozen D, E~
def _check_theta(theta: ArrayLike, name: str = "theta") -> FloatArray:
    return reals(name, theta, 0.0, math.pi, lo_open=True, hi_open=True)


def _z_of_theta(theta: FloatArray) -> FloatArray:
    """z = cos(theta), refusing a theta so close to a pole that cos(theta) rounds to +-1 (within ~1.1e-8
    rad of 0 or pi), where V(z, D, lambda) is not defined."""
    z = np.cos(theta)
    if np.any(np.abs(z) >= 1.0):
        bad = np.ravel(theta)[np.ravel(np.abs(z) >= 1.0)][0]
        raise ArgumentError("theta", "in (0, pi) and at least ~1.1e-8 rad from the poles (cos(theta) = +-1 "
                            "in float64 there)", float(bad))
    return z


#: the fields each function reads from its run (:func:`tippetop.runs.check_run` checks them)
_BAND_FIELDS = ("top", "t", "theta", "jellett", "routh", "modified_energy")
_RESIDUAL_FIELDS = ("top", "theta", "theta_dot", "jellett", "routh", "modified_energy")
_STATES_FIELDS = ("top", "mu", "t", "info", "at")
_TIMES_FIELDS = ("top", "t", "theta", "jellett", "routh", "at", "locate", "extrema")


def g_dz(top: TippeTop) -> float:
    """g'(z) = -I3 sigma alpha, the (constant) derivative of g(z) of (MErTT3) used in (dyn_sys_theta).

    Parameters
    ----------
    top : TippeTop
        The top.

    Returns
    -------
    float
        g'(z), kg m^2.

    Raises
    ------
    ValueError
        ``top`` is not a :class:`~tippetop.TippeTop`.
    """
    check_top(top)
    return -top.I3 * top.sigma * top.alpha


def mett_energy(top: TippeTop, theta: ArrayLike, y: ArrayLike, D: ArrayLike, lam: float) -> FloatArray:
    """E~ = g(cos theta) y^2 + V(cos theta, D, lambda), the integral (METTsection5) of (dyn_sys_theta).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination in (0, pi), rad, at least ~1.1e-8 rad from the poles.
    y : array_like
        theta_dot, rad/s.
    D : array_like
        Routh's integral D.
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    numpy.ndarray
        E~, broadcast over ``theta``, ``y`` and ``D``.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    check_top(top)
    theta = _check_theta(theta)
    y = reals("y", y, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    z = _z_of_theta(theta)
    return g_of_z(top, z) * np.asarray(y, dtype=float) ** 2 + potential(top, z, D, lam)


def dyn_sys_theta(
    top: TippeTop, theta: ArrayLike, y: ArrayLike, D: ArrayLike, lam: float
) -> tuple[FloatArray, FloatArray]:
    """(theta_dot, y_dot) of (dyn_sys_theta) for frozen D and lambda, vectorised:
    theta_dot = y, y_dot = sin(theta) (g'(z) y^2 + V_z(z, D, lambda)) / (2 g(z)), z = cos(theta).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination in (0, pi), rad, at least ~1.1e-8 rad from the poles.
    y : array_like
        theta_dot, rad/s.
    D : array_like
        Routh's integral D, frozen.
    lam : float
        Jellett's integral lambda > 0.

    Returns
    -------
    theta_dot, y_dot : numpy.ndarray
        The right-hand side, broadcast over ``theta``, ``y`` and ``D``.

    Raises
    ------
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    check_top(top)
    theta = _check_theta(theta)
    y = reals("y", y, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    y = np.asarray(y, dtype=float)
    z = _z_of_theta(theta)
    ydot = np.sin(theta) * (g_dz(top) * y * y + potential_dz(top, z, D, lam)) / (2.0 * g_of_z(top, z))
    return np.broadcast_to(y, ydot.shape).copy(), ydot


@dataclass(frozen=True)
class Orbit:
    """One closed orbit of (dyn_sys_theta) at frozen ``D``, ``lam``, energy ``E_tilde``: samples
    ``t, theta, y`` over one period ``period``, from the turning angle ``theta_minus`` round to it.

    Parameters
    ----------
    D : float
        Routh's integral D, frozen.
    lam : float
        Jellett's integral lambda, frozen.
    E_tilde : float
        The modified energy E~.
    theta_minus, theta_plus : float
        The turning angles arccos z2 and arccos z1, rad.
    period : float
        The period, s.
    t : numpy.ndarray
        Sample times from 0 to ``period``, s.
    theta : numpy.ndarray
        theta at the samples, rad.
    y : numpy.ndarray
        y = theta_dot at the samples, rad/s.
    """

    D: float
    lam: float
    E_tilde: float
    theta_minus: float
    theta_plus: float
    period: float
    t: FloatArray
    theta: FloatArray
    y: FloatArray


def closed_orbit(
    top: TippeTop, D: float, lam: float, E_tilde: float, *, n: int = 400, rtol: float = 1e-12
) -> Orbit:
    """The periodic solution of (dyn_sys_theta) with energy E~ (METTsection5) at frozen D, lambda.

    Starts at the turning angle theta_- = arccos z2 (y = 0), integrates (DOP853) to the second zero
    of y, i.e. one full period, and resamples it at ``n`` equal steps. Raises ``ValueError`` when
    E~ <= V(z_min, D, lambda) (no orbit) or for bad input.

    Parameters
    ----------
    top : TippeTop
        The top.
    D : float
        Routh's integral D, frozen.
    lam : float
        Jellett's integral lambda > 0.
    E_tilde : float
        The modified energy E~.
    n : int, optional
        Number of samples of the period, in [3, 10**6] (default 400).
    rtol : float, optional
        Relative tolerance of the DOP853 run, in [1e-14, 1e-3] (default 1e-12).

    Returns
    -------
    Orbit
        The orbit, sampled at ``n`` equal steps over one period.

    Raises
    ------
    ValueError
        No orbit (E~ <= V(z_min, D, lambda)), no full period found, or bad input.
    """
    check_top(top)
    D = real("D", D, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    E_tilde = real("E_tilde", E_tilde, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    n = integer("n", n, 3, 10**6)
    rtol = real("rtol", rtol, 1e-14, 1e-3)
    z1, z2 = turning_points(top, E_tilde, D, lam)
    th_m, th_p = float(np.arccos(z2)), float(np.arccos(z1))

    def f(_t, s):
        a, b = dyn_sys_theta(top, s[0], s[1], D, lam)
        return [float(a), float(b)]

    def y_zero(_t, s):
        return s[1]

    # A time scale: crossing [theta_-, theta_+] at the speed at its midpoint; the run stops at the
    # third zero of y (the one at t = 0 may or may not be reported), so the horizon is only a cap.
    mid = np.cos(0.5 * (th_m + th_p))
    speed = math.sqrt(max(E_tilde - float(potential(top, mid, D, lam)), 0.0) / float(g_of_z(top, mid)))
    horizon = 1e3 * (th_p - th_m) / max(speed, 1e-300) + 1.0
    y_zero.terminal = 3
    from scipy.integrate import solve_ivp  # here, not at the top: importing tippetop loads no scipy.integrate

    sol = solve_ivp(f, (0.0, horizon), [th_m, 0.0], method="DOP853", rtol=rtol, atol=1e-14,
                    events=y_zero, dense_output=True)
    ev = sol.t_events[0]
    ev = ev[ev > 1e-9 * horizon]
    if ev.size < 2:
        raise ValueError(f"closed_orbit: no full period found within {horizon:.3g} s (D={D!r}, E_tilde={E_tilde!r})")
    period = float(ev[1])
    t = np.linspace(0.0, period, n)
    th, y = sol.sol(t)
    return Orbit(D=D, lam=float(lam), E_tilde=E_tilde, theta_minus=th_m, theta_plus=th_p, period=period,
                 t=t, theta=th, y=y)


def mett_symbolic():
    """:func:`tippetop.symbolic.oscillation.mett_symbolic`: the SymPy certificate for (METTsection5) and
    (dyn_sys_theta), ``(dE_dt, theta_ddot_from_mett, theta_ddot_paper)``; imported on the first call,
    so that ``import tippetop`` does not load SymPy.

    Returns
    -------
    tuple
        ``(dE_dt, theta_ddot_from_mett, theta_ddot_paper)``, SymPy expressions.
    """
    from .symbolic.oscillation import mett_symbolic

    return mett_symbolic()


def g_rational_symbolic():
    """:func:`tippetop.symbolic.oscillation.g_rational_symbolic`: the SymPy pair g(z) of (MErTT3) for a
    rational top and Section 5's g(z), with the difference of g'(z) from -I3 sigma alpha; imported on the
    first call, so that ``import tippetop`` does not load SymPy.

    Returns
    -------
    tuple
        The SymPy pair of g(z) and the difference of g'(z) from -I3 sigma alpha.
    """
    from .symbolic.oscillation import g_rational_symbolic

    return g_rational_symbolic()


# --------------------------------------------------------------------------- along a run
def _lam(traj: SampledRun) -> float:
    """Jellett's lambda of the run at t = 0, with its sign."""
    return float(check_run(traj, ("jellett",)).jellett[0])


def _mirror(traj: SampledRun) -> float:
    """-1 for a run with lambda < 0 (omega3(0) < 0: a top spun the other way), else +1.

    Such a run is the mirror image of one with lambda > 0: (phi_dot, omega3, nu_y) -> -(phi_dot, omega3,
    nu_y) takes the equations of motion into themselves and (D, lambda) into (-D, -lambda), and
    V(z, -D, -lambda) = V(z, D, lambda). The functions of this module evaluate V, z_min and the
    turning points at (sign D, sign lambda), so they take either sign."""
    return -1.0 if _lam(traj) < 0 else 1.0


#: Round-off allowance for E~ - V(z_min) (relative to the size of V's terms, over sin^2 theta_min):
#: the METT residual of the runs is < 10 eps / sin^2 theta (see the chapter), so 1e-12 is generous.
BAND_ROUNDOFF = 1e-12


def _potential_per_sample(top: TippeTop, z: FloatArray, traj: SampledRun) -> FloatArray:
    """V(z_i, D_i, lambda_i) with the run's own lambda_i at each sample: V - m g R (1 - alpha z) is
    homogeneous of degree 2 in (D, lambda), so it is m g R (1 - alpha z) + s^2 (V(z, D/s, lambda_0)
    - m g R (1 - alpha z)) with s = lambda_i / lambda_0."""
    lam0, sg = _lam(traj), _mirror(traj)
    s = traj.jellett / lam0
    grav = top.m * top.g * top.R * (1.0 - top.alpha * z)
    return grav + s * s * (potential(top, z, sg * traj.routh / s, sg * lam0) - grav)


def nutational_band(traj: SampledRun) -> tuple[FloatArray, FloatArray]:
    """(theta_minus(t), theta_plus(t)): the turning angles with V(cos theta_pm, D(t), lambda) = E~(t)
    (Section 5), along a run, with lambda = the run's Jellett integral at t = 0.

    theta_- = arccos z2 <= theta_+ = arccos z1 with z1 < z2 from :func:`turning_points`. Where
    E~(t) <= V(z_min, D(t), lambda) (the state sits at the bottom of the potential, and round-off or
    the integrator's drift of lambda puts E~ a hair below) both are arccos z_min. Raises
    ``ValueError`` if E~(t) lies below V(z_min, D(t), lambda(t)), with lambda(t) the sample's own,
    by more than round-off: ``BAND_ROUNDOFF`` times the size of V's terms over sin^2 theta_min.
    A run with lambda < 0 is evaluated at (-D, -lambda) (the mirror symmetry, see ``_mirror``).

    Parameters
    ----------
    traj : SampledRun
        A run with the fields ``top``, ``t``, ``theta``, ``jellett``, ``routh``, ``modified_energy``
        (any :class:`~tippetop.runs.SampledRun`: a Trajectory, VectorTrajectory, RollingTrajectory, MujocoRun).

    Returns
    -------
    theta_minus, theta_plus : numpy.ndarray
        The turning angles at each sample, rad.

    Raises
    ------
    ValueError
        E~(t) below V(z_min, D(t), lambda(t)) beyond round-off, or ``traj`` is not a run.
    """
    check_run(traj, _BAND_FIELDS)
    sg = _mirror(traj)
    top, lam = traj.top, sg * _lam(traj)
    E, D = traj.modified_energy, sg * traj.routh
    zm = z_min(top, D, lam)
    # Round-off in E~ - V: relative to the size of the terms of V, and amplified by 1/(1 - z^2) near
    # the poles (1 - z^2 is computed from z = cos theta).
    scale = np.abs(E) + top.m * top.g * top.R * (1 + top.alpha) + (D**2 + top.sigma * lam**2 / top.R**2) / (2 * top.I1)
    tol = BAND_ROUNDOFF * scale / np.minimum(1.0, (1 - zm) * (1 + zm))
    true_gap = E - _potential_per_sample(top, zm, traj)
    if np.any(true_gap < -tol):
        i = int(np.argmax(true_gap < -tol))
        raise ValueError(
            f"E~(t) < V(z_min, D(t), lambda(t)) beyond round-off at t={float(traj.t[i])!r}: "
            f"E~ - V_min = {float(true_gap[i])!r}; not a state of the METT"
        )
    gap = E - potential(top, zm, D, lam)
    th_m = np.arccos(zm)
    th_p = th_m.copy()
    ok = gap > 0
    if np.any(ok):
        z1, z2 = turning_points(top, E[ok], D[ok], lam, zm=zm[ok])
        th_m[ok], th_p[ok] = np.arccos(z2), np.arccos(z1)
    return th_m, th_p


def band_violation(traj: SampledRun, band: tuple[FloatArray, FloatArray] | None = None) -> float:
    """The largest distance (rad) by which theta(t) leaves the band [theta_-(t), theta_+(t)]
    (<= 0 when theta(t) is inside at every sample).

    Parameters
    ----------
    traj : SampledRun
        A run with the fields of :func:`nutational_band` (any :class:`~tippetop.runs.SampledRun`), or
        only ``theta`` when ``band`` is given.
    band : tuple of numpy.ndarray, optional
        Its band (theta_minus, theta_plus) from :func:`nutational_band`; computed if None.

    Returns
    -------
    float
        The largest distance, rad.

    Raises
    ------
    ValueError
        ``traj`` is not a run or ``band`` is not a pair of arrays.
    """
    check_run(traj, _BAND_FIELDS if band is None else ("theta",))
    if band is not None:
        if not (isinstance(band, tuple | list) and len(band) == 2):
            raise ArgumentError("band", "None or the pair (theta_minus, theta_plus) of nutational_band", band)
        band = tuple(reals("band", b_, -MAX_MAGNITUDE, MAX_MAGNITUDE) for b_ in band)
        if any(b_.shape != np.shape(traj.theta) for b_ in band):
            raise ArgumentError("band", f"a pair of arrays of the run's shape {np.shape(traj.theta)}",
                                [b_.shape for b_ in band])
    th_m, th_p = nutational_band(traj) if band is None else band
    return float(np.max(np.maximum(th_m - traj.theta, traj.theta - th_p)))


def relative_mett_residual(traj: SampledRun, *, lam_per_sample: bool = True) -> FloatArray:
    """(g(cos theta) theta_dot^2 + V(cos theta, D(t), lambda) - E~(t)) / E~(t) along a run: the
    relative residual of the METT (METTsection5) with the run's D(t) and E~(t).

    With ``lam_per_sample`` (default) lambda is the run's Jellett integral at each sample, and since
    the METT is an algebraic identity in the state this is round-off. V - m g R (1 - alpha z) is
    homogeneous of degree 2 in (D, lambda), so V(z, D_i, lambda_i) is evaluated as
    m g R (1 - alpha z) + s_i^2 (V(z, D_i / s_i, lambda_0) - m g R (1 - alpha z)), s_i = lambda_i/lambda_0.
    With ``lam_per_sample=False`` lambda is its value at t = 0, and the residual also carries the
    integrator's drift of lambda (it is conserved only by the exact flow).

    Parameters
    ----------
    traj : SampledRun
        A run with the fields ``top``, ``theta``, ``theta_dot``, ``jellett``, ``routh``, ``modified_energy``
        (any :class:`~tippetop.runs.SampledRun`).
    lam_per_sample : bool, optional
        Use each sample's own lambda (default True).

    Returns
    -------
    numpy.ndarray
        The relative residual at each sample.

    Raises
    ------
    ValueError
        ``traj`` is not a run, or ``lam_per_sample`` is not a bool.
    """
    sg = _mirror(check_run(traj, _RESIDUAL_FIELDS))
    top = traj.top
    z = np.cos(_check_theta(traj.theta))
    if not isinstance(lam_per_sample, bool | np.bool_):
        raise ArgumentError("lam_per_sample", "True or False", lam_per_sample)
    V = _potential_per_sample(top, z, traj) if lam_per_sample else potential(top, z, sg * traj.routh,
                                                                              sg * _lam(traj))
    E = g_of_z(top, z) * traj.theta_dot**2 + V
    return (E - traj.modified_energy) / traj.modified_energy


def theta_dot_sign_changes(traj: DenseRun, t_span: tuple[float, float] | None = None) -> int:
    """The number of sign changes of theta_dot(t) in ``t_span`` (default the whole run), located on
    the dense output (an exact zero at the start, such as theta_dot(0) = 0 of Fig. 3, is not a
    change): Section 5's measure of an oscillatory theta(t).

    Parameters
    ----------
    traj : DenseRun
        A run with the method ``locate`` of the dense output (a :class:`~tippetop.Trajectory` of
        :func:`~tippetop.simulate`; see :class:`~tippetop.runs.DenseRun`).
    t_span : tuple of float, optional
        (t0, t1) with t0 <= t1, s (default the whole run).

    Returns
    -------
    int
        The number of sign changes.

    Raises
    ------
    ValueError
        ``traj`` is not a run or ``t_span`` is not a pair (t0, t1) with t0 <= t1.
    """
    return int(theta_dot_zeros(traj, t_span).size)


def theta_dot_zeros(traj: DenseRun, t_span: tuple[float, float] | None = None) -> FloatArray:
    """The times of the sign changes of theta_dot (the turning times of theta: maxima and minima),
    located on the run's dense output; consecutive differences are the passing times of Section 5.

    Parameters
    ----------
    traj : DenseRun
        A run with the method ``locate`` of the dense output (a :class:`~tippetop.Trajectory` of
        :func:`~tippetop.simulate`; see :class:`~tippetop.runs.DenseRun`).
    t_span : tuple of float, optional
        (t0, t1) with t0 <= t1, s (default the whole run).

    Returns
    -------
    numpy.ndarray
        The located times, s, increasing.

    Raises
    ------
    ValueError
        ``traj`` is not a run or ``t_span`` is not a pair (t0, t1) with t0 <= t1.
    """
    check_run(traj, ("locate",))
    if t_span is not None:
        span = reals("t_span", t_span, -MAX_MAGNITUDE, MAX_MAGNITUDE)
        if span.shape != (2,) or not span[0] <= span[1]:
            raise ArgumentError("t_span", "a pair (t0, t1) with t0 <= t1", t_span)
        t_span = (float(span[0]), float(span[1]))
    return traj.locate("theta_dot", 0.0, 0, t_span)


def states_at(traj: DenseRun, t: ArrayLike) -> Trajectory:
    """A :class:`Trajectory` of the run's states at the times ``t`` (from its dense output), with
    their integrals: for quantities at located times (the band at the turning times, say). It keeps the
    run's ``top``, ``mu``, ``info``, friction law ``friction`` (so its g_n is the run's law's) and
    dense output ``dense``.

    Parameters
    ----------
    traj : DenseRun
        A run with the fields ``top``, ``mu``, ``t``, ``info`` and the dense output's ``at`` (a
        :class:`~tippetop.Trajectory` of :func:`~tippetop.simulate`; see :class:`~tippetop.runs.DenseRun`);
        a run without the fields ``friction`` and ``dense`` is taken as a viscous run, and the result
        then has no dense output.
    t : array_like
        One or more times in the run, s.

    Returns
    -------
    Trajectory
        The states at ``t``, under the run's friction law, with the run's dense output.

    Raises
    ------
    ValueError
        ``traj`` is not a run, or a time outside it.
    """
    check_run(traj, _STATES_FIELDS)
    t = np.atleast_1d(reals("t", t, float(traj.t[0]), float(traj.t[-1]), hint="t must lie in the run"))
    if t.size == 0:
        raise ArgumentError("t", "one or more times in the run", t)
    return Trajectory.from_states(traj.top, traj.mu, t, traj.at(t), traj.info, dense=getattr(traj, "dense", None),
                                  friction=getattr(traj, "friction", "viscous"))


def band_at(traj: DenseRun, band: tuple[FloatArray, FloatArray] | None, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(theta_-, theta_+) at the times ``t``, from the run's states there (dense output); ``band``
    is accepted for symmetry with the sampled functions and ignored (the band at located times is
    computed from the located states, not interpolated).

    Parameters
    ----------
    traj : DenseRun
        A run with the fields of :func:`states_at`.
    band : tuple of numpy.ndarray or None
        Ignored.
    t : array_like
        One or more times in the run, s.

    Returns
    -------
    theta_minus, theta_plus : numpy.ndarray
        The turning angles at ``t``, rad.

    Raises
    ------
    ValueError
        ``traj`` is not a run, or a time outside it (see :func:`nutational_band` for the others).
    """
    del band
    return nutational_band(states_at(traj, t))


def band_crossing(
    traj: DenseRun, band: tuple[FloatArray, FloatArray] | None, edges: ArrayLike
) -> list[tuple[float | None, float | None, float | None, int]]:
    """How much of the band theta(t) crosses per half-nutation: for each window [edges[k], edges[k+1])
    the (median, min, max, count) over the half-nutations starting in it of
    |theta(t_{j+1}) - theta(t_j)| / (theta_+(t_j) - theta_-(t_j)), t_j the zeros of theta_dot, all
    located on the dense output (``band``, the sampled band, is not used and may be None).
    1 means the run crosses its instantaneous band exactly, as a frozen orbit would; a window
    without a half-nutation gives (None, None, None, 0). Half-nutations starting where the band has
    zero width (theta at the potential's minimum, e.g. after the inversion) are not counted.

    Parameters
    ----------
    traj : DenseRun
        A run with the fields of :func:`states_at` and ``locate`` (see :class:`~tippetop.runs.DenseRun`).
    band : tuple of numpy.ndarray or None
        The sampled band (not used).
    edges : array_like
        An increasing 1-d array of at least two times, s: the windows.

    Returns
    -------
    list of tuple
        (median, min, max, count) for each window.

    Raises
    ------
    ValueError
        ``traj`` is not a run, or ``edges`` is not an increasing 1-d array of at least two times.
    """
    check_run(traj, _STATES_FIELDS + ("locate",))
    edges = reals("edges", edges, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0):
        raise ValueError(f"edges must be an increasing 1-d array of >= 2 times; got edges={edges!r}")
    z = theta_dot_zeros(traj)
    at = states_at(traj, z)
    lo, hi = nutational_band(at) if band is None else band_at(traj, band, z)
    width = (hi - lo)[:-1]
    has_band = width > 0  # the band has no width where the state sits at the potential's minimum
    frac = np.abs(np.diff(at.theta)) / np.where(has_band, width, 1.0)
    out = []
    for a, b in pairwise(edges):
        sel = (z[:-1] >= a) & (z[:-1] < b) & has_band
        f = frac[sel]
        out.append((float(np.median(f)), float(f.min()), float(f.max()), int(f.size)) if f.size else
                   (None, None, None, 0))
    return out


@dataclass(frozen=True)
class InversionTimes:
    """Times (s) of an inverting run, defined in the module docstring: ``t_min`` (with
    ``theta_min`` = theta there), ``t_D0``, ``t_half``, ``t_inverted`` (for ``margin``),
    ``duration = t_inverted - t_min`` and ``duration_D0 = t_inverted - t_D0``.

    Parameters
    ----------
    t_min : float
        The time of the lowest minimum of theta before theta first reaches pi/2, s.
    theta_min : float
        theta at ``t_min``, rad.
    t_D0 : float
        The first time D(t) <= D0, s.
    t_half : float
        The first time theta(t) >= pi/2, s.
    t_inverted : float
        The first time theta(t) >= pi - ``margin``, s.
    margin : float
        The inversion level's distance from pi, rad.
    """

    t_min: float
    theta_min: float
    t_D0: float
    t_half: float
    t_inverted: float
    margin: float

    @property
    def duration(self) -> float:
        """t_inverted - t_min: the time of inversion from the moment theta(t) starts to rise."""
        return self.t_inverted - self.t_min

    @property
    def duration_D0(self) -> float:
        """t_inverted - t_D0."""
        return self.t_inverted - self.t_D0


def _first_up(traj: DenseRun, quantity: str, value: float) -> float | None:
    """The first located time ``quantity`` >= ``value`` (the start if it already is); None if never."""
    if float(getattr(traj, quantity)[0]) >= value:
        return float(traj.t[0])
    t = traj.locate(quantity, value, 1)
    return float(t[0]) if t.size else None


def _first_routh_below(traj: DenseRun, D0: float, sign: float = 1.0) -> float:
    """The first time sign D(t) <= D0 (t[0] if it holds at t = 0), D = I3 omega3 sqrt(d(cos theta))
    evaluated on the dense output: the first sample bracket is scanned at 64 sub-points, then Brent's
    method. ``sign`` = -1 measures a run with lambda < 0 through its mirror image."""
    from scipy.optimize import brentq

    D = sign * traj.routh
    if D[0] <= D0:
        return float(traj.t[0])
    idx = np.flatnonzero(D <= D0)
    if idx.size == 0:
        return math.nan
    top = traj.top

    def f(t):
        y = traj.at(t)
        return sign * float(routh(top, y[0], y[4])) - D0

    t_lo, t_hi = float(traj.t[idx[0] - 1]), float(traj.t[idx[0]])
    grid = np.linspace(t_lo, t_hi, 65)
    y = traj.at(grid)
    g = sign * routh(top, y[0], y[4]) - D0
    j = int(np.flatnonzero(g <= 0)[0])
    return float(brentq(f, grid[j - 1], grid[j], xtol=1e-15, rtol=4 * np.finfo(float).eps))


def _check_margin(margin: float) -> float:
    # below 1e-9 rad, pi - margin is pi to round-off (and the Euler angles are singular there)
    return real("margin", margin, 1e-9, 0.5 * math.pi, hi_open=True, hint="margin is in radians, < pi/2")


def inversion_times(traj: DenseRun, margin: float = 0.1) -> InversionTimes:
    """The inversion times of a run (module docstring): t_min, t_D0, t_half, t_inverted.

    Raises ``ValueError`` when the run does not invert, i.e. theta never reaches pi - margin.

    Both signs of lambda: a run with omega3(0) < 0 (lambda < 0) is the mirror image of the run with
    omega3(0) > 0 and the same theta(t), so t_D0 is the first time -D(t) <= -D0 with D0 that of the
    mirror's -lambda, and every time equals the mirror run's (checked to 1e-9 s in the test
    suite).

    Parameters
    ----------
    traj : DenseRun
        A run with the fields ``top``, ``t``, ``theta``, ``jellett``, ``routh`` and the dense output's
        ``at``, ``locate``, ``extrema`` (a :class:`~tippetop.Trajectory` of :func:`~tippetop.simulate`).
    margin : float, optional
        The inversion level is pi - ``margin``, ``margin`` in [1e-9, pi/2) rad (default 0.1).

    Returns
    -------
    InversionTimes
        The times.

    Raises
    ------
    ValueError
        The run does not invert, or bad input.
    """
    check_run(traj, _TIMES_FIELDS)
    margin = _check_margin(margin)
    t, th = traj.t, traj.theta
    t_inv = _first_up(traj, "theta", math.pi - margin)
    if t_inv is None:
        raise ValueError(
            f"the run does not invert: theta reaches at most {float(th.max())!r} < pi - margin = "
            f"{math.pi - margin!r} by t = {float(t[-1])!r} s (extend t_end or use simulate_until_inverted)"
        )
    t_half = _first_up(traj, "theta", 0.5 * math.pi)
    t_lows, th_lows = traj.extrema("min", (float(t[0]), t_half))
    cand_t = np.concatenate([[float(t[0])], t_lows])
    cand_th = np.concatenate([[float(th[0])], th_lows])
    i = int(np.argmin(cand_th))
    sg = _mirror(traj)
    D0 = boundary_values(traj.top, sg * _lam(traj)).D0
    t_D0 = _first_routh_below(traj, D0, sg)
    return InversionTimes(t_min=float(cand_t[i]), theta_min=float(cand_th[i]), t_D0=float(t_D0), t_half=float(t_half),
                          t_inverted=float(t_inv), margin=margin)


# --------------------------------------------------------------------------- runs


def check_run_settings(t_end: float, dt_out: object, rtol: object, atol: object) -> tuple[float, float, float]:
    """(dt_out, rtol, atol) checked for a run of ``t_end`` seconds by the simulators' one set of checks
    (:class:`tippetop.dynamics.RunSettings`): dt_out in (0, t_end] with at most
    :data:`~tippetop.validate.MAX_RUN_SAMPLES` = 10**6 samples, rtol in [2.2e-14, 1e-3] (100 machine
    epsilons), atol in (0, 1e-3]."""
    run = RunSettings(t_end, dt_out, rtol, atol, max_samples=MAX_RUN_SAMPLES)
    return run.dt_out, run.rtol, run.atol


def check_start_values(mu: object, theta0: object, omega3_0: object) -> tuple[float, float, float]:
    """(mu, theta0, omega3_0) checked by the simulators' one set of checks (:func:`tippetop.dynamics.check_mu`,
    :class:`tippetop.dynamics.Start`): mu in [0, 1e6], theta0 in (0, pi), |omega3_0| <= 1e6 rad/s (either
    sign; beyond 1e6 rad/s the integrator's round-off is reported as a loss of contact)."""
    start = Start(theta0, omega3_0)
    return check_mu(mu), start.theta0, start.omega3_0


class NotInverted(ValueError):
    """The run has not inverted by ``t_max`` (a ``ValueError``, as before)."""


def simulate_until_inverted(
    top: TippeTop,
    mu: float,
    theta0: float,
    omega3_0: float,
    *,
    margin: float = 0.1,
    chunk: float = 2.0,
    t_max: float = 80.0,
    dt_out: float = 1e-3,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> Trajectory:
    """A run of :func:`simulate` until theta >= pi - margin and then on to the end of the next whole
    ``chunk`` of seconds (the run ends at (ceil(t / chunk) + 1) chunk, t the first time theta reaches
    pi - margin, or at ``t_max``).

    The crossing is a terminal event of :func:`simulate` (``stop_theta``), located on the dense
    output; the run returned is then one integration from t = 0 (so it is exactly the
    :func:`simulate` run to that end time, with its dense output). Raises :class:`NotInverted` if theta
    has not reached pi - margin by ``t_max``, and :class:`SimulationError` (with the run so far) if
    the top loses contact or the integrator fails.

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        Friction coefficient in [0, 1e6].
    theta0 : float
        theta(0) in (0, pi), rad.
    omega3_0 : float
        omega3(0), rad/s (either sign).
    margin : float, optional
        The inversion level is pi - ``margin``, rad (default 0.1).
    chunk : float, optional
        The run ends at a whole number of chunks, in [1e-3, 1e4] s (default 2).
    t_max : float, optional
        The longest run, in (0, 1e4] s (default 80).
    dt_out : float, optional
        Output interval, s (default 1e-3).
    rtol : float, optional
        Relative tolerance (default 1e-10).
    atol : float, optional
        Absolute tolerance (default 1e-12).

    Returns
    -------
    Trajectory
        The run.

    Raises
    ------
    NotInverted
        theta has not reached pi - ``margin`` by ``t_max``.
    SimulationError
        The top loses contact or the integrator fails.
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    check_top(top)
    margin = _check_margin(margin)
    t_max = real("t_max", t_max, 0.0, T_MAX_LIMIT, lo_open=True, hint=f"runs longer than {T_MAX_LIMIT:g} s are not needed: "
                 "a tippe top inverts within seconds")
    chunk = real("chunk", chunk, 1e-3, T_MAX_LIMIT)
    mu, theta0, omega3_0 = check_start_values(mu, theta0, omega3_0)
    dt_out, rtol, atol = check_run_settings(min(chunk, t_max), dt_out, rtol, atol)
    level = math.pi - margin
    kw = {"dt_out": dt_out, "rtol": rtol, "atol": atol}
    if theta0 >= level:
        t_cross = 0.0
    else:
        first = simulate(top, mu, theta0, omega3_0, t_max, stop_theta=level, **kw)  # dense: a stop is located
        if "stopped" not in first.info:
            raise NotInverted(
                f"the run does not invert by t_max={t_max!r} s: theta reaches at most {float(first.theta.max())!r} "
                f"< pi - margin = {level!r}"
            )
        t_cross = float(first.t[-1])
    t_end = min(t_max, (math.ceil(t_cross / chunk) + 1) * chunk) if t_cross > 0 else min(t_max, chunk)
    return simulate(top, mu, theta0, omega3_0, t_end, **kw)


def omega3_for_lambda(top: TippeTop, lam: float, theta0: float) -> float:
    """omega3(0) giving Jellett's integral ``lam`` at theta(0) = ``theta0`` with phi_dot(0) = 0:
    lam = R I3 omega3 (cos theta0 - alpha). Needs cos theta0 > alpha (else lambda and omega3 have
    opposite signs). Either sign of lambda: a negative one gives omega3(0) < 0, a top spun the other way.

    Parameters
    ----------
    top : TippeTop
        The top.
    lam : float
        Jellett's integral lambda, either sign.
    theta0 : float
        theta(0) in (0, pi) with cos theta0 > alpha, rad.

    Returns
    -------
    float
        omega3(0), rad/s.

    Raises
    ------
    ValueError
        cos theta0 <= alpha, or bad input.
    """
    check_top(top)
    lam = real("lam", lam, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    theta0 = real("theta0", theta0, 0.0, math.pi, lo_open=True, hi_open=True)
    c = math.cos(theta0) - top.alpha
    if not c > 0:
        raise ValueError(
            f"theta0 must satisfy cos(theta0) > alpha = {top.alpha!r} (lambda > 0 with phi_dot(0) = 0), "
            f"i.e. theta0 < {math.acos(top.alpha)!r}; got theta0={theta0!r}"
        )
    return lam / (top.R * top.I3 * c)


@dataclass(frozen=True)
class InversionRow:
    """One run of a scan: ``mu``, ``omega3_0``, ``lam_ratio`` = lambda/lambda_thres, and either
    ``times`` (an inverting run) or ``lost_contact_at`` / ``theta_at_loss`` (the run stopped first:
    g_n reached 0, or another :class:`SimulationError`). ``outcome`` says which: "inverted",
    "not inverted by t_max", or the stop reason of the SimulationError (e.g. "contact").

    Parameters
    ----------
    mu : float
        The run's friction coefficient, s/m.
    omega3_0 : float
        The run's initial spin, rad/s.
    lam_ratio : float
        lambda/lambda_thres of the run.
    times : InversionTimes or None
        The inversion times of an inverting run (None otherwise).
    lost_contact_at : float, optional
        The time at which the run stopped, s (None for a run that did not stop).
    theta_at_loss : float, optional
        theta there, rad (nan if the run kept no trajectory).
    outcome : str
        "inverted" (default), "not inverted by t_max", or the stop reason.
    """

    mu: float
    omega3_0: float
    lam_ratio: float
    times: InversionTimes | None
    lost_contact_at: float | None = None
    theta_at_loss: float | None = None
    outcome: str = "inverted"


def _theta_at_stop(exc: SimulationError) -> float:
    """theta at the time ``exc.t`` where a run stopped (a loss of contact, the event located on the
    dense output), read from the same dense output; nan if the run kept no trajectory (it stopped at
    t = 0) and the last sample's theta if it kept no dense output reaching ``exc.t``."""
    tr = exc.trajectory
    if tr is None:
        return float("nan")
    if tr.dense is not None and tr.t[0] <= exc.t <= tr.dense.t_end:
        return float(tr.at(exc.t)[0])
    return float(tr.theta[-1])


def inversion_scan(
    top: TippeTop,
    mus: ArrayLike,
    omega3_0s: ArrayLike,
    theta0: float = FIG3_THETA0,
    *,
    margin: float = 0.1,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    dt_out: float = 2e-3,
    t_max: float = 80.0,
) -> list[InversionRow]:
    """Inversion times for each pair (mu, omega3_0) of the broadcast arrays ``mus``, ``omega3_0s``
    (runs by :func:`simulate_until_inverted`). A run whose normal force reaches 0 before it inverts
    is recorded with the time and theta of the loss of contact instead of times (both located on the
    run's dense output; ``outcome`` the stop reason); a run that has not inverted by ``t_max`` is
    recorded with ``outcome`` "not inverted by t_max", and the scan goes on. At most ``MAX_RUNS`` = 10**4 runs; the arguments are checked
    before the first run. omega3_0 of either sign (see :func:`inversion_times`).

    Parameters
    ----------
    top : TippeTop
        The top.
    mus : array_like
        Friction coefficients in [0, 1e6].
    omega3_0s : array_like
        omega3(0) in [-1e6, 1e6] rad/s, broadcast with ``mus``.
    theta0 : float, optional
        theta(0) in (0, pi), rad (default ``FIG3_THETA0``).
    margin : float, optional
        The inversion level is pi - ``margin``, rad (default 0.1).
    rtol : float, optional
        Relative tolerance (default 1e-8).
    atol : float, optional
        Absolute tolerance (default 1e-10).
    dt_out : float, optional
        Output interval, s (default 2e-3).
    t_max : float, optional
        The longest run, in (0, 1e4] s (default 80).

    Returns
    -------
    list of InversionRow
        One row per pair, in the order of the broadcast arrays.

    Raises
    ------
    ValueError
        Bad input, or more than ``MAX_RUNS`` runs.
    """
    check_top(top)
    mus_a = reals("mus", mus, 0.0, 1e6, max_size=MAX_RUNS)
    w_a = reals("omega3_0s", omega3_0s, -1e6, 1e6, max_size=MAX_RUNS)
    try:
        mus_b, w_b = np.broadcast_arrays(mus_a, w_a)
    except ValueError:
        raise ArgumentError("omega3_0s", f"an array that broadcasts with mus (shape {mus_a.shape})", w_a) from None
    if mus_b.size > MAX_RUNS:
        raise ArgumentError("mus", f"at most {MAX_RUNS} runs with omega3_0s", mus_b.size,
                            f"mus and omega3_0s ask for {mus_b.size} runs, more than MAX_RUNS = {MAX_RUNS}; "
                            "split the scan")
    theta0 = real("theta0", theta0, 0.0, math.pi, lo_open=True, hi_open=True)
    margin = _check_margin(margin)
    t_max = real("t_max", t_max, 0.0, T_MAX_LIMIT, lo_open=True)
    dt_out, rtol, atol = check_run_settings(min(2.0, t_max), dt_out, rtol, atol)
    rows = []
    for mu, w in zip(mus_b.ravel(), w_b.ravel(), strict=True):
        lam = top.R * top.I3 * w * (math.cos(theta0) - top.alpha)
        ratio = lam / top.lambda_thres
        try:
            tr = simulate_until_inverted(top, float(mu), theta0, float(w), margin=margin, t_max=t_max,
                                         rtol=rtol, atol=atol, dt_out=dt_out)
        except SimulationError as exc:
            th = _theta_at_stop(exc)
            reason = getattr(exc.reason, "value", exc.reason)
            rows.append(InversionRow(float(mu), float(w), ratio, None, exc.t, th, outcome=str(reason)))
            continue
        except NotInverted:
            rows.append(InversionRow(float(mu), float(w), ratio, None, outcome="not inverted by t_max"))
            continue
        rows.append(InversionRow(float(mu), float(w), ratio, inversion_times(tr, margin)))
    return rows


def run_lambda(traj: SampledRun) -> float:
    """lambda/lambda_thres of a run (Jellett's integral at t = 0 over the top's threshold).

    Parameters
    ----------
    traj : SampledRun
        A run with the fields ``top`` and ``jellett`` (any :class:`~tippetop.runs.SampledRun`).

    Returns
    -------
    float
        lambda/lambda_thres.

    Raises
    ------
    ValueError
        ``traj`` is not a run.
    """
    return _lam(check_run(traj, ("top", "jellett"))) / traj.top.lambda_thres


@lru_cache(maxsize=4)
def figure3_runs(t_end: float = FIG3_T_END) -> tuple[Trajectory, Trajectory]:
    """The two runs of Fig. 3 (quadplot), computed once per ``t_end`` and cached: Example 1's top
    with omega3(0) = 155 rad/s (plots a, b) and Cohen's with omega3(0) = 100 rad/s (plots c, d),
    both with mu = 0.3, theta(0) = 0.1 rad and theta_dot = phi_dot = nu_x = nu_y = 0 at t = 0.

    Parameters
    ----------
    t_end : float, optional
        Length of both runs in (0, 1e4] s (default ``FIG3_T_END``).

    Returns
    -------
    tuple of Trajectory
        Example 1's run and Cohen's.

    Raises
    ------
    ValueError
        ``t_end`` outside (0, 1e4].
    """
    t_end = real("t_end", t_end, 0.0, T_MAX_LIMIT, lo_open=True)
    ex1 = simulate(TippeTop.example1(), FIG3_MU, FIG3_THETA0, FIG3_OMEGA3["example1"], t_end)
    coh = simulate(TippeTop.cohen(), FIG3_MU, FIG3_THETA0, FIG3_OMEGA3["cohen"], t_end)
    return ex1, coh
