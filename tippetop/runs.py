"""What the analysis functions read from a run, as protocols, and the one check of a run argument.

The library has several classes of runs: :class:`tippetop.Trajectory` (:func:`tippetop.simulate`),
:class:`tippetop.VectorTrajectory` (:func:`tippetop.simulate_vector`), :class:`tippetop.RollingTrajectory`
(:func:`tippetop.simulate_rolling`) and :class:`tippetop.engine.MujocoRun` (MuJoCo). They share the
names of their sampled fields, so a function that reads only samples takes any of them:

* :class:`SampledRun`: the top and the arrays sampled at ``t`` that the band, the METT residual, the
  nutation periods and the bound T_upp read (``theta``, ``theta_dot``, ``phi_dot``, ``omega3`` and the
  integrals ``jellett``, ``routh``, ``modified_energy``);
* :class:`GlidingRun`: a :class:`SampledRun` that also has the friction coefficient ``mu`` and the
  gliding velocity ``nu_x``, ``nu_y`` of the contact point;
* :class:`DenseRun`: a :class:`SampledRun` with the integrator's dense output, ``at`` (the state at
  any time), ``locate`` and ``extrema``, and its settings ``info``: the functions that locate times
  (zeros of theta_dot, the inversion times) need it, and only :class:`tippetop.Trajectory` has it.

A :class:`tippetop.Trajectory` is all three (a run made without dense output has the methods, and
they refuse); :class:`tippetop.VectorTrajectory` and :class:`tippetop.engine.MujocoRun` are a
:class:`SampledRun` and a :class:`GlidingRun`, with ``routh`` and ``modified_energy`` computed from
their own states (:class:`RunIntegrals`); :class:`tippetop.RollingTrajectory` is a :class:`SampledRun`
(the rolling top has no friction coefficient, and v_A = 0). A :class:`tippetop.laws.LawRun` is a
run's outcome, not a run: its run is its ``traj``.

Each function checks its run with :func:`check_run` for exactly the fields it reads, so it takes any
object that has them and refuses one that lacks them with an :class:`~tippetop.validate.ArgumentError`
naming the parameter and the missing fields.
"""

from __future__ import annotations

import inspect
from functools import cached_property
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import integrals
from .model import TippeTop
from .validate import ArgumentError

__all__ = ["DENSE_FIELDS", "GLIDING_FIELDS", "SAMPLED_FIELDS", "DenseRun", "GlidingRun", "RunIntegrals", "SampledRun",
           "check_run", "missing_fields"]

FloatArray = NDArray[np.float64]

#: the fields of :class:`SampledRun`
SAMPLED_FIELDS = ("top", "t", "theta", "theta_dot", "phi_dot", "omega3", "jellett", "routh", "modified_energy")
#: the fields of :class:`GlidingRun`
GLIDING_FIELDS = SAMPLED_FIELDS + ("mu", "nu_x", "nu_y")
#: the fields and methods of :class:`DenseRun`
DENSE_FIELDS = SAMPLED_FIELDS + ("info", "at", "locate", "extrema")

_ABSENT = object()
#: the methods of :class:`DenseRun`, named apart from the fields in a refusal
_METHODS = ("at", "locate", "extrema")


@runtime_checkable
class SampledRun(Protocol):
    """A run sampled at the times ``t``: the arrays the analysis functions read, all of shape (n,).

    A protocol: a class is a ``SampledRun`` by having these attributes (``isinstance`` checks that it
    has them), not by deriving from it, and the protocol itself is not instantiated.

    Attributes
    ----------
    top : TippeTop
        The top.
    t : numpy.ndarray
        Sample times, s.
    theta : numpy.ndarray
        Inclination theta, rad.
    theta_dot : numpy.ndarray
        Its rate, rad/s.
    phi_dot : numpy.ndarray
        The precession rate, rad/s.
    omega3 : numpy.ndarray
        The spin, rad/s.
    jellett : numpy.ndarray
        Jellett's integral lambda, kg m^3/s.
    routh : numpy.ndarray
        Routh's integral D = I3 omega3 sqrt(d(cos theta)), kg m^2/s.
    modified_energy : numpy.ndarray
        The modified energy E~ of (modified_energy3), J.
    """

    top: TippeTop
    t: FloatArray
    theta: FloatArray
    theta_dot: FloatArray
    phi_dot: FloatArray
    omega3: FloatArray
    jellett: FloatArray
    routh: FloatArray
    modified_energy: FloatArray

    def __init__(self) -> None:
        raise TypeError(f"{type(self).__name__} is a protocol: a run class has its attributes, it is not instantiated")


@runtime_checkable
class GlidingRun(SampledRun, Protocol):
    """A :class:`SampledRun` of a top gliding under friction: also ``mu`` and the gliding velocity.

    Attributes
    ----------
    mu : float
        The friction coefficient.
    nu_x : numpy.ndarray
        The velocity of the contact point along x-hat, m/s.
    nu_y : numpy.ndarray
        The velocity of the contact point along y-hat, m/s.
    """

    mu: float
    nu_x: FloatArray
    nu_y: FloatArray


