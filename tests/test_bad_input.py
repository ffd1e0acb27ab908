"""Bad and unusual input over the whole public API (issue 15), property-based.

The callables are enumerated from the ``__all__`` of the library's modules (functions, and the
:class:`~tippetop.TippeTop` constructor; the result records such as ``BoundaryValues`` are built by the
library, not by users, and are left out) plus every widget class. For each, Hypothesis draws every
argument from a strategy mixing a valid value (``VALID`` and ``OVERRIDES`` below, chosen so that the
all-valid call succeeds) with NaN, +-inf, +-1e300, 1e-300, -1, 0, None, a string, a list, a complex
number and a bool (objects such as ``top`` or ``traj`` get None, a string, a number and a list).

Each call runs in a forked child under ``resource.setrlimit(RLIMIT_AS, current + 3 GB)`` and a
CPU-time limit of 20 s (``RLIMIT_CPU``: the child's own CPU seconds, so a loaded machine does not fail
a case; a wall-time limit of 600 s is only a backstop against a child that waits), with RuntimeWarnings
as errors. It passes when it either returns results
whose every float (in numbers, arrays, tuples, lists, dicts and dataclasses) is finite (NaN or inf
only where a docstring says so: ``NAN_OK``, ``INF_OK``), or raises ``TypeError``/``ValueError``
whose message names an argument that received a bad value, or raises :class:`tippetop.SimulationError`
(a physical outcome, named by its reason). A MemoryError, a timeout, a crash, another exception, an
error for all-valid input, or an error naming none of the bad arguments fails.

The fuzz classes of issue 24 are drawn too: arrays and unhashable values where a string option is
expected (``BAD_OPTIONS``), a run of another kind where a ``Trajectory`` is (``BAD_OBJECTS``), empty
sequences, NumPy float32 scalars and bodies against the triangle inequality of principal moments.

Hypothesis runs derandomized (the same cases on every machine), without shrinking (each case is a
fork), and with few examples per callable, so the file stays near a minute on a loaded two-core box.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import multiprocessing as mp
import re
import resource
import signal
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
from cpu_limit import limit_cpu
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from matplotlib.figure import Figure

import tippetop as tt
from tippetop.dynamics import SimulationError, simulate

EX1 = tt.TippeTop.example1()
LAM = 2.0 * EX1.lambda_thres
_BV = tt.boundary_values(EX1, LAM)
D_MID = 0.5 * (_BV.D0 + _BV.D1)
_ZM = float(tt.z_min(EX1, D_MID, LAM))
E_MID = float(tt.potential(EX1, _ZM, D_MID, LAM)) + 0.05 * (_BV.E0 - float(tt.potential(EX1, _ZM, D_MID, LAM)))
RUN = tt.simulate_until_inverted(EX1, 0.3, 0.1, 155.0, dt_out=2e-3, rtol=1e-8, atol=1e-10)
SHORT = simulate(EX1, 0.3, 0.1, 155.0, 0.05)
SHORT_VEC = tt.simulate_vector(EX1, 0.3, 0.1, 155.0, 0.05)
Y10 = tt.vector_state_from_euler(EX1, 0.5, 0.0, 0.0, 1.0, 155.0, 0.0, 0.0)
E_S, L_Z, L_3 = (float(v) for v in tt.smooth_plane_integrals(EX1, 0.5, 0.0, 1.0, 155.0))
TINY_SPEC = {"theta0": 0.1, "t_max": 0.5, "margin": 0.1, "dt_out": 2e-3, "rtol": 1e-8, "atol": 1e-10,
             "mu_omega": {"mu": [0.3, 0.3, 1], "omega3_0": [155.0, 155.0, 1]},
             "alpha_gamma": {"alpha": [0.3, 0.3, 1], "s": [0.0, 0.0, 1], "mu": 0.3, "lam_ratio": 2.0},
             "rational": {"alpha": [0.3, 0.3, 1], "mu": 0.3, "lam_ratio": 2.0},
             "family": {"m": 0.02, "R": 0.02, "I3_over_mR2": 0.4}}

AXES = Figure().add_subplot()
#: a valid value for each argument name (the all-valid call succeeds)
VALID = {
    "top": EX1, "z": 0.3, "D": D_MID, "lam": LAM, "E_tilde": E_MID, "eps": 0.1, "sign": 1, "delta": 1e-7,
    "pole": "D1", "C": 2.0, "z1": -0.5, "w": 0.3, "theta": 0.5, "theta_dot": 0.0, "phi_dot": 1.0,
    "omega3": 155.0, "nu_x": 0.0, "nu_y": 0.0, "phi": 0.0, "mu": 0.3, "theta0": 0.1, "omega3_0": 155.0,
    "t_end": 0.05, "dt_out": 1e-3, "rtol": 1e-8, "atol": 1e-10, "t_max": 8.0, "margin": 0.1, "chunk": 2.0,
    "mus": 0.3, "omega3_0s": 155.0, "traj": RUN, "band": None, "edges": [0.0, 3.0, 7.0], "t_span": (0.0, 3.0),
    "t": 0.5, "y": 0.1, "n": 64, "n_D": 5, "n_z": 16, "alphas": [0.3], "gamma_fractions": [0.5], "sigma": 2.5,
    "lam_over_thres": 2.0, "method": "quadrature", "nodes": 8, "swing": True, "constant": 21.95,
    "eps_max": 0.9, "E_s": E_S, "L_z": L_Z, "L_3": L_3, "normal_force": 0.2, "value": 6.88e-6,
    "printed": "6.88e-6", "m": 0.02, "R": 0.02, "alpha": 0.3, "I1": 3e-6, "I3": 3.2e-6, "g": 9.81,
    "gamma": 1.0, "I3_over_mR2": 0.4, "lam_per_sample": True, "a": 0.6, "b": -0.8, "rates": None,
    "tops": EX1, "n_jobs": 1, "progress": False, "desc": "atlas", "spec": TINY_SPEC, "force": False,
    # never the book's atlas (None): an all-valid call would overwrite it with TINY_SPEC's
    "name": "x", "lo": 0.0, "hi": 1.0,
    "ax": AXES, "fractions": [0.2, 0.5], "eps_marks": (0.1,), "title": "a run",
    "path": Path(tempfile.mkdtemp(prefix="tippetop-bad-input-")) / "atlas.npz", "seed": None, "s": 0.5, "lam_ratio": 2.0, "dense": True, "friction": "viscous",
    "controller": "standard",
}
SANDBOX_ATLAS = Path(tempfile.mkdtemp(prefix="tippetop-bad-input-")) / "default-atlas.npz"
#: per-callable valid values where a name means something else there
OVERRIDES = {
    "vector_rhs": {"y": Y10}, "euler_from_vector_state": {"y": Y10}, "rolling_rhs": {"y": Y10[:6]},
    "compare_runs": {"a": SHORT, "b": SHORT_VEC}, "theta_maxima": {"t": RUN.t, "theta_dot": RUN.theta_dot},
    "prop4_extrema": {"n": 4, "delta": 1e-4}, "closed_orbit": {"n": 50, "rtol": 1e-10},
    "D_near_D1": {"delta": 1e-7}, "figure3_runs": {"t_end": 0.2}, "run_point": {"t_max": 8.0},
    "states_at": {"t": 0.5}, "band_at": {"t": 0.5}, "sweep": {"t_max": 8.0},
    "TopExplorer": {"theta": 0.6}, "WindowExplorer": {"eps": 0.1}, "PeriodExplorer": {"eps": 0.5, "w": 0.5},
    "GlidingExplorer": {"t_end": 0.1, "dt_out": 2e-4}, "OscillationExplorer": {"t_end": 2.0, "dt_out": 5e-3},
    "rate_check": {"traj": SHORT}, "figure_run": {"traj": SHORT}, "draw_top": {"theta": 0.6},
    "figure_sharpness": {"eps": [0.05, 0.1]}, "window_geometry": {"n": 40},
    "rhs": {"y": [0.1, 0.0, 0.0, 0.0, 155.0, 0.0, 0.0]}, "simulate_mujoco": {"t_end": 0.02},
    "RunSettings": {"t_end": 1.0}, "simulate_reference": {"method": "DOP853"},
    "paper_state": {"qpos": [[0.0, 0.0, 0.014, 0.99875, 0.0, 0.04998, 0.0]], "qvel": [[0.0, 0.0, 0.0, 0.0, 0.0, 155.0]]},
}
#: callables documented to return NaN (a measure that does not apply) or +inf (no root) for some valid input
NAN_OK = {"max_T_upp_along", "run_point", "sweep", "compute_atlas", "load_or_compute", "run_periods", "inversion_scan", "band_crossing"}
INF_OK = {"delta_plus_sharp", "delta_by_bisection", "delta_minus_sharp"}
#: the slow callables get fewer examples (each runs a simulation or a sweep)
SLOW = {"simulate_mujoco", "simulate_reference", "run_point", "sweep", "compute_atlas", "load_or_compute", "inversion_scan", "simulate_until_inverted",
        "prop4_extrema", "OscillationExplorer", "GlidingExplorer", "figure3_runs", "run_periods", "smooth_plane_offset",
        "printed_rates",
        "rate_check", "convexity_sweep", "figure_sharpness", "figure_windows", "figure_run"}

OBJECTS = {"ax", "top", "traj", "band", "spec", "path", "seed", "tops", "rates", "a_run", "edges", "t_span"}
#: a top whose moments no rigid body has (I3 > 2 I1): a mathematical case the formulas accept and the
#: simulators refuse by name
NOT_RIGID = tt.TippeTop(m=0.02, R=0.02, alpha=0.3, I1=1e-6, I3=3e-6)
BAD_NUMBERS = [math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, -1.0, 0.0, None, "x", [1.0, 2.0], 1 + 1j, True,
               [], np.float32(1e38), np.array([0.1, 0.2])]
BAD_OBJECTS = [None, "x", 1.0, [1.0], [], SHORT_VEC]
#: the arguments that take a string option, and what is drawn for them
OPTIONS = {"friction", "cone", "solver", "integrator", "start", "method", "pole", "kind", "controller"}
BAD_OPTIONS = [np.array(["viscous", "coulomb"]), ["viscous"], {"a": 1}, None, 1.0, "nope", b"viscous"]

MODULES = tuple(importlib.import_module(f"tippetop.{m}") for m in (
    "model", "integrals", "dynamics", "mett", "diagnostics", "minimum", "period", "oscillation", "atlas",
    "vector_model", "rolling", "checks", "engine"))


def _widget_classes():
    from tippetop.widgets.minimum import WindowExplorer
    from tippetop.widgets.model import TopExplorer
    from tippetop.widgets.oscillation import OscillationExplorer
    from tippetop.widgets.period import GlidingExplorer, PeriodExplorer
    from tippetop.widgets.potential import PotentialExplorer, QExplorer

    return [TopExplorer, PotentialExplorer, QExplorer, WindowExplorer, PeriodExplorer, GlidingExplorer,
            OscillationExplorer]


#: the figure functions with plain arguments (the others take results of the library, axes grids or an
#: Atlas: ``convexity_map(s)``, ``draw_windows``, ``window_axes``, ``WindowsPlot``, ``draw_band``,
#: ``figure3``, ``figure_band``, ``figure_boundary_values``, ``figure_inversion_times``, ``figure_orbits``,
#: ``figure_sphere``, ``animate_sphere``, ``draw_gliding_vs_rolling``, ``periods_figure``, ``plot_map``,
#: ``plot_rational_curve``; not covered here)
PLOTTING = {"model": ["draw_top", "figure1", "figure_run"],
            "potential": ["draw_potential", "draw_q", "figure2", "potential_family", "zmin_track"],
            "minimum": ["figure_sharpness", "figure_windows", "window_geometry"],
            "period": ["draw_h_functions"]}

#: the checks themselves: their message names the caller's argument ``name``, not their own parameters;
#: tests/test_validate.py and tests/test_model.py test them
CHECKERS = {"check_finite", "check_open_interval", "check_positive", "check_rigid_body", "check_top"}


def public_callables() -> dict[str, object]:
    """name -> callable: the functions of the modules' ``__all__`` that take arguments, TippeTop, the
    widget classes, and :func:`tippetop.simulate` (whose checks are another engineer's, see below)."""
    out: dict[str, object] = {}
    for mod in MODULES:
        for name in mod.__all__:
            obj = getattr(mod, name)
            if (inspect.isfunction(obj) and getattr(obj, "__module__", "").startswith("tippetop") and _params(obj)
                    and name not in CHECKERS):
                out.setdefault(name, obj)
    for mod_name, names in PLOTTING.items():
        mod = importlib.import_module(f"tippetop.plotting.{mod_name}")
        for name in names:
            out[name] = getattr(mod, name)
    out["TippeTop"] = tt.TippeTop
    out["Start"] = tt.Start
    out["RunSettings"] = tt.RunSettings
    for cls in _widget_classes():
        out[cls.__name__] = cls
    out["simulate"] = simulate
    return out


def _params(fn) -> list[inspect.Parameter]:
    sig = inspect.signature(fn)
    return [p for p in sig.parameters.values()
            if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD) and p.name not in ("self", "cls")]


