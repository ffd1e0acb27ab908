"""The friction laws compared from the same start: runs and scans of :func:`tippetop.simulate` with
``friction="viscous"`` (the paper's law F = -mu g_n v_A of (nu_x3), (nu_y3)) or ``"coulomb"``
(|F| = mu g_n against v_A while the top glides, the rolling top while the rolling force lies in the cone).

A run starts from Fig. 3's (quadplot) state (v_A = 0, "rolling") or from a top spun in place
(:func:`tippetop.nu_at_rest`, "in place") and ends when theta rises through pi - MARGIN, at a loss of
contact, after too many stick-slip switches or at its end time; :class:`LawRun` says which, with the
times of the inversion and of the first rolling. :func:`law_scan` runs a law over a grid of
(mu, omega3(0)) (the atlas, :mod:`tippetop.atlas`, is the viscous law's), and
:func:`load_or_compute_scans` keeps the Coulomb scans of the chapter "Beyond the paper" in
``book/_data/beyond_scans.npz``, keyed by a hash of the code that made them.

Example
-------
>>> import tippetop as tt
>>> from tippetop.laws import law_run
>>> top = tt.TippeTop.example1()
>>> law_run(top, "viscous", 0.3, 155.0).outcome  # Fig. 3's run inverts under the paper's law
'inverted'
>>> law_run(top, "coulomb", 0.3, 155.0).outcome  # and rolls without inverting under Coulomb's
'not inverted'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path

import numpy as np

from . import datafile
from .atlas import max_T_upp_along
from .cache import source_digest
from .dynamics import SimulationError, Start, Trajectory, check_mu, nu_at_rest, simulate
from .model import TippeTop, check_positive
from .motion import FRICTION_LAWS
from .oscillation import inversion_times, theta_dot_sign_changes
from .runs import GlidingRun, check_run
from .validate import ArgumentError, choice

__all__ = ["MARGIN", "OUTCOMES", "SCAN_PATH", "SCAN_SPEC", "STARTS", "LawRun", "LawScan", "law_run", "law_scan",
           "load_or_compute_scans", "sampled_phases", "scan_code_version", "start_run", "start_velocity"]

#: the two starts: Fig. 3's (v_A = 0, "rolling") and a top spun in place ("in place", the centre of mass at rest)
STARTS = ("rolling", "in place")
#: inverted means theta >= pi - MARGIN (as in the oscillation chapter)
MARGIN = 0.1
#: a run stops a little past pi - MARGIN (stop_theta), so that the crossing itself is located on the dense output
_STOP_PAST = 1e-6
#: outcome codes of :class:`LawScan`
INVERTED, NOT_INVERTED, LOST_CONTACT, STICK_SLIP, ROLLS_PAST_HALF = 0, 1, 2, 3, 4
#: the outcomes of a run, in the order of their codes ("stick-slip": it kept sticking and slipping
#: beyond the run's budget of switches, MAX_SWITCHES, and was stopped there, not inverted; "rolls past
#: pi/2": theta rose through pi/2, located on the dense output, and the top then rolls to the end with
#: every located minimum of theta above pi/2, never reaching pi - MARGIN)
OUTCOMES = ("inverted", "not inverted", "lost contact", "stick-slip", "rolls past pi/2")
#: the switch budget of a scan run (10**4 switches of a 200 s run cost about 40 s)
MAX_SWITCHES = 2_000


def _check_start(start: str) -> str:
    return choice("start", start, STARTS)  # an array or other unhashable value is named, not compared


def _check_law(friction: str) -> str:
    return choice("friction", friction, tuple(FRICTION_LAWS))


def start_velocity(top: TippeTop, theta0: float, omega3_0: float, start: str) -> tuple[float, float]:
    """(nu_x(0), nu_y(0)) of a start: (0, 0) for Fig. 3's "rolling" start, :func:`tippetop.nu_at_rest`
    for a top spun "in place" (theta_dot = phi_dot = 0).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta0 : float
        Initial inclination theta(0) (rad).
    omega3_0 : float
        Initial spin omega3(0) (rad/s).
    start : {"rolling", "in place"}
        The start: "rolling" (v_A = 0) or "in place" (theta_dot = phi_dot = 0).

    Returns
    -------
    nu_x0 : float
        nu_x(0) (m/s).
    nu_y0 : float
        nu_y(0) (m/s).

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    if _check_start(start) == "rolling":
        return 0.0, 0.0
    return nu_at_rest(top, theta0, omega3_0)


