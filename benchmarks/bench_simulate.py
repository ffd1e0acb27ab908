"""Benchmark of tippetop.simulate against plain SciPy, and of the book's widgets.

Run from the repository root:

    python benchmarks/bench_simulate.py            # simulate vs SciPy, numba compile/cache, widgets
    python benchmarks/bench_simulate.py --suite    # also time the whole test suite and the book build

Baseline: ``scipy.integrate.solve_ivp(method="RK45")``, rtol 1e-10, atol 1e-12, on the Fig. 3
(quadplot) run of Example 1 (mu = 0.3, theta(0) = 0.1 rad, omega3(0) = 155 rad/s, t_end = 12 s),
output every 1 ms, no events (the plainest SciPy run), with a plain-float Python right-hand side:
the formula of :mod:`tippetop.motion` run as plain Python (every compiled function of the module
replaced by its ``.py_func``) on Python floats and lists, no argument checks. The speed-up is printed against it; the same run with the library's public
:func:`tippetop.rhs` (which validates its arguments at every call) is printed beside it, since that
is what a user calling the public function would get. All are timed in this one process as CPU time
(``time.process_time``), interleaved in rounds, best of ``--repeat`` (the machine may be shared; the
load average is printed).

The widgets: every slider moved from its default across its range and back, and, for an explorer
whose moves simulate, every combination of its controls on a grid over their whole ranges
(``--range-points`` values per slider, every choice), each a first visit.

``--t-end``, ``--no-cold``, ``--explorers``, ``--range-points`` and the repeats shrink the run (``tests/test_benchmarks.py``
runs it so, to keep it from rotting); the figures in ``benchmarks/README.md`` are of the full run.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import inspect
import itertools
import math
import os
import pkgutil
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import ipywidgets
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
FIG3 = {"mu": 0.3, "theta0": 0.1, "t_end": 12.0}
#: the limit (CPU seconds) of a simulating widget update: a new run, its measures, redraw and PNG
SIM_LIMIT = 0.15

_FIRST_CALL = """
import sys, time
t_end = float(sys.argv[1])
t0 = time.process_time()
import tippetop
t1 = time.process_time()
tippetop.simulate(tippetop.TippeTop.example1(), 0.3, 0.1, 155.0, t_end)
t2 = time.process_time()
tippetop.simulate(tippetop.TippeTop.example1(), 0.3, 0.1, 155.0, t_end)
t3 = time.process_time()
print(t1 - t0, t2 - t1, t3 - t2)
"""


def first_call(cache_dir: str, t_end: float = 12.0) -> tuple[float, float, float]:
    """(import, first simulate, second simulate) CPU seconds in a fresh interpreter with numba's
    on-disk cache in ``cache_dir``: an empty one forces numba to compile (and fills it)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, "-c", _FIRST_CALL, repr(t_end)], env=env, capture_output=True, text=True, check=True)
    a, b, c = (float(x) for x in out.stdout.split())
    return a, b, c


def _plain_python(name: str) -> Callable:
    """The function ``name`` of :mod:`tippetop.motion` as plain Python: every compiled function of the
    module replaced by its ``.py_func`` in one copy of the module's namespace, so that the formula runs
    in the interpreter throughout (``rhs_nb.py_func`` alone still calls the compiled functions it
    uses). The same source text, not a copy of the equations."""
    import types

    from numba.core.registry import CPUDispatcher

    from tippetop import motion

    namespace = dict(vars(motion))
    for key, value in vars(motion).items():
        if isinstance(value, CPUDispatcher):
            f = value.py_func
            namespace[key] = types.FunctionType(f.__code__, namespace, f.__name__, f.__defaults__, f.__closure__)
    return namespace[name]


def plain_rhs(top, mu: float) -> Callable:
    """The right-hand side on plain floats: the printed formula of :mod:`tippetop.motion` run as plain
    Python (:func:`_plain_python`), with the parameters as a tuple of floats and the state as a list,
    so that no compiled code, no NumPy scalar and no argument check is on the path of a call."""
    from tippetop.dynamics import _params
    from tippetop.motion import VISCOUS

    law, p, formula = VISCOUS, tuple(float(v) for v in _params(top, mu)), _plain_python("rhs_nb")

    def f(_t, y):
        out = [0.0] * 7
        formula(law, p, y.tolist(), out)
        return out

    return f


