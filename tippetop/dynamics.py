"""Equations of motion of the rolling and gliding tippe top, (ddth3)-(nu_y3), with the normal
force (equ_for_g_n), and :func:`simulate`, which integrates them and returns a :class:`Trajectory`.

The state vector is ``y = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y)``; phi itself does
not enter the right-hand side but is carried so that the symmetry axis can be drawn.

Two implementations of the same equations live here:

- :func:`rhs`, plain Python floats: the readable reference, transcribed from the paper;
- a numba-compiled right-hand side and a numba-compiled Dormand-Prince 8(5,3) integrator
  (the algorithm of SciPy's ``DOP853``: the same tableau, error norm, step-size control, 7th-order
  dense output and terminal events located on the dense output), which :func:`simulate` uses.

The compiled functions are cached on disk (``cache=True``), so only the first import on a
machine pays the compile time. The tests check the compiled right-hand side against :func:`rhs`
and the compiled integrator against SciPy's ``solve_ivp(method="DOP853")`` with :func:`rhs`
(:func:`simulate_reference`).

A run keeps the integrator's dense output (:class:`DenseOutput`: the 7th-order interpolating
polynomial of every step), so that times and extrema are located, not read off samples:
:meth:`Trajectory.at` evaluates the state at any t and :meth:`Trajectory.locate` finds the times
where a state component (or g_n) crosses a value, by bisection on the interpolant to float
resolution in t. Their accuracy is the integrator's, about rtol of the run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from .integrals import energy, jellett, modified_energy, routh
from .integrator import DOP853 as _dop
from .model import TippeTop, check_finite, check_positive

__all__ = [
    "STATE_NAMES",
    "DenseOutput",
    "SimulationError",
    "Trajectory",
    "normal_force",
    "rhs",
    "simulate",
    "simulate_reference",
]

STATE_NAMES = ("theta", "phi", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y")
_N_STATE = len(STATE_NAMES)
FloatArray = NDArray[np.float64]


class SimulationError(RuntimeError):
    """A run that cannot continue: loss of contact, theta reaching 0 or pi, or integrator failure.

    ``t`` is the time at which it happened, ``reason`` says why, ``trajectory`` holds the run up
    to that time (so the failure can be looked at, never mistaken for a finished run)."""

    def __init__(self, reason: str, t: float, trajectory: Trajectory | None = None) -> None:
        super().__init__(f"simulation stopped at t = {t:.6g} s: {reason}")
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
) -> FloatArray:
    """The normal force g_n of (equ_for_g_n), vectorised over the state."""
    theta = np.asarray(theta, dtype=float)
    s, c = np.sin(theta), np.cos(theta)
    m, R, a, I1, I3 = top.m, top.R, top.alpha, top.I1, top.I3
    num = m * top.g * I1 + m * R * a * (
        c * (I1 * np.asarray(phi_dot) ** 2 * s * s + I1 * np.asarray(theta_dot) ** 2)
        - I3 * np.asarray(phi_dot) * np.asarray(omega3) * s * s
    )
    den = I1 + m * R * R * a * a * s * s - m * R * R * a * s * (1 - a * c) * mu * np.asarray(nu_x)
    return num / den


def rhs(top: TippeTop, mu: float, y: ArrayLike) -> tuple[tuple[float, ...], float]:
    """Right-hand side of (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3) for one state ``y``.

    Returns ``(dy/dt, g_n)`` with g_n from (equ_for_g_n). Plain floats: this is the reference
    implementation that faster back ends are checked against."""
    th, _phi, thd, phd, w3, nx, ny = (float(v) for v in y)
    m, R, a, I1, I3, g = top.m, top.R, top.alpha, top.I1, top.I3, top.g
    s, c = math.sin(th), math.cos(th)
    gn = (m * g * I1 + m * R * a * (c * (I1 * phd * phd * s * s + I1 * thd * thd) - I3 * phd * w3 * s * s)) / (
        I1 + m * R * R * a * a * s * s - m * R * R * a * s * (1 - a * c) * mu * nx
    )
    mg = mu * gn
    thdd = s / I1 * (I1 * phd * phd * c - I3 * w3 * phd - R * a * gn) + R * mg * nx / I1 * (1 - a * c)
    phdd = (I3 * thd * w3 - 2 * I1 * thd * phd * c - mg * ny * R * (a - c)) / (I1 * s)
    w3d = -mg * ny * R * s / I3
    nxd = (
        R * s / I1 * (phd * w3 * (I3 * (1 - a * c) - I1) + gn * R * a * (1 - a * c) - I1 * a * (thd * thd + phd * phd * s * s))
        - mg * nx / (m * I1) * (I1 + m * R * R * (1 - a * c) ** 2)
        + phd * ny
    )
    nyd = (
        -mg * ny / (m * I1 * I3) * (I1 * I3 + m * R * R * I3 * (a - c) ** 2 + m * R * R * I1 * s * s)
        + w3 * thd * R / I1 * (I3 * (a - c) + I1 * c)
        - phd * nx
    )
    return (thd, phd, thdd, phdd, w3d, nxd, nyd), gn


@dataclass(frozen=True)
class Trajectory:
    """A simulated run: equal-length arrays sampled at ``t``.

    ``energy`` is the full E (gliding included), ``modified_energy`` is E~ of (modified_energy3),
    ``routh`` is D = I3 omega3 sqrt(d(cos theta)), ``jellett`` is lambda; ``normal_force`` is g_n."""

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
    normal_force: FloatArray = field(repr=False)
    jellett: FloatArray = field(repr=False)
    routh: FloatArray = field(repr=False)
    energy: FloatArray = field(repr=False)
    modified_energy: FloatArray = field(repr=False)
    info: dict = field(default_factory=dict, repr=False, compare=False)
    dense: DenseOutput | None = field(default=None, repr=False, compare=False)

    @classmethod
    def from_states(cls, top: TippeTop, mu: float, t: FloatArray, Y: FloatArray, info: dict | None = None,
                    dense: DenseOutput | None = None) -> Trajectory:
        """Build a trajectory from times ``t`` (n,) and states ``Y`` (7, n), computing the integrals;
        ``dense`` is the run's :class:`DenseOutput` (None for a run without one)."""
        th, ph, thd, phd, w3, nx, ny = (np.ascontiguousarray(row, dtype=float) for row in Y)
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
            normal_force=normal_force(top, mu, th, thd, phd, w3, nx),
            jellett=jellett(top, th, phd, w3),
            routh=routh(top, th, w3),
            energy=energy(top, th, thd, phd, w3, nx, ny),
            modified_energy=modified_energy(top, th, thd, phd, w3),
            info=dict(info or {}),
            dense=dense,
        )

    def _dense(self) -> DenseOutput:
        if self.dense is None:
            raise ValueError(
                "this trajectory has no dense output (made with dense=False, joined from samples, or longer than "
                f"tippetop.dynamics.DENSE_MAX_STEPS = {DENSE_MAX_STEPS} steps); re-run it with simulate(..., dense=True)"
            )
        return self.dense

    def at(self, t: ArrayLike) -> FloatArray:
        """The state at time(s) ``t`` from the integrator's dense output: shape (7,) or (7, m)."""
        return self._dense()(t)

    def locate(self, quantity: str, value: float = 0.0, direction: int = 0,
               t_span: tuple[float, float] | None = None) -> FloatArray:
        """The times where ``quantity`` (a name of ``STATE_NAMES`` or ``"normal_force"``) crosses
        ``value``, located on the dense output (see :meth:`DenseOutput.locate`)."""
        return self._dense().locate(quantity, value, direction, t_span)

    def extrema(self, kind: str = "max", t_span: tuple[float, float] | None = None) -> tuple[FloatArray, FloatArray]:
        """(times, theta values) of the maxima (``kind="max"``) or minima (``"min"``) of theta: the
        zeros of theta_dot where it changes sign from + to - (maxima) or - to + (minima), located on
        the dense output."""
        if kind not in ("max", "min"):
            raise ValueError(f"kind must be 'max' or 'min'; got kind={kind!r}")
        t = self.locate("theta_dot", 0.0, -1 if kind == "max" else 1, t_span)
        return t, (self.at(t)[0] if t.size else np.empty(0))

    @property
    def state(self) -> FloatArray:
        """The states as a (7, n) array in the order of ``STATE_NAMES``."""
        return np.vstack([getattr(self, name) for name in STATE_NAMES])

    def axis(self) -> FloatArray:
        """The symmetry axis 3-hat(t) = (sin th cos phi, sin th sin phi, cos th) as a (3, n) array."""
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
    (a stop event). ``params`` are (m, R, alpha, I1, I3, g, mu), for g_n."""

    t0: FloatArray
    h: FloatArray
    y0: FloatArray
    F: FloatArray
    t_end: float
    params: FloatArray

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
        _dense_many(self.t0, self.h, self.y0, self.F, flat, out)
        return out[:, 0] if tq.ndim == 0 else out

    def locate(self, quantity: str, value: float = 0.0, direction: int = 0,
               t_span: tuple[float, float] | None = None) -> FloatArray:
        """The times in ``t_span`` (default the whole run) where ``quantity`` - ``value`` changes sign,
        upwards (``direction`` = 1), downwards (-1) or both (0), as an increasing array.

        ``quantity`` is a name of ``STATE_NAMES`` or ``"normal_force"`` (g_n of (equ_for_g_n)). Each
        step's polynomial is scanned at 16 equal sub-intervals for sign changes (a value exactly 0 at
        the start of a sub-interval does not count, so theta_dot(0) = 0 of a run from rest is not a
        crossing), and each change is bisected to float resolution in t. The times are roots of the
        interpolant; against the exact solution they carry the integrator's error (about rtol)."""
        if quantity not in _QUANTITY:
            raise ValueError(f"quantity must be one of {sorted(_QUANTITY)}; got quantity={quantity!r}")
        if direction not in (-1, 0, 1):
            raise ValueError(f"direction must be -1, 0 or 1; got direction={direction!r}")
        value = check_finite("value", value)
        lo, hi = (self.t_start, self.t_end) if t_span is None else (float(t_span[0]), float(t_span[1]))
        if not lo <= hi:
            raise ValueError(f"t_span must be an interval (t0, t1) with t0 <= t1; got t_span={t_span!r}")
        t = _roots_nb(_QUANTITY[quantity], value, direction, self.params, self.t0, self.h, self.y0, self.F,
                      self.t_end, 16)
        return t[(t >= lo) & (t <= hi)]

    def shifted(self, dt: float, dphi: float) -> DenseOutput:
        """The same interpolant with time shifted by ``dt`` and phi by ``dphi`` (to join runs)."""
        y0 = self.y0.copy()
        y0[:, 1] += dphi
        return DenseOutput(self.t0 + dt, self.h, y0, self.F, self.t_end + dt, self.params)

    @staticmethod
    def join(parts: Sequence[DenseOutput]) -> DenseOutput:
        """One interpolant from consecutive pieces (each starting where the previous one ends)."""
        return DenseOutput(np.concatenate([p.t0 for p in parts]), np.concatenate([p.h for p in parts]),
                           np.concatenate([p.y0 for p in parts]), np.concatenate([p.F for p in parts]),
                           parts[-1].t_end, parts[0].params)