def _valid(name: str, p: inspect.Parameter):
    over = OVERRIDES.get(name, {})
    if p.name in over:
        return over[p.name]
    if p.name in VALID:
        return VALID[p.name]
    if p.default is not inspect.Parameter.empty:
        return p.default
    raise KeyError(f"no valid value for argument {p.name!r} of {name}")


CALLABLES = public_callables()

#: callables whose property test has known failures from tippetop.dynamics (none at these examples;
#: the concrete cases are in test_simulate_known_defects)
KNOWN_DYNAMICS: dict[str, str] = {}

#: what tippetop.simulate did with these arguments before it checked them through validate:
#: (argument, value, what happened); each is now an ArgumentError naming the argument
SIMULATE_DEFECTS = [
    ("t_end", 1e9, "MemoryError: asks NumPy for 7.3 TiB of sample indices"),
    ("t_end", 1e300, "ValueError 'Maximum allowed size exceeded', not naming t_end"),
    ("dt_out", 1e-15, "MemoryError: asks for 7.1 PiB"),
    ("dt_out", 1e-300, "ValueError 'Maximum allowed size exceeded', not naming dt_out"),
    ("atol", 1e10, "ArgumentError naming phi_dot (from integrals, |phi_dot| = 2.9e80 > 1e50), not atol"),
    ("omega3_0", 1e300, "ArgumentError naming omega3 (from integrals), not omega3_0"),
    ("theta_dot0", 1e300, "ArgumentError naming theta_dot (from integrals), not theta_dot0"),
    ("phi_dot0", 1e300, "ArgumentError naming phi_dot (from integrals), not phi_dot0"),
    ("nu_y0", 1e300, "ArgumentError naming nu_y (from integrals), not nu_y0"),
]
#: runs that reported physics for round-off (issue 15): a SimulationError 'loss of contact' at once
SIMULATE_FALSE_PHYSICS = [({"rtol": 0.5, "atol": 1.0}, "loss of contact at t = 0.052 s"),
                          ({"omega3_0": 1e16}, "loss of contact at t = 2.5e-13 s")]