def public_rhs(top, mu: float) -> Callable:
    """The right-hand side through the public :func:`tippetop.rhs` (argument checks at every call)."""
    from tippetop import rhs

    return lambda _t, y: rhs(top, mu, y)[0]


def baseline_rk45(top, mu: float, theta0: float, omega3_0: float, t_end: float, rhs_of: Callable = plain_rhs):
    """Plain SciPy: solve_ivp RK45 with a Python rhs (``rhs_of(top, mu)``), rtol 1e-10, atol 1e-12, 1 ms output."""
    from scipy.integrate import solve_ivp

    y0 = np.array([theta0, 0.0, 0.0, 0.0, omega3_0, 0.0, 0.0])
    t_eval = np.arange(round(t_end / 1e-3) + 1) * 1e-3
    sol = solve_ivp(rhs_of(top, mu), (0.0, t_end), y0, method="RK45", t_eval=t_eval, rtol=1e-10, atol=1e-12)
    assert sol.status == 0, sol.message
    return sol


def best_times(fns: dict[str, Callable], repeats: dict[str, int]) -> dict[str, tuple[float, object]]:
    """(best CPU seconds, last result) of each function, called in interleaved rounds (round r calls
    every function that has more than r repeats), so that a change of the machine's load falls on all."""
    best: dict[str, float] = {k: math.inf for k in fns}
    result: dict[str, object] = {}
    for r in range(max(repeats.values())):
        for name, fn in fns.items():
            if r < repeats[name]:
                t0 = time.process_time()
                result[name] = fn()
                best[name] = min(best[name], time.process_time() - t0)
    return {k: (best[k], result[k]) for k in fns}


def ratio(a: float, b: float) -> float:
    """a / b, or NaN where the CPU clock saw no time for b (a tiny run)."""
    return a / b if b > 0 else math.nan


def load() -> str:
    """The machine's load averages over 1, 5 and 15 minutes."""
    return "load average " + ", ".join(f"{x:.2f}" for x in os.getloadavg())


