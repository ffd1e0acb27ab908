"""The purely rolling tippe top: the contact point does not move (v_A = 0), in vector form.

Section 5 of the paper calls this "the limiting case of constant D and E~ when the METT describes
purely rolling TT": for it the frozen potential V(z, D, lambda) is exact and the nutation period is
T(E~, D) of (Integral_for_period). The book uses it to tell apart what the gliding of the contact
point does to the nutation from what the frozen-potential picture predicts.

Everything is in the inertial frame, as in :mod:`tippetop.vector_model`. The state is
``y = (3-hat (3), omega (3))``. With a = R (alpha 3-hat - z) (from the centre of mass to the contact
point), the rolling condition v_A = s_dot + omega x a = 0 gives the velocity of the centre of mass,
s_dot = -omega x a, and its rate s_ddot = -omega_dot x a - omega x a_dot with a_dot = R alpha
(omega x 3-hat). The contact force is F = m (s_ddot + g z) (Newton), and Euler's equation about the
centre of mass, d/dt (I omega) = a x F with I = I1 Id + (I3 - I1) 3 3^T, becomes linear in omega_dot:

    [I + m (|a|^2 Id - a a^T)] omega_dot = -(I3 - I1)(3-hat.omega)(omega x 3-hat) + m a x (g z - omega x a_dot),
    d/dt 3-hat = omega x 3-hat.

The normal force is g_n = F.z. Energy, Jellett's lambda = -L.a and Routh's D are integrals of this
system, and E = E~ because v_A = 0. Nothing here uses the printed equations of motion.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .dynamics import RunSettings, Start
from .integrals import modified_energy, routh
from .model import TippeTop, check_top
from .validate import MAX_MAGNITUDE, ArgumentError, reals
from .vector_model import euler_from_vector_state, integrate_until_contact_lost, vector_run, vector_state_from_euler

__all__ = ["RollingTrajectory", "rolling_rhs", "simulate_rolling"]

FloatArray = NDArray[np.float64]


def _rhs(top: TippeTop, y):
    """Right-hand side and g_n on components (Cramer's rule for the 3x3 system); works for Python
    floats (fast in the integrator) and for NumPy arrays (many states at once)."""
    ux, uy, uz, wx, wy, wz = y
    m, R, al, I1, I3, g = top.m, top.R, top.alpha, top.I1, top.I3, top.g
    ax, ay, az = R * al * ux, R * al * uy, R * (al * uz - 1.0)  # a = R (alpha 3 - z)
    edx, edy, edz = wy * uz - wz * uy, wz * ux - wx * uz, wx * uy - wy * ux  # omega x 3 = d/dt 3
    adx, ady, adz = R * al * edx, R * al * edy, R * al * edz  # a_dot
    # c = omega x a_dot;  rhs = -(I3 - I1)(3.omega)(omega x 3) + m a x (g z - c)
    cx, cy, cz = wy * adz - wz * ady, wz * adx - wx * adz, wx * ady - wy * adx
    gx, gy, gz = -cx, -cy, g - cz
    k = -(I3 - I1) * (ux * wx + uy * wy + uz * wz)
    bx = k * edx + m * (ay * gz - az * gy)
    by = k * edy + m * (az * gx - ax * gz)
    bz = k * edz + m * (ax * gy - ay * gx)
    # M = (I1 + m |a|^2) Id + (I3 - I1) 3 3^T - m a a^T, symmetric
    c0, c1 = I1 + m * (ax * ax + ay * ay + az * az), I3 - I1
    m11, m22, m33 = c0 + c1 * ux * ux - m * ax * ax, c0 + c1 * uy * uy - m * ay * ay, c0 + c1 * uz * uz - m * az * az
    m12, m13, m23 = c1 * ux * uy - m * ax * ay, c1 * ux * uz - m * ax * az, c1 * uy * uz - m * ay * az
    A11, A22, A33 = m22 * m33 - m23 * m23, m11 * m33 - m13 * m13, m11 * m22 - m12 * m12
    A12, A13, A23 = m13 * m23 - m12 * m33, m12 * m23 - m13 * m22, m12 * m13 - m11 * m23
    det = m11 * A11 + m12 * A12 + m13 * A13
    wdx = (A11 * bx + A12 * by + A13 * bz) / det
    wdy = (A12 * bx + A22 * by + A23 * bz) / det
    wdz = (A13 * bx + A23 * by + A33 * bz) / det
    # g_n = m (s_ddot_z + g), s_ddot = -omega_dot x a - omega x a_dot
    g_n = m * (-(wdx * ay - wdy * ax) - (wx * ady - wy * adx) + g)
    return (edx, edy, edz, wdx, wdy, wdz), g_n


def rolling_rhs(top: TippeTop, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """d/dt (3-hat, omega) of the rolling top (module docstring) and its normal force g_n, for a state
    ``y`` of shape (6,) or (6, n) (3-hat, then omega). Returns shapes (6, ...) and (...).

    Parameters
    ----------
    top : TippeTop
        The top.
    y : array_like
        A state (6,) or states (6, n): 3-hat, then omega (rad/s); finite real number(s) in [-1e50, 1e50].

    Returns
    -------
    dy_dt : numpy.ndarray
        d/dt of the state, shape (6, ...).
    g_n : numpy.ndarray
        The normal force (N), shape (...).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    y = reals("y", y, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    if y.shape[:1] != (6,) or y.ndim > 2:
        raise ValueError(f"y must have shape (6,) or (6, n) (3-hat, then omega); got y.shape={y.shape}")
    dy, g_n = _rhs(top, tuple(y))
    return np.array(dy, dtype=float), np.asarray(g_n, dtype=float)


@dataclass(frozen=True)
class RollingTrajectory:
    """A run of the rolling top: times ``t`` and the Euler-angle quantities computed from the states
    (theta, phi, theta_dot, phi_dot, omega3), the normal force, Jellett's ``jellett`` = -L.a, Routh's
    ``routh`` = D(theta, omega3), the energy ``energy`` (from the vector state) and the modified energy
    ``modified_energy`` = E~ (eq. (modified_energy3), from the Euler quantities). The attribute names
    are those of :class:`tippetop.Trajectory`, so the functions that read samples
    (:class:`tippetop.runs.SampledRun`, e.g. :func:`tippetop.run_periods`) take either.

    Parameters
    ----------
    top : TippeTop
        The top.
    t : numpy.ndarray
        Sample times (s), shape (n,).
    y : numpy.ndarray
        States (6, n): 3-hat, then omega.
    theta : numpy.ndarray
        theta (rad) at each sample.
    phi : numpy.ndarray
        phi (rad) at each sample.
    theta_dot : numpy.ndarray
        theta_dot (rad/s) at each sample.
    phi_dot : numpy.ndarray
        phi_dot (rad/s) at each sample.
    omega3 : numpy.ndarray
        omega3 (rad/s) at each sample.
    normal_force : numpy.ndarray
        Normal force g_n (N) at each sample.
    jellett : numpy.ndarray
        Jellett's integral lambda (kg m^3/s) at each sample.
    routh : numpy.ndarray
        Routh's integral D (kg m^2/s) at each sample.
    energy : numpy.ndarray
        Energy E (J) at each sample.
    modified_energy : numpy.ndarray
        Modified energy E~ (J) at each sample.
    info : dict, optional
        The run's settings and diagnostics.
    """

    top: TippeTop
    t: FloatArray
    y: FloatArray = field(repr=False)
    theta: FloatArray = field(repr=False)
    phi: FloatArray = field(repr=False)
    theta_dot: FloatArray = field(repr=False)
    phi_dot: FloatArray = field(repr=False)
    omega3: FloatArray = field(repr=False)
    normal_force: FloatArray = field(repr=False)
    jellett: FloatArray = field(repr=False)
    routh: FloatArray = field(repr=False)
    energy: FloatArray = field(repr=False)
    modified_energy: FloatArray = field(repr=False)
    info: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_states(cls, top: TippeTop, t: FloatArray, y: FloatArray, info: dict | None = None) -> RollingTrajectory:
        """Build a trajectory from times ``t`` (n,) and states ``y`` (6, n).

        Parameters
        ----------
        top : TippeTop
            The top.
        t : numpy.ndarray
            Sample times (s), shape (n,).
        y : numpy.ndarray
            States (6, n): 3-hat, then omega.
        info : dict, optional
            The run's settings and diagnostics (default empty).

        Returns
        -------
        RollingTrajectory
            The trajectory, its quantities computed from the states.
        """
        y = np.asarray(y, dtype=float)
        w = y[3:6]
        # the vector-model state with the CM velocity of rolling, s_dot = -omega x a (horizontal part)
        u = y[0:3] / np.linalg.norm(y[0:3], axis=0)  # as euler_from_vector_state does; |3-hat| drifts by ~1e-12
        a = top.R * (top.alpha * u - np.array([[0.0], [0.0], [1.0]]))
        r_dot = -np.cross(w, a, axis=0)[:2]
        q = euler_from_vector_state(top, np.concatenate([y, np.zeros_like(r_dot), r_dot]))
        g_n = rolling_rhs(top, y)[1]
        return cls(top=top, t=np.asarray(t, dtype=float), y=y, theta=q["theta"], phi=q["phi"],
                   theta_dot=q["theta_dot"], phi_dot=q["phi_dot"], omega3=q["omega3"], normal_force=g_n,
                   jellett=q["jellett"], routh=routh(top, q["theta"], q["omega3"]), energy=q["energy"],
                   modified_energy=modified_energy(top, q["theta"], q["theta_dot"], q["phi_dot"], q["omega3"]),
                   info=dict(info or {}))


def simulate_rolling(
    top: TippeTop,
    theta0: float | None = None,
    omega3_0: float | None = None,
    t_end: float | None = None,
    theta_dot0: float | None = None,
    phi_dot0: float | None = None,
    *,
    start: Start | None = None,
    settings: RunSettings | None = None,
    dt_out: float | None = None,
    rtol: float | None = None,
    atol: float | None = None,
) -> RollingTrajectory:
    """Integrate the rolling top (module docstring) from t = 0 to ``t_end``, starting at inclination
    ``theta0``, spin ``omega3_0`` and rates ``theta_dot0``, ``phi_dot0``, with the contact point
    at rest (nu = 0, as in the paper's Fig. 3 runs at t = 0). Output every ``dt_out`` s and at
    ``t_end``; SciPy's DOP853 with ``rtol``, ``atol``.

    The start and settings are objects or spelled out, as for :func:`tippetop.simulate`
    (:func:`tippetop.dynamics.resolve_run`). The rolling top has no friction coefficient and its
    contact point does not glide, so a ``start`` must have ``nu_x0 = nu_y0 = 0`` (a top spun in place,
    :meth:`~tippetop.dynamics.Start.spun_in_place`, glides: run it with :func:`tippetop.simulate`).

    Parameters
    ----------
    top : TippeTop
        The top (a rigid body: I3 <= 2 I1).
    theta0 : float, optional
        Initial inclination in (0, pi), rad; needed unless ``start`` is given.
    omega3_0 : float, optional
        Initial spin in [-1e6, 1e6], rad/s; needed unless ``start`` is given.
    t_end : float, optional
        End time in (0, 1e4], s; needed unless ``settings`` is given.
    theta_dot0, phi_dot0 : float, optional
        Initial rates in [-1e6, 1e6], rad/s (default 0).
    start : Start, optional
        The whole initial state, with ``nu_x0 = nu_y0 = 0`` m/s, instead of ``theta0`` ... ``phi_dot0``.
    settings : RunSettings, optional
        The whole settings, instead of ``t_end``, ``dt_out``, ``rtol``, ``atol`` (checked again under
        this simulator's bounds; its own tolerances, not this simulator's defaults, apply).
    dt_out : float, optional
        Output interval in (0, t_end], s (default 1e-3), at most
        :data:`~tippetop.validate.MAX_RUN_SAMPLES` = 10**6 samples.
    rtol : float, optional
        Relative tolerance in [100 machine epsilons, 1e-3] (default 1e-11).
    atol : float, optional
        Absolute tolerance in (0, 1e-3] (default 1e-13).

    Returns
    -------
    RollingTrajectory
        The run, sampled at ``tippetop.dynamics.output_times(t_end, dt_out)``.

    Raises
    ------
    SimulationError
        The normal force reaches 0 (the top would jump) or the integrator fails.
    ValueError
        Bad input, named; a ``start`` whose contact point glides (nu_x0 or nu_y0 not 0).
    """
    start, run = vector_run(top, start, settings, default_rtol=1e-11, default_atol=1e-13, theta0=theta0,
                            omega3_0=omega3_0, theta_dot0=theta_dot0, phi_dot0=phi_dot0, t_end=t_end, dt_out=dt_out,
                            rtol=rtol, atol=atol)
    if start.nu_x0 != 0.0 or start.nu_y0 != 0.0:
        raise ArgumentError("start", "a Start with nu_x0 = nu_y0 = 0 (the rolling top's contact point does not "
                            "glide; a top that glides, e.g. Start.spun_in_place, runs with tippetop.simulate)", start)
    y0 = vector_state_from_euler(top, start.theta0, 0.0, start.theta_dot0, start.phi_dot0, start.omega3_0, 0.0, 0.0)[:6]
    return integrate_until_contact_lost(
        lambda y: _rhs(top, y), y0, run.t_end, run.dt_out, run.rtol, run.atol, "scipy DOP853 (rolling, vector form)",
        lambda t, y, info: RollingTrajectory.from_states(top, t, y, info))
