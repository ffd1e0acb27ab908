"""The inversion atlas: whether and how fast the top inverts over grids of parameters, and the
paper's oscillation criterion T_inv > 10 T_upp (Section 5.1, Proposition 4 (T_upp)) on the same runs.

Each grid point is one run of :func:`tippetop.simulate` from theta(0) = 0.1 rad with
theta_dot = phi_dot = nu_x = nu_y = 0 (the initial values of Fig. 3, quadplot), continued by
:func:`tippetop.oscillation.simulate_until_inverted` until theta >= pi - margin or ``t_max``.
The measures of a run (one row of ``FIELDS``):

* ``status``: 0 inverted (theta reached pi - margin), 1 not inverted by ``t_max``, 2 lost contact
  before inverting (g_n reached 0: the model's contact assumption fails, a real top would jump),
  3 theta reached 0 or pi, 4 integrator failure, 5 inverted and lost contact afterwards
  (``STATUS`` names them); the inversion measures are given for status 0 and 5;
* ``lam_ratio``: lambda / lambda_thres of the run;
* ``t_min``, ``t_inverted``, ``T_inv = t_inverted - t_min``: the inversion times of
  :func:`tippetop.oscillation.inversion_times` (the time of inversion "from the moment when
  theta(t) starts to rise" of Section 5);
* ``n_osc``: the located sign changes of theta_dot between t_min and t_inverted (Section 5 calls theta(t)
  oscillatory when theta_dot changes sign a number of times);
* ``T_upp``: the largest T_upp(D(t)) of Proposition 4 over the samples of [t_min, t_inverted] at
  which its hypotheses hold (D1 < D < D0, |w| <= 1 - 1e-4, eps < 0.9); NaN when they hold
  nowhere or the top is not rational (T_upp is derived for rational tops only);
  ``upp_coverage`` is the fraction of those samples where they hold;
* ``t_stop``, ``theta_stop``: the end of the run (t_max, the inversion chunk end, or the time of
  the loss of contact) and theta there; ``theta_max`` the largest theta reached.

The sweeps run over the machine's cores with joblib, with a tqdm progress bar, and unchanged on any
joblib backend: on a Dask cluster through joblib's dask backend (``distributed`` is pinned), e.g.
``with distributed.Client("tcp://scheduler:8786"), joblib.parallel_config(backend="dask"): sweep(...)``,
with the same results bit for bit (a two-process ``LocalCluster`` is compared with the in-process sweep
in the test suite; the workers need the same pins and ``tippetop``). :func:`load_or_compute` caches the atlas in
``book/_data/atlas.npz`` together with the parameters, a hash of the code that made it and a checksum of
its arrays (:mod:`tippetop.datafile`), and recomputes it when the file is absent, damaged, of the wrong
shapes, or was made by other code or other parameters.
"""

from __future__ import annotations

import json
import math
import numbers
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from joblib import Parallel, delayed
from numpy.typing import ArrayLike, NDArray
from tqdm import tqdm

from . import datafile
from .cache import source_digest
from .checks import Table
from .dynamics import SimulationError, StopReason, simulate
from .integrals import boundary_values
from .model import TippeTop, check_open_interval, check_top
from .oscillation import (
    MAX_RUNS,
    T_MAX_LIMIT,
    NotInverted,
    check_run_settings,
    check_start_values,
    inversion_times,
    simulate_until_inverted,
    theta_dot_zeros,
)
from .period import DELTA_PROP4, EPS_MAX_PROP4, T_upp, eps_param, w_param
from .runs import SampledRun, check_run
from .validate import MAX_MAGNITUDE, ArgumentError, integer, real, reals

__all__ = [
    "ATLAS_PATH",
    "DEFAULT_SPEC",
    "FIELDS",
    "STATUS",
    "Atlas",
    "check_spec",
    "code_version",
    "compute_atlas",
    "family_rational_gamma",
    "family_top",
    "load_or_compute",
    "max_T_upp_along",
    "run_point",
    "sweep",
]

FloatArray = NDArray[np.float64]

FIELDS = ("status", "lam_ratio", "t_min", "t_inverted", "T_inv", "n_osc", "T_upp", "upp_coverage",
          "t_stop", "theta_stop", "theta_max")
STATUS = {0: "inverted", 1: "not inverted by t_max", 2: "lost contact", 3: "theta reached 0 or pi",
          4: "integrator failure", 5: "inverted, then lost contact"}
_F = {name: i for i, name in enumerate(FIELDS)}

#: where the book keeps the computed atlas
ATLAS_PATH = Path(__file__).resolve().parent.parent / "book" / "_data" / "atlas.npz"