def bench_simulate(repeat: int, baseline_repeat: int, t_end: float = 12.0, cold: bool = True) -> None:
    import tippetop
    from tippetop import jellett
    from tippetop.dynamics import simulate_reference

    run = dict(FIG3, t_end=t_end)
    print(f"== simulate vs plain SciPy: Fig. 3 run of Example 1 (mu 0.3, theta0 0.1, omega3(0) 155 rad/s, "
          f"t_end {t_end:g} s); CPU times; {load()}")
    if cold:
        with tempfile.TemporaryDirectory() as tmp:  # the second process loads what the first one wrote
            imp, first, warm_fresh = first_call(tmp, t_end)
            imp2, cached, _ = first_call(tmp, t_end)
    top = tippetop.TippeTop.example1()
    tippetop.simulate(top, 0.3, 0.1, 155.0, 1e-3)  # load the compiled code in this process
    for rhs_of in (plain_rhs, public_rhs):  # and SciPy's solver modules: no first-call cost in a timing
        baseline_rk45(top, mu=0.3, theta0=0.1, omega3_0=155.0, t_end=1e-3, rhs_of=rhs_of)
    timed = best_times({
        "simulate": lambda: tippetop.simulate(top, **run, omega3_0=155.0),
        "plain": lambda: baseline_rk45(top, **run, omega3_0=155.0),
        "public": lambda: baseline_rk45(top, **run, omega3_0=155.0, rhs_of=public_rhs),
        "dop853": lambda: simulate_reference(top, **run, omega3_0=155.0),
    }, {"simulate": repeat, "plain": baseline_repeat, "public": baseline_repeat, "dop853": 1})
    (t_fast, fast), (t_base, base), (t_pub, pub), (t_dop, dop) = (timed[k] for k in ("simulate", "plain", "public",
                                                                                      "dop853"))
    dth_pub = float(np.max(np.abs(base.y[0] - pub.y[0])))  # the same formula, in Python and compiled: round-off
    per_call = {}
    for name, make in (("plain", plain_rhs), ("public", public_rhs)):
        f, y = make(top, 0.3), base.y[:, -1]
        t0 = time.process_time()
        for _ in range(2000):
            f(0.0, y)
        per_call[name] = (time.process_time() - t0) / 2000
    lam_b = jellett(top, base.y[0], base.y[3], base.y[4])
    drift_f = float(np.max(np.abs(fast.jellett / fast.jellett[0] - 1)))
    drift_b = float(np.max(np.abs(lam_b / lam_b[0] - 1)))
    assert np.allclose(fast.t, base.t, rtol=0, atol=1e-12)
    dth = float(np.max(np.abs(fast.theta - base.y[0])))
    dth_dop = float(np.max(np.abs(fast.theta - dop.theta)))
    print(f"fast path      : {fast.info['method']} with numba-compiled rhs (numba {_version('numba')}), "
          f"rtol 1e-10, atol 1e-12, {fast.info['nsteps']} steps, {fast.info['nfev']} rhs evaluations")
    print(f"baseline       : scipy {_version('scipy')} solve_ivp RK45, plain-float Python rhs (the printed formula, "
          f"no argument checks), rtol 1e-10, atol 1e-12, {base.nfev} rhs evaluations")
    print(f"time simulate  : {t_fast * 1e3:.1f} ms (warm, best of {repeat})")
    print(f"time baseline  : {t_base:.3f} s (best of {baseline_repeat}), {t_base / base.nfev * 1e6:.1f} us per "
          f"rhs evaluation with SciPy's overhead")
    print(f"speed-up       : {ratio(t_base, t_fast):.0f}x against the plain-float baseline (target >= 20x: "
          f"{'PASS' if ratio(t_base, t_fast) >= 20 else 'FAIL'})")
    print(f"public rhs     : the same RK45 run with tippetop.rhs (argument checks at every call): {t_pub:.3f} s, "
          f"{ratio(t_pub, t_fast):.0f}x simulate (best of {baseline_repeat}; max |dtheta| {dth_pub:.1e} rad from the "
          f"plain-float run: the compiled formula's round-off)")
    print(f"one rhs call   : plain-float Python {per_call['plain'] * 1e6:.1f} us, tippetop.rhs "
          f"{per_call['public'] * 1e6:.1f} us (2000 calls each)")
    print(f"Jellett drift  : simulate {drift_f:.1e}, baseline {drift_b:.1e} (max |lambda/lambda(0) - 1|; "
          f"target <= 1e-10: {'PASS' if drift_f <= 1e-10 else 'FAIL'})")
    print(f"max |dtheta|   : {dth:.1e} rad vs the RK45 baseline (target <= 1e-6: {'PASS' if dth <= 1e-6 else 'FAIL'}); "
          f"{dth_dop:.1e} rad vs scipy DOP853 with tippetop.rhs ({t_dop:.2f} s)")
    print(f"theta({t_end:g} s)    : simulate {fast.theta[-1]:.6f}, baseline {base.y[0, -1]:.6f} rad")
    if cold:
        print(f"numba compile  : import {imp:.2f} s CPU, first call {first:.2f} s CPU with an empty cache "
              f"(compile + save), then {warm_fresh * 1e3:.0f} ms")
        print(f"numba cached   : import {imp2:.2f} s CPU, first call {cached:.2f} s CPU in a second fresh process, "
              f"with the on-disk cache the first one wrote")
    coh = tippetop.TippeTop.cohen()
    timed = best_times({"simulate": lambda: tippetop.simulate(coh, **run, omega3_0=100.0),
                        "plain": lambda: baseline_rk45(coh, **run, omega3_0=100.0)}, {"simulate": repeat, "plain": 1})
    (t_coh, rc), (t_cohb, _) = timed["simulate"], timed["plain"]
    drift_c = float(np.max(np.abs(rc.jellett / rc.jellett[0] - 1)))
    print(f"Cohen run      : simulate {t_coh * 1e3:.1f} ms, baseline {t_cohb:.3f} s, speed-up {ratio(t_cohb, t_coh):.0f}x, "
          f"Jellett drift {drift_c:.1e}, theta({t_end:g} s) {rc.theta[-1]:.6f}")


def _version(name: str) -> str:
    return importlib.import_module(name).__version__