# ----------------------------------------------------------------------------- compiled back end
# Parameters are passed to the compiled code as p = (m, R, alpha, I1, I3, g, mu).
_N = 7
# The Dormand-Prince 8(5,3) tableau as data (tippetop.integrator, from Hairer-Norsett-Wanner's dop853.f).
_A = _dop.A  # (16, 16); rows 13-15 are the dense-output stages
_B = _dop.B  # (12,)
_C = _dop.C  # (16,)
_E3 = _dop.E3  # (13,)
_E5 = _dop.E5  # (13,)
_D = _dop.D  # (4, 16)
_N_STAGES = _dop.n_stages  # 12
_N_EXT = _dop.n_stages_extended  # 16
_SAFETY, _MIN_FACTOR, _MAX_FACTOR, _ERR_EXP = 0.9, 0.2, 10.0, -1.0 / 8.0
_MAX_STEPS = 20_000_000  # a run needing more steps is reported as an integrator failure
_RTOL_MIN = 100 * np.finfo(float).eps  # below this SciPy clips rtol with a warning; here it is an error

# status codes of the compiled integrator
_OK, _CONTACT, _POLE, _TOO_SMALL, _TOO_MANY, _NONFINITE = 0, 1, 2, 3, 4, 5


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _gn_nb(p, y):  # pragma: no cover - compiled
    m, R, a, I1, I3, g, mu = p[0], p[1], p[2], p[3], p[4], p[5], p[6]
    th, thd, phd, w3, nx = y[0], y[2], y[3], y[4], y[5]
    s, c = math.sin(th), math.cos(th)
    return (m * g * I1 + m * R * a * (c * (I1 * phd * phd * s * s + I1 * thd * thd) - I3 * phd * w3 * s * s)) / (
        I1 + m * R * R * a * a * s * s - m * R * R * a * s * (1 - a * c) * mu * nx
    )


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _rhs_nb(p, y, out):  # pragma: no cover - compiled
    """Write dy/dt of (ddth3)-(nu_y3) into ``out`` and return g_n (equ_for_g_n); same algebra as rhs."""
    m, R, a, I1, I3, mu = p[0], p[1], p[2], p[3], p[4], p[6]
    th, thd, phd, w3, nx, ny = y[0], y[2], y[3], y[4], y[5], y[6]
    s, c = math.sin(th), math.cos(th)
    gn = _gn_nb(p, y)
    mg = mu * gn
    out[0] = thd
    out[1] = phd
    out[2] = s / I1 * (I1 * phd * phd * c - I3 * w3 * phd - R * a * gn) + R * mg * nx / I1 * (1 - a * c)
    out[3] = (I3 * thd * w3 - 2 * I1 * thd * phd * c - mg * ny * R * (a - c)) / (I1 * s)
    out[4] = -mg * ny * R * s / I3
    out[5] = (
        R * s / I1 * (phd * w3 * (I3 * (1 - a * c) - I1) + gn * R * a * (1 - a * c) - I1 * a * (thd * thd + phd * phd * s * s))
        - mg * nx / (m * I1) * (I1 + m * R * R * (1 - a * c) ** 2)
        + phd * ny
    )
    out[6] = (
        -mg * ny / (m * I1 * I3) * (I1 * I3 + m * R * R * I3 * (a - c) ** 2 + m * R * R * I1 * s * s)
        + w3 * thd * R / I1 * (I3 * (a - c) + I1 * c)
        - phd * nx
    )
    return gn


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _dense_eval(F, y_old, x, out):  # pragma: no cover - compiled
    """DOP853 dense output at fraction x of the step (SciPy's Dop853DenseOutput)."""
    npow = F.shape[0]
    for j in range(_N):
        out[j] = 0.0
    for i in range(npow):
        f = F[npow - 1 - i]
        for j in range(_N):
            out[j] += f[j]
            if i % 2 == 0:
                out[j] *= x
            else:
                out[j] *= 1.0 - x
    for j in range(_N):
        out[j] += y_old[j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _dense_many(T0, H, Y0, F, tq, out):  # pragma: no cover - compiled
    """The states at the times ``tq`` (each in the interpolant's range) into ``out`` (7, m)."""
    n = T0.shape[0]
    buf = np.empty(_N)
    for i in range(tq.shape[0]):
        t = tq[i]
        k = np.searchsorted(T0, t, side="right") - 1
        k = min(max(k, 0), n - 1)
        _dense_eval(F[k], Y0[k], (t - T0[k]) / H[k], buf)
        for j in range(_N):
            out[j, i] = buf[j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _quantity(kind, p, y):  # pragma: no cover - compiled
    if kind < _N:
        return y[kind]
    return _gn_nb(p, y)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _roots_nb(kind, value, direction, p, T0, H, Y0, F, t_end, nsub):  # pragma: no cover - compiled
    """Times where quantity ``kind`` (a state index, or 7 for g_n) minus ``value`` changes sign in the
    direction ``direction`` (1 up, -1 down, 0 both) on the dense output; each step is scanned at
    ``nsub`` sub-intervals and each sign change bisected to float resolution in t."""
    cap = 64
    out = np.empty(cap)
    n_out = 0
    buf = np.empty(_N)
    eps4 = 4 * 2.220446049250313e-16
    for k in range(T0.shape[0]):
        h = H[k]
        xend = min(1.0, (t_end - T0[k]) / h)
        _dense_eval(F[k], Y0[k], 0.0, buf)
        fa = _quantity(kind, p, buf) - value
        xa = 0.0
        for i in range(1, nsub + 1):
            xb = xend * i / nsub
            _dense_eval(F[k], Y0[k], xb, buf)
            fb = _quantity(kind, p, buf) - value
            up = fa < 0.0 and fb >= 0.0
            down = fa > 0.0 and fb <= 0.0
            if (up and direction >= 0) or (down and direction <= 0):
                lo, hi = xa, xb
                for _ in range(200):
                    if (hi - lo) * h <= eps4 * max(1.0, abs(T0[k])):
                        break
                    mid = 0.5 * (lo + hi)
                    _dense_eval(F[k], Y0[k], mid, buf)
                    fm = _quantity(kind, p, buf) - value
                    if (fm < 0.0) == up:
                        lo = mid
                    else:
                        hi = mid
                if n_out == cap:
                    bigger = np.empty(2 * cap)
                    bigger[:cap] = out
                    out = bigger
                    cap *= 2
                out[n_out] = T0[k] + 0.5 * (lo + hi) * h
                n_out += 1
            fa = fb
            xa = xb
    return out[:n_out].copy()


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _event(kind, p, y):  # pragma: no cover - compiled
    if kind == 0:
        return _gn_nb(p, y)
    return math.sin(y[0])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _locate(kind, p, F, y_old, t_old, h, ybuf):  # pragma: no cover - compiled
    """Time in [t_old, t_old + h] where event ``kind`` crosses 0 downwards, by bisection on the dense output."""
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (hi - lo) * abs(h) <= 4 * 2.220446049250313e-16 * max(1.0, abs(t_old)):
            break
        _dense_eval(F, y_old, mid, ybuf)
        if _event(kind, p, ybuf) > 0:
            lo = mid
        else:
            hi = mid
    return t_old + hi * h


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _integrate(p, y0, t_eval, t_end, rtol, atol, max_steps, A, B, C, E3, E5, Dm, dense_max):  # pragma: no cover - compiled
    """Dormand-Prince 8(5,3) with SciPy's step control; returns (Y, n_out, status, t_stop, nfev, nsteps,
    (T0, H, Y0, F, n_dense)).

    Y[:, :n_out] are the states at t_eval[:n_out]; integration stops at the first downward zero of
    g_n (status 1) or of sin(theta) (status 2), at a too-small step (3), too many steps (4) or a
    non-finite state (5). The dense output of the first n_dense steps is T0, H, Y0, F[:n_dense]
    (start, length, start state, coefficients of each step); it is kept for at most ``dense_max``
    steps (n_dense = -1 when the run took more, 0 when dense_max = 0)."""
    cap = 256 if dense_max > 0 else 1
    DT = np.empty(cap)
    DH = np.empty(cap)
    DY = np.empty((cap, _N))
    DF = np.empty((cap, 7, _N))
    nd = 0
    n_eval = t_eval.shape[0]
    Y = np.empty((_N, n_eval))
    K = np.empty((_N_EXT, _N))
    F = np.empty((7, _N))
    y = y0.copy()
    y_new = np.empty(_N)
    ytmp = np.empty(_N)
    ybuf = np.empty(_N)
    f = np.empty(_N)
    scale = np.empty(_N)
    t = 0.0
    nfev = 1
    _rhs_nb(p, y, f)
    # initial step (SciPy's select_initial_step, order 8)
    d0 = 0.0
    d1 = 0.0
    for j in range(_N):
        scale[j] = atol + abs(y[j]) * rtol
        d0 += (y[j] / scale[j]) ** 2
        d1 += (f[j] / scale[j]) ** 2
    d0 = math.sqrt(d0 / _N)
    d1 = math.sqrt(d1 / _N)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_end)
    for j in range(_N):
        ytmp[j] = y[j] + h0 * f[j]
    _rhs_nb(p, ytmp, ybuf)
    nfev += 1
    d2 = 0.0
    for j in range(_N):
        d2 += ((ybuf[j] - f[j]) / scale[j]) ** 2
    d2 = math.sqrt(d2 / _N) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 9.0)
    h_abs = min(100 * h0, h1, t_end)
    if not (h_abs > 0.0 and math.isfinite(h_abs)):  # degenerate scales (e.g. atol ~ 1e-300)
        h_abs = min(1e-6, t_end)

    k = 0  # next output index
    while k < n_eval and t_eval[k] <= t:
        for j in range(_N):
            Y[j, k] = y[j]
        k += 1
    status = 0
    nsteps = 0
    ev_old0 = _event(0, p, y)
    ev_old1 = _event(1, p, y)
    while t < t_end:
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        h_abs = max(h_abs, min_step)
        accepted = False
        rejected = False
        h = 0.0
        t_new = t
        while not accepted:
            if h_abs < min_step:
                return Y, k, _TOO_SMALL, t, nfev, nsteps, (DT, DH, DY, DF, nd)
            t_new = t + h_abs
            t_new = min(t_new, t_end)
            h = t_new - t
            h_abs = abs(h)
            # one Runge-Kutta step
            for j in range(_N):
                K[0, j] = f[j]
            for s in range(1, _N_STAGES):
                for j in range(_N):
                    acc = 0.0
                    for q in range(s):
                        acc += K[q, j] * A[s, q]
                    ytmp[j] = y[j] + acc * h
                _rhs_nb(p, ytmp, K[s])
            for j in range(_N):
                acc = 0.0
                for q in range(_N_STAGES):
                    acc += K[q, j] * B[q]
                y_new[j] = y[j] + h * acc
            _rhs_nb(p, y_new, K[_N_STAGES])
            nfev += _N_STAGES
            # error norm
            e5 = 0.0
            e3 = 0.0
            for j in range(_N):
                sc = atol + max(abs(y[j]), abs(y_new[j])) * rtol
                a5 = 0.0
                a3 = 0.0
                for q in range(_N_STAGES + 1):
                    a5 += K[q, j] * E5[q]
                    a3 += K[q, j] * E3[q]
                e5 += (a5 / sc) ** 2
                e3 += (a3 / sc) ** 2
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * _N)
            if err < 1.0:
                if err == 0.0:
                    factor = _MAX_FACTOR
                else:
                    factor = min(_MAX_FACTOR, _SAFETY * err**_ERR_EXP)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                accepted = True
            elif err >= 1.0:
                h_abs *= max(_MIN_FACTOR, _SAFETY * err**_ERR_EXP)
                rejected = True
            else:  # NaN
                h_abs *= _MIN_FACTOR
                rejected = True
        nsteps += 1
        for j in range(_N):
            if not math.isfinite(y_new[j]):
                return Y, k, _NONFINITE, t, nfev, nsteps, (DT, DH, DY, DF, nd)
        # dense output coefficients (SciPy's DOP853._dense_output_impl)
        for s in range(_N_STAGES + 1, _N_EXT):
            for j in range(_N):
                acc = 0.0
                for q in range(s):
                    acc += K[q, j] * A[s, q]
                ytmp[j] = y[j] + acc * h
            _rhs_nb(p, ytmp, K[s])
        nfev += _N_EXT - _N_STAGES - 1
        for j in range(_N):
            dy = y_new[j] - y[j]
            F[0, j] = dy
            F[1, j] = h * K[0, j] - dy
            F[2, j] = 2 * dy - h * (K[_N_STAGES, j] + K[0, j])
            for r in range(4):
                acc = 0.0
                for q in range(_N_EXT):
                    acc += Dm[r, q] * K[q, j]
                F[3 + r, j] = h * acc
        if dense_max > 0 and nd >= 0:
            if nd == dense_max:
                nd = -1  # too many steps to keep: the run is returned without its dense output
            else:
                if nd == cap:
                    cap = min(2 * cap, dense_max)
                    DT2 = np.empty(cap)
                    DH2 = np.empty(cap)
                    DY2 = np.empty((cap, _N))
                    DF2 = np.empty((cap, 7, _N))
                    DT2[:nd] = DT[:nd]
                    DH2[:nd] = DH[:nd]
                    DY2[:nd] = DY[:nd]
                    DF2[:nd] = DF[:nd]
                    DT, DH, DY, DF = DT2, DH2, DY2, DF2
                DT[nd] = t
                DH[nd] = h
                for j in range(_N):
                    DY[nd, j] = y[j]
                    for r in range(7):
                        DF[nd, r, j] = F[r, j]
                nd += 1
        # terminal events: g_n or sin(theta) reaching 0 from above
        ev_new0 = _event(0, p, y_new)
        ev_new1 = _event(1, p, y_new)
        t_stop = t_new
        status = 0
        if ev_old0 >= 0 and ev_new0 <= 0:
            t_stop = _locate(0, p, F, y, t, h, ybuf)
            status = _CONTACT
        if ev_old1 >= 0 and ev_new1 <= 0:
            t1 = _locate(1, p, F, y, t, h, ybuf)
            if status == 0 or t1 < t_stop:
                t_stop = t1
                status = _POLE
        while k < n_eval and t_eval[k] <= t_stop:
            if t_eval[k] == t_new:
                for j in range(_N):
                    Y[j, k] = y_new[j]
            else:
                _dense_eval(F, y, (t_eval[k] - t) / h, ybuf)
                for j in range(_N):
                    Y[j, k] = ybuf[j]
            k += 1
        if status != 0:
            return Y, k, status, t_stop, nfev, nsteps, (DT, DH, DY, DF, nd)
        if nsteps >= max_steps:
            return Y, k, _TOO_MANY, t_new, nfev, nsteps, (DT, DH, DY, DF, nd)
        t = t_new
        for j in range(_N):
            y[j] = y_new[j]
            f[j] = K[_N_STAGES, j]
        ev_old0 = ev_new0
        ev_old1 = ev_new1
    return Y, k, _OK, t, nfev, nsteps, (DT, DH, DY, DF, nd)