@dataclass(frozen=True)
class LawRun:
    """One run and what it did: ``outcome`` (one of :data:`OUTCOMES`), ``t_inverted`` (theta first
    >= pi - MARGIN, located on the dense output; NaN if not), ``t_end`` (where the run ended),
    ``t_roll`` (end of the first gliding phase, when the top starts to roll; NaN if it never rolls)
    and the run ``traj`` (up to a loss of contact). ``t_half`` is the first time theta rises
    through pi/2 and ``roll_band`` the (lowest, highest) located extrema of theta over the last
    rolling phase (NaN where there is none), both from the dense output; ``roll_band`` is found on
    first use (a scan of every step of that phase, which a picture of theta(t) does not need) unless
    the outcome needed it.

    Parameters
    ----------
    friction : {"viscous", "coulomb"}
        The friction law, "viscous" or "coulomb".
    mu : float
        Friction coefficient (s/m for the viscous law, none for Coulomb's).
    omega3_0 : float
        Initial spin omega3(0) (rad/s).
    start : str
        The start's name.
    outcome : str
        What the run did, one of ``OUTCOMES``.
    t_inverted : float
        When theta first reached pi - MARGIN (s); NaN if never.
    t_end : float
        Where the run ended (s).
    t_roll : float
        End of the first gliding phase (s); NaN if it never rolls.
    traj : Trajectory or None
        The run (None if it stopped at once).
    t_half : float, optional
        When theta first reached pi/2 (s); NaN if never.
    """

    friction: str
    mu: float
    omega3_0: float
    start: str
    outcome: str
    t_inverted: float
    t_end: float
    t_roll: float
    traj: Trajectory | None
    t_half: float = math.nan

    @cached_property
    def roll_band(self) -> tuple[float, float]:
        """(lowest, highest) theta over the last rolling phase (rad), from its located extrema and its ends
        on the dense output; NaN where the run does not end rolling or has no dense output."""
        return _last_roll_band(self.traj)

    @property
    def phases(self) -> tuple[tuple[float, float, str], ...]:
        """(t0, t1, "gliding" | "rolling") stretches (a viscous run glides throughout)."""
        if self.traj is None:
            return ()
        return tuple(self.traj.info.get("phases", ((0.0, self.t_end, "gliding"),)))

    def rolling_time(self) -> float:
        """Total time spent rolling (s), from the recorded (event-located) phases.

        Returns
        -------
        float
            Seconds spent rolling.
        """
        return float(sum(b - a for a, b, m in self.phases if m == "rolling"))

    def glide_after_roll(self) -> float:
        """Largest |v_A| (m/s) on the samples after the top first rolls (0 when it rolls from then to the
        end; NaN if it never rolls): read from the state, not from the recorded phases.

        Returns
        -------
        float
            The largest |v_A| after the first rolling (m/s).
        """
        if self.traj is None or math.isnan(self.t_roll):
            return math.nan
        after = self.traj.t >= self.t_roll
        return float(np.max(np.hypot(self.traj.nu_x[after], self.traj.nu_y[after]), initial=0.0))

    def phases_consistent(self) -> bool:
        """True when the recorded phases agree with the state: v_A = 0 exactly on every sample inside a
        "rolling" phase and v_A != 0 on every sample inside a "gliding" one (phase ends excluded).

        Returns
        -------
        bool
            Whether the phases agree with the state.
        """
        if self.traj is None:
            return True
        t, v = self.traj.t, np.hypot(self.traj.nu_x, self.traj.nu_y)
        for a, b, mode in self.phases:
            inside = (t > a) & (t < b)
            if np.any((v[inside] == 0.0) != (mode == "rolling")):
                return False
        return True


