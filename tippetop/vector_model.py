"""The rolling and gliding tippe top in vector form, (TT_equ) with the contact condition and the
friction law, integrated directly with no Euler angles: an independent cross-check of
:func:`tippetop.simulate`, which integrates the Euler-angle system (ddth3)-(nu_y3).

Everything is in the inertial frame (X, Y, Z). The state is
``y = (3-hat (3), omega (3), r (2), r_dot (2))``: the symmetry axis, the angular velocity, and the
planar position and velocity of the centre of mass. The height of the CM is not a state: the
contact condition z.(a + s) = 0 fixes it, s_z = R (1 - alpha 3-hat_z), and its rate
s_z_dot = -R alpha z.(omega x 3-hat). With a = R (alpha 3-hat - z), I = I1 Id + (I3 - I1) 3 3^T,
v_A = s_dot + omega x a and F = g_n (z - mu v_A), the equations are

    d/dt 3-hat = omega x 3-hat,
    I omega_dot = a x F - I_dot omega,   I_dot omega = (I3 - I1) (3-hat.omega) (omega x 3-hat),
    m r_ddot = -mu g_n v_A,
    m d^2 s_z/dt^2 = g_n - m g,

and the last row, linear in omega_dot and g_n, gives g_n in closed form. Nothing here uses the
printed (ddth3)-(equ_for_g_n) or the Euler angles; these are computed only from the output
(theta = angle between z and 3-hat, etc.) for comparison. The equations are written once, as
:func:`tippetop.motion.vector_form`, which :func:`tippetop.simulate` also integrates inside the polar
cap (pi - theta < :data:`tippetop.motion.POLE_CAP_IN`), where the Euler angles are singular.
"""

from __future__ import annotations

import html
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .dynamics import RunSettings, SimulationError, Start, StopReason, check_mu, output_times, resolve_run
from .model import TippeTop, check_rigid_body, check_top
from .motion import vector_form
from .runs import GlidingRun, RunIntegrals, check_run
from .validate import MAX_MAGNITUDE, MAX_RUN_SAMPLES, ArgumentError, real, reals

__all__ = [
    "VECTOR_STATE_NAMES",
    "RunComparison",
    "RunTable",
    "VectorTrajectory",
    "compare_runs",
    "euler_from_vector_state",
    "simulate_vector",
    "vector_rhs",
    "vector_state_from_euler",
]

FloatArray = NDArray[np.float64]

VECTOR_STATE_NAMES = ("e3_X", "e3_Y", "e3_Z", "omega_X", "omega_Y", "omega_Z", "r_X", "r_Y", "r_dot_X", "r_dot_Y")


def _rhs(top: TippeTop, mu: float, y):
    """Right-hand side and g_n on components; works for Python floats and for NumPy arrays."""
    ex, ey, ez, wx, wy, wz, _rx, _ry, rdx, rdy = y
    *dy, gn = vector_form.py_func(top.m, top.R, top.alpha, top.I1, top.I3, top.g, mu, ex, ey, ez, wx, wy, wz, rdx, rdy)
    return (*dy[:6], rdx, rdy, *dy[6:]), gn


