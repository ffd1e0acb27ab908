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
"""

from __future__ import annotations

import math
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
    "SimulationError",
    "Trajectory",
    "normal_force",
    "rhs",
    "simulate",
    "simulate_reference",
]

STATE_NAMES = ("theta", "phi", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y")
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

    @classmethod
    def from_states(cls, top: TippeTop, mu: float, t: FloatArray, Y: FloatArray, info: dict | None = None) -> Trajectory:
        """Build a trajectory from times ``t`` (n,) and states ``Y`` (7, n), computing the integrals."""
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
        )

    @property
    def state(self) -> FloatArray:
        """The states as a (7, n) array in the order of ``STATE_NAMES``."""
        return np.vstack([getattr(self, name) for name in STATE_NAMES])

    def axis(self) -> FloatArray:
        """The symmetry axis 3-hat(t) = (sin th cos phi, sin th sin phi, cos th) as a (3, n) array."""
        s = np.sin(self.theta)
        return np.vstack([s * np.cos(self.phi), s * np.sin(self.phi), np.cos(self.theta)])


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
def _integrate(p, y0, t_eval, t_end, rtol, atol, max_steps, A, B, C, E3, E5, Dm):  # pragma: no cover - compiled
    """Dormand-Prince 8(5,3) with SciPy's step control; returns (Y, n_out, status, t_stop, nfev, nsteps).

    Y[:, :n_out] are the states at t_eval[:n_out]; integration stops at the first downward zero of
    g_n (status 1) or of sin(theta) (status 2), at a too-small step (3), too many steps (4) or a
    non-finite state (5)."""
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
                return Y, k, _TOO_SMALL, t, nfev, nsteps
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
                return Y, k, _NONFINITE, t, nfev, nsteps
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
            return Y, k, status, t_stop, nfev, nsteps
        if nsteps >= max_steps:
            return Y, k, _TOO_MANY, t_new, nfev, nsteps
        t = t_new
        for j in range(_N):
            y[j] = y_new[j]
            f[j] = K[_N_STAGES, j]
        ev_old0 = ev_new0
        ev_old1 = ev_new1
    return Y, k, _OK, t, nfev, nsteps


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
) -> Trajectory:
    """Integrate (ddth3)-(nu_y3) with g_n from (equ_for_g_n) from t = 0 to ``t_end``.

    Initial values are theta(0) = ``theta0`` in (0, pi), omega3(0) = ``omega3_0`` and the optional
    theta_dot, phi_dot, nu_x, nu_y; phi(0) = 0. Output is sampled every ``dt_out`` seconds (and at
    ``t_end``). Raises :class:`SimulationError` if the top loses contact (g_n <= 0), theta reaches
    0 or pi, or the integrator fails; ``ValueError`` for bad input.

    The integrator is a numba-compiled Dormand-Prince 8(5,3) (SciPy's DOP853 algorithm) with a
    compiled right-hand side; ``info`` records the method, the number of right-hand-side
    evaluations ``nfev`` and of steps ``nsteps``."""
    mu, theta0, t_end, dt_out, rtol, atol, (w30, thd0, phd0, nx0, ny0) = _check_inputs(
        top, mu, theta0, omega3_0, t_end, theta_dot0, phi_dot0, nu_x0, nu_y0, dt_out, rtol, atol
    )
    y0 = np.array([theta0, 0.0, thd0, phd0, w30, nx0, ny0])
    t_eval = output_times(t_end, dt_out)
    p = _params(top, mu)
    if _gn_nb(p, y0) <= 0:
        raise SimulationError("the normal force g_n is <= 0 at the initial state: no contact", 0.0)
    Y, n, status, t_stop, nfev, nsteps = _integrate(p, y0, t_eval, t_end, rtol, atol, _MAX_STEPS, _A, _B, _C, _E3, _E5, _D)
    info = {"method": "numba DOP853", "nfev": int(nfev), "nsteps": int(nsteps), "rtol": rtol, "atol": atol}
    traj = Trajectory.from_states(top, mu, t_eval[:n], Y[:, :n], info) if n else None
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