#: the grids of the book's atlas. mu_omega: Example 1's top, mu and omega3(0) log-spaced;
#: alpha_gamma: the family m = 0.02 kg, R = 0.02 m, I3 = 2/5 m R^2, I1 = gamma I3 with
#: gamma = 1 + s alpha, s in (-1, 1) (so 1 - alpha < gamma < 1 + alpha), omega3(0) giving
#: lambda = lam_ratio lambda_thres; alpha <= 1/2, so that the whole wedge has gamma > 1/2, i.e.
#: I3 < 2 I1, as the principal moments of a rigid body must (:class:`tippetop.TippeTop`);
#: rational: the same family on its rational curve.
DEFAULT_SPEC: dict[str, Any] = {
    "theta0": 0.1,
    "t_max": 60.0,
    "margin": 0.1,
    "dt_out": 2e-3,
    "rtol": 1e-10,
    "atol": 1e-12,
    "mu_omega": {"mu": [0.05, 1.0, 20], "omega3_0": [40.0, 400.0, 20]},
    "alpha_gamma": {"alpha": [0.1, 0.5, 20], "s": [-0.95, 0.95, 20], "mu": 0.3, "lam_ratio": 2.0},
    "rational": {"alpha": [0.1, 0.6, 20], "mu": 0.3, "lam_ratio": 2.0},
    "family": {"m": 0.02, "R": 0.02, "I3_over_mR2": 0.4},
}

#: the ranges of the family's parameters (:func:`family_top`), checked up front by :func:`check_spec`
FAMILY_RANGE = {"m": (1e-4, 1e4), "R": (1e-4, 1e2), "I3_over_mR2": (1e-2, 1.0)}

# the modules whose code determines the atlas; their code (cache.source_digest) is hashed into the cache key
_CODE_MODULES = ("model", "motion", "integrator", "integrals", "dynamics", "mett", "period", "oscillation", "atlas")


def code_version() -> str:
    """SHA-256 (first 16 hex digits) of the code of the modules that compute the atlas.

    The code is the source without docstrings, comments and blank lines (:func:`tippetop.cache.source_digest`):
    editing the documentation keeps the stored atlas current.

    Returns
    -------
    str
        16 hex digits.
    """
    here = Path(__file__).resolve().parent
    return source_digest(here / f"{name}.py" for name in _CODE_MODULES)[:16]