def _params(top: TippeTop, mu: float) -> FloatArray:
    return np.array([top.m, top.R, top.alpha, top.I1, top.I3, top.g, mu], dtype=np.float64)


def _rhs_fast(top: TippeTop, mu: float, y: ArrayLike) -> tuple[FloatArray, float]:
    """The compiled right-hand side for one state: ``(dy/dt, g_n)``, for tests against :func:`rhs`."""
    out = np.empty(_N)
    gn = _rhs_nb(_params(top, mu), np.asarray(y, dtype=np.float64), out)
    return out, float(gn)


def _check_inputs(top, mu, theta0, omega3_0, t_end, theta_dot0, phi_dot0, nu_x0, nu_y0, dt_out, rtol, atol):
    if not isinstance(top, TippeTop):
        raise ValueError(f"top must be a TippeTop; got top={top!r}")  # noqa: TRY004 - house rule: ValueError
    mu = check_finite("mu", mu)
    if mu < 0:
        raise ValueError(f"mu must be >= 0 (valid range [0, inf)); got mu={mu!r}")
    theta0 = check_finite("theta0", theta0)
    if not 0.0 < theta0 < math.pi:
        raise ValueError(f"theta0 must lie in the open interval (0, pi); got theta0={theta0!r}")
    t_end = check_positive("t_end", t_end)
    dt_out = check_positive("dt_out", dt_out)
    rtol = check_positive("rtol", rtol)
    if not _RTOL_MIN <= rtol < 1.0:
        raise ValueError(f"rtol must lie in [{_RTOL_MIN:.3g}, 1) (100 machine epsilons up to 1); got rtol={rtol!r}")
    atol = check_positive("atol", atol)
    vals = [check_finite(n, v) for n, v in (("omega3_0", omega3_0), ("theta_dot0", theta_dot0),
                                           ("phi_dot0", phi_dot0), ("nu_x0", nu_x0), ("nu_y0", nu_y0))]
    return mu, theta0, t_end, dt_out, rtol, atol, vals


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