def sampled_phases(traj: GlidingRun) -> tuple[tuple[float, float, str], ...]:
    """(t0, t1, "gliding" | "rolling") stretches read from the samples (rolling where v_A = 0 exactly, as
    the rolling top keeps it), for drawing at the samples' resolution; the chapter checks that they agree
    with the event-located ``info["phases"]``.

    Parameters
    ----------
    traj : GlidingRun
        The run: one with the fields ``t``, ``nu_x``, ``nu_y`` (a :class:`~tippetop.Trajectory`, or the
        ``traj`` of a :class:`LawRun`; see :class:`~tippetop.runs.GlidingRun`).

    Returns
    -------
    tuple
        (t0, t1, phase) stretches, in time order.

    Raises
    ------
    ValueError
        ``traj`` lacks one of those fields.
    """
    check_run(traj, ("t", "nu_x", "nu_y"))
    rolling = (traj.nu_x == 0.0) & (traj.nu_y == 0.0)
    edges = np.flatnonzero(np.diff(rolling.astype(np.int8))) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [rolling.size - 1]])
    return tuple((float(traj.t[a]), float(traj.t[b]), "rolling" if rolling[a] else "gliding")
                 for a, b in zip(starts, ends))


def law_run(top: TippeTop, friction: str, mu: float, omega3_0: float, start: str = "rolling", *,
            t_end: float = 12.0, theta0: float = 0.1, dt_out: float = 0.01, rtol: float = 1e-8,
            atol: float = 1e-10, controller: str = "standard") -> LawRun:
    """Run :func:`tippetop.simulate` with ``friction`` from theta(0) = ``theta0``, omega3(0), the
    ``start`` velocity (:func:`start_velocity`) until theta rises through pi - MARGIN (the event
    ``stop_theta``, set 1e-6 rad past it so that :func:`tippetop.inversion_times` locates the
    crossing on the dense output) or ``t_end``; a loss of contact (g_n = 0) ends the run with outcome "lost contact",
    more than MAX_SWITCHES stick-slip switches with "stick-slip" (:func:`start_run` for any start).

    Parameters
    ----------
    top : TippeTop
        The top.
    friction : {"viscous", "coulomb"}
        The friction law, "viscous" or "coulomb".
    mu : float
        Friction coefficient in [0, 1e6] (s/m for the viscous law, none for Coulomb's).
    omega3_0 : float
        Initial spin omega3(0), > 0 (rad/s).
    start : {"rolling", "in place"}, optional
        The start: "rolling" (v_A = 0) or "in place" (theta_dot = phi_dot = 0).
    t_end : float, optional
        End time in (0, 1e6], s (:func:`tippetop.simulate` checks it).
    theta0 : float, optional
        Initial inclination theta(0) in (0, pi) (rad).
    dt_out : float, optional
        Output interval in (0, t_end], s.
    rtol : float, optional
        Relative tolerance in [100 machine epsilons, 1e-3].
    atol : float, optional
        Absolute tolerance in (0, 1e-3].
    controller : {"standard", "pi"}, optional
        The step-size rule (:func:`tippetop.simulate`; default SciPy's).

    Returns
    -------
    LawRun
        The run and what it did.

    Raises
    ------
    ValueError
        If an argument is out of its range (the message names it, its value and the valid range), or
        the run passed pi/2 and kept no dense output (more than DENSE_MAX_STEPS steps), so that its
        outcome cannot be located (:func:`start_run`).
    """
    friction = _check_law(friction)
    mu = check_mu(mu)
    omega3_0 = check_positive("omega3_0", omega3_0)
    nx, ny = start_velocity(top, theta0, omega3_0, start)
    return start_run(top, friction, mu, Start(theta0, omega3_0, 0.0, 0.0, nx, ny), t_end=t_end, dt_out=dt_out,
                     rtol=rtol, atol=atol, label=start, controller=controller)