@runtime_checkable
class DenseRun(SampledRun, Protocol):
    """A :class:`SampledRun` with the integrator's dense output, as :class:`tippetop.Trajectory` has it.

    Attributes
    ----------
    info : dict
        The run's settings and diagnostics (``rtol``, ``atol``, ...).
    """

    info: dict

    def at(self, t: ArrayLike) -> FloatArray:
        """The state (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y) at the time(s) ``t``: (7,) or (7, m).

        Parameters
        ----------
        t : array_like
            One or more times in the run, s.

        Returns
        -------
        numpy.ndarray
            The state(s).
        """

    def locate(self, quantity: str, value: float = 0.0, direction: int = 0,
               t_span: tuple[float, float] | None = None) -> FloatArray:
        """The times at which ``quantity`` crosses ``value`` (``direction`` +1 up, -1 down, 0 both).

        Parameters
        ----------
        quantity : str
            A state's name ("theta", "theta_dot", ...).
        value : float, optional
            The level (default 0).
        direction : int, optional
            +1, -1 or 0 (default 0).
        t_span : tuple of float, optional
            (t0, t1) (default the whole run).

        Returns
        -------
        numpy.ndarray
            The located times, s.
        """

    def extrema(self, kind: str = "max", t_span: tuple[float, float] | None = None) -> tuple[FloatArray, FloatArray]:
        """(times, values) of the maxima or minima of theta.

        Parameters
        ----------
        kind : {"max", "min"}, optional
            Which extrema (default "max").
        t_span : tuple of float, optional
            (t0, t1) (default the whole run).

        Returns
        -------
        times, values : numpy.ndarray
            The located extrema, s and rad.
        """


class RunIntegrals:
    """Routh's ``routh`` and the modified energy ``modified_energy`` of a run class that samples ``top``,
    ``theta``, ``theta_dot``, ``phi_dot`` and ``omega3``, computed from them on first access and kept, as
    :class:`tippetop.Trajectory` computes its own: a base for the run classes whose integrator does not
    give them (:class:`tippetop.VectorTrajectory`, :class:`tippetop.engine.MujocoRun`), so that they are
    :class:`SampledRun`.
    """

    @cached_property
    def routh(self) -> FloatArray:
        """Routh's integral D = I3 omega3 sqrt(d(cos theta)) (kg m^2/s) at each sample."""
        return integrals.routh(self.top, self.theta, self.omega3)

    @cached_property
    def modified_energy(self) -> FloatArray:
        """The modified energy E~ of (modified_energy3) (J) at each sample."""
        return integrals.modified_energy(self.top, self.theta, self.theta_dot, self.phi_dot, self.omega3)


def _has(obj: object, name: str) -> bool:
    """Whether ``obj`` has ``name``, looked up without computing it (a run's integrals are computed on
    first access), and by ``hasattr`` for attributes that only exist when read."""
    return inspect.getattr_static(obj, name, _ABSENT) is not _ABSENT or hasattr(obj, name)


def _expected(needs: tuple[str, ...]) -> str:
    """What a run with ``needs`` is, for a message: "a run with the fields t, theta and the
    dense-output methods at, locate"."""
    fields = [k for k in needs if k not in _METHODS]
    methods = [k for k in needs if k in _METHODS]
    parts = ([f"the fields {', '.join(fields)}"] if fields else []) + (
        [f"the dense-output methods {', '.join(methods)}"] if methods else [])
    return "a run with " + " and ".join(parts)


def missing_fields(traj: object, needs: tuple[str, ...] = SAMPLED_FIELDS) -> tuple[str, ...]:
    """The fields of ``needs`` that ``traj`` lacks, in the order of ``needs``.

    Parameters
    ----------
    traj : object
        A run, or anything.
    needs : tuple of str, optional
        Field and method names (default :data:`SAMPLED_FIELDS`).

    Returns
    -------
    tuple of str
        The names ``traj`` has no attribute for (empty if it has them all).
    """
    return tuple(k for k in needs if not _has(traj, k))


def check_run(traj: Any, needs: tuple[str, ...] = SAMPLED_FIELDS, name: str = "traj", what: str | None = None) -> Any:
    """``traj`` itself when it has every field and method of ``needs``, else an
    :class:`~tippetop.validate.ArgumentError` naming ``name``, what was passed and the fields it
    lacks: "traj must be a run with the fields top, t, theta, ... and the dense-output methods at,
    locate; got traj=...; VectorTrajectory has no at, locate".

    Parameters
    ----------
    traj : object
        The argument.
    needs : tuple of str, optional
        The fields and methods the caller reads (default :data:`SAMPLED_FIELDS`).
    name : str, optional
        The parameter's name (default "traj").
    what : str, optional
        What the caller takes (default "a run with the fields ... and the dense-output methods ...",
        from ``needs``).

    Returns
    -------
    object
        ``traj`` itself, of its own type.

    Raises
    ------
    ValueError
        ``traj`` lacks a field of ``needs`` (an :class:`~tippetop.validate.ArgumentError`).
    """
    missing = missing_fields(traj, needs)
    if missing:
        hint = f"{type(traj).__name__} has no {', '.join(missing)}"
        inner = getattr(traj, "traj", None)
        if inner is not None and not missing_fields(inner, needs):
            hint += f"; its run is its .traj ({type(inner).__name__})"
        raise ArgumentError(name, what or _expected(needs), traj, hint=hint)
    return traj