# ----------------------------------------------------------------------------- running one case
def _finite_everywhere(x, depth: int = 0) -> str | None:
    """'' if every float inside ``x`` is finite, else a description of the first that is not."""
    if depth > 4:
        return None
    if isinstance(x, float | np.floating):
        return None if math.isfinite(x) else f"non-finite float {x!r}"
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fc" and not np.all(np.isfinite(x)):
            return f"non-finite array element {x[~np.isfinite(x)].flat[0]!r}"
        return None
    if isinstance(x, dict):
        x = list(x.values())
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        x = [getattr(x, f.name) for f in dataclasses.fields(x)]
    if isinstance(x, list | tuple):
        for item in x[:1000]:
            bad = _finite_everywhere(item, depth + 1)
            if bad:
                return bad
    return None


def _names(message: str, names: list[str]) -> bool:
    return any(re.search(rf"(?<![A-Za-z0-9_]){re.escape(n)}(?![A-Za-z0-9_])", message) for n in names)


#: the CPU seconds one case may use (RLIMIT_CPU of the child), and the wall-clock backstop
CPU_LIMIT, WALL_LIMIT = 20, 600.0


def _sandbox(cpu: int = CPU_LIMIT) -> None:
    """In the child: the memory and CPU-time limits, and the atlas's default path pointed away from the
    book's ``book/_data/atlas.npz`` (a call with ``path=None`` and a tiny spec would overwrite it)."""
    limit = _vm_bytes() + 3 * 1024**3
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    limit_cpu(cpu, grace=5)  # SIGXCPU at cpu s, SIGKILL 5 s later
    import tippetop.atlas as atlas_module

    atlas_module.ATLAS_PATH = SANDBOX_ATLAS