def _explorers(only: list[str] | None = None):
    import tippetop.widgets as w
    from tippetop.widgets import Explorer

    for info in pkgutil.iter_modules(w.__path__):
        if only is not None and info.name not in only:
            continue
        mod = importlib.import_module(f"tippetop.widgets.{info.name}")
        for _, cls in inspect.getmembers(mod, inspect.isclass):
            if issubclass(cls, Explorer) and cls is not Explorer and cls.__module__ == mod.__name__:
                yield mod.__name__, cls


def _positions(control, n: int = 5) -> list[float]:
    """Slider values to move to from the current one: ``n`` spread over the slider's whole range and
    the neighbouring step, on the slider's step grid, without the current value."""
    step = getattr(control, "step", None)
    lo, hi = getattr(control, "min", None), getattr(control, "max", None)
    if step is None or lo is None or hi is None or not isinstance(control.value, (int, float)):
        return []
    log = isinstance(control, ipywidgets.FloatLogSlider)
    cur = math.log(control.value, control.base) if log else control.value
    grid = [lo + round((x - lo) / step) * step for x in np.linspace(lo, hi, n)]
    grid.append(cur + step if cur + step <= hi else cur - step)
    out = []
    for x in grid:
        v = min(max(control.base ** x, control.base ** lo), control.base ** hi) if log else min(max(x, lo), hi)
        if abs(x - cur) > step / 2 and all(abs(v - w) > 1e-12 * max(1.0, abs(v)) for w in out):
            out.append(float(v))
    return out


def _range_values(control, n: int) -> list:
    """``n`` values of a slider spread over its whole range, ends included, on its step grid; every
    option of a choice (toggle buttons); nothing for other controls."""
    options = getattr(control, "options", None)
    if options is not None:
        return [o[1] if isinstance(o, tuple) else o for o in options]
    step, lo, hi = getattr(control, "step", None), getattr(control, "min", None), getattr(control, "max", None)
    if step is None or lo is None or hi is None:
        return []
    xs = sorted({min(lo + round((x - lo) / step) * step, hi) for x in np.linspace(lo, hi, n)})
    return [float(control.base ** x) if isinstance(control, ipywidgets.FloatLogSlider) else float(x) for x in xs]


def _range_settings(ex, n: int) -> list[dict]:
    """Every combination of the explorer's controls and choices, each at :func:`_range_values`."""
    controls = {**ex.controls, **getattr(ex, "choices", {})}
    axes = {name: _range_values(c, n) for name, c in controls.items()}
    axes = {name: v for name, v in axes.items() if v}
    return [dict(zip(axes, combo, strict=True)) for combo in itertools.product(*axes.values())]


def _stall_reference(samples: int) -> tuple[float, float, int]:
    """The same drawing redone ``samples`` times: one unchanging matplotlib figure (a line in one axes,
    Agg draw and PNG, the work of a widget update with nothing moved). Returns median, worst (s) and how
    many took 100 ms or more: how much this machine alone stretches such a task, to read the widgets'
    worst single times by."""
    import io

    import PIL.Image
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 3.6), dpi=80)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    t = np.linspace(0, 10, 400)
    ax.plot(t, np.sin(t))
    ax.set_title("a fixed figure")
    ts = []
    for _ in range(samples):
        t0 = time.process_time()
        fig.canvas.draw()
        PIL.Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3]).save(io.BytesIO(), format="png",
                                                                                compress_level=1)
        ts.append(time.process_time() - t0)
    return statistics.median(ts), max(ts), sum(t >= 0.1 for t in ts)