def family_top(alpha: float, gamma: float, m: float = 0.02, R: float = 0.02, I3_over_mR2: float = 0.4) -> TippeTop:
    """The top of the (alpha, gamma) atlas: mass ``m``, radius ``R``, I3 = ``I3_over_mR2`` m R^2,
    I1 = gamma I3. It is rational (Section 3.1) exactly on gamma = (1 + sigma (1 - alpha^2)) / (1 + sigma),
    sigma = 1/``I3_over_mR2`` (gamma = 1 - 5 alpha^2 / 7 for the default, Example 1 at alpha = 0.3).
    Ranges: alpha in (0, 1), gamma in [1/2, 2] (gamma >= 1/2 is I3 <= 2 I1, which the principal
    moments of a rigid body satisfy), m in [1e-4, 1e4] kg, R in [1e-4, 100] m, I3_over_mR2 in [0.01, 1]
    (``FAMILY_RANGE``).

    Parameters
    ----------
    alpha : float
        Centre-of-mass offset alpha; a finite real number in (0, 1).
    gamma : float
        gamma = I1/I3; a finite real number in [0.5, 2].
    m : float, optional
        Mass (kg); a finite real number in [0.0001, 10000].
    R : float, optional
        Radius (m); a finite real number in [0.0001, 100].
    I3_over_mR2 : float, optional
        I3 / (m R^2); a finite real number in [0.01, 1].

    Returns
    -------
    TippeTop
        The top.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    alpha = check_open_interval("alpha", alpha, 0.0, 1.0)
    gamma = real("gamma", gamma, 0.5, 2.0, hint="gamma = I1/I3 < 1/2 is I3 > 2 I1, which no rigid body has")
    m, R = real("m", m, *FAMILY_RANGE["m"]), real("R", R, *FAMILY_RANGE["R"])
    I3 = real("I3_over_mR2", I3_over_mR2, *FAMILY_RANGE["I3_over_mR2"]) * m * R * R
    return TippeTop(m=m, R=R, alpha=float(alpha), I1=gamma * I3, I3=I3)


def family_rational_gamma(alpha: ArrayLike, I3_over_mR2: float = 0.4) -> FloatArray:
    """gamma = I1/I3 on the rational curve of the family of :func:`family_top` (Section 3.1).

    Parameters
    ----------
    alpha : float or array_like
        The centre-of-mass offset alpha = a/R, each in (0, 1).
    I3_over_mR2 : float, optional
        I3 / (m R^2) of the family, in [0.01, 1] (``FAMILY_RANGE``).

    Returns
    -------
    numpy.ndarray
        gamma = (1 + sigma (1 - alpha^2)) / (1 + sigma), sigma = 1/``I3_over_mR2``, of the shape of
        ``alpha`` (1 - 5 alpha^2 / 7 for the default).
    """
    alpha = reals("alpha", alpha, 0.0, 1.0, lo_open=True, hi_open=True)
    I3_over_mR2 = real("I3_over_mR2", I3_over_mR2, *FAMILY_RANGE["I3_over_mR2"])
    sigma = 1.0 / I3_over_mR2
    return (1.0 + sigma * (1.0 - alpha**2)) / (1.0 + sigma)


def _omega3_for(top: TippeTop, lam_ratio: float, theta0: float) -> float:
    """omega3(0) with lambda = lam_ratio lambda_thres at theta(0) = theta0, phi_dot(0) = 0."""
    return lam_ratio * top.lambda_thres / (top.R * top.I3 * (math.cos(theta0) - top.alpha))


# --------------------------------------------------------------------------- one run
def max_T_upp_along(traj: SampledRun, lam: float,
                    t_span: tuple[float, float] | None = None) -> tuple[float, float]:
    """(max T_upp over the samples of ``t_span`` where Prop. 4's hypotheses hold, their fraction).

    At each sample of the run with t0 <= t <= t1 whose Routh value D is in (D1, D0), the bound
    T_upp of Proposition 4 (T_upp) is evaluated where its hypotheses hold: w = a/b (k2_est3) in
    [-1 + delta, 1 - delta] and epsilon = 2 beta/b^2 (epsilon_estimate) below its bound
    (:func:`tippetop.T_upp`). A run with lambda < 0 is measured as its mirror image,
    (D, lambda) -> (-D, -lambda).

    Parameters
    ----------
    traj : SampledRun
        The run: one with the fields ``top``, ``t``, ``routh`` (any :class:`~tippetop.runs.SampledRun`);
        its top must be rational (Section 3.1) for a bound.
    lam : float
        Jellett's integral lambda of the run (kg m^3/s), finite and nonzero, at most 1e50 in size.
    t_span : tuple of float, optional
        The interval (t0, t1) in s, finite, t0 <= t1; default the whole run.

    Returns
    -------
    T_upp : float
        The largest T_upp (s) over the samples where the hypotheses hold; NaN if the top is not
        rational or no sample of ``t_span`` satisfies them.
    coverage : float
        The fraction, in [0, 1], of the samples of ``t_span`` where they hold (0 with a NaN bound).

    Raises
    ------
    ValueError
        If ``traj`` lacks one of those fields, ``lam`` is zero, not finite or larger than 1e50 in size, or
        ``t_span`` is not a pair of finite times with t0 <= t1.
    """
    check_run(traj, ("top", "t", "routh"))
    lam = real("lam", lam, -MAX_MAGNITUDE, MAX_MAGNITUDE)
    if lam == 0.0:
        raise ArgumentError("lam", "a nonzero finite real (Jellett's integral lambda, kg m^3/s)", lam)
    if t_span is None:
        t0, t1 = float(traj.t[0]), float(traj.t[-1])
    else:
        span = reals("t_span", t_span, -MAX_MAGNITUDE, MAX_MAGNITUDE)
        if span.shape != (2,) or not span[0] <= span[1]:
            raise ArgumentError("t_span", "a pair (t0, t1) with t0 <= t1", t_span)
        t0, t1 = float(span[0]), float(span[1])
    top = traj.top
    if not top.is_rational:
        return math.nan, 0.0
    sign = -1.0 if lam < 0 else 1.0
    lam = sign * lam
    sel = (traj.t >= t0) & (traj.t <= t1)
    D = sign * traj.routh[sel]
    if D.size == 0:
        return math.nan, 0.0
    bv = boundary_values(top, lam)
    ok = (D > bv.D1) & (D < bv.D0)
    good = np.zeros_like(ok)
    if np.any(ok):
        w = w_param(top, D[ok], lam)
        eps = eps_param(top, D[ok], lam)
        good[ok] = (np.abs(w) <= 1.0 - DELTA_PROP4) & (eps < EPS_MAX_PROP4)
    if not np.any(good):
        return math.nan, 0.0
    return float(np.max(T_upp(top, D[good], lam))), float(np.mean(good))


def run_point(
    top: TippeTop,
    mu: float,
    omega3_0: float,
    theta0: float = 0.1,
    *,
    t_max: float = 60.0,
    margin: float = 0.1,
    dt_out: float = 2e-3,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> FloatArray:
    """The measures ``FIELDS`` (module docstring) of one run from theta(0) = ``theta0``,
    omega3(0) = ``omega3_0`` (other velocities 0), as a float array.

    Bad input raises ``ValueError`` (from :func:`tippetop.simulate` and the checks here). omega3_0 of
    either sign: a run with omega3(0) < 0 (lambda < 0) is measured as its mirror image (``lam_ratio``
    keeps its sign; the times are those of the mirror run, see :func:`tippetop.inversion_times`).

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        Viscous friction coefficient (s/m); a finite real number in [0, 1e6].
    omega3_0 : float
        Initial spin omega3(0) (rad/s); a finite real number in [-1e6, 1e6].
    theta0 : float, optional
        Initial inclination theta(0) (rad); a finite real number in (0, pi).
    t_max : float, optional
        Longest time simulated (s); a finite real number in (0, 10000].
    margin : float, optional
        theta counts as inverted from pi - margin on (rad); a finite real number in [1e-9, pi/2).
    dt_out : float, optional
        Output interval (s); a finite real number in (0, 8].
    rtol : float, optional
        Relative tolerance of the integrator; a finite real number in [100 machine epsilons, 1e-3].
    atol : float, optional
        Absolute tolerance of the integrator; a finite real number in (0, 1e-3].

    Returns
    -------
    numpy.ndarray
        The measures, shape (len(FIELDS),), NaN where one does not apply.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    check_top(top)
    mu, theta0, omega3_0 = check_start_values(mu, theta0, omega3_0)
    t_max = real("t_max", t_max, 0.0, T_MAX_LIMIT, lo_open=True)
    dt_out, rtol, atol = check_run_settings(t_max, dt_out, rtol, atol)  # a non-inverting run is rerun whole
    out = np.full(len(FIELDS), np.nan)
    out[_F["lam_ratio"]] = top.R * top.I3 * omega3_0 * (math.cos(theta0) - top.alpha) / top.lambda_thres
    out[_F["upp_coverage"]] = 0.0
    kw = {"dt_out": dt_out, "rtol": rtol, "atol": atol}
    try:
        traj = simulate_until_inverted(top, mu, theta0, omega3_0, margin=margin, t_max=t_max, **kw)
    except SimulationError as exc:
        code = {StopReason.CONTACT: 2, StopReason.POLE: 3}.get(exc.reason, 4)
        out[_F["status"]] = code
        out[_F["t_stop"]] = exc.t
        traj = exc.trajectory
        if traj is None:
            return out
        out[_F["theta_stop"]] = traj.theta[-1]
        out[_F["theta_max"]] = traj.theta.max()
        if not (code == 2 and traj.theta.max() >= math.pi - margin):
            return out
        _measure(traj, margin, out)
        out[_F["status"]] = 5
        return out
    except NotInverted:
        traj = simulate(top, mu, theta0, omega3_0, t_max, **kw)  # the whole non-inverting run
        out[_F["status"]] = 1
        out[_F["t_stop"]] = traj.t[-1]
        out[_F["theta_stop"]] = traj.theta[-1]
        out[_F["theta_max"]] = traj.theta.max()
        return out
    _measure(traj, margin, out)
    out[_F["status"]] = 0
    out[_F["t_stop"]] = traj.t[-1]
    out[_F["theta_stop"]] = traj.theta[-1]
    out[_F["theta_max"]] = traj.theta.max()
    return out


def _measure(traj, margin: float, out: FloatArray) -> None:
    """Fill the inversion measures of ``out`` from an inverting run (times and sign changes of
    theta_dot located on the run's dense output)."""
    times = inversion_times(traj, margin)
    zeros = theta_dot_zeros(traj, (times.t_min, times.t_inverted))
    lam = float(traj.jellett[0])
    t_upp, cover = max_T_upp_along(traj, lam, (times.t_min, times.t_inverted)) if lam != 0 else (math.nan, 0.0)
    out[_F["t_min"]] = times.t_min
    out[_F["t_inverted"]] = times.t_inverted
    out[_F["T_inv"]] = times.duration
    out[_F["n_osc"]] = np.count_nonzero((zeros >= times.t_min) & (zeros <= times.t_inverted))
    out[_F["T_upp"]] = t_upp
    out[_F["upp_coverage"]] = cover


# --------------------------------------------------------------------------- many runs
def sweep(
    tops: TippeTop | Sequence[TippeTop],
    mus: ArrayLike,
    omega3_0s: ArrayLike,
    theta0: float = 0.1,
    *,
    n_jobs: int = -1,
    progress: bool = True,
    desc: str = "atlas",
    **run_kw: Any,
) -> FloatArray:
    """The measures of :func:`run_point` for each (top, mu, omega3_0) of the broadcast inputs, as an
    array of shape broadcast_shape + (len(FIELDS),), computed in parallel by joblib (``n_jobs`` as in
    joblib; the active ``joblib.parallel_config`` backend is used, e.g. ``backend="dask"`` with a
    ``distributed.Client`` for a Dask cluster, where ``n_jobs=-1`` means every worker thread) with a
    tqdm progress bar. The runs are independent and deterministic, so every backend gives the same array.
    At most ``MAX_RUNS`` = 10**4 runs; every argument is checked before the first run.

    Parameters
    ----------
    tops : TippeTop or collections.abc.Sequence of TippeTop
        The top or tops.
    mus : array_like
        Viscous friction coefficients (s/m); finite real number(s) in [0, 1e6].
    omega3_0s : array_like
        Initial spins omega3(0) (rad/s); finite real number(s) in [-1e6, 1e6].
    theta0 : float, optional
        Initial inclination theta(0) (rad); a finite real number in (0, pi).
    n_jobs : int, optional
        Parallel jobs (joblib's convention: -1 all CPUs); a nonzero integer in [-1024, 1024].
    progress : bool, optional
        Show a progress bar.
    desc : str, optional
        The progress bar's label.
    **run_kw : dict
        Passed on to :func:`run_point` (``t_max``, ``margin``, ``dt_out``, ``rtol``, ``atol``).

    Returns
    -------
    numpy.ndarray
        The measures, shape broadcast_shape + (len(FIELDS),).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    _check_n_jobs(n_jobs)
    mus = reals("mus", mus, 0.0, 1e6, max_size=MAX_RUNS)
    omega3_0s = reals("omega3_0s", omega3_0s, -1e6, 1e6, max_size=MAX_RUNS)
    if isinstance(tops, TippeTop):
        top_arr = np.empty((), dtype=object)
        top_arr[()] = tops
    else:
        if not isinstance(tops, Sequence) or len(tops) > MAX_RUNS:
            raise ArgumentError("tops", f"a TippeTop or a sequence of at most {MAX_RUNS} of them", tops)
        for i, t in enumerate(tops):
            check_top(t, f"tops[{i}]")
        top_arr = np.empty(len(tops), dtype=object)
        top_arr[:] = list(tops)
    try:
        top_b, mu_b, w_b = np.broadcast_arrays(top_arr, mus, omega3_0s)
    except ValueError:
        raise ArgumentError("omega3_0s", f"an array broadcasting with tops {top_arr.shape} and mus {mus.shape}",
                            omega3_0s) from None
    if mu_b.size > MAX_RUNS:
        raise ArgumentError("mus", "", mu_b.size, f"tops, mus and omega3_0s ask for {mu_b.size} runs, more than "
                            f"MAX_RUNS = {MAX_RUNS}; split the sweep")
    shape = mu_b.shape
    jobs = [delayed(run_point)(t, float(m), float(w), theta0, **run_kw)
            for t, m, w in zip(top_b.ravel(), mu_b.ravel(), w_b.ravel(), strict=True)]
    # compile (or load the numba cache) here once, so local workers find it on disk (the workers of a
    # remote Dask cluster compile or load their own cache on their first run)
    simulate(TippeTop.example1(), 0.3, 0.1, 155.0, 1e-3)
    results = Parallel(n_jobs=n_jobs, return_as="generator", batch_size=4)(jobs)
    rows = list(tqdm(results, total=len(jobs), desc=desc, disable=not progress, file=sys.stderr, mininterval=1.0))
    return np.asarray(rows, dtype=float).reshape(*shape, len(FIELDS))


def _grid(spec: Sequence[float], log: bool) -> FloatArray:
    lo, hi, n = float(spec[0]), float(spec[1]), int(spec[2])
    return np.geomspace(lo, hi, n) if log else np.linspace(lo, hi, n)


@dataclass
class Atlas:
    """The computed atlas: grids, the measures (arrays ``(..., len(FIELDS))``), the spec and code
    version that made them, and how long it took (``seconds``, ``n_runs``).

    Parameters
    ----------
    spec : dict
        The spec that made it (:func:`check_spec`).
    version : str
        The :func:`code_version` that made it.
    mu : numpy.ndarray
        The mu values of the mu_omega grid (s/m).
    omega3_0 : numpy.ndarray
        The omega3(0) values of the mu_omega grid (rad/s).
    mu_omega : numpy.ndarray
        The measures over (mu, omega3(0)), shape (len(mu), len(omega3_0), len(FIELDS)).
    alpha : numpy.ndarray
        The alpha values of the alpha_gamma grid.
    s : numpy.ndarray
        The s values of the alpha_gamma grid, gamma = 1 + s alpha.
    gamma : numpy.ndarray
        gamma = I1/I3 over the alpha_gamma grid.
    alpha_gamma : numpy.ndarray
        The measures over (alpha, s), shape (len(alpha), len(s), len(FIELDS)).
    rational_alpha : numpy.ndarray
        The alpha values of the rational grid.
    rational_gamma : numpy.ndarray
        gamma of the rational top at each of them.
    rational : numpy.ndarray
        The measures along the rational curve, shape (len(rational_alpha), len(FIELDS)).
    seconds : float
        Wall time of the computation (s).
    n_runs : int
        Number of runs.
    source : str, optional
        Where it came from: "computed" or "cached in <file>".
    """

    spec: dict
    version: str
    mu: FloatArray
    omega3_0: FloatArray
    mu_omega: FloatArray
    alpha: FloatArray
    s: FloatArray
    gamma: FloatArray
    alpha_gamma: FloatArray
    rational_alpha: FloatArray
    rational_gamma: FloatArray
    rational: FloatArray
    seconds: float
    n_runs: int
    source: str = field(default="computed")

    def get(self, grid: str, name: str) -> FloatArray:
        """The measure ``name`` (one of FIELDS) over ``grid`` ("mu_omega", "alpha_gamma", "rational").

        Parameters
        ----------
        grid : {"mu_omega", "alpha_gamma", "rational"}
            The grid: "mu_omega", "alpha_gamma" or "rational".
        name : str
            The measure, one of ``FIELDS``.

        Returns
        -------
        numpy.ndarray
            The measure over the grid.

        Raises
        ------
        ValueError
            If ``grid`` or ``name`` is not one of its values.
        """
        if grid not in ("mu_omega", "alpha_gamma", "rational"):
            raise ValueError(f"grid must be one of 'mu_omega', 'alpha_gamma', 'rational'; got grid={grid!r}")
        if name not in _F:
            raise ValueError(f"name must be one of {FIELDS}; got name={name!r}")
        return getattr(self, grid)[..., _F[name]]

    def summary(self) -> Table:
        """A table (:class:`tippetop.checks.Table`): for each grid, the number of runs and of runs with
        each outcome of ``STATUS`` that occurs.

        Returns
        -------
        Table
            The table.
        """
        grids = {"mu_omega": "$(\\mu, \\omega_3(0))$", "alpha_gamma": "$(\\gamma, \\alpha)$",
                 "rational": "rational curve"}
        status = {g: self.get(g, "status").astype(int) for g in grids}
        seen = [k for k in STATUS if any(np.any(st == k) for st in status.values())]
        table = Table("Runs of the atlas by outcome",
                      ["grid", "runs"] + [STATUS[k].replace("t_max", "$t_{\\max}$") for k in seen])
        for g, name in grids.items():
            table.add(name, str(status[g].size), *(str(int(np.count_nonzero(status[g] == k))) for k in seen))
        return table

    def criterion(self, grid: str) -> FloatArray:
        """1.0 where T_inv > 10 T_upp, 0.0 where not, NaN where T_upp is not defined or no inversion.

        Parameters
        ----------
        grid : {"mu_omega", "alpha_gamma", "rational"}
            The grid: "mu_omega", "alpha_gamma" or "rational".

        Returns
        -------
        numpy.ndarray
            1.0, 0.0 or NaN over the grid.
        """
        t_inv, t_upp = self.get(grid, "T_inv"), self.get(grid, "T_upp")
        return np.where(np.isfinite(t_inv) & np.isfinite(t_upp), (t_inv > 10.0 * t_upp).astype(float), np.nan)


def _check_n_jobs(n_jobs: object) -> int:
    """joblib's n_jobs: a nonzero integer in [-1024, 1024] (-1: every core)."""
    n = integer("n_jobs", n_jobs, -1024, 1024)
    if n == 0:
        raise ArgumentError("n_jobs", "a nonzero integer in [-1024, 1024] (-1: every core)", n_jobs)
    return n


def _grid_spec(where: str, value: object, lo: float, hi: float, log: bool) -> None:
    if not (isinstance(value, Sequence) and len(value) == 3):
        raise ArgumentError(where, "a list [first, last, count]", value)
    real(f"{where}[0]", value[0], lo, hi, lo_open=log)
    real(f"{where}[1]", value[1], lo, hi, lo_open=log)
    n = value[2]
    if isinstance(n, bool | np.bool_) or not isinstance(n, numbers.Integral) or not 1 <= n <= 200:
        raise ArgumentError(f"{where}[2]", "an integer count in [1, 200]", n)


def check_spec(spec: object) -> dict:
    """``spec`` as a plain dict if it has every key of ``DEFAULT_SPEC`` with a valid value, else an
    ``ArgumentError`` naming the missing keys or the bad entry ("spec['mu_omega']['mu'][0]" ...).

    Ranges: theta0 in (0, 0.5] rad (cos theta0 > 0.6 >= alpha, so lambda > 0 on every grid); t_max in (0, 1e4] s; margin in [1e-9, pi/2); dt_out in [1e-5, 1] s; rtol in
    [1e-14, 1e-3]; atol in [1e-16, 1e-3]; grids [first, last, count] with count in [1, 200];
    mu in (0, 1e6]; omega3_0 in (0, 1e6] rad/s; alpha in (0, 1); s in (-1, 1); lam_ratio in (0, 100];
    family m in [1e-4, 1e4] kg, R in [1e-4, 100] m, I3_over_mR2 in [0.01, 1] (``FAMILY_RANGE``, as
    :func:`family_top`); the alpha_gamma grid must keep gamma = 1 + s alpha >= 1/2 (I3 <= 2 I1) at its
    corners. NumPy scalars are accepted and returned as Python numbers.

    Parameters
    ----------
    spec : dict
        The specification; a dict like DEFAULT_SPEC.

    Returns
    -------
    dict
        ``spec`` as a plain dict.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    if not isinstance(spec, dict):
        raise ArgumentError("spec", "a dict like DEFAULT_SPEC", spec)
    missing = sorted(set(DEFAULT_SPEC) - set(spec))
    if missing:
        raise ArgumentError("spec", f"a dict with the keys of DEFAULT_SPEC ({sorted(DEFAULT_SPEC)})", spec,
                            f"spec is missing the key(s) {missing}; start from DEFAULT_SPEC (copy.deepcopy) and change it")
    for key, grids in (("mu_omega", ("mu", "omega3_0")), ("alpha_gamma", ("alpha", "s", "mu", "lam_ratio")),
                       ("rational", ("alpha", "mu", "lam_ratio")), ("family", ("m", "R", "I3_over_mR2"))):
        sub = spec[key]
        if not isinstance(sub, dict) or set(grids) - set(sub):
            raise ArgumentError(f"spec[{key!r}]", f"a dict with the keys {list(grids)}", sub)
    real("spec['theta0']", spec["theta0"], 0.0, 0.5, lo_open=True)
    real("spec['t_max']", spec["t_max"], 0.0, T_MAX_LIMIT, lo_open=True)
    real("spec['margin']", spec["margin"], 1e-9, 0.5 * math.pi, hi_open=True)
    real("spec['dt_out']", spec["dt_out"], 1e-5, 1.0)
    real("spec['rtol']", spec["rtol"], 1e-14, 1e-3)
    real("spec['atol']", spec["atol"], 1e-16, 1e-3)
    _grid_spec("spec['mu_omega']['mu']", spec["mu_omega"]["mu"], 0.0, 1e6, True)
    _grid_spec("spec['mu_omega']['omega3_0']", spec["mu_omega"]["omega3_0"], 0.0, 1e6, True)
    _grid_spec("spec['alpha_gamma']['alpha']", spec["alpha_gamma"]["alpha"], 0.0, 0.6, True)
    _grid_spec("spec['alpha_gamma']['s']", spec["alpha_gamma"]["s"], -0.999, 0.999, False)
    _grid_spec("spec['rational']['alpha']", spec["rational"]["alpha"], 0.0, 0.6, True)
    for key in ("alpha_gamma", "rational"):
        real(f"spec[{key!r}]['mu']", spec[key]["mu"], 0.0, 1e6)
        real(f"spec[{key!r}]['lam_ratio']", spec[key]["lam_ratio"], 0.0, 100.0, lo_open=True,
             hint="lambda = lam_ratio lambda_thres > 0; a top spun the other way is the mirror image of this one")
    for key in ("m", "R", "I3_over_mR2"):
        real(f"spec['family'][{key!r}]", spec["family"][key], *FAMILY_RANGE[key])
    ag = spec["alpha_gamma"]
    gamma_min = 1.0 + min(float(ag["s"][0]), float(ag["s"][1]), 0.0) * max(float(ag["alpha"][0]), float(ag["alpha"][1]))
    if gamma_min < 0.5:
        raise ArgumentError("spec['alpha_gamma']", "a grid with gamma = 1 + s alpha >= 1/2 everywhere", ag,
                            f"spec['alpha_gamma'] reaches gamma = 1 + s alpha = {gamma_min:.4g} < 1/2, i.e. I3 > 2 I1, "
                            "which no rigid body has; lower the largest alpha or raise the smallest s")
    return json.loads(json.dumps(datafile.plain(spec)))


def compute_atlas(spec: dict | None = None, *, n_jobs: int = -1, progress: bool = True) -> Atlas:
    """Run the three sweeps of ``spec`` (``DEFAULT_SPEC`` if None, checked by :func:`check_spec`
    before any run) and return the :class:`Atlas`.

    Parameters
    ----------
    spec : dict, optional
        The specification (default ``DEFAULT_SPEC``); a dict like DEFAULT_SPEC.
    n_jobs : int, optional
        Parallel jobs (joblib's convention: -1 all CPUs); a nonzero integer in [-1024, 1024].
    progress : bool, optional
        Show a progress bar.

    Returns
    -------
    Atlas
        The atlas.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    spec = check_spec(DEFAULT_SPEC if spec is None else spec)
    _check_n_jobs(n_jobs)
    run_kw = {k: spec[k] for k in ("t_max", "margin", "dt_out", "rtol", "atol")}
    theta0 = float(spec["theta0"])
    fam = spec["family"]
    start = time.perf_counter()
    # (mu, omega3(0)) for Example 1
    mo = spec["mu_omega"]
    mu, w = _grid(mo["mu"], True), _grid(mo["omega3_0"], True)
    res_mo = sweep(TippeTop.example1(), mu[:, None], w[None, :], theta0, n_jobs=n_jobs, progress=progress,
                   desc="(mu, omega3) atlas", **run_kw)
    # (alpha, gamma) for the family, lambda = lam_ratio lambda_thres
    ag = spec["alpha_gamma"]
    alpha, s = _grid(ag["alpha"], False), _grid(ag["s"], False)
    A, S = np.meshgrid(alpha, s, indexing="ij")
    G = 1.0 + S * A
    tops = [family_top(a, g, **fam) for a, g in zip(A.ravel(), G.ravel(), strict=True)]
    w_ag = np.array([_omega3_for(t, ag["lam_ratio"], theta0) for t in tops])
    res_ag = sweep(tops, ag["mu"], w_ag, theta0, n_jobs=n_jobs, progress=progress, desc="(alpha, gamma) atlas",
                   **run_kw).reshape(*A.shape, len(FIELDS))
    # the rational curve of the family
    ra = spec["rational"]
    r_alpha = _grid(ra["alpha"], False)
    I3 = fam["I3_over_mR2"] * fam["m"] * fam["R"] ** 2
    r_tops = [TippeTop.rational(fam["m"], fam["R"], float(a), I3) for a in r_alpha]
    r_gamma = np.array([t.gamma for t in r_tops])
    w_r = np.array([_omega3_for(t, ra["lam_ratio"], theta0) for t in r_tops])
    res_r = sweep(r_tops, ra["mu"], w_r, theta0, n_jobs=n_jobs, progress=progress, desc="rational curve", **run_kw)
    seconds = time.perf_counter() - start
    n_runs = res_mo.shape[0] * res_mo.shape[1] + A.size + r_alpha.size
    return Atlas(spec=spec, version=code_version(), mu=mu, omega3_0=w, mu_omega=res_mo, alpha=alpha, s=s, gamma=G,
                 alpha_gamma=res_ag, rational_alpha=r_alpha, rational_gamma=r_gamma, rational=res_r,
                 seconds=seconds, n_runs=n_runs)


_ARRAYS = ("mu", "omega3_0", "mu_omega", "alpha", "s", "gamma", "alpha_gamma", "rational_alpha", "rational_gamma",
           "rational")


def _schema(spec: dict) -> datafile.Schema:
    """The shape, dtype kind and finiteness of every array of the atlas of ``spec``."""
    n_mu, n_w = spec["mu_omega"]["mu"][2], spec["mu_omega"]["omega3_0"][2]
    n_a, n_s, n_r = spec["alpha_gamma"]["alpha"][2], spec["alpha_gamma"]["s"][2], spec["rational"]["alpha"][2]
    F = len(FIELDS)
    return {"mu": ((n_mu,), "f", True), "omega3_0": ((n_w,), "f", True), "mu_omega": ((n_mu, n_w, F), "f", False),
            "alpha": ((n_a,), "f", True), "s": ((n_s,), "f", True), "gamma": ((n_a, n_s), "f", True),
            "alpha_gamma": ((n_a, n_s, F), "f", False), "rational_alpha": ((n_r,), "f", True),
            "rational_gamma": ((n_r,), "f", True), "rational": ((n_r, F), "f", False),
            "seconds": ((), "f", True), "n_runs": ((), "i", True)}


def _key(spec: dict) -> dict:
    """What made an atlas: its spec, the code version and the fields (the data file's key)."""
    return {"spec": spec, "version": code_version(), "fields": list(FIELDS)}


def _check_path(path: object) -> Path:
    """``path`` as a Path to a ``.npz`` file (not a directory); no write access is asked for (a valid
    cache in a read-only directory is read; a stale one there is recomputed in memory, see
    :func:`tippetop.datafile.load_or_compute`)."""
    import os

    if not isinstance(path, str | os.PathLike) or not str(path):
        raise ArgumentError("path", "a path (str or pathlib.Path) to a .npz file", path)
    p = Path(path)
    if p.is_dir() or p.suffix != ".npz":
        raise ArgumentError("path", "the path of a .npz file (not a directory)", str(path),
                            hint="e.g. path=Path(dir) / 'atlas.npz'")
    parent = p.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ArgumentError("path", "a .npz file in a directory (a parent on the path is a file)", str(path))
    return p


def load_or_compute(path: str | Path | None = None, spec: dict | None = None, *, force: bool = False,
                    n_jobs: int = -1, progress: bool = True) -> Atlas:
    """The atlas of ``spec`` (``DEFAULT_SPEC`` if None): read from ``path`` (``ATLAS_PATH`` if None) when
    that file is a valid data file (:func:`tippetop.datafile.read`: readable, every array of the
    spec's shapes, its checksum right) made with the same spec, fields and :func:`code_version`, else
    computed by :func:`compute_atlas` and saved there atomically (unless the file or its directory is
    read-only: then the atlas is returned computed, with a ``DataFileWarning``). ``force=True`` always
    recomputes. A damaged file is recomputed, never an exception.

    ``path`` (a ``.npz`` file, not a directory) and ``spec`` are checked before anything is computed.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        The data file (default ``ATLAS_PATH``); the path of a .npz file (not a directory).
    spec : dict, optional
        The specification (default ``DEFAULT_SPEC``); a dict like DEFAULT_SPEC.
    force : bool, optional
        Compute even if the stored data are current.
    n_jobs : int, optional
        Parallel jobs (joblib's convention: -1 all CPUs); a nonzero integer in [-1024, 1024].
    progress : bool, optional
        Show a progress bar.

    Returns
    -------
    Atlas
        The atlas, its ``source`` saying where it came from.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    path = _check_path(ATLAS_PATH if path is None else path)
    spec = check_spec(DEFAULT_SPEC if spec is None else spec)
    _check_n_jobs(n_jobs)
    box: list[Atlas] = []

    def compute() -> dict[str, np.ndarray]:
        atlas = compute_atlas(spec, n_jobs=n_jobs, progress=progress)
        box.append(atlas)
        return {"seconds": np.array(atlas.seconds), "n_runs": np.array(atlas.n_runs),
                **{k: getattr(atlas, k) for k in _ARRAYS}}

    arrays, source = datafile.load_or_compute(path, _key(spec), _schema(spec), compute, force=force, what="atlas")
    if box:
        return box[0]
    return Atlas(spec=spec, version=code_version(), seconds=float(arrays["seconds"]), n_runs=int(arrays["n_runs"]),
                 source=source, **{k: arrays[k] for k in _ARRAYS})


# --------------------------------------------------------------------------- figures
def __getattr__(name: str) -> Any:
    """``plot_map`` and ``plot_rational_curve`` live in :mod:`tippetop.plotting.atlas` (the plotting
    layer, above this one); ``from tippetop.atlas import plot_map`` keeps working through this lazy
    re-export, which imports that module only when a figure is asked for."""
    if name in ("plot_map", "plot_rational_curve"):
        import importlib

        return getattr(importlib.import_module("tippetop.plotting.atlas"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