def _child(conn, fn, kwargs, bad_names, name, cpu=CPU_LIMIT):
    _sandbox(cpu)
    warnings.simplefilter("error", RuntimeWarning)
    try:
        result = fn(**kwargs)
    except SimulationError as exc:
        conn.send(("ok", f"SimulationError: {exc}"))
        return
    except (TypeError, ValueError) as exc:
        msg = str(exc)
        if not bad_names:
            conn.send(("fail", f"{type(exc).__name__} for all-valid input: {msg}"))
        elif _names(msg, bad_names):
            conn.send(("ok", msg))
        else:
            conn.send(("fail", f"{type(exc).__name__} naming none of {bad_names}: {msg}"))
        return
    except BaseException as exc:  # noqa: BLE001 - every other outcome is the failure being looked for
        conn.send(("fail", f"{type(exc).__name__}: {exc}"[:500]))
        return
    bad = _finite_everywhere(result)
    if bad and not (("nan" in bad and name in NAN_OK) or ("inf" in bad and name in INF_OK)):
        conn.send(("fail", f"returned a {bad} for finite arguments"))
    else:
        conn.send(("ok", "returned"))


def _vm_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[0]) * resource.getpagesize()


def run_case(name: str, kwargs: dict, bad_names: list[str], timeout: float = WALL_LIMIT,
             cpu: int = CPU_LIMIT) -> tuple[str, str]:
    """(verdict, detail) of one call in a forked child limited to ``cpu`` CPU seconds (and ``timeout``
    wall seconds as a backstop)."""
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(send, CALLABLES[name], kwargs, bad_names, name, cpu))
    proc.start()
    send.close()
    if not recv.poll(timeout):
        proc.kill()
        proc.join()
        return "fail", f"timeout after {timeout} s of wall time"
    try:
        verdict = recv.recv()
    except EOFError:
        proc.join(5)
        if proc.exitcode in (-signal.SIGXCPU, -signal.SIGKILL):
            return "fail", f"CPU time limit of {cpu} s exceeded"
        verdict = ("fail", f"the child died without an answer (exit code {proc.exitcode})")
    proc.join(5)
    if proc.is_alive():
        proc.kill()
    if proc.exitcode not in (0, None) and verdict[0] == "ok":
        verdict = ("fail", f"child exit code {proc.exitcode}")
    return verdict