_REASONS = {
    _CONTACT: "loss of contact: the normal force g_n reached 0",
    _POLE: "theta reached 0 or pi, where the Euler angles are singular",
    _TOO_SMALL: "integrator failure: required step size is less than spacing between numbers",
    _TOO_MANY: "integrator failure: the step limit tippetop.dynamics._MAX_STEPS was reached",
    _NONFINITE: "integrator failure: the state became non-finite",
}


def simulate(
    top: TippeTop,
    mu: float,
    theta0: float,
    omega3_0: float,
    t_end: float,
    theta_dot0: float = 0.0,
    phi_dot0: float = 0.0,
    nu_x0: float = 0.0,
    nu_y0: float = 0.0,
    *,
    dt_out: float = 1e-3,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    dense: bool = True,
) -> Trajectory:
    """Integrate (ddth3)-(nu_y3) with g_n from (equ_for_g_n) from t = 0 to ``t_end``.

    Initial values are theta(0) = ``theta0`` in (0, pi), omega3(0) = ``omega3_0`` and the optional
    theta_dot, phi_dot, nu_x, nu_y; phi(0) = 0. Output is sampled every ``dt_out`` seconds (and at
    ``t_end``). Raises :class:`SimulationError` if the top loses contact (g_n <= 0), theta reaches
    0 or pi, or the integrator fails; ``ValueError`` for bad input.

    The integrator is a numba-compiled Dormand-Prince 8(5,3) (SciPy's DOP853 algorithm) with a
    compiled right-hand side; ``info`` records the method, the number of right-hand-side
    evaluations ``nfev`` and of steps ``nsteps``. With ``dense`` (default) the trajectory keeps
    the integrator's dense output (:class:`DenseOutput`, up to ``DENSE_MAX_STEPS`` steps), for
    :meth:`Trajectory.at` and :meth:`Trajectory.locate`."""
    mu, theta0, t_end, dt_out, rtol, atol, (w30, thd0, phd0, nx0, ny0) = _check_inputs(
        top, mu, theta0, omega3_0, t_end, theta_dot0, phi_dot0, nu_x0, nu_y0, dt_out, rtol, atol
    )
    y0 = np.array([theta0, 0.0, thd0, phd0, w30, nx0, ny0])
    t_eval = output_times(t_end, dt_out)
    p = _params(top, mu)
    if _gn_nb(p, y0) <= 0:
        raise SimulationError("the normal force g_n is <= 0 at the initial state: no contact", 0.0)
    Y, n, status, t_stop, nfev, nsteps, (DT, DH, DY, DF, nd) = _integrate(
        p, y0, t_eval, t_end, rtol, atol, _MAX_STEPS, _A, _B, _C, _E3, _E5, _D, DENSE_MAX_STEPS if dense else 0)
    info = {"method": "numba DOP853", "nfev": int(nfev), "nsteps": int(nsteps), "rtol": rtol, "atol": atol}
    dense_out = None
    if nd > 0:
        t_last = float(t_stop) if status in (_CONTACT, _POLE) else float(DT[nd - 1] + DH[nd - 1])
        dense_out = DenseOutput(DT[:nd], DH[:nd], DY[:nd], DF[:nd], t_last, p)  # views: at most 2x the used size
    info["dense"] = ("kept" if dense_out is not None else "not requested" if not dense else
                     f"dropped: more than DENSE_MAX_STEPS = {DENSE_MAX_STEPS} steps" if nd < 0 else "no step taken")
    traj = Trajectory.from_states(top, mu, t_eval[:n], Y[:, :n], info, dense_out) if n else None
    if status != _OK:
        raise SimulationError(_REASONS[int(status)], float(t_stop), traj)
    return traj