def _roll_band(tr: Trajectory, a: float, b: float) -> tuple[float, float]:
    """(lowest, highest) of theta over [a, b]: its located minima and maxima (the upward and downward
    zeros of theta_dot, as :meth:`tippetop.Trajectory.extrema` finds them, from one scan,
    :meth:`tippetop.dynamics.DenseOutput.crossings`) and the ends, from the dense output."""
    if tr.dense is None:
        raise ValueError("the roll's band needs the run's dense output; this trajectory has none")
    t, up = tr.dense.crossings("theta_dot", 0.0, 0, (a, b))
    theta = tr.at(np.concatenate([t, [a, b]]))[0]
    ends = theta[t.size:]
    lo, hi = theta[:t.size][up], theta[:t.size][~up]
    return float(np.min(np.concatenate([lo, ends]))), float(np.max(np.concatenate([hi, ends])))


def _last_roll_band(tr: Trajectory | None) -> tuple[float, float]:
    """:func:`_roll_band` over the last phase of ``tr`` if that phase is rolling and has length; else NaN."""
    phases = tr.info.get("phases", ()) if tr is not None and tr.dense is not None else ()
    last = phases[-1] if phases else None
    if last is None or last[2] != "rolling" or not last[1] > last[0]:
        return math.nan, math.nan
    return _roll_band(tr, last[0], last[1])


def start_run(top: TippeTop, friction: str, mu: float, start: Start, *, t_end: float = 12.0, dt_out: float = 0.01,
              rtol: float = 1e-8, atol: float = 1e-10, label: str = "given", controller: str = "standard") -> LawRun:
    """:func:`law_run` from any :class:`~tippetop.dynamics.Start` (``label`` names it in the result).

    Parameters
    ----------
    top : TippeTop
        The top.
    friction : {"viscous", "coulomb"}
        The friction law, "viscous" or "coulomb".
    mu : float
        Friction coefficient in [0, 1e6] (s/m for the viscous law, none for Coulomb's).
    start : Start
        The initial state.
    t_end : float, optional
        End time in (0, 1e6], s (:func:`tippetop.simulate` checks it).
    dt_out : float, optional
        Output interval in (0, t_end], s.
    rtol : float, optional
        Relative tolerance in [100 machine epsilons, 1e-3].
    atol : float, optional
        Absolute tolerance in (0, 1e-3].
    label : str, optional
        The start's name in the result.
    controller : {"standard", "pi"}, optional
        The step-size rule (:func:`tippetop.simulate`; default SciPy's).

    Returns
    -------
    LawRun
        The run and what it did.

    Raises
    ------
    ValueError
        If an argument is out of its range (the message names it, its value and the valid range), or
        the run passed pi/2 and kept no dense output (more than
        ``tippetop.dynamics.DENSE_MAX_STEPS`` steps): "rolls past pi/2" and "not inverted" are told
        apart on the located minima of theta, never on the samples.
    """
    friction = _check_law(friction)
    mu = check_mu(mu)
    if not isinstance(start, Start):
        raise ArgumentError("start", "a tippetop.dynamics.Start", start)
    try:
        tr = simulate(top, mu, **start.kwargs(), t_end=t_end, friction=friction,
                      stop_theta=math.pi - MARGIN + _STOP_PAST, dt_out=dt_out, rtol=rtol, atol=atol,
                      max_switches=MAX_SWITCHES, controller=controller)
        outcome = "inverted" if "stopped" in tr.info else "not inverted"
    except SimulationError as exc:
        if exc.reason.name not in ("CONTACT", "NO_CONTACT", "SWITCH_LIMIT"):
            raise
        tr, outcome = exc.trajectory, "stick-slip" if exc.reason.name == "SWITCH_LIMIT" else "lost contact"
    t_stop = float(tr.t[-1]) if tr is not None else 0.0
    t_inv = inversion_times(tr, MARGIN).t_inverted if outcome == "inverted" else math.nan
    phases = tr.info.get("phases", ()) if tr is not None else ()
    t_roll = next((a for a, _b, m in phases if m == "rolling"), math.nan)
    t_half = math.nan
    if tr is not None and tr.dense is not None:
        up = tr.locate("theta", math.pi / 2, 1)
        t_half = float(tr.t[0]) if tr.theta[0] >= math.pi / 2 else (float(up[0]) if up.size else math.nan)
    elif outcome == "not inverted" and tr is not None and np.any(tr.theta >= math.pi / 2):
        # "rolls past pi/2" is decided on the located minima of theta: without the dense output it
        # cannot be told from "not inverted", and neither label may be given on the samples' word
        raise ValueError(f"the run took {tr.info['nsteps']} steps, more than tippetop.dynamics.DENSE_MAX_STEPS, "
                         "so its dense output was dropped; theta passed pi/2 and whether the top then rolls above "
                         "it needs that output: shorten t_end or loosen rtol")
    run = LawRun(friction, mu, start.omega3_0, label, outcome, t_inv, t_stop, float(t_roll), tr, t_half)
    if outcome == "not inverted" and not math.isnan(t_half) and run.roll_band[0] > math.pi / 2:
        band = run.roll_band
        run = replace(run, outcome="rolls past pi/2")
        run.__dict__["roll_band"] = band  # where cached_property keeps it: the scan is not repeated
    return run


