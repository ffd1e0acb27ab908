"""Equations of motion of the rolling and gliding tippe top, (ddth3)-(nu_y3), with the normal
force (equ_for_g_n), and :func:`simulate`, which integrates them and returns a :class:`Trajectory`.

The state vector is ``y = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y)``; phi itself does
not enter the right-hand side but is carried so that the symmetry axis can be drawn.

The equations are written once, as compiled functions, in :mod:`tippetop.motion` (the friction
law chosen by name, ``friction="viscous"``, the paper's F = -mu g_n v_A and the only law so far);
:func:`rhs` runs their plain-Python form (``.py_func``), which :func:`simulate_reference` integrates
with SciPy's ``solve_ivp``. :func:`simulate` integrates them with the compiled Dormand-Prince 8(5,3)
of :mod:`tippetop.integrator` (SciPy's DOP853 algorithm: the same tableau, error norm, step-size
control, 7th-order dense output and terminal events located on the dense output; the events are
data here, ``_EVENTS``: g_n and sin(theta) reaching 0 from above, each with its :class:`StopReason`).
The compiled functions are cached on disk (``cache=True``); no function is passed to compiled
code, so the cache holds in fresh processes and joblib workers.

A run keeps the integrator's dense output (:class:`DenseOutput`: the 7th-order interpolating
polynomial of every step), so that times and extrema are located, not read off samples:
:meth:`Trajectory.at` evaluates the state at any t and :meth:`Trajectory.locate` finds the times
where a state component (or g_n) crosses a value, by bisection on the interpolant to float
resolution in t. Their accuracy is the integrator's, about rtol of the run.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import pairwise
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import integrator as _int
from .integrals import energy, jellett, modified_energy, routh
from .model import TippeTop, check_finite, check_rigid_body, check_top
from .motion import (
    COULOMB,
    EVENT_CAP,
    EVENT_CONTACT,
    EVENT_POLE,
    EVENT_SLIP_STOP,
    EVENT_STICK_LIMIT,
    EVENT_THETA,
    FRICTION_LAWS,
    P_PHI_REF,
    POLE,
    POLE_CAP_IN,
    VISCOUS,
    check_friction,
    euler_from_pole_many,
    normal_force_many,
    pole_from_euler,
    rhs_nb,
    rolling_force,
)
from .validate import ArgumentError, choice, integer, object_or_fields, real, reals, size

__all__ = [
    "MAX_RUN_BYTES",
    "MAX_RUN_OUTPUT",
    "MAX_SWITCHES",
    "SLIP_STOP",
    "SLIP_STOP_ATOL",
    "STATE_NAMES",
    "DenseOutput",
    "RunSettings",
    "SimulationError",
    "Start",
    "StopReason",
    "Trajectory",
    "check_mu",
    "normal_force",
    "nu_at_rest",
    "resolve_run",
    "rhs",
    "simulate",
    "simulate_reference",
    "slip_stop",
]

STATE_NAMES = ("theta", "phi", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y")
_N_STATE = len(STATE_NAMES)
FloatArray = NDArray[np.float64]


class StopReason(enum.Enum):
    """Why a run stopped early (the ``reason`` of a :class:`SimulationError`).

    Parameters
    ----------
    value : str
        The reason in words; ``StopReason(value)`` is the member with that value.
    """

    NO_CONTACT = "no contact at the initial state"  #: g_n <= 0 at t = 0
    CONTACT = "loss of contact"  #: g_n reached 0 from above
    POLE = "theta reached 0 or pi"  #: the Euler angles are singular there
    FAILURE = "integrator failure"  #: too small a step, too many steps, a non-finite state, an engine warning
    NOT_INVERTED = "not inverted"  #: a run asked to invert did not by its t_max
    SWITCH_LIMIT = "stick-slip switch limit"  #: a Coulomb run switched more often than its max_switches


class SimulationError(RuntimeError):
    """A run that cannot continue: loss of contact, theta reaching 0 or pi, or integrator failure.

    ``t`` is the time at which it happened, ``reason`` (a :class:`StopReason`) says why and
    ``message`` in words, ``trajectory`` holds the run up to that time (so the failure can be looked
    at, never mistaken for a finished run).

    Parameters
    ----------
    message : str
        What happened, in words.
    t : float
        The time at which it happened, s.
    trajectory : Trajectory, optional
        The run up to ``t`` (None when no sample was taken).
    reason : StopReason
        Why the run stopped (default ``StopReason.FAILURE``).

    Raises
    ------
    ValueError
        ``reason`` is not a :class:`StopReason`.
    """

    def __init__(self, message: str, t: float, trajectory: Trajectory | None = None, *,
                 reason: StopReason = StopReason.FAILURE) -> None:
        super().__init__(f"simulation stopped at t = {t:.6g} s: {message}")
        if not isinstance(reason, StopReason):
            raise ValueError(f"reason must be a StopReason; got reason={reason!r}")  # noqa: TRY004 - house rule
        self.message = message
        self.reason = reason
        self.t = t
        self.trajectory = trajectory


def normal_force(
    top: TippeTop,
    mu: float,
    theta: ArrayLike,
    theta_dot: ArrayLike,
    phi_dot: ArrayLike,
    omega3: ArrayLike,
    nu_x: ArrayLike,
    nu_y: ArrayLike = 0.0,
    friction: str = "viscous",
) -> FloatArray:
    """The normal force g_n of (equ_for_g_n), vectorised over the state (broadcast arrays), for the
    friction law ``friction`` (for the paper's viscous law it does not depend on ``nu_y``); the
    compiled :func:`tippetop.motion.normal_force_nb` at each state.

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        Friction coefficient in [0, 1e6] (s/m for the viscous law, none for Coulomb's).
    theta : array_like
        Inclination, rad, in [-1e6, 1e6].
    theta_dot, phi_dot, omega3 : array_like
        Rates and spin, rad/s, in [-1e6, 1e6].
    nu_x : array_like
        Gliding velocity of the contact point along the first axis, m/s, in [-1e3, 1e3].
    nu_y : array_like
        Gliding velocity along the second axis, m/s, in [-1e3, 1e3] (default 0).
    friction : {"viscous", "coulomb"}
        The friction law (default ``"viscous"``).

    Returns
    -------
    numpy.ndarray or float
        g_n, N, of the broadcast shape of the state arguments (a float for scalar arguments).

    Raises
    ------
    ValueError
        A value out of range, or state arrays that do not broadcast together.
    """
    law = check_friction(friction)
    check_top(top)
    mu = check_mu(mu)
    values = [reals(n, v, -RATE_MAX, RATE_MAX) for n, v in (("theta", theta), ("theta_dot", theta_dot),
                                                               ("phi_dot", phi_dot), ("omega3", omega3))]
    values += [reals(n, v, -SPEED_MAX, SPEED_MAX) for n, v in (("nu_x", nu_x), ("nu_y", nu_y))]
    try:
        th, thd, phd, w3, nx, ny = np.broadcast_arrays(*values)
    except ValueError:
        raise ArgumentError("theta", "arrays of one broadcastable shape with the other state arguments",
                            tuple(np.shape(v) for v in values)) from None
    Y = np.zeros((_N_STATE, th.size))
    for row, v in zip((0, 2, 3, 4, 5, 6), (th, thd, phd, w3, nx, ny), strict=True):
        Y[row] = v.ravel()
    out = np.empty(th.size)
    normal_force_many(law, _params(top, mu), Y, out)
    return out.reshape(th.shape) if th.ndim else out[0]


def nu_at_rest(top: TippeTop, theta: float, omega3: float, theta_dot: float = 0.0,
               phi_dot: float = 0.0) -> tuple[float, float]:
    """(nu_x, nu_y) of the contact point when the centre of mass has no horizontal velocity (its
    vertical velocity is fixed by theta_dot through the contact): v_A = horizontal part of
    omega x a with a = R (alpha 3-hat - z-hat), i.e. nu_x = R theta_dot (alpha cos theta - 1) and
    nu_y = R sin theta (omega3 + phi_dot (alpha - cos theta)). A top spun in place starts so; Fig. 3's
    runs start instead with v_A = 0, the centre of mass moving.

    Parameters
    ----------
    top : TippeTop
        The top.
    theta : float
        Inclination in [0, pi], rad.
    omega3 : float
        Spin in [-1e6, 1e6], rad/s.
    theta_dot, phi_dot : float
        Rates in [-1e6, 1e6], rad/s (default 0).

    Returns
    -------
    tuple of float
        (nu_x, nu_y), m/s.
    """
    check_top(top)
    th = real("theta", theta, 0.0, math.pi)
    w3, thd, phd = (real(n, v, -RATE_MAX, RATE_MAX) for n, v in (("omega3", omega3), ("theta_dot", theta_dot),
                                                                 ("phi_dot", phi_dot)))
    s, c = math.sin(th), math.cos(th)
    return top.R * thd * (top.alpha * c - 1.0), top.R * s * (w3 + phd * (top.alpha - c))


def rhs(top: TippeTop, mu: float, y: ArrayLike, friction: str = "viscous") -> tuple[tuple[float, ...], float]:
    """Right-hand side of (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3) for one state ``y``.

    Returns ``(dy/dt, g_n)`` with g_n from (equ_for_g_n). It runs the plain-Python form
    (``.py_func``) of the compiled right-hand side of :mod:`tippetop.motion`: the reference path
    that :func:`simulate_reference` integrates with SciPy (the algebra is checked independently
    against the SymPy derivation and the vector model).

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        Friction coefficient in [0, 1e6] (s/m for the viscous law, none for Coulomb's).
    y : array_like
        The state (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y), 7 numbers in [-1e6, 1e6]
        (rad, rad/s, m/s).
    friction : {"viscous", "coulomb"}
        The friction law (default ``"viscous"``).

    Returns
    -------
    tuple
        ``(dy/dt, g_n)``: the 7 derivatives (a tuple of float) and the normal force g_n, N.
    """
    law = check_friction(friction)
    check_top(top)
    y = reals("y", y, -RATE_MAX, RATE_MAX)
    if y.shape != (_N_STATE,):
        raise ArgumentError("y", f"a state of {_N_STATE} numbers {STATE_NAMES}", y)
    out = np.empty(_N_STATE)
    gn = rhs_nb.py_func(law, _params(top, check_mu(mu)), y, out)
    return tuple(float(v) for v in out), float(gn)


class _Derived:
    """A field of :class:`Trajectory` that follows from the states (g_n and the integrals): given to
    the constructor it is kept as given; left out, it is computed from the states on first access
    (``Trajectory._derived``) and kept. A run's integrals cost about a fifth of a 12 s run's time and
    many callers read only the angles, so a run does not compute them until asked."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, obj: object, owner: type | None = None):
        if obj is None:
            return self  # the dataclass default: "not given"
        value = obj.__dict__.get(self.name)
        if value is None:
            value = obj.__dict__[self.name] = obj._derived(self.name)
        return value

    def __set__(self, obj: object, value: object) -> None:
        if not isinstance(value, _Derived):
            obj.__dict__[self.name] = value


@dataclass(frozen=True)
class Trajectory:
    """A simulated run: equal-length arrays sampled at ``t``.

    ``energy`` is the full E (gliding included), ``modified_energy`` is E~ of (modified_energy3),
    ``routh`` is D = I3 omega3 sqrt(d(cos theta)), ``jellett`` is lambda; ``normal_force`` is g_n
    under the run's friction law ``friction``. A Coulomb run lists its stretches of gliding and
    rolling in ``info["phases"]``, as (t_start, t_end, "gliding" or "rolling").

    Parameters
    ----------
    top : TippeTop
        The top of the run.
    mu : float
        The run's friction coefficient (s/m for the viscous law, none for Coulomb's).
    t : numpy.ndarray
        Sample times, s, shape (n,).
    theta, phi : numpy.ndarray
        Inclination and precession angle at the samples, rad.
    theta_dot, phi_dot, omega3 : numpy.ndarray
        Their rates and the spin omega3, rad/s.
    nu_x, nu_y : numpy.ndarray
        Gliding velocity of the contact point, m/s.
    normal_force : numpy.ndarray, optional
        g_n of (equ_for_g_n), N; left out, computed from the states on first access.
    jellett, routh, energy, modified_energy : numpy.ndarray, optional
        The integrals lambda, D, E and E~ at the samples; left out, computed on first access.
    info : dict
        What the integrator reports (method, ``nfev``, ``nsteps``, ``phases``, ``dense``, ...).
    dense : DenseOutput, optional
        The integrator's dense output (None for a run without one).
    friction : {"viscous", "coulomb"}
        The friction law of the run (default ``"viscous"``).
    """

    top: TippeTop
    mu: float
    t: FloatArray
    theta: FloatArray
    phi: FloatArray
    theta_dot: FloatArray
    phi_dot: FloatArray
    omega3: FloatArray
    nu_x: FloatArray
    nu_y: FloatArray
    normal_force: FloatArray = field(default=_Derived(), repr=False)
    jellett: FloatArray = field(default=_Derived(), repr=False)
    routh: FloatArray = field(default=_Derived(), repr=False)
    energy: FloatArray = field(default=_Derived(), repr=False)
    modified_energy: FloatArray = field(default=_Derived(), repr=False)
    info: dict = field(default_factory=dict, repr=False, compare=False)
    dense: DenseOutput | None = field(default=None, repr=False, compare=False)
    friction: str = "viscous"

    @classmethod
    def from_states(cls, top: TippeTop, mu: float, t: FloatArray, Y: FloatArray, info: dict | None = None,
                    dense: DenseOutput | None = None, *, friction: str) -> Trajectory:
        """Build a trajectory from times ``t`` (n,) and states ``Y`` (7, n); the integrals and g_n
        (under the friction law ``friction``) are computed from the states on first access;
        ``dense`` is the run's :class:`DenseOutput` (None for a run without one).

        Parameters
        ----------
        top : TippeTop
            The top of the run.
        mu : float
            The run's friction coefficient.
        t : numpy.ndarray
            Sample times, s, shape (n,).
        Y : numpy.ndarray
            States, shape (7, n), rows in the order of ``STATE_NAMES``.
        info : dict, optional
            What the integrator reports (copied; default empty).
        dense : DenseOutput, optional
            The run's dense output.
        friction : {"viscous", "coulomb"}
            The friction law of the run, always given: the g_n computed later from the states
            depends on it.

        Returns
        -------
        Trajectory
            The run.

        Raises
        ------
        ValueError
            ``friction`` is not a law's name.
        """
        check_friction(friction)
        Y = np.ascontiguousarray(Y, dtype=float)
        th, ph, thd, phd, w3, nx, ny = (np.ascontiguousarray(row) for row in Y)
        return cls(
            top=top,
            mu=mu,
            t=np.asarray(t, dtype=float),
            theta=th,
            phi=ph,
            theta_dot=thd,
            phi_dot=phd,
            omega3=w3,
            nu_x=nx,
            nu_y=ny,
            info=dict(info or {}),
            dense=dense,
            friction=friction,
        )

    def _derived(self, name: str) -> FloatArray:
        """The integral or force ``name`` at the samples (see :class:`_Derived`)."""
        top, th, thd, phd, w3 = self.top, self.theta, self.theta_dot, self.phi_dot, self.omega3
        if name == "normal_force":
            gn = np.empty(th.size)
            normal_force_many(check_friction(self.friction), _params(top, self.mu), self.state, gn)
            return gn
        if name == "jellett":
            return jellett(top, th, phd, w3)
        if name == "routh":
            return routh(top, th, w3)
        if name == "energy":
            return energy(top, th, thd, phd, w3, self.nu_x, self.nu_y)
        return modified_energy(top, th, thd, phd, w3)

    def _dense(self) -> DenseOutput:
        if self.dense is None:
            raise ValueError(
                "this trajectory has no dense output (made with dense=False, joined from samples, or longer than "
                f"tippetop.dynamics.DENSE_MAX_STEPS = {DENSE_MAX_STEPS} steps); re-run it with simulate(..., dense=True)"
            )
        return self.dense

    def at(self, t: ArrayLike) -> FloatArray:
        """The state at time(s) ``t`` from the integrator's dense output: shape (7,) or (7, m).

        Parameters
        ----------
        t : array_like
            Time(s) in the run's interval, s.

        Returns
        -------
        numpy.ndarray
            The state(s), rows in the order of ``STATE_NAMES``: shape (7,) for a scalar ``t``, (7, m)
            for m times.

        Raises
        ------
        ValueError
            The trajectory has no dense output, or a time lies outside the run.
        """
        return self._dense()(t)

    def locate(self, quantity: str, value: float = 0.0, direction: int = 0,
               t_span: tuple[float, float] | None = None) -> FloatArray:
        """The times where ``quantity`` (a name of ``STATE_NAMES`` or ``"normal_force"``) crosses
        ``value``, located on the dense output (see :meth:`DenseOutput.locate`).

        Parameters
        ----------
        quantity : str
            A name of ``STATE_NAMES`` or ``"normal_force"``.
        value : float
            The level crossed (default 0).
        direction : int
            1 (upwards), -1 (downwards) or 0 (both, default).
        t_span : tuple of float, optional
            (t0, t1) with t0 <= t1, s (default the whole run).

        Returns
        -------
        numpy.ndarray
            The crossing times, s, increasing.
        """
        return self._dense().locate(quantity, value, direction, t_span)

    def extrema(self, kind: str = "max", t_span: tuple[float, float] | None = None) -> tuple[FloatArray, FloatArray]:
        """(times, theta values) of the maxima (``kind="max"``) or minima (``"min"``) of theta: the
        zeros of theta_dot where it changes sign from + to - (maxima) or - to + (minima), located on
        the dense output.

        Parameters
        ----------
        kind : {"max", "min"}
            Maxima (default) or minima.
        t_span : tuple of float, optional
            (t0, t1) with t0 <= t1, s (default the whole run).

        Returns
        -------
        tuple of numpy.ndarray
            (times, s; theta values, rad) of the extrema.
        """
        if kind not in ("max", "min"):
            raise ValueError(f"kind must be 'max' or 'min'; got kind={kind!r}")
        t = self.locate("theta_dot", 0.0, -1 if kind == "max" else 1, t_span)
        return t, (self.at(t)[0] if t.size else np.empty(0))

    @property
    def state(self) -> FloatArray:
        """The states as a (7, n) array in the order of ``STATE_NAMES``."""
        return np.vstack([getattr(self, name) for name in STATE_NAMES])

    def axis(self) -> FloatArray:
        """The symmetry axis 3-hat(t) = (sin th cos phi, sin th sin phi, cos th) as a (3, n) array.

        Returns
        -------
        numpy.ndarray
            The unit vector 3-hat at the samples, shape (3, n).
        """
        s = np.sin(self.theta)
        return np.vstack([s * np.cos(self.phi), s * np.sin(self.phi), np.cos(self.theta)])


#: a run keeps its dense output only up to this many steps (about 470 bytes each, so 90 MB at most);
#: a longer run is returned without it (``Trajectory.dense`` None, ``info["dense"]`` says why)
DENSE_MAX_STEPS = 200_000

_QUANTITY = {name: k for k, name in enumerate(STATE_NAMES)} | {"normal_force": _N_STATE}


@dataclass(frozen=True)
class DenseOutput:
    """The integrator's own interpolant of a run: DOP853's 7th-order dense output, one polynomial per
    step (SciPy's ``Dop853DenseOutput``). Step k covers [t0[k], t0[k] + h[k]] with the state ``y0[k]``
    at its start and the coefficients ``F[k]`` (7, 7); the last step may end early, at ``t_end``
    (a stop event). ``params`` are (m, R, alpha, I1, I3, g, mu), for g_n.

    Parameters
    ----------
    t0 : numpy.ndarray
        Start times of the steps, s, shape (k,).
    h : numpy.ndarray
        Step sizes, s, shape (k,).
    y0 : numpy.ndarray
        The state at the start of each step, shape (k, 7).
    F : numpy.ndarray
        The coefficients of each step's polynomial, shape (k, 7, 7).
    t_end : float
        End of the interpolant, s.
    params : numpy.ndarray
        The compiled code's parameters (m, R, alpha, I1, I3, g, mu, ...), for g_n.
    law : int
        The friction law's code (:data:`tippetop.motion.FRICTION_LAWS`; default 0, viscous).
    phi_ref : numpy.ndarray, optional
        Per step: NaN for a step in the Euler angles, and for a step in the polar chart (inside the
        polar cap of a viscous run, :data:`tippetop.motion.POLE_CAP_IN`) the phi where the run entered
        the chart; its state and coefficients are then the chart's, and the interpolant converts them
        (:func:`tippetop.motion.euler_from_pole`). None: every step is in the Euler angles.
    """

    t0: FloatArray
    h: FloatArray
    y0: FloatArray
    F: FloatArray
    t_end: float
    params: FloatArray
    law: int = 0
    phi_ref: FloatArray | None = None

    @property
    def t_start(self) -> float:
        return float(self.t0[0])

    def __call__(self, t: ArrayLike) -> FloatArray:
        """The state at time(s) ``t`` in [t_start, t_end]: (7,) for a scalar, (7, m) for an array."""
        tq = np.asarray(t, dtype=float)
        flat = np.atleast_1d(tq).ravel()
        if flat.size and not (flat.min() >= self.t_start and flat.max() <= self.t_end):
            bad = flat[(flat < self.t_start) | (flat > self.t_end) | np.isnan(flat)][0]
            raise ValueError(f"t must lie in the run's interval [{self.t_start!r}, {self.t_end!r}]; got t={float(bad)!r}")
        out = np.empty((_N_STATE, flat.size))
        _int.dense_many(self.t0, self.h, self.y0, self.F, flat, out)
        if self.phi_ref is not None:  # the steps in the polar chart: their states converted
            k = np.clip(np.searchsorted(self.t0, flat, side="right") - 1, 0, self.t0.size - 1)
            ref = self.phi_ref[k]
            for r in np.unique(ref[~np.isnan(ref)]):
                sel = ref == r
                out[:, sel] = _euler(_chart_params(self.params, r), out[:, sel])
        return out[:, 0] if tq.ndim == 0 else out

    def _blocks(self) -> list[tuple[int, int, int, FloatArray]]:
        """(first step, end step, code, parameters) of the runs of steps in one chart."""
        if self.phi_ref is None:
            return [(0, self.t0.size, self.law, self.params)]
        polar = ~np.isnan(self.phi_ref)
        edges = [0, *(np.flatnonzero(np.diff(self.phi_ref.view(np.int64)) != 0) + 1), self.t0.size]
        out = []
        for a, b in pairwise(edges):
            if polar[a]:
                out.append((a, b, POLE, _chart_params(self.params, self.phi_ref[a])))
            else:
                out.append((a, b, self.law, self.params))
        return out

    def locate(self, quantity: str, value: float = 0.0, direction: int = 0,
               t_span: tuple[float, float] | None = None) -> FloatArray:
        """The times in ``t_span`` (default the whole run) where ``quantity`` - ``value`` changes sign,
        upwards (``direction`` = 1), downwards (-1) or both (0), as an increasing array.

        ``quantity`` is a name of ``STATE_NAMES`` or ``"normal_force"`` (g_n of (equ_for_g_n)). Each
        step's polynomial is scanned at 16 equal sub-intervals for sign changes (a value exactly 0 at
        the start of a sub-interval does not count, so theta_dot(0) = 0 of a run from rest is not a
        crossing), and each change is bisected to float resolution in t. The times are roots of the
        interpolant; against the exact solution they carry the integrator's error (about rtol).

        Parameters
        ----------
        quantity : str
            A name of ``STATE_NAMES`` or ``"normal_force"``.
        value : float
            The level crossed, finite (default 0).
        direction : int
            1 (upwards), -1 (downwards) or 0 (both, default).
        t_span : tuple of float, optional
            (t0, t1) with t0 <= t1, s (default the whole run).

        Returns
        -------
        numpy.ndarray
            The crossing times, s, increasing.

        Raises
        ------
        ValueError
            An unknown ``quantity``, a ``direction`` not -1, 0 or 1, a non-finite ``value`` or an
            empty ``t_span``.
        """
        return self.crossings(quantity, value, direction, t_span)[0]

    def crossings(self, quantity: str, value: float = 0.0, direction: int = 0,
                  t_span: tuple[float, float] | None = None) -> tuple[FloatArray, np.ndarray]:
        """(times, upward): :meth:`locate`'s times, and whether each crossing is upwards, from the same
        scan (so that maxima and minima come from one pass over the steps).

        Parameters
        ----------
        quantity, value, direction, t_span
            As :meth:`locate`.

        Returns
        -------
        tuple of numpy.ndarray
            The crossing times (s, increasing) and a boolean array, True where the crossing is upwards.

        Raises
        ------
        ValueError
            As :meth:`locate`.
        """
        if quantity not in _QUANTITY:
            raise ValueError(f"quantity must be one of {sorted(_QUANTITY)}; got quantity={quantity!r}")
        if direction not in (-1, 0, 1):
            raise ValueError(f"direction must be -1, 0 or 1; got direction={direction!r}")
        value = check_finite("value", value)
        lo, hi = (self.t_start, self.t_end) if t_span is None else (float(t_span[0]), float(t_span[1]))
        if not lo <= hi:
            raise ValueError(f"t_span must be an interval (t0, t1) with t0 <= t1; got t_span={t_span!r}")
        times, ups = [], []
        for a, b, code, pp in self._blocks():
            end = self.t_end if b == self.t0.size else float(self.t0[b])
            t, up = _int.roots(_QUANTITY[quantity], value, direction, code, pp, self.t0[a:b], self.h[a:b],
                               self.y0[a:b], self.F[a:b], end, 16)
            times.append(t)
            ups.append(up)
        t = times[0] if len(times) == 1 else np.concatenate(times)
        up = (ups[0] if len(ups) == 1 else np.concatenate(ups)).astype(bool)
        inside = (t >= lo) & (t <= hi)
        return t[inside], up[inside]

    def shifted(self, dt: float, dphi: float) -> DenseOutput:
        """The same interpolant with time shifted by ``dt`` and phi by ``dphi`` (to join runs).

        Parameters
        ----------
        dt : float
            Time shift, s.
        dphi : float
            Shift of phi, rad.

        Returns
        -------
        DenseOutput
            The shifted interpolant.
        """
        y0 = self.y0.copy()
        if self.phi_ref is None:
            y0[:, 1] += dphi
            return DenseOutput(self.t0 + dt, self.h, y0, self.F, self.t_end + dt, self.params, self.law)
        euler = np.isnan(self.phi_ref)
        y0[euler, 1] += dphi
        return DenseOutput(self.t0 + dt, self.h, y0, self.F, self.t_end + dt, self.params, self.law,
                           self.phi_ref + dphi)

    @staticmethod
    def join(parts: Sequence[DenseOutput]) -> DenseOutput:
        """One interpolant from consecutive pieces (each starting where the previous one ends).

        Parameters
        ----------
        parts : collections.abc.Sequence of DenseOutput
            The pieces in time order (at least one).

        Returns
        -------
        DenseOutput
            The joined interpolant (the parameters and friction law of the first piece).
        """
        refs = None
        if any(p.phi_ref is not None for p in parts):
            refs = np.concatenate([np.full(p.t0.size, np.nan) if p.phi_ref is None else p.phi_ref for p in parts])
        return DenseOutput(np.concatenate([p.t0 for p in parts]), np.concatenate([p.h for p in parts]),
                           np.concatenate([p.y0 for p in parts]), np.concatenate([p.F for p in parts]),
                           parts[-1].t_end, parts[0].params, parts[0].law, refs)


# ----------------------------------------------------------------------------- compiled back end
# Parameters are passed to the compiled code as p = (m, R, alpha, I1, I3, g, mu); the equations are
# tippetop.motion's, the integrator tippetop.integrator's (the DOP853 tableau as data).
_N = 7
_MAX_STEPS = 20_000_000  # a run needing more steps is reported as an integrator failure
_RTOL_MIN = 100 * np.finfo(float).eps  # below this SciPy clips rtol with a warning; here it is an error
#: the default budget of stick-slip switches of a Coulomb run (simulate's max_switches); a run that
#: needs more stops with StopReason.SWITCH_LIMIT (a top that keeps sticking and slipping at every
#: nutation, e.g. Example 1 at mu = 0.03, 250 rad/s: 10 000 switches in 98.6 s)
MAX_SWITCHES = 10_000


class _Switch(enum.Enum):
    """What a Coulomb run does at a switching event (the run goes on, in the other mode)."""

    ROLL = "the gliding stopped: the top rolls"  #: |v_A| fell to slip_stop(atol): v_A is set to 0
    GLIDE = "rolling needs more friction than mu g_n: the top glides"  #: the rolling force left the cone
    THETA = "theta reached the stop level"  #: the run ends there (simulate's stop_theta)
    CAP_IN = "pi - theta fell to POLE_CAP_IN: the run goes on in the polar chart"  #: viscous law only
    CAP_OUT = "pi - theta rose to POLE_CAP_OUT: the run goes on in the Euler angles"


#: the events of a run, as data: (event code, direction, what it means) - g_n and sin(theta)
#: reaching 0 from above end the run; the Coulomb law adds one switch per phase: while gliding,
#: |v_A| falling to slip_stop(atol); while rolling, the rolling force reaching the cone
_EVENTS = ((EVENT_CONTACT, -1, StopReason.CONTACT), (EVENT_POLE, -1, StopReason.POLE))
_SWITCH_EVENTS = {"gliding": ((EVENT_SLIP_STOP, -1, _Switch.ROLL),), "rolling": ((EVENT_STICK_LIMIT, -1, _Switch.GLIDE),)}
_THETA_EVENT = (EVENT_THETA, 1, _Switch.THETA)
#: whether viscous runs change to the polar chart in the polar cap (off only to time the Euler angles alone)
_POLAR_CHART = True
#: the polar cap's edge, in the Euler angles (entering) and in the polar chart (leaving)
_CAP_EVENTS = {False: ((EVENT_CAP, -1, _Switch.CAP_IN),), True: ((EVENT_CAP, 1, _Switch.CAP_OUT),)}


def _with_cap(events: tuple, polar: bool) -> tuple:
    """A viscous phase's events: the cap's event in place of the pole's (in the Euler angles it is
    min(theta, pi - theta - POLE_CAP_IN), which also reaches 0 where theta reaches 0: one event
    for both, told apart by theta; in the polar chart there is no pole)."""
    return tuple(e for e in events if e[0] != EVENT_POLE) + _CAP_EVENTS[polar]


#: Coulomb's law: the gliding stops (v_A is set to 0 and the top rolls) when |v_A| falls to
#: slip_stop(atol) = max(SLIP_STOP, SLIP_STOP_ATOL * atol), in m/s. The step-size control holds the
#: components of v_A only to about atol once |v_A| is that small, and the friction direction v_A / |v_A|
#: turns at a rate ~ 1 / |v_A|: below a few atol the numerical |v_A| wanders instead of falling (at rtol
#: 3e-6, atol 3e-8, Example 1 at mu = 0.0182, 80 rad/s, rolling start: |v_A| between 3e-9 and 5e-8 for 60 ms,
#: 658 000 steps, before it happened to reach 1e-9). At atol <= 1e-10, the book's runs, the level is 1e-9.
SLIP_STOP = 1e-9
#: the multiple of a run's atol below which a Coulomb run's gliding speed is not followed (:func:`slip_stop`)
SLIP_STOP_ATOL = 10.0


def slip_stop(atol: float) -> float:
    """The gliding speed at which a Coulomb run of :func:`simulate` rolls (v_A is set to 0).

    Parameters
    ----------
    atol : float
        The run's absolute tolerance, in (0, 1e-3].

    Returns
    -------
    float
        The larger of :data:`SLIP_STOP` and :data:`SLIP_STOP_ATOL` times ``atol``, m/s.

    Raises
    ------
    ValueError
        If ``atol`` is not a real number in (0, 1e-3].
    """
    return max(SLIP_STOP, SLIP_STOP_ATOL * real("atol", atol, 0.0, TOL_MAX, lo_open=True))


def _params(top: TippeTop, mu: float, theta_stop: float = math.pi, slip: float = SLIP_STOP) -> FloatArray:
    """p = (m, R, alpha, I1, I3, g, mu, theta level of the stop event, slip speed of the stick event
    (:func:`slip_stop`), phi where a run enters the polar chart)."""
    return np.array([top.m, top.R, top.alpha, top.I1, top.I3, top.g, mu, theta_stop, slip, 0.0], dtype=np.float64)


def _rhs_fast(top: TippeTop, mu: float, y: ArrayLike) -> tuple[FloatArray, float]:
    """The compiled right-hand side for one state: ``(dy/dt, g_n)``, for tests against :func:`rhs`."""
    out = np.empty(_N)
    gn = rhs_nb(check_friction("viscous"), _params(top, mu), np.asarray(y, dtype=np.float64), out)
    return out, float(gn)


#: bounds of a run's arguments (also in the error messages), shared by every simulator of the library
#: (:class:`Start`, :class:`RunSettings`). Spins and rates beyond 1e6 rad/s and gliding speeds beyond
#: 1e3 m/s are no tippe top's, and there round-off, not physics, decides whether g_n reaches 0;
#: tolerances looser than 1e-3 let the integrator report round-off as a loss of contact.
RATE_MAX, SPEED_MAX, MU_MAX, T_END_MAX, TOL_MAX = 1e6, 1e3, 1e6, 1e6, 1e-3

#: the memory a run of :func:`simulate` may take at its peak, the result and every temporary included:
#: the samples (states, integrals, normal force: about 105 bytes each in the result, and a peak of
#: about 300 bytes each above the process's base, measured at 1e6 and 3e6 samples; RUN_BYTES_PER_SAMPLE
#: = 320 allows for that) plus the dense output (at most DENSE_MAX_STEPS steps of about 470 bytes)
MAX_RUN_BYTES = 2**30
RUN_BYTES_PER_SAMPLE = 320
#: the most output samples of one run: (MAX_RUN_BYTES - dense output) / RUN_BYTES_PER_SAMPLE, about 3.06e6
MAX_RUN_OUTPUT = (MAX_RUN_BYTES - 470 * DENSE_MAX_STEPS) // RUN_BYTES_PER_SAMPLE


@dataclass(frozen=True)
class Start:
    """A validated initial state of the top (phi(0) = 0), the one set of checks of every simulator:
    ``theta0`` in (0, pi); ``omega3_0``, ``theta_dot0``, ``phi_dot0`` in [-1e6, 1e6] rad/s;
    ``nu_x0``, ``nu_y0`` (the contact point's gliding velocity) in [-1e3, 1e3] m/s. A bad value is an
    :class:`~tippetop.validate.ArgumentError` naming it. Every simulator runs from it,
    ``simulate(top, mu, start=start, t_end=...)`` (or ``**start.kwargs()``); :meth:`spun_in_place` is the
    start of a top spun with its centre of mass at rest.

    Parameters
    ----------
    theta0 : float
        Initial inclination theta(0) in (0, pi), rad.
    omega3_0 : float
        Initial spin omega3(0) in [-1e6, 1e6], rad/s.
    theta_dot0, phi_dot0 : float
        Initial rates in [-1e6, 1e6], rad/s (default 0).
    nu_x0, nu_y0 : float
        Initial gliding velocity of the contact point in [-1e3, 1e3], m/s (default 0).
    """

    theta0: float
    omega3_0: float
    theta_dot0: float = 0.0
    phi_dot0: float = 0.0
    nu_x0: float = 0.0
    nu_y0: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "theta0", real("theta0", self.theta0, 0.0, math.pi, lo_open=True, hi_open=True))
        for name in ("omega3_0", "theta_dot0", "phi_dot0"):
            object.__setattr__(self, name, real(name, getattr(self, name), -RATE_MAX, RATE_MAX))
        for name in ("nu_x0", "nu_y0"):
            object.__setattr__(self, name, real(name, getattr(self, name), -SPEED_MAX, SPEED_MAX))

    @classmethod
    def spun_in_place(cls, top: TippeTop, theta0: float, omega3_0: float, theta_dot0: float = 0.0,
                      phi_dot0: float = 0.0) -> Start:
        """The start whose centre of mass has no horizontal velocity (:func:`nu_at_rest`).

        Parameters
        ----------
        top : TippeTop
            The top.
        theta0 : float
            Initial inclination in (0, pi), rad.
        omega3_0 : float
            Initial spin in [-1e6, 1e6], rad/s.
        theta_dot0, phi_dot0 : float
            Initial rates in [-1e6, 1e6], rad/s (default 0).

        Returns
        -------
        Start
            The start, with ``nu_x0``, ``nu_y0`` from :func:`nu_at_rest`.
        """
        s = cls(theta0, omega3_0, theta_dot0, phi_dot0)  # checked here, so a bad value is named as the caller named it
        nx, ny = nu_at_rest(top, s.theta0, s.omega3_0, s.theta_dot0, s.phi_dot0)
        return cls(s.theta0, s.omega3_0, s.theta_dot0, s.phi_dot0, nx, ny)

    def kwargs(self) -> dict[str, float]:
        """The start as keyword arguments of :func:`simulate` and the other simulators.

        Returns
        -------
        dict
            ``theta0``, ``omega3_0``, ``theta_dot0``, ``phi_dot0``, ``nu_x0``, ``nu_y0`` to their values.
        """
        return {"theta0": self.theta0, "omega3_0": self.omega3_0, "theta_dot0": self.theta_dot0,
                "phi_dot0": self.phi_dot0, "nu_x0": self.nu_x0, "nu_y0": self.nu_y0}

    def state(self) -> FloatArray:
        """The state vector y(0) = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y) with phi = 0.

        Returns
        -------
        numpy.ndarray
            y(0), shape (7,).
        """
        return np.array([self.theta0, 0.0, self.theta_dot0, self.phi_dot0, self.omega3_0, self.nu_x0, self.nu_y0])


@dataclass(frozen=True)
class RunSettings:
    """Validated settings of a run, the one set of checks of every simulator: ``t_end`` in
    (0, ``max_t_end``] s (default 1e6); ``dt_out`` in (0, t_end] with at most ``max_samples`` output
    samples (default ``MAX_RUN_OUTPUT``, about 3.06e6, so that a run peaks below ``MAX_RUN_BYTES`` = 1 GiB;
    a simulator whose samples cost more lowers it); ``rtol`` in [100 machine epsilons, 1e-3]; ``atol`` in (0, 1e-3].
    Every simulator takes it, ``simulate(top, mu, theta0, omega3_0, settings=settings)``, and checks it
    again under its own bounds (:func:`resolve_run`).

    Parameters
    ----------
    t_end : float
        End time in (0, ``max_t_end``], s.
    dt_out : float
        Output interval in (0, t_end], s (default 1e-3), at most ``max_samples`` samples.
    rtol : float
        Relative tolerance in [100 machine epsilons, 1e-3] (default 1e-10).
    atol : float
        Absolute tolerance in (0, 1e-3] (default 1e-12).
    max_samples : int
        The most output samples, in [1, ``MAX_RUN_OUTPUT``] (default ``MAX_RUN_OUTPUT``).
    max_t_end : float
        The bound on ``t_end`` in (0, 1e6], s (default 1e6).
    """

    t_end: float
    dt_out: float = 1e-3
    rtol: float = 1e-10
    atol: float = 1e-12
    max_samples: int = MAX_RUN_OUTPUT
    max_t_end: float = T_END_MAX

    def __post_init__(self) -> None:
        object.__setattr__(self, "max_samples", integer("max_samples", self.max_samples, 1, MAX_RUN_OUTPUT))
        object.__setattr__(self, "max_t_end", real("max_t_end", self.max_t_end, 0.0, T_END_MAX, lo_open=True))
        t_end = real("t_end", self.t_end, 0.0, self.max_t_end, lo_open=True)
        dt_out = real("dt_out", self.dt_out, 0.0, t_end, lo_open=True)
        size("dt_out", t_end / dt_out + 2, self.max_samples,
             f"t_end / dt_out output samples (a run peaks at about {RUN_BYTES_PER_SAMPLE} bytes per sample, "
             f"MAX_RUN_BYTES = 1 GiB in all): raise dt_out or split the run (t_end={t_end!r})")
        object.__setattr__(self, "t_end", t_end)
        object.__setattr__(self, "dt_out", dt_out)
        object.__setattr__(self, "rtol", real("rtol", self.rtol, _RTOL_MIN, TOL_MAX))
        object.__setattr__(self, "atol", real("atol", self.atol, 0.0, TOL_MAX, lo_open=True))


def check_mu(mu: object) -> float:
    """The friction coefficient mu in [0, 1e6] (units of the law: s/m for the paper's viscous law,
    none for Coulomb's).

    Parameters
    ----------
    mu : float
        The friction coefficient to check, in [0, 1e6].

    Returns
    -------
    float
        ``mu`` as a float.

    Raises
    ------
    ValueError
        ``mu`` not a finite real number in [0, 1e6].
    """
    return real("mu", mu, 0.0, MU_MAX)


#: the spelled-out form of a :class:`Start` and of a :class:`RunSettings` (the simulators' parameters)
_START_FIELDS = ("theta0", "omega3_0", "theta_dot0", "phi_dot0", "nu_x0", "nu_y0")
_SETTINGS_FIELDS = ("t_end", "dt_out", "rtol", "atol")


def resolve_run(
    start: Start | None = None,
    settings: RunSettings | None = None,
    *,
    theta0: float | None = None,
    omega3_0: float | None = None,
    theta_dot0: float | None = None,
    phi_dot0: float | None = None,
    nu_x0: float | None = None,
    nu_y0: float | None = None,
    t_end: float | None = None,
    dt_out: float | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    default_rtol: float = 1e-10,
    default_atol: float = 1e-12,
    max_samples: int = MAX_RUN_OUTPUT,
    max_t_end: float = T_END_MAX,
) -> tuple[Start, RunSettings]:
    """The checked start and settings of a run, given as objects or spelled out: the one rule of every
    simulator's ``start=``/``settings=`` and its spelled-out parameters.

    The start is either ``start`` or the spelled-out ``theta0``, ``omega3_0`` (both needed) and the
    optional rates and gliding velocities; the settings are either ``settings`` or the spelled-out
    ``t_end`` (needed) and the optional ``dt_out``, ``rtol``, ``atol``. None means "not given"; the
    two groups are independent (a ``Start`` with a spelled-out ``t_end`` is a run). A spelled-out
    value left out takes :class:`Start`'s default (0) or, for the settings, ``dt_out`` = 1e-3 s and the
    simulator's ``default_rtol``, ``default_atol``. A given ``settings`` is checked again under the
    simulator's bounds, the smaller of its own and ``max_samples`` (output samples), ``max_t_end`` (s).

    Parameters
    ----------
    start : Start or None
        The initial state, or None to spell it out.
    settings : RunSettings or None
        The run's settings, or None to spell them out.
    theta0, omega3_0, theta_dot0, phi_dot0 : float or None
        Initial inclination (rad, in (0, pi)), spin and rates (rad/s, in [-1e6, 1e6]).
    nu_x0, nu_y0 : float or None
        Initial gliding velocity of the contact point (m/s, in [-1e3, 1e3]).
    t_end, dt_out : float or None
        End time and output interval (s).
    rtol, atol : float or None
        Relative and absolute tolerances of the integrator.
    default_rtol, default_atol : float
        The simulator's tolerances when neither ``settings`` nor ``rtol``, ``atol`` are given.
    max_samples : int
        The simulator's bound on the output samples, in [1, ``MAX_RUN_OUTPUT``].
    max_t_end : float
        The simulator's bound on ``t_end`` (s), in (0, 1e6].

    Returns
    -------
    tuple of (Start, RunSettings)
        The validated start and settings (a given ``Start`` itself; ``settings`` re-checked).

    Raises
    ------
    ArgumentError
        A ``ValueError`` (and ``TypeError``): ``start`` or ``settings`` not of their class or None; a
        ``Start`` together with a spelled-out start value, or a ``RunSettings`` with a spelled-out
        setting (the message names both); ``theta0``, ``omega3_0`` or ``t_end`` missing with no object
        to take it from; a bad value, named as :class:`Start` and :class:`RunSettings` name it.
    """
    max_samples = integer("max_samples", max_samples, 1, MAX_RUN_OUTPUT)
    max_t_end = real("max_t_end", max_t_end, 0.0, T_END_MAX, lo_open=True)
    default_rtol = real("default_rtol", default_rtol, _RTOL_MIN, TOL_MAX)
    default_atol = real("default_atol", default_atol, 0.0, TOL_MAX, lo_open=True)

    def spelled_settings(t_end, dt_out=1e-3, rtol=default_rtol, atol=default_atol):
        return RunSettings(t_end, dt_out, rtol, atol, max_samples=max_samples, max_t_end=max_t_end)

    start = object_or_fields("start", start, Start, dict(zip(_START_FIELDS, (
        theta0, omega3_0, theta_dot0, phi_dot0, nu_x0, nu_y0), strict=True)), ("theta0", "omega3_0"))
    settings = object_or_fields("settings", settings, RunSettings, dict(zip(_SETTINGS_FIELDS, (
        t_end, dt_out, rtol, atol), strict=True)), ("t_end",), spelled_settings)
    if max_samples < settings.max_samples or max_t_end < settings.max_t_end:  # a given settings, tighter bounds
        settings = RunSettings(settings.t_end, settings.dt_out, settings.rtol, settings.atol,
                               max_samples=min(max_samples, settings.max_samples),
                               max_t_end=min(max_t_end, settings.max_t_end))
    return start, settings


def _check_inputs(top, mu, start, settings, spelled):
    """(mu, Start, RunSettings) of :func:`simulate` and :func:`simulate_reference` (see :func:`resolve_run`)."""
    check_rigid_body(top)
    mu = check_mu(mu)
    return (mu, *resolve_run(start, settings, **spelled))


def output_times(t_end: float, dt_out: float) -> FloatArray:
    """The output times of a run: 0, dt_out, 2 dt_out, ... up to ``t_end``, with ``t_end`` itself last.

    A last multiple of ``dt_out`` that lands on ``t_end`` up to rounding (0.3 / 1e-5 * 1e-5 is
    0.30000000000000004) is set to ``t_end``: beyond it, the integrator would never reach it and the
    run would end one sample short."""
    n = math.floor(t_end / dt_out + 1e-9)
    grid = np.arange(n + 1) * dt_out
    if grid[-1] >= t_end * (1 - 1e-12):
        grid[-1] = t_end
        return grid
    return np.append(grid, t_end)


_FAILURES = {
    _int.TOO_SMALL: "integrator failure: required step size is less than spacing between numbers",
    _int.TOO_MANY: "integrator failure: the step limit tippetop.dynamics._MAX_STEPS was reached",
    _int.NONFINITE: "integrator failure: the state became non-finite",
}
_MESSAGES = {
    StopReason.NO_CONTACT: "the normal force g_n is <= 0 at the initial state: no contact",
    StopReason.CONTACT: "loss of contact: the normal force g_n reached 0",
    StopReason.POLE: "theta reached 0 or pi, where the Euler angles are singular",
}


def _stop(reason: StopReason, t: float, trajectory: Trajectory | None = None) -> SimulationError:
    return SimulationError(_MESSAGES[reason], t, trajectory, reason=reason)


def _dense_note(r: _RunResult, dense: bool) -> str:
    """What became of a run's dense output, for ``info["dense"]``."""
    if r.dense is not None:
        return "kept"
    if not dense:
        return "not requested"
    return "no step taken" if r.dense_steps == 0 else f"dropped: more than DENSE_MAX_STEPS = {DENSE_MAX_STEPS} steps"


def simulate(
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
    dense: bool = True,
    friction: str = "viscous",
    stop_theta: float | None = None,
    max_switches: int = MAX_SWITCHES,
    controller: str = "standard",
) -> Trajectory:
    """Integrate (ddth3)-(nu_y3) with g_n from (equ_for_g_n) from t = 0 to ``t_end``.

    The start is ``start`` (a :class:`Start`) or spelled out, theta(0) = ``theta0``, omega3(0) =
    ``omega3_0`` and the optional theta_dot, phi_dot, nu_x, nu_y; phi(0) = 0. The settings are
    ``settings`` (a :class:`RunSettings`) or spelled out, ``t_end`` and the optional ``dt_out``,
    ``rtol``, ``atol``; giving an object and a spelled-out value of its group is an error
    (:func:`resolve_run` states the rule). Output is sampled every ``dt_out`` seconds (and at
    ``t_end``).

    The integrator is a numba-compiled Dormand-Prince 8(5,3) (SciPy's DOP853 algorithm) with a
    compiled right-hand side; ``info`` records the method, the step-size ``controller``, the number of
    right-hand-side evaluations ``nfev`` and of steps ``nsteps``. With ``dense`` (default) the trajectory keeps
    the integrator's dense output (:class:`DenseOutput`, up to ``DENSE_MAX_STEPS`` steps), for
    :meth:`Trajectory.at` and :meth:`Trajectory.locate`.

    The Euler angles are singular at theta = pi, where an inverted top ends up. A viscous run changes,
    at an event, to the polar chart when pi - theta falls to :data:`tippetop.motion.POLE_CAP_IN`: the
    vector form of (TT_equ) (:func:`tippetop.motion.vector_form`) in the state (3-hat_X, 3-hat_Y,
    omega, r_dot), which has no singularity there; it changes back when pi - theta rises to
    :data:`tippetop.motion.POLE_CAP_OUT`. ``info["polar_chart"]`` lists those stretches as (t_in,
    t_out). Samples and dense output are Euler-angle states throughout; inside the cap phi is the
    azimuth of the axis within pi of its value at the entry (it jumps by 2 pi where the azimuth wraps).
    Coulomb's law stays in the Euler angles.

    ``friction`` names the friction law (:data:`tippetop.motion.FRICTION_LAWS`): ``"viscous"``, the
    paper's F = -mu g_n v_A, or ``"coulomb"``, |F| = mu g_n against v_A while the top glides and the
    rolling top (v_A = 0) while the force rolling needs lies in the cone |F| <= mu g_n. A Coulomb run
    switches at events: when |v_A| falls to :func:`slip_stop` (1e-9 m/s, or 10 atol if that is
    larger) v_A is set to 0 and the top rolls; when the rolling force reaches the cone it glides
    again. ``info["phases"]`` lists the stretches as (t_start, t_end, "gliding" | "rolling"); at
    mu = 0 no switch exists and the run is the viscous law's.

    Parameters
    ----------
    top : TippeTop
        The top (a rigid body: I3 <= 2 I1).
    mu : float
        Friction coefficient in [0, 1e6] (s/m for the viscous law, none for Coulomb's).
    theta0 : float, optional
        Initial inclination theta(0) in (0, pi), rad; needed unless ``start`` is given.
    omega3_0 : float, optional
        Initial spin omega3(0) in [-1e6, 1e6], rad/s; needed unless ``start`` is given.
    t_end : float, optional
        End time in (0, 1e6], s; needed unless ``settings`` is given.
    theta_dot0, phi_dot0 : float, optional
        Initial rates in [-1e6, 1e6], rad/s (default 0).
    nu_x0, nu_y0 : float, optional
        Initial gliding velocity of the contact point in [-1e3, 1e3], m/s (default 0).
    start : Start, optional
        The whole initial state, instead of ``theta0`` ... ``nu_y0``.
    settings : RunSettings, optional
        The whole settings, instead of ``t_end``, ``dt_out``, ``rtol``, ``atol``.
    dt_out : float, optional
        Output interval in (0, t_end], s (default 1e-3), at most ``MAX_RUN_OUTPUT`` samples.
    rtol : float, optional
        Relative tolerance in [100 machine epsilons, 1e-3] (default 1e-10).
    atol : float, optional
        Absolute tolerance in (0, 1e-3] (default 1e-12).
    dense : bool
        Keep the dense output (default True).
    friction : str
        ``"viscous"`` (default) or ``"coulomb"``.
    stop_theta : float, optional
        End the run where theta first rises through this level in (theta0, pi), rad (an event located
        on the dense output; the last sample is that point, ``info["stopped"]`` says so).
    max_switches : int
        The most stick-slip switches of a Coulomb run, in [0, 1e7] (default ``MAX_SWITCHES``).
    controller : str
        The step-size rule after an accepted step: ``"standard"`` (default), SciPy's DOP853 rule
        h min(10, 0.9 err^(-1/8)), which every run of the book's chapters uses (each step as SciPy's, to
        round-off; the friction-law explorer's slider moves take ``"pi"``);
        or ``"pi"``, Gustafsson's proportional-integral rule h min(10, 0.9 err^(-0.7/8) max(err_prev,
        1e-4)^(0.4/8)), err_prev the error norm of the step before (Hairer and Wanner, Solving Ordinary
        Differential Equations II, Section IV.2): other steps than SciPy's, and on the Fig. 3 run measured
        by ``benchmarks/bench_peers.py`` a given error in less time. After a rejected step both take SciPy's.

    Returns
    -------
    Trajectory
        The run, sampled at the times of ``output_times(t_end, dt_out)`` (0, dt_out, 2 dt_out, ..., t_end).

    Raises
    ------
    SimulationError
        The top loses contact (g_n <= 0), theta reaches 0 or pi, the integrator fails, or a Coulomb
        run needs more than ``max_switches`` switches (``StopReason.SWITCH_LIMIT``).
    ValueError
        Bad input (an :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    law = check_friction(friction)
    mu, start, run = _check_inputs(top, mu, start, settings, {
        "theta0": theta0, "omega3_0": omega3_0, "theta_dot0": theta_dot0, "phi_dot0": phi_dot0, "nu_x0": nu_x0,
        "nu_y0": nu_y0, "t_end": t_end, "dt_out": dt_out, "rtol": rtol, "atol": atol})
    if not isinstance(dense, bool | np.bool_):
        raise ArgumentError("dense", "True or False", dense)
    choice("controller", controller, tuple(_int.CONTROLLERS))
    theta0, y0 = start.theta0, start.state()
    t_eval = output_times(run.t_end, run.dt_out)
    if stop_theta is not None:
        stop_theta = check_finite("stop_theta", stop_theta)
        if not theta0 < stop_theta < math.pi:
            raise ValueError(f"stop_theta must lie in (theta0, pi) = ({theta0!r}, pi); got stop_theta={stop_theta!r}")
    p = _params(top, mu, math.pi if stop_theta is None else stop_theta, slip_stop(run.atol))  # pi: never reached
    max_switches = integer("max_switches", max_switches, 0, 10**7)
    events = _EVENTS + ((_THETA_EVENT,) if stop_theta is not None else ())
    r = _run(law, p, y0, t_eval, run, events, switching=law == COULOMB and mu > 0,
             dense_max=DENSE_MAX_STEPS if dense else 0, max_switches=max_switches, controller=controller)
    info, t_stop, Ys, n, status = r.info, r.t_stop, r.states, r.n, r.status
    info["dense"] = _dense_note(r, dense)
    t_out = t_eval[:n]
    if status == _int.EVENT and r.what is _Switch.THETA:  # a requested stop: the run ends at it
        info["stopped"] = f"theta reached stop_theta = {stop_theta!r} at t = {t_stop!r} s"
        t_out, Ys = np.append(t_out, t_stop), np.hstack([Ys, r.y_stop[:, None]])
        n, status = n + 1, _int.OK
    traj = Trajectory.from_states(top, mu, t_out, Ys, info, r.dense, friction=friction) if n else None
    if status == _int.NO_CONTACT:  # g_n <= 0 where a phase starts: at t = 0, or at a stick-slip switch
        raise _stop(StopReason.NO_CONTACT if t_stop == 0.0 else StopReason.CONTACT, t_stop, traj)
    if status == _int.EVENT:
        raise _stop(r.what, t_stop, traj)
    if status == _SWITCHES:
        raise SimulationError(f"more than max_switches = {max_switches} stick-slip switches (the top keeps "
                              "sticking and slipping; raise max_switches to follow it further)",
                              t_stop, traj, reason=StopReason.SWITCH_LIMIT)
    if status != _int.OK:
        theta_stop = None if r.y_stop is None else float(r.y_stop[0])
        raise SimulationError(_FAILURES[int(status)] + _near_pole(theta_stop), t_stop, traj, reason=StopReason.FAILURE)
    return traj


def _near_pole(th: float | None) -> str:
    """'' or, when the integrator failed at theta = ``th`` within 1e-6 rad of 0 or pi, a note that the
    Euler angles are singular there (phi_dot grows like 1/sin theta and the steps shrink)."""
    if th is None or not math.isfinite(th) or min(th, math.pi - th) > 1e-6:
        return ""
    return (f", at theta = {th!r} (pi - theta = {math.pi - th:.3g}): the Euler angles are singular at the pole, "
            "where phi_dot grows like 1/sin(theta) and the step size shrinks (the viscous law changes to its polar "
            "chart near theta = pi, Coulomb's law does not, and neither near theta = 0); stop the run earlier "
            "(stop_theta) or use simulate_vector, whose state has no pole")


_SWITCHES = -1  # status of _run: too many stick-slip switches


def _mode(law: int, p: FloatArray, y: FloatArray) -> str:
    """"rolling" for a Coulomb state with v_A = 0 whose rolling force lies in the cone, else "gliding"."""
    if law == COULOMB and y[5] == 0.0 and y[6] == 0.0 and rolling_force(p, y)[3]:
        return "rolling"
    return "gliding"


class _RunResult(NamedTuple):
    """What :func:`_run` returns: the states at ``t_eval[:n]``, how the run ended and its record."""

    states: FloatArray  #: (7, n) states at t_eval[:n]
    n: int  #: the number of output samples reached
    status: int  #: integrator.OK, integrator.EVENT, a failure code or _SWITCHES
    what: StopReason | _Switch | None  #: what the last event meant (None when no event ended the run)
    t_stop: float  #: where the run ended (s)
    y_stop: FloatArray  #: the state at t_stop
    info: dict  #: method, nfev, nsteps, tolerances, phases, switch_events
    dense: DenseOutput | None  #: the dense output, None when not kept
    dense_steps: int  #: the steps of dense output kept (-1: more than dense_max)


# The dense store of a run starts with room for 5/4 of the steps the last run of its friction law kept
# (256 to 16384), and doubles when full. The run keeps views of the store when it fills half of it or more
# (as it always does after a doubling), else copies of the rows it used: so a trajectory holds at most
# twice the memory its dense output needs, and a run like the last one is neither copied nor grown
# (copying a Fig. 3 run's dense output at rtol 1e-12 into fresh memory cost a quarter of the run). The
# results do not depend on it.
_DENSE_ROOM = dict.fromkeys((*FRICTION_LAWS.values(), POLE), 16384)


def _chart_params(p: FloatArray, phi_ref: float) -> FloatArray:
    """The parameters ``p`` of a stretch in the polar chart entered at phi = ``phi_ref``."""
    pp = p.copy()
    pp[P_PHI_REF] = phi_ref
    return pp


def _to_pole(p: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(parameters, state) of the polar chart at the Euler-angle state ``y``: phi there is the chart's
    reference for phi (``p[P_PHI_REF]``)."""
    pp, c = _chart_params(p, y[1]), np.empty(_N)
    pole_from_euler(pp, np.ascontiguousarray(y, dtype=float), c)
    return pp, c


def _euler(pp: FloatArray, C: FloatArray) -> FloatArray:
    """The Euler-angle states (7, n) of the polar-chart states ``C`` (7, n) (parameters ``pp``)."""
    out = np.empty_like(C)
    euler_from_pole_many(pp, np.ascontiguousarray(C, dtype=float), out)
    return out


def _dense_part(out: _int.Integration, nd: int, t_last: float, pp: FloatArray, law: int, polar: bool) -> DenseOutput:
    """A phase's dense output: views of the store when it fills half of it or more, else copies."""
    rows = [a[:nd] if 2 * nd >= out.dense[0].shape[0] else a[:nd].copy() for a in out.dense]
    return DenseOutput(*rows, t_last, pp, law, np.full(nd, pp[P_PHI_REF]) if polar else None)


def _run(law: int, p: FloatArray, y0: FloatArray, t_eval: FloatArray, run: RunSettings, events: tuple, *,
         switching: bool, dense_max: int, max_switches: int = MAX_SWITCHES, controller: str = "standard") -> _RunResult:
    """Integrate phase by phase: with ``switching`` (Coulomb, mu > 0) each phase adds its switching
    event (:data:`_SWITCH_EVENTS`) to ``events``; a switch ends the phase and the next starts from
    the state there (with v_A = 0 after the gliding stops); a stop event or a failure ends the run.
    The viscous law changes to the polar chart inside the polar cap pi - theta < POLE_CAP_IN and back
    at POLE_CAP_OUT (:data:`_CAP_EVENTS`); the samples and the result are Euler-angle states.
    ``run`` gives t_end and the tolerances; the dense output is kept for at most ``dense_max`` steps; the
    step-size rule is ``controller`` (a name of :data:`tippetop.integrator.CONTROLLERS`)."""
    charts = law == VISCOUS and _POLAR_CHART
    polar = charts and math.pi - y0[0] < POLE_CAP_IN
    (pp, y), t0, k0, mode = (_to_pole(p, y0) if polar else (p, y0)), 0.0, 0, _mode(law, p, y0)
    Ys, dense_parts, phases, caps = [], [], [], []
    nfev = nsteps = nd_total = switches = 0
    while True:
        phase_events = _with_cap(events, polar) if charts else events + (_SWITCH_EVENTS[mode] if switching else ())
        code = POLE if polar else law
        out = _int.integrate(
            code, pp, y, t0, t_eval[k0:], run.t_end, rtol=run.rtol, atol=run.atol, max_steps=_MAX_STEPS - nsteps,
            codes=np.array([e[0] for e in phase_events], dtype=np.int64),
            directions=np.array([e[1] for e in phase_events], dtype=np.int64),
            dense_max=max(dense_max - nd_total, 0) if nd_total >= 0 else 0,
            dense_cap=min(max(_DENSE_ROOM[code] * 5 // 4, 256), 16384), controller=_int.CONTROLLERS[controller])
        n, status, nd, t_stop = out.n_out, out.status, out.n_dense, float(out.t_stop)
        nfev, nsteps, k0 = nfev + out.nfev, nsteps + out.nsteps, k0 + n
        Ys.append(_euler(pp, out.Y[:, :n]) if polar else out.Y[:, :n])
        if nd > 0 and nd_total >= 0:
            _DENSE_ROOM[code] = nd
            t_last = t_stop if status == _int.EVENT else float(out.dense[0][nd - 1] + out.dense[1][nd - 1])
            dense_parts.append(_dense_part(out, nd, t_last, pp, law, polar))
            nd_total += nd
        elif nd < 0:
            nd_total = -1
        if phases and phases[-1][2] == mode:  # a stop of the gliding where the cone cannot hold the top
            phases[-1] = (phases[-1][0], t_stop, mode)
        else:
            phases.append((t0, t_stop, mode))
        if polar:
            caps.append((t0, t_stop))
        what = phase_events[out.event][2] if status == _int.EVENT else None
        y_stop = _euler(pp, np.asarray(out.y_stop)[:, None])[:, 0] if polar else np.array(out.y_stop)
        if what is _Switch.CAP_IN and y_stop[0] < math.pi / 2:
            what = StopReason.POLE  # the cap's event in the Euler angles is theta reaching 0
        if what in (_Switch.CAP_IN, _Switch.CAP_OUT):  # the other chart, from the same state
            polar, t0 = not polar, t_stop
            pp, y = _to_pole(p, y_stop) if polar else (p, y_stop)
            continue
        if what not in (_Switch.ROLL, _Switch.GLIDE):
            break
        switches += 1
        if switches > max_switches:
            status = _SWITCHES
            break
        y = y_stop.copy()
        y[5] = y[6] = 0.0  # v_A = 0 at a switch (the interpolant's is slip_stop(atol) or less)
        # after the gliding stops, it rolls if the cone allows; past the cone, it glides (even where
        # round-off puts the force at the restart just inside)
        mode = _mode(law, p, y) if what is _Switch.ROLL else "gliding"
        t0 = t_stop
    info = {"method": "numba DOP853", "controller": controller, "nfev": int(nfev), "nsteps": int(nsteps), "rtol": run.rtol, "atol": run.atol,
            "phases": tuple(phases), "switch_events": switches, "polar_chart": tuple(caps)}
    dense_out = None
    if dense_parts and nd_total > 0:
        dense_out = dense_parts[0] if len(dense_parts) == 1 else DenseOutput.join(dense_parts)
    Y = Ys[0] if len(Ys) == 1 and Ys[0].flags.c_contiguous else np.hstack(Ys)  # no copy of a whole run
    return _RunResult(Y, k0, int(status), what, t_stop, y_stop, info, dense_out, nd_total)


def simulate_reference(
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
    method: str = "DOP853",
    friction: str = "viscous",
) -> Trajectory:
    """The same run as :func:`simulate`, integrated by SciPy's ``solve_ivp(method=method)`` with the
    plain-Python :func:`rhs`: the slow reference the compiled path is checked and timed against.

    Same inputs, errors and events as :func:`simulate` (the start and settings as objects or spelled
    out, :func:`resolve_run`), for the paper's viscous law only.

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
        End time in (0, 1e6], s; needed unless ``settings`` is given.
    theta_dot0, phi_dot0 : float, optional
        Initial rates in [-1e6, 1e6], rad/s (default 0).
    nu_x0, nu_y0 : float, optional
        Initial gliding velocity of the contact point in [-1e3, 1e3], m/s (default 0).
    start : Start, optional
        The whole initial state, instead of ``theta0`` ... ``nu_y0``.
    settings : RunSettings, optional
        The whole settings, instead of ``t_end``, ``dt_out``, ``rtol``, ``atol``.
    dt_out : float, optional
        Output interval in (0, t_end], s (default 1e-3).
    rtol : float, optional
        Relative tolerance in [100 machine epsilons, 1e-3] (default 1e-10).
    atol : float, optional
        Absolute tolerance in (0, 1e-3] (default 1e-12).
    method : str
        An explicit solve_ivp method: ``"DOP853"`` (default), ``"RK45"`` or ``"RK23"``.
    friction : str
        ``"viscous"`` (the only law here; ``"coulomb"`` is refused: it needs :func:`simulate`'s switching).

    Returns
    -------
    Trajectory
        The run, without dense output.

    Raises
    ------
    SimulationError
        The top loses contact, theta reaches 0 or pi, or the integrator fails.
    ValueError
        Bad input, named.
    """
    choice("method", method, ("DOP853", "RK45", "RK23"))
    if check_friction(friction) == COULOMB:
        raise ValueError("simulate_reference integrates the paper's viscous law only (friction='viscous'); "
                         "got friction='coulomb', which needs the switching of simulate")
    mu, start, run = _check_inputs(top, mu, start, settings, {
        "theta0": theta0, "omega3_0": omega3_0, "theta_dot0": theta_dot0, "phi_dot0": phi_dot0, "nu_x0": nu_x0,
        "nu_y0": nu_y0, "t_end": t_end, "dt_out": dt_out, "rtol": rtol, "atol": atol})
    t_end, rtol, atol = run.t_end, run.rtol, run.atol
    y0 = start.state()
    t_eval = output_times(t_end, run.dt_out)

    def f(_t, y):
        return rhs(top, mu, y, friction)[0]

    def contact(_t, y):
        return rhs(top, mu, y, friction)[1]

    def pole(_t, y):
        return math.sin(y[0])

    contact.terminal = True
    contact.direction = -1
    pole.terminal = True
    pole.direction = -1
    if rhs(top, mu, y0, friction)[1] <= 0:
        raise _stop(StopReason.NO_CONTACT, 0.0)
    from scipy.integrate import solve_ivp  # here, not at the top: importing tippetop loads no scipy.integrate

    sol = solve_ivp(f, (0.0, t_end), y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol, events=(contact, pole))
    info = {"method": f"scipy {method}", "nfev": int(sol.nfev), "rtol": rtol, "atol": atol}
    sol.t = np.asarray(sol.t, dtype=float)  # a list when the first step fails (e.g. atol = 1e-300)
    traj = (Trajectory.from_states(top, mu, sol.t, np.asarray(sol.y, dtype=float), info, friction="viscous")
            if sol.t.size else None)
    if sol.status == 1:
        if sol.t_events[0].size:
            raise _stop(StopReason.CONTACT, float(sol.t_events[0][0]), traj)
        raise _stop(StopReason.POLE, float(sol.t_events[1][0]), traj)
    if sol.status != 0:
        raise SimulationError(f"integrator failure: {sol.message}", float(sol.t[-1]) if sol.t.size else 0.0, traj)
    return traj