def simulate_reference(
    top: TippeTop,
    mu: float,
    theta0: float,
    omega3_0: float,
    t_end: float,
    theta_dot0: float = 0.0,
    phi_dot0: float = 0.0,
    nu_x0: float = 0.0,
    nu_y0: float = 0.0,
    *,
    dt_out: float = 1e-3,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "DOP853",
) -> Trajectory:
    """The same run as :func:`simulate`, integrated by SciPy's ``solve_ivp(method=method)`` with the
    plain-Python :func:`rhs`: the slow reference the compiled path is checked and timed against.

    Same inputs, errors and events as :func:`simulate`; ``method`` is any explicit solve_ivp method
    (``"DOP853"``, ``"RK45"``, ...)."""
    mu, theta0, t_end, dt_out, rtol, atol, (w30, thd0, phd0, nx0, ny0) = _check_inputs(
        top, mu, theta0, omega3_0, t_end, theta_dot0, phi_dot0, nu_x0, nu_y0, dt_out, rtol, atol
    )
    y0 = np.array([theta0, 0.0, thd0, phd0, w30, nx0, ny0])
    t_eval = output_times(t_end, dt_out)

    def f(_t, y):
        return rhs(top, mu, y)[0]

    def contact(_t, y):
        return rhs(top, mu, y)[1]

    def pole(_t, y):
        return math.sin(y[0])

    contact.terminal = True
    contact.direction = -1
    pole.terminal = True
    pole.direction = -1
    if rhs(top, mu, y0)[1] <= 0:
        raise SimulationError("the normal force g_n is <= 0 at the initial state: no contact", 0.0)
    sol = solve_ivp(f, (0.0, t_end), y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol, events=(contact, pole))
    info = {"method": f"scipy {method}", "nfev": int(sol.nfev), "rtol": rtol, "atol": atol}
    traj = Trajectory.from_states(top, mu, sol.t, sol.y, info) if sol.t.size else None
    if sol.status == 1:
        if sol.t_events[0].size:
            raise SimulationError("loss of contact: the normal force g_n reached 0", float(sol.t_events[0][0]), traj)
        raise SimulationError("theta reached 0 or pi, where the Euler angles are singular", float(sol.t_events[1][0]), traj)
    if sol.status != 0:
        raise SimulationError(f"integrator failure: {sol.message}", float(sol.t[-1]) if sol.t.size else 0.0, traj)
    return traj