@dataclass(frozen=True)
class LawScan:
    """A scan over ``mu`` (rows) and ``omega3_0`` (columns) of one law and start: ``outcome``
    (codes INVERTED, NOT_INVERTED, LOST_CONTACT), ``t_inverted``, ``t_end`` (where each run
    ended), ``t_roll`` (first rolling, NaN if never), ``rolling_time`` and, for runs that invert,
    ``T_inv`` (t_inverted - t_min), ``n_osc`` (sign changes of theta_dot in [t_min, t_inverted])
    and ``T_upp`` (largest T_upp(D(t)) of Proposition 4 over that window, NaN where undefined);
    ``glide_after_roll`` and ``consistent`` (1.0 or 0.0) as :meth:`LawRun.glide_after_roll` and
    :meth:`LawRun.phases_consistent`; ``t_half``, ``roll_lo`` and ``roll_hi`` as :attr:`LawRun.t_half`
    and :attr:`LawRun.roll_band`.

    Parameters
    ----------
    friction : {"viscous", "coulomb"}
        The friction law, "viscous" or "coulomb".
    start : str
        The start's name.
    t_max : float
        Longest time of each run (s).
    mu : numpy.ndarray
        The mu of the rows.
    omega3_0 : numpy.ndarray
        The omega3(0) of the columns (rad/s).
    outcome : numpy.ndarray
        Outcome codes, shape (len(mu), len(omega3_0)).
    t_inverted : numpy.ndarray
        Inversion times (s), NaN if none.
    t_end : numpy.ndarray
        End times (s).
    t_roll : numpy.ndarray
        First rolling (s), NaN if never.
    rolling_time : numpy.ndarray
        Seconds spent rolling.
    T_inv : numpy.ndarray
        Inversion durations (s), NaN if no inversion.
    n_osc : numpy.ndarray
        Sign changes of theta_dot while inverting.
    T_upp : numpy.ndarray
        Largest bound T_upp of Proposition 4 along each inversion (s), NaN if none.
    glide_after_roll : numpy.ndarray
        Largest |v_A| after the first rolling (m/s).
    consistent : numpy.ndarray
        1.0 where the phases agree with the state.
    t_half : numpy.ndarray
        When theta first reached pi/2 (s).
    roll_lo : numpy.ndarray
        Lowest theta while rolling (rad).
    roll_hi : numpy.ndarray
        Highest theta while rolling (rad).
    """

    friction: str
    start: str
    t_max: float
    mu: np.ndarray
    omega3_0: np.ndarray
    outcome: np.ndarray
    t_inverted: np.ndarray
    t_end: np.ndarray
    t_roll: np.ndarray
    rolling_time: np.ndarray
    T_inv: np.ndarray
    n_osc: np.ndarray
    T_upp: np.ndarray
    glide_after_roll: np.ndarray
    consistent: np.ndarray
    t_half: np.ndarray
    roll_lo: np.ndarray
    roll_hi: np.ndarray

    def count(self, outcome: str) -> int:
        """How many runs had ``outcome``.

        Parameters
        ----------
        outcome : str
            One of ``OUTCOMES``.

        Returns
        -------
        int
            The number of runs.
        """
        return int(np.count_nonzero(self.outcome == OUTCOMES.index(outcome)))