def vector_rhs(top: TippeTop, mu: float, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Right-hand side of the vector form of (TT_equ) and the normal force g_n from the contact
    condition, for a state ``y`` of shape (10,) or (10, n) ordered as ``VECTOR_STATE_NAMES``.

    Returns ``(dy/dt, g_n)`` with shapes (10, ...) and (...).

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        Friction coefficient (s/m for the viscous law, none for Coulomb's); a finite real number in [0, 1e6].
    y : array_like
        A state (10,) or states (10, n), ordered as ``VECTOR_STATE_NAMES``; finite real number(s) in [-1e50,
        1e50].

    Returns
    -------
    dy_dt : numpy.ndarray
        d/dt of the state, shape (10, ...).
    g_n : numpy.ndarray
        The normal force (N), shape (...).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    mu = real("mu", mu, 0.0, 1e6)
    y = reals("y", y, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    if y.shape[:1] != (10,):
        raise ValueError(f"y must have shape (10,) or (10, n) (the order of VECTOR_STATE_NAMES); got y.shape={y.shape}")
    dy, gn = _rhs(top, float(mu), tuple(y))
    return np.array(dy, dtype=float), np.asarray(gn, dtype=float)


def vector_state_from_euler(
    top: TippeTop,
    theta: ArrayLike,
    phi: ArrayLike,
    theta_dot: ArrayLike,
    phi_dot: ArrayLike,
    omega3: ArrayLike,
    nu_x: ArrayLike,
    nu_y: ArrayLike,
) -> FloatArray:
    """The vector state (3-hat, omega, r = 0, r_dot) of an Euler-angle state, shape (10, ...).

    Uses omega = -phi_dot sin(theta) 1 + theta_dot 2 + omega3 3 and v_A = nu_x x-hat + nu_y y-hat
    (Section 2), r_dot = v_A - (omega x a) horizontal; the planar position r is set to 0.

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : array_like
        Inclination theta (rad); finite real number(s) in [-1e50, 1e50].
    phi : array_like
        Azimuth phi (rad); finite real number(s) in [-1e50, 1e50].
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
        The vector states, shape (10, ...) (the arguments broadcast).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    names = ("theta", "phi", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y")
    values = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y)
    arrays = [reals(k, v, -MAX_MAGNITUDE, MAX_MAGNITUDE) for k, v in zip(names, values, strict=True)]
    try:
        th, ph, thd, phd, w3, nx, ny = np.broadcast_arrays(*arrays)
    except ValueError:
        raise ArgumentError("theta", "arrays that broadcast against each other (theta, phi, ..., nu_y)",
                            [a.shape for a in arrays]) from None
    st, ct, sp_, cp = np.sin(th), np.cos(th), np.sin(ph), np.cos(ph)
    xh = np.array([cp, sp_, np.zeros_like(th)])
    yh = np.array([-sp_, cp, np.zeros_like(th)])
    zh = np.array([np.zeros_like(th), np.zeros_like(th), np.ones_like(th)])
    e3 = st * xh + ct * zh
    e1 = ct * xh - st * zh
    w = -phd * st * e1 + thd * yh + w3 * e3
    a = top.R * (top.alpha * e3 - zh)
    wxa = np.cross(w, a, axis=0)
    v_A = nx * xh + ny * yh
    r_dot = (v_A - wxa)[:2]
    return np.concatenate([e3, w, np.zeros_like(r_dot), r_dot], axis=0)


def euler_from_vector_state(top: TippeTop, y: ArrayLike) -> dict[str, FloatArray]:
    """Euler-angle quantities of vector states ``y`` (10, ...): theta, phi (unwrapped along the last
    axis when 2-D), theta_dot, phi_dot, omega3, nu_x, nu_y, and the vector-form values of the normal
    force ``g_n``, Jellett's ``jellett`` = -L.a, the energy ``energy`` = 1/2 m s_dot^2 + 1/2 omega.L
    + m g s_z, and ``axis_norm_error`` = |3-hat| - 1.

    phi and phi_dot are undefined where sin(theta) = 0; such a state raises ``ValueError``.

    Parameters
    ----------
    top : TippeTop
        The top.
    y : array_like
        Vector states (10, ...); finite real number(s) in [-1e50, 1e50].

    Returns
    -------
    dict
        name -> values, the shape of ``y[0]``.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    y = reals("y", y, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    if y.shape[:1] != (10,):
        raise ValueError(f"y must have shape (10,) or (10, n); got y.shape={y.shape}")
    e3, w, r_dot = y[0:3], y[3:6], y[8:10]
    norm = np.sqrt(np.sum(e3 * e3, axis=0))
    rho = np.hypot(e3[0], e3[1])
    if np.any(rho == 0):
        raise ValueError("euler_from_vector_state: the axis is vertical (sin theta = 0) in some state, "
                         "where phi and phi_dot are undefined")
    theta = np.arctan2(rho, e3[2])
    phi = np.arctan2(e3[1], e3[0])
    if phi.ndim == 1:
        phi = np.unwrap(phi)
    st, ct = np.sin(theta), np.cos(theta)
    xh = np.array([e3[0] / rho, e3[1] / rho, np.zeros_like(rho)])
    yh = np.array([-xh[1], xh[0], np.zeros_like(rho)])
    zh = np.array([np.zeros_like(rho), np.zeros_like(rho), np.ones_like(rho)])
    u = e3 / norm
    e1 = ct * xh - st * zh
    R, al = top.R, top.alpha
    a = R * (al * u - zh)
    wxa = np.cross(w, a, axis=0)
    s_dot = np.array([r_dot[0], r_dot[1], -R * al * np.cross(w, u, axis=0)[2]])
    v_A = s_dot + wxa
    L = top.I1 * w + (top.I3 - top.I1) * np.sum(u * w, axis=0) * u
    return {
        "theta": theta,
        "phi": phi,
        "theta_dot": np.sum(w * yh, axis=0),
        "phi_dot": -np.sum(w * e1, axis=0) / st,
        "omega3": np.sum(w * u, axis=0),
        "nu_x": np.sum(v_A * xh, axis=0),
        "nu_y": np.sum(v_A * yh, axis=0),
        "jellett": -np.sum(L * a, axis=0),
        "energy": 0.5 * top.m * np.sum(s_dot * s_dot, axis=0) + 0.5 * np.sum(w * L, axis=0)
        + top.m * top.g * R * (1.0 - al * u[2]),
        "axis_norm_error": norm - 1.0,
    }


@dataclass(frozen=True)
class VectorTrajectory(RunIntegrals):
    """A run of the vector form: times ``t`` (n,), states ``y`` (10, n) in the order of
    ``VECTOR_STATE_NAMES``, the normal force ``normal_force`` (n,), and the Euler-angle quantities
    computed from the states (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y), Jellett's
    ``jellett``, the energy ``energy`` and ``axis_norm_error`` = |3-hat| - 1; Routh's ``routh`` and
    the modified energy ``modified_energy`` from the Euler-angle quantities on first access
    (:class:`~tippetop.runs.RunIntegrals`). The names are those of :class:`tippetop.Trajectory`, so the functions that read samples
    (:class:`tippetop.runs.SampledRun`) take either.

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        Friction coefficient (s/m for the viscous law, none for Coulomb's).
    t : numpy.ndarray
        Sample times (s), shape (n,).
    y : numpy.ndarray
        Vector states (10, n), ordered as ``VECTOR_STATE_NAMES``.
    normal_force : numpy.ndarray
        Normal force g_n (N).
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
    nu_x : numpy.ndarray
        nu_x (m/s) at each sample.
    nu_y : numpy.ndarray
        nu_y (m/s) at each sample.
    jellett : numpy.ndarray
        Jellett's integral lambda (kg m^3/s) at each sample.
    energy : numpy.ndarray
        Energy E (J) at each sample.
    axis_norm_error : numpy.ndarray
        | |3-hat| - 1 | at each sample.
    info : dict, optional
        The run's settings and diagnostics.
    """

    top: TippeTop
    mu: float
    t: FloatArray
    y: FloatArray = field(repr=False)
    normal_force: FloatArray = field(repr=False)
    theta: FloatArray = field(repr=False)
    phi: FloatArray = field(repr=False)
    theta_dot: FloatArray = field(repr=False)
    phi_dot: FloatArray = field(repr=False)
    omega3: FloatArray = field(repr=False)
    nu_x: FloatArray = field(repr=False)
    nu_y: FloatArray = field(repr=False)
    jellett: FloatArray = field(repr=False)
    energy: FloatArray = field(repr=False)
    axis_norm_error: FloatArray = field(repr=False)
    info: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_states(cls, top: TippeTop, mu: float, t: FloatArray, y: FloatArray, info: dict | None = None) -> VectorTrajectory:
        """Build a trajectory from times ``t`` (n,) and vector states ``y`` (10, n).

        Parameters
        ----------
        top : TippeTop
            The top.
        mu : float
            Friction coefficient (s/m for the viscous law, none for Coulomb's).
        t : numpy.ndarray
            Sample times (s), shape (n,).
        y : numpy.ndarray
            Vector states (10, n).
        info : dict, optional
            The run's settings and diagnostics (default empty).

        Returns
        -------
        VectorTrajectory
            The trajectory, its quantities computed from the states.
        """
        y = np.asarray(y, dtype=float)
        q = euler_from_vector_state(top, y)
        return cls(top=top, mu=mu, t=np.asarray(t, dtype=float), y=y, normal_force=vector_rhs(top, mu, y)[1],
                   info=dict(info or {}), **q)

    @property
    def axis(self) -> FloatArray:
        """The symmetry axis 3-hat(t) as a (3, n) array."""
        return self.y[0:3]

    @property
    def omega(self) -> FloatArray:
        """The angular velocity omega(t) in the inertial frame, (3, n)."""
        return self.y[3:6]

    @property
    def position(self) -> FloatArray:
        """The planar position r(t) of the centre of mass, (2, n)."""
        return self.y[6:8]


def simulate_vector(
    top: TippeTop,
    mu: float,
    theta0: float | None = None,
    omega3_0: float | None = None,
    t_end: float | None = None,
    theta_dot0: float | None = None,
    phi_dot0: float | None = None,
    nu_x0: float | None = None,
    nu_y0: float | None = None,
    *,
    start: Start | None = None,
    settings: RunSettings | None = None,
    dt_out: float | None = None,
    rtol: float | None = None,
    atol: float | None = None,
) -> VectorTrajectory:
    """Integrate the vector form of (TT_equ) (see the module docstring) from t = 0 to ``t_end``.

    The arguments mean what they mean for :func:`tippetop.simulate` (same initial state, phi(0) = 0,
    r(0) = 0; the start and settings as objects or spelled out, :func:`tippetop.dynamics.resolve_run`;
    output every ``dt_out`` s and at ``t_end``; SciPy's DOP853 with ``rtol``, ``atol``), so the two
    runs can be compared sample by sample. The vector form has no singularity at theta = 0 or pi.

    Parameters
    ----------
    top : TippeTop
        The top (a rigid body: I3 <= 2 I1).
    mu : float
        Friction coefficient in [0, 1e6], s/m.
    theta0 : float, optional
        Initial inclination in (0, pi), rad; needed unless ``start`` is given.
    omega3_0 : float, optional
        Initial spin in [-1e6, 1e6], rad/s; needed unless ``start`` is given.
    t_end : float, optional
        End time in (0, 1e4], s (the SciPy path is slow); needed unless ``settings`` is given.
    theta_dot0, phi_dot0 : float, optional
        Initial rates in [-1e6, 1e6], rad/s (default 0).
    nu_x0, nu_y0 : float, optional
        Initial gliding velocity of the contact point in [-1e3, 1e3], m/s (default 0).
    start : Start, optional
        The whole initial state, instead of ``theta0`` ... ``nu_y0``.
    settings : RunSettings, optional
        The whole settings, instead of ``t_end``, ``dt_out``, ``rtol``, ``atol`` (checked again under
        this simulator's bounds).
    dt_out : float, optional
        Output interval in (0, t_end], s (default 1e-3), at most
        :data:`~tippetop.validate.MAX_RUN_SAMPLES` = 10**6 samples.
    rtol : float, optional
        Relative tolerance in [100 machine epsilons, 1e-3] (default 1e-10).
    atol : float, optional
        Absolute tolerance in (0, 1e-3] (default 1e-12).

    Returns
    -------
    VectorTrajectory
        The run, sampled at ``tippetop.dynamics.output_times(t_end, dt_out)``.

    Raises
    ------
    SimulationError
        The top loses contact (g_n <= 0) or the integrator fails.
    ValueError
        Bad input, named.
    """
    mu = check_mu(mu)
    start, run = vector_run(top, start, settings, theta0=theta0, omega3_0=omega3_0, theta_dot0=theta_dot0,
                            phi_dot0=phi_dot0, nu_x0=nu_x0, nu_y0=nu_y0, t_end=t_end, dt_out=dt_out, rtol=rtol,
                            atol=atol)
    y0 = vector_state_from_euler(top, start.theta0, 0.0, start.theta_dot0, start.phi_dot0, start.omega3_0,
                                 start.nu_x0, start.nu_y0)
    return integrate_until_contact_lost(
        lambda y: _rhs(top, mu, y), y0, run.t_end, run.dt_out, run.rtol, run.atol, "scipy DOP853 (vector form)",
        lambda t, y, info: VectorTrajectory.from_states(top, mu, t, y, info))


_T_END_MAX = 1e4  # the longest run of the vector-form and rolling simulators (s): their SciPy path is slow


def vector_run(top: TippeTop, start: Start | None, settings: RunSettings | None, *, default_rtol: float = 1e-10,
               default_atol: float = 1e-12, **spelled: float | None) -> tuple[Start, RunSettings]:
    """The checked :class:`~tippetop.dynamics.Start` and :class:`~tippetop.dynamics.RunSettings` of a
    vector-form run, by the one rule and set of checks of every simulator
    (:func:`tippetop.dynamics.resolve_run`, to which ``start``, ``settings``, the tolerances' defaults and
    the spelled-out values go) under this path's bounds: 0 < t_end <= 1e4 s, at most
    :data:`~tippetop.validate.MAX_RUN_SAMPLES` = 10**6 output samples. A top that is no rigid body
    (I3 > 2 I1) is refused (:func:`tippetop.model.check_rigid_body`)."""
    check_rigid_body(top)
    return resolve_run(start, settings, default_rtol=default_rtol, default_atol=default_atol,
                       max_samples=MAX_RUN_SAMPLES, max_t_end=_T_END_MAX, **spelled)


def check_start(top: TippeTop, theta0: float, t_end: float, dt_out: float, rtol: float, atol: float,
                **rates: float) -> tuple[float, float, float, float, float, list[float]]:
    """The checked (theta0, t_end, dt_out, rtol, atol, [rates...]) of a vector-form run (:func:`vector_run`):
    ``top`` a TippeTop, 0 < theta0 < pi, 0 < t_end <= 1e4 s, dt_out in (0, t_end] with at most
    :data:`~tippetop.validate.MAX_RUN_SAMPLES` = 10**6 output samples, 100 eps <= rtol <= 1e-3,
    0 < atol <= 1e-3, the named rates (``omega3_0``, ``theta_dot0``, ``phi_dot0`` in [-1e6, 1e6] rad/s,
    ``nu_x0``, ``nu_y0`` in [-1e3, 1e3] m/s); ``ArgumentError`` (a ``ValueError``) naming the parameter."""
    start, run = vector_run(top, None, None, theta0=theta0, t_end=t_end, dt_out=dt_out, rtol=rtol, atol=atol, **rates)
    return start.theta0, run.t_end, run.dt_out, run.rtol, run.atol, [getattr(start, n) for n in rates]


def integrate_until_contact_lost(rhs_gn: Callable[[list], tuple], y0: FloatArray, t_end: float, dt_out: float,
                                 rtol: float, atol: float, method: str, build: Callable[[FloatArray, FloatArray, dict], Any]):
    """Integrate ``rhs_gn(y) -> (dy/dt, g_n)`` (on a list of floats) with SciPy's DOP853 from ``y0`` at
    t = 0 to ``t_end``, output at ``tippetop.dynamics.output_times(t_end, dt_out)``, stopping where g_n falls to
    0; the run is ``build(t, y, info)``. Raises :class:`tippetop.SimulationError` (with the run so far)
    if g_n <= 0 at the start, reaches 0, or the integrator fails."""

    def f(_t, y):
        return rhs_gn(y.tolist())[0]

    def contact(_t, y):
        return rhs_gn(y.tolist())[1]

    contact.terminal = True
    contact.direction = -1
    if rhs_gn(y0.tolist())[1] <= 0:
        raise SimulationError("the normal force g_n is <= 0 at the initial state: no contact", 0.0,
                              reason=StopReason.NO_CONTACT)
    from scipy.integrate import solve_ivp  # here, not at the top: importing tippetop loads no scipy.integrate

    sol = solve_ivp(f, (0.0, t_end), y0, method="DOP853", t_eval=output_times(t_end, dt_out), rtol=rtol, atol=atol,
                    events=(contact,))
    info = {"method": method, "nfev": int(sol.nfev), "rtol": rtol, "atol": atol}
    sol.t = np.asarray(sol.t, dtype=float)  # a list when the first step fails (e.g. atol = 1e-300)
    traj = build(sol.t, np.asarray(sol.y, dtype=float), info) if sol.t.size else None
    if sol.status == 1:
        raise SimulationError("loss of contact: the normal force g_n reached 0", float(sol.t_events[0][0]), traj,
                              reason=StopReason.CONTACT)
    if sol.status != 0:
        raise SimulationError(f"integrator failure: {sol.message}", float(sol.t[-1]) if sol.t.size else 0.0, traj)
    return traj


# ----------------------------------------------------------------------------- comparing runs
@dataclass(frozen=True)
class RunComparison:
    """How closely two runs sampled at the same times agree (see :func:`compare_runs`).

    ``max_dtheta`` is max |theta_a - theta_b| over the run (rad), at time ``t_at_max`` where run a
    has inclination ``theta_at_max``; ``max_dtheta_upright``, ``max_dtheta_crossing`` and
    ``max_dtheta_inverted`` are the same maximum over the samples where theta_a < pi/4,
    pi/4 <= theta_a <= 3 pi/4 and theta_a > 3 pi/4 (None where run a has no such sample); ``max_domega3_rel`` and ``max_dnu`` are
    max |omega3_a - omega3_b| / max |omega3_a| and max |nu_a - nu_b| (m/s, both components);
    ``lambda_drift_a``, ``lambda_drift_b`` are (max - min)/|lambda(0)| of Jellett's integral.

    Parameters
    ----------
    max_dtheta : float
        max |theta_a - theta_b| over the run (rad).
    t_at_max : float
        Time of that maximum (s).
    theta_at_max : float
        theta of run a there (rad).
    max_dtheta_upright : float
        The same while theta < pi/3 (rad); None if no sample.
    max_dtheta_crossing : float
        The same while pi/3 <= theta <= 2 pi/3 (rad); None if no sample.
    max_dtheta_inverted : float
        The same while theta > 2 pi/3 (rad); None if no sample.
    max_domega3_rel : float
        max |omega3_a - omega3_b| / max |omega3_a|.
    max_dnu : float
        max difference of the gliding velocities (m/s).
    lambda_drift_a : float
        Drift of Jellett's lambda along run a, relative.
    lambda_drift_b : float
        Drift of Jellett's lambda along run b, relative.
    """

    max_dtheta: float
    t_at_max: float
    theta_at_max: float
    max_dtheta_upright: float | None
    max_dtheta_crossing: float | None
    max_dtheta_inverted: float | None
    max_domega3_rel: float
    max_dnu: float
    lambda_drift_a: float
    lambda_drift_b: float


def compare_runs(a: GlidingRun, b: GlidingRun) -> RunComparison:
    """The agreement of two runs ``a``, ``b`` (a :class:`tippetop.Trajectory`,
    :class:`VectorTrajectory` or :class:`tippetop.engine.MujocoRun` each) sampled at the same times: a
    :class:`RunComparison`.

    Raises ``ValueError`` if the sample times differ.

    Parameters
    ----------
    a : GlidingRun
        The first run: one with the fields ``t``, ``theta``, ``omega3``, ``nu_x``, ``nu_y``, ``jellett``
        (see :class:`~tippetop.runs.GlidingRun`).
    b : GlidingRun
        The second run, with the same fields, sampled at the same times.

    Returns
    -------
    RunComparison
        How closely they agree.

    Raises
    ------
    ValueError
        If the runs are not runs or their sample times differ.
    """
    for name, run in (("a", a), ("b", b)):
        check_run(run, ("t", "theta", "omega3", "nu_x", "nu_y", "jellett"), name=name)
    if a.t.shape != b.t.shape or not np.allclose(a.t, b.t, rtol=0, atol=1e-12):
        raise ValueError(f"runs a and b must be sampled at the same times; got {a.t.size} and {b.t.size} samples "
                         f"ending at {a.t[-1]!r} and {b.t[-1]!r}")
    d = np.abs(np.asarray(a.theta) - np.asarray(b.theta))
    i = int(np.argmax(d))
    th = np.asarray(a.theta)

    def _max(mask):
        return float(d[mask].max()) if np.any(mask) else None

    def _drift(lam):
        lam = np.asarray(lam)
        return float(np.ptp(lam) / abs(lam[0]))

    return RunComparison(
        max_dtheta=float(d[i]),
        t_at_max=float(a.t[i]),
        theta_at_max=float(th[i]),
        max_dtheta_upright=_max(th < math.pi / 4),
        max_dtheta_crossing=_max((th >= math.pi / 4) & (th <= 3 * math.pi / 4)),
        max_dtheta_inverted=_max(th > 3 * math.pi / 4),
        max_domega3_rel=float(np.abs(a.omega3 - b.omega3).max() / np.abs(a.omega3).max()),
        max_dnu=float(max(np.abs(a.nu_x - b.nu_x).max(), np.abs(a.nu_y - b.nu_y).max())),
        lambda_drift_a=_drift(a.jellett),
        lambda_drift_b=_drift(b.jellett),
    )


_COLUMNS = (
    ("max |Δθ| (rad)", "max_dtheta", ".2e"),
    ("at t (s)", "t_at_max", ".3f"),
    ("θ there (rad)", "theta_at_max", ".3f"),
    ("max |Δθ|, θ < π/4", "max_dtheta_upright", ".1e"),
    ("max |Δθ|, π/4 ≤ θ ≤ 3π/4", "max_dtheta_crossing", ".1e"),
    ("max |Δθ|, θ > 3π/4", "max_dtheta_inverted", ".1e"),
    ("max |Δω3| / max |ω3|", "max_domega3_rel", ".1e"),
    ("max |Δν| (m/s)", "max_dnu", ".1e"),
    ("λ drift, a", "lambda_drift_a", ".1e"),
    ("λ drift, b", "lambda_drift_b", ".1e"),
)


def _fmt(value: float | None, fmt: str) -> str:
    return "—" if value is None else format(value, fmt)


@dataclass(frozen=True)
class RunTable:
    """Named :class:`RunComparison` rows, shown as a table in a notebook.

    Parameters
    ----------
    rows : dict
        name -> RunComparison.
    """

    rows: dict

    def _repr_markdown_(self) -> str:
        def esc(text: str) -> str:
            return text.replace("|", "\\|")

        head = "| runs compared (a vs b) | " + " | ".join(esc(c[0]) for c in _COLUMNS) + " |"
        sep = "|---" * (len(_COLUMNS) + 1) + "|"
        body = [
            f"| {esc(name)} | " + " | ".join(_fmt(getattr(r, attr), fmt) for _, attr, fmt in _COLUMNS) + " |"
            for name, r in self.rows.items()
        ]
        return "\n".join([head, sep, *body])

    def _repr_html_(self) -> str:
        head = "<tr><th>runs compared (a vs b)</th>" + "".join(f"<th>{html.escape(c[0])}</th>" for c in _COLUMNS) + "</tr>"
        body = "".join(
            f"<tr><td>{html.escape(name)}</td>"
            + "".join(f"<td>{_fmt(getattr(r, attr), fmt)}</td>" for _, attr, fmt in _COLUMNS)
            + "</tr>"
            for name, r in self.rows.items()
        )
        return f'<table class="tippetop-comparison"><thead>{head}</thead><tbody>{body}</tbody></table>'