class Arg(tuple):
    """(kind, value) of a drawn argument, shown short in Hypothesis' report (a run's repr is pages)."""

    def __repr__(self) -> str:
        kind, value = self
        text = repr(value)
        return f"{kind}:{text if len(text) < 60 else type(value).__name__}"


def _strategy(name: str, p: inspect.Parameter):
    valid = _valid(name, p)
    bad = BAD_OBJECTS if p.name in OBJECTS or name in ("compare_runs",) and p.name in ("a", "b") else BAD_NUMBERS
    if p.name in OPTIONS:
        bad = BAD_OPTIONS
    if p.name in ("top", "tops"):
        bad = [*BAD_OBJECTS, NOT_RIGID]
    if p.default is None:  # None means the default there, a valid value
        bad = [b for b in bad if b is not None]
    return st.one_of(st.just(Arg(("valid", valid))), st.sampled_from(bad).map(lambda v: Arg(("bad", v))))


def _is_same(a, b) -> bool:
    try:
        return a is b or (type(a) is type(b) and bool(np.all(a == b)))
    except Exception:  # noqa: BLE001
        return False


# ----------------------------------------------------------------------------- the tests
def test_the_callables_cover_the_public_api():
    """Every function of the modules' __all__ and every explorer is enumerated, and each of its arguments
    has a valid value (the all-valid call is the first case of each property test)."""
    n_functions = sum(1 for v in CALLABLES.values() if inspect.isfunction(v))
    assert n_functions >= 100 and len(CALLABLES) >= 110, len(CALLABLES)
    for name, fn in CALLABLES.items():
        for p in _params(fn):
            _valid(name, p)


def _marks(name: str):
    reason = KNOWN_DYNAMICS.get(name)
    return [pytest.mark.xfail(strict=False, reason=reason)] if reason else []