def law_scan(top: TippeTop, friction: str, mus, omegas, start: str = "rolling", *, t_max: float = 200.0,
             theta0: float = 0.1, dt_out: float = 0.05) -> LawScan:
    """:func:`law_run` over every (mu, omega3(0)) pair, to ``t_max`` s (light settings: rtol 1e-8,
    output every ``dt_out``; times are located on the dense output, T_upp is maximised over the samples).

    Parameters
    ----------
    top : TippeTop
        The top.
    friction : {"viscous", "coulomb"}
        The friction law, "viscous" or "coulomb".
    mus : array_like
        Friction coefficients in [0, 1e6] (the rows).
    omegas : array_like
        Initial spins omega3(0) > 0 (rad/s), the columns.
    start : {"rolling", "in place"}, optional
        The start: "rolling" (v_A = 0) or "in place" (theta_dot = phi_dot = 0).
    t_max : float, optional
        Longest time of each run, > 0 (s).
    theta0 : float, optional
        Initial inclination theta(0) in (0, pi) (rad).
    dt_out : float, optional
        Output interval in (0, t_end], s.

    Returns
    -------
    LawScan
        The scan.

    Raises
    ------
    ValueError
        If an argument is out of its range; the message names it, its value and the valid range.
    """
    mus = np.asarray(mus, dtype=float)
    omegas = np.asarray(omegas, dtype=float)
    t_max = check_positive("t_max", t_max)
    shape = (mus.size, omegas.size)
    outcome = np.zeros(shape, dtype=int)
    f = {k: np.full(shape, np.nan) for k in ("t_inverted", "t_end", "t_roll", "rolling_time", "T_inv", "n_osc",
                                           "T_upp", "glide_after_roll", "consistent", "t_half", "roll_lo", "roll_hi")}
    for i, mu in enumerate(mus):
        for j, w in enumerate(omegas):
            r = law_run(top, friction, float(mu), float(w), start, t_end=t_max, theta0=theta0, dt_out=dt_out)
            outcome[i, j] = OUTCOMES.index(r.outcome)
            f["t_inverted"][i, j], f["t_end"][i, j], f["t_roll"][i, j] = r.t_inverted, r.t_end, r.t_roll
            f["rolling_time"][i, j] = r.rolling_time()
            f["glide_after_roll"][i, j] = r.glide_after_roll()
            f["consistent"][i, j] = float(r.phases_consistent())
            f["t_half"][i, j], (f["roll_lo"][i, j], f["roll_hi"][i, j]) = r.t_half, r.roll_band
            if r.outcome == "inverted":
                it = inversion_times(r.traj, MARGIN)
                f["T_inv"][i, j] = it.duration
                f["n_osc"][i, j] = theta_dot_sign_changes(r.traj, (it.t_min, it.t_inverted))
                lam = float(r.traj.jellett[0])
                f["T_upp"][i, j] = max_T_upp_along(r.traj, lam, (it.t_min, it.t_inverted))[0]
    return LawScan(friction, start, t_max, mus, omegas, outcome, **f)