def bench_widgets(repeat: int, only: list[str] | None = None, positions: int = 5, range_points: int = 3) -> None:
    import tippetop.dynamics as dyn

    print(f"== widget updates: Explorer.update(name=value) (redraw + PNG) moving each slider from its default "
          f"to {positions} values across its range and to the next step, and back; each move {repeat} times (CPU "
          f"time). A move's "
          f"cost is its best time over the {repeat} repeats (timeit's rule: slower repeats are the machine, "
          f"not the code); the limit applies to the slowest move. Single times are shown too.")
    from tippetop import rolling
    from tippetop.cache import RUNS

    calls = {"n": 0, "t": 0.0}
    # the integrations made by an update: simulate calls dynamics._run, simulate_rolling
    # rolling.integrate_until_contact_lost; each is counted and timed
    wrapped = [(dyn, "_run", dyn._run), (rolling, "integrate_until_contact_lost", rolling.integrate_until_contact_lost)]

    def counting(original):
        def run(*args, **kwargs):
            calls["n"] += 1
            t0 = time.process_time()
            try:
                return original(*args, **kwargs)
            finally:
                calls["t"] += time.process_time() - t0
        return run

    for mod, name, original in wrapped:
        setattr(mod, name, counting(original))
    n_single = 0
    full_gc: list[float] = []  # durations of Python's full (generation 2) garbage collections
    gc_start = [0.0]

    def on_gc(phase, info):
        if phase == "start":
            gc_start[0] = time.process_time()
        elif info["generation"] == 2:
            full_gc.append(time.process_time() - gc_start[0])

    gc.callbacks.append(on_gc)
    try:
        for modname, cls in _explorers(only):
            try:
                ex = cls()
            except Exception as exc:  # noqa: BLE001 - report, do not stop the benchmark
                print(f"{modname}.{cls.__name__}: cannot be built with defaults ({type(exc).__name__}: {exc})")
                continue
            ex.update()
            # the explorer's text layouts, kept across redraws (tippetop.widgets.Explorer); a new run's new
            # tick labels and readouts are laid out on its first visit, about 30 ms of the Coulomb explorer's
            texts: dict = getattr(ex, "_text_cache", {})
            # of each simulating move, its (CPU time, the part of it inside the integrations) per repeat
            sim: dict[tuple, list[tuple[float, float]]] = {}
            plain: dict[tuple, list[float]] = {}
            for name, control in ex.controls.items():
                old = control.value
                targets = _positions(control, positions)
                for _ in range(repeat):
                    for v in targets:
                        for key, value in (((name, v, "to"), v), ((name, v, "back"), old)):
                            calls["n"], calls["t"] = 0, 0.0
                            cached = set(RUNS.keys())
                            laid_out = set(texts)
                            t0 = time.process_time()
                            ex.update(**{name: value})
                            dt = time.process_time() - t0
                            if calls["n"]:
                                sim.setdefault(key, []).append((dt, calls["t"]))
                                # its next repeat is a first visit again: a new run, new text layouts
                                for new in set(RUNS.keys()) - cached:
                                    RUNS.discard(new)
                                for new in set(texts) - laid_out:
                                    del texts[new]
                            else:
                                plain.setdefault(key, []).append(dt)
            label = f"{modname}.{cls.__name__}"
            if sim and range_points > 1:
                # a grid over the whole range: not only moves from the defaults, each setting a first visit
                settings = _range_settings(ex, range_points)
                timed, refused = [], []
                for setting in settings:
                    calls["n"], calls["t"] = 0, 0.0
                    cached, laid_out = set(RUNS.keys()), set(texts)
                    t0 = time.process_time()
                    try:
                        ex.update(**setting)
                    except ValueError as exc:
                        refused.append((setting, str(exc)[:160]))
                    else:
                        timed.append((time.process_time() - t0, calls["t"], setting))
                    for new in set(RUNS.keys()) - cached:
                        RUNS.discard(new)
                    for new in set(texts) - laid_out:
                        del texts[new]
                timed.sort(key=lambda x: x[0])
                over = [x for x in timed if x[0] >= SIM_LIMIT]
                worst = timed[-1] if timed else (math.nan, math.nan, {})
                shown = ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in worst[2].items())
                print(f"{label}: range grid ({len(settings)} settings: every slider at {range_points} values from "
                      f"end to end, every choice; one run each, a first visit): median "
                      f"{statistics.median(x[0] for x in timed) * 1e3:.0f} ms, slowest {worst[0] * 1e3:.0f} ms (of which "
                      f"{worst[1] * 1e3:.0f} ms integrating) at {shown}; {len(over)} at or over {SIM_LIMIT * 1e3:.0f} "
                      f"ms: {'PASS' if not over and not refused else 'FAIL'}; refused {len(refused)}")
                for setting, why in refused:
                    print(f"    refused at {setting}: {why}")
            if sim:
                best_sim = [min(ts) for ts in sim.values()]  # (time, integrating) of its fastest repeat
                slowest = max(best_sim)
                single_sim = [t for ts in sim.values() for t, _ in ts]
                print(f"{label}: simulating moves ({len(sim)}, each repeat a new run: the cache entries a "
                      f"move made, runs and text layouts, are dropped after it): median {statistics.median(b[0] for b in best_sim) * 1e3:.0f} "
                      f"ms, slowest {slowest[0] * 1e3:.0f} ms (of which {slowest[1] * 1e3:.0f} ms integrating), limit "
                      f"{SIM_LIMIT * 1e3:.0f} ms: {'PASS' if slowest[0] < SIM_LIMIT else 'FAIL'}; single times "
                      f"({len(single_sim)}) worst {max(single_sim) * 1e3:.0f} ms, "
                      f"{sum(t >= SIM_LIMIT for t in single_sim)} at or over {SIM_LIMIT * 1e3:.0f} ms")
            if plain:
                best = [min(ts) for ts in plain.values()]
                single = [t for ts in plain.values() for t in ts]
                n_single += len(single)
                over = sum(t >= 0.1 for t in single)
                print(f"{label}: non-simulating moves ({len(best)}): median {statistics.median(best) * 1e3:.0f} ms, "
                      f"slowest {max(best) * 1e3:.0f} ms, limit 100 ms: {'PASS' if max(best) < 0.1 else 'FAIL'}; "
                      f"single times ({len(single)}) worst {max(single) * 1e3:.0f} ms, {over} at or over 100 ms")
    finally:
        for mod, name, original in wrapped:
            setattr(mod, name, original)
        gc.callbacks.remove(on_gc)
    if full_gc:
        print(f"garbage coll.  : {len(full_gc)} full collections during the widget updates, "
              f"{min(full_gc) * 1e3:.0f}-{max(full_gc) * 1e3:.0f} ms each")
    n_ref = max(n_single // 2, 50)
    med, worst, over = _stall_reference(n_ref)
    print(f"machine stalls : one unchanging figure redrawn {n_ref} times (same draw + PNG each time): median "
          f"{med * 1e3:.0f} ms, worst {worst * 1e3:.0f} ms, {over} at or over 100 ms")


def bench_suite() -> None:
    """Time README command 1's build (into a fresh folder: every chapter executes) and then command 2's
    test run against that site, the order CI uses."""
    print("== book build, then the whole test suite against it (wall-clock times)")
    jb = Path(sys.executable).with_name("jupyter-book")
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        r = subprocess.run([str(jb), "build", ".", "--path-output", out, "-W", "-n", "--keep-going"], check=False,
                           cwd=ROOT, capture_output=True, text=True)
        t_build = time.perf_counter() - t0
        print(f"jupyter-book build: {t_build:.0f} s (exit code {r.returncode})")
        env = dict(os.environ, TIPPETOP_SITE=str(Path(out) / "_build" / "html"))
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "pytest", "-q", "--no-header"], check=False, cwd=ROOT,
                           capture_output=True, text=True, env=env)
        t_tests = time.perf_counter() - t0
    tail = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr.strip()[-200:]
    print(f"python -m pytest: {t_tests:.0f} s ({tail})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs of the fast path (best time is shown)")
    parser.add_argument("--widget-repeat", type=int, default=3, help="repeats of each widget move (best is its cost)")
    parser.add_argument("--baseline-repeat", type=int, default=2, help="runs of the SciPy baseline")
    parser.add_argument("--suite", action="store_true", help="also time the test suite and the book build")
    parser.add_argument("--t-end", type=float, default=12.0, help="length of the Fig. 3 run, s")
    parser.add_argument("--no-cold", action="store_true", help="skip the fresh-process compile and cache timings")
    parser.add_argument("--explorers", nargs="*", default=None,
                        help="widget modules to time (default: all; none: skip the widgets)")
    parser.add_argument("--positions", type=int, default=5, help="slider positions across each range")
    parser.add_argument("--range-points", type=int, default=3,
                        help="values per slider of a simulating explorer's whole-range grid (1: skip it)")
    args = parser.parse_args()
    print(f"machine        : {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {_version('numpy')}; {load()}")
    bench_simulate(args.repeat, args.baseline_repeat, args.t_end, not args.no_cold)
    if args.explorers is None or args.explorers:
        bench_widgets(args.widget_repeat, args.explorers, args.positions, args.range_points)
    if args.suite:
        bench_suite()


if __name__ == "__main__":
    main()