@pytest.mark.parametrize("name", [pytest.param(n, marks=_marks(n)) for n in sorted(CALLABLES)])
def test_all_valid_call_succeeds(name):
    fn = CALLABLES[name]
    kwargs = {p.name: _valid(name, p) for p in _params(fn)}
    verdict, detail = run_case(name, kwargs, [])
    assert verdict == "ok", f"{name}({kwargs}): {detail}"


def _property(name: str):
    fn = CALLABLES[name]
    params = _params(fn)
    strategies = st.fixed_dictionaries({p.name: _strategy(name, p) for p in params})

    @settings(max_examples=4 if name in SLOW else 16, deadline=None, derandomize=True, database=None,
              phases=[Phase.explicit, Phase.generate], suppress_health_check=list(HealthCheck))
    @given(drawn=strategies)
    def check(drawn):
        kwargs = {k: v for k, (_, v) in drawn.items()}
        by_name = {p.name: p for p in params}
        bad = [k for k, (kind, v) in drawn.items() if kind == "bad" and not _is_same(v, _valid(name, by_name[k]))]
        verdict, detail = run_case(name, kwargs, bad)
        assert verdict == "ok", f"{name}({ {k: v for k, v in kwargs.items() if k in bad} }): {detail}"

    return check


@pytest.mark.parametrize("name", [pytest.param(n, marks=_marks(n)) for n in sorted(CALLABLES)])
def test_bad_input_is_named_or_harmless(name):
    _property(name)()


def _spin(s: float) -> None:
    """Burn CPU for ``s`` seconds of this process's CPU time."""
    import time

    end = time.process_time() + s
    while time.process_time() < end:
        pass


def test_memory_limit_and_timeout_are_enforced():
    """The harness itself: a call that allocates 8 GB fails with a MemoryError in the child, not by
    swapping; one that computes past its CPU-time limit fails on the CPU limit (however loaded the
    machine, since it counts the child's own CPU seconds); one that only waits hits the wall backstop."""
    CALLABLES["_alloc"] = lambda n: np.ones(n)
    CALLABLES["_sleep"] = lambda s: __import__("time").sleep(s)
    CALLABLES["_spin"] = _spin
    try:
        verdict, detail = run_case("_alloc", {"n": 10**9}, [])
        assert verdict == "fail" and "MemoryError" in detail
        verdict, detail = run_case("_spin", {"s": 30.0}, [], cpu=1)
        assert verdict == "fail" and "CPU time limit of 1 s" in detail
        verdict, detail = run_case("_sleep", {"s": 5.0}, [], timeout=0.5)
        assert verdict == "fail" and "timeout" in detail
    finally:
        del CALLABLES["_alloc"], CALLABLES["_sleep"], CALLABLES["_spin"]


@pytest.mark.parametrize(("arg", "value", "what"), SIMULATE_DEFECTS)
def test_simulate_known_defects(arg, value, what):
    """The bad-input cases of tippetop.simulate found by this test: each is refused by name, within
    the memory and time limits (they were: ``what``)."""
    kwargs = {"top": EX1, "mu": 0.3, "theta0": 0.1, "omega3_0": 155.0, "t_end": 1.0, arg: value}
    verdict, detail = run_case("simulate", kwargs, [arg])
    assert verdict == "ok", f"simulate({arg}={value!r}): {detail} (it was: {what})"


@pytest.mark.parametrize(("kwargs", "what"), SIMULATE_FALSE_PHYSICS)
def test_simulate_does_not_report_round_off_as_physics(kwargs, what):
    """rtol = 0.5 or omega3(0) = 1e16 are refused by name, not reported as a loss of contact (they
    were: ``what``)."""
    args = {"top": EX1, "mu": 0.3, "theta0": 0.1, "omega3_0": 155.0, "t_end": 1.0} | kwargs
    with pytest.raises(ValueError) as exc:
        simulate(**args)
    assert not isinstance(exc.value, SimulationError)
    assert str(exc.value).split()[0] in kwargs


ATLAS_FILE = Path(tt.atlas.ATLAS_PATH)
ATLAS_BYTES = ATLAS_FILE.read_bytes() if ATLAS_FILE.exists() else None


def test_the_books_atlas_is_untouched():
    """No case of this file wrote the book's cached atlas (last in the file, so it runs after them)."""
    assert (ATLAS_FILE.read_bytes() if ATLAS_FILE.exists() else None) == ATLAS_BYTES