#: the chapter's Coulomb scans of Example 1's top (theta(0) = 0.1 rad), one per start
SCAN_SPEC = {"friction": "coulomb", "theta0": 0.1, "t_max": 200.0, "dt_out": 0.05,
             "mu": [0.002, 0.003, 0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.05, 0.1, 0.2, 0.5],
             "omega3_0": [80.0, 100.0, 120.0, 155.0, 200.0, 250.0], "starts": list(STARTS)}
#: where :func:`load_or_compute_scans` keeps them (the book's data folder)
SCAN_PATH = Path(__file__).resolve().parents[1] / "book" / "_data" / "beyond_scans.npz"
# the modules whose code determines the scans; their code (cache.source_digest) is hashed into the cache key
_CODE_FILES = ("model.py", "motion.py", "integrator.py", "integrals.py", "dynamics.py", "mett.py", "period.py",
               "oscillation.py", "atlas.py", "laws.py")
_ARRAYS = ("mu", "omega3_0", "outcome", "t_inverted", "t_end", "t_roll", "rolling_time", "T_inv", "n_osc", "T_upp",
           "glide_after_roll", "consistent", "t_half", "roll_lo", "roll_hi")


def scan_code_version() -> str:
    """SHA-256 (first 16 hex digits) of the code of the modules that compute the scans.

    The code is the source without docstrings, comments and blank lines (:func:`tippetop.cache.source_digest`):
    editing the documentation keeps the stored scans current.

    Returns
    -------
    str
        16 hex digits.
    """
    here = Path(__file__).resolve().parent
    return source_digest(here / name for name in _CODE_FILES)[:16]


def load_or_compute_scans(top: TippeTop | None = None, path: str | Path | None = None, *,
                          force: bool = False) -> dict[str, LawScan]:
    """The :data:`SCAN_SPEC` scans of Example 1's top by start: read from ``path`` (:data:`SCAN_PATH`)
    when it was made with the same spec and :func:`scan_code_version`, else computed by
    :func:`law_scan` (about 30 s) and saved there.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    path : str or pathlib.Path, optional
        The data file (default ``SCAN_PATH``).
    force : bool, optional
        Compute even if the file is current.

    Returns
    -------
    dict
        start -> its scan.

    Raises
    ------
    ValueError
        If ``top`` is not Example 1's top (use :func:`law_scan` for another).
    """
    top = TippeTop.example1() if top is None else top
    if top != TippeTop.example1():
        raise ValueError("load_or_compute_scans caches Example 1's top only; call law_scan for another top")
    path = SCAN_PATH if path is None else Path(path)
    key = {"spec": SCAN_SPEC, "version": scan_code_version()}
    n_mu, n_w = len(SCAN_SPEC["mu"]), len(SCAN_SPEC["omega3_0"])
    schema = {f"{st}/{a}": ((n_mu,) if a == "mu" else (n_w,) if a == "omega3_0" else (n_mu, n_w),
                            "i" if a == "outcome" else "f", a in ("mu", "omega3_0"))
              for st in SCAN_SPEC["starts"] for a in _ARRAYS}

    def compute() -> dict[str, np.ndarray]:
        scans = {st: law_scan(top, SCAN_SPEC["friction"], SCAN_SPEC["mu"], SCAN_SPEC["omega3_0"], st,
                              t_max=SCAN_SPEC["t_max"], theta0=SCAN_SPEC["theta0"], dt_out=SCAN_SPEC["dt_out"])
                 for st in SCAN_SPEC["starts"]}
        return {f"{st}/{a}": getattr(s, a) for st, s in scans.items() for a in _ARRAYS}

    # read and written by tippetop.datafile: a damaged or foreign file is recomputed, writes are atomic
    z, _ = datafile.load_or_compute(path, key, schema, compute, force=force, what="Coulomb scans")
    return {st: LawScan(SCAN_SPEC["friction"], st, SCAN_SPEC["t_max"], **{a: z[f"{st}/{a}"] for a in _ARRAYS})
            for st in SCAN_SPEC["starts"]}
