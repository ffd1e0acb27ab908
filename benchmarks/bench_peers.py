"""Benchmark of tippetop.simulate against compiled ODE integrators a user could pick instead, at
matched error, on the Fig. 3 (quadplot) run of Example 1 (mu = 0.3, theta(0) = 0.1 rad,
omega3(0) = 155 rad/s, t_end = 12 s, output every 1 ms), at several rtol (atol 1e-12 throughout).

Peers, each with the same compiled right-hand side (:func:`tippetop.motion.rhs_nb`, the paper's
viscous law) and the same output grid:

- ``simulate``: tippetop's compiled DOP853, as a user calls it (argument checks, dense output kept,
  the integrals of the run computed, events g_n = 0 and sin(theta) = 0 watched), with SciPy's step-size
  rule (the default, ``controller="standard"``: each step as SciPy's DOP853 takes it);
- ``simulate, PI``: the same with ``controller="pi"``, Gustafsson's proportional-integral step-size rule
  (other steps, so its errors at a given rtol differ from the others');
- ``numbalsoda dop853`` (optional; ``pip install numbalsoda``, which builds from source and needs a
  Fortran compiler, e.g. ``apt-get install gfortran``): Hairer's DOP853 in C++, the right-hand side a
  numba ``cfunc`` of ``rhs_nb``; no events, no dense output kept, no integrals;
- ``diffrax Dopri8`` (optional; ``pip install diffrax``, which brings JAX): the printed right-hand side
  traced by JAX (``rhs_nb.py_func`` on JAX arrays), timed after its first (tracing) call;
- ``scipy DOP853``: ``solve_ivp`` with ``rhs_nb`` called from Python (``--scipy``; slow).

Error: max |theta - theta_ref| on the output grid, against ``simulate`` at rtol 1e-13, atol 1e-15.
Times are CPU times (``time.process_time``), the methods interleaved in rounds, best of
``--repeat``; the load average is printed (the machine may be shared).

At matched error: the methods sharing SciPy's step-size rule make the same steps, so at one rtol their
errors agree and the table compares them as they stand. ``simulate, PI`` makes other steps, so every
method is also run on a ladder of rtol, from ten times the loosest of ``--rtol`` to a third of the
tightest in steps of sqrt(10), and the time each takes at a given error is read off a least-squares line
of log time against log error through its runs within a decade of that error (the error is not monotone
in rtol, so no single run is the match; "n/a" where fewer than two runs fall within the decade). The
errors compared at are the peer's at each of ``--rtol``; the same reading for ``simulate``, whose steps
are the peer's, shows how far it can stray from the table's ratio. Run from the repository root:

    python benchmarks/bench_peers.py [--repeat 7] [--rtol 1e-6 1e-8 1e-10 1e-12] [--scipy]
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import os
import platform
import time
from collections.abc import Callable

import numba
import numpy as np

import tippetop
from tippetop.dynamics import _params, output_times
from tippetop.motion import VISCOUS, rhs_nb

TOP = tippetop.TippeTop.example1()
RUN = {"mu": 0.3, "theta0": 0.1, "omega3_0": 155.0}
ATOL = 1e-12
OURS = ("simulate", "simulate, PI")


def _y0() -> np.ndarray:
    return np.array([RUN["theta0"], 0.0, 0.0, 0.0, RUN["omega3_0"], 0.0, 0.0])


def run_simulate(t_eval: np.ndarray, rtol: float, controller: str = "standard") -> np.ndarray:
    """theta on the grid from :func:`tippetop.simulate` (output every 1 ms)."""
    return tippetop.simulate(TOP, **RUN, t_end=float(t_eval[-1]), rtol=rtol, atol=ATOL, controller=controller).theta


def run_simulate_pi(t_eval: np.ndarray, rtol: float) -> np.ndarray:
    """:func:`run_simulate` with the PI step-size rule."""
    return run_simulate(t_eval, rtol, "pi")


def ladder(rtols: list[float]) -> list[float]:
    """rtol from ten times the loosest of ``rtols`` to a third of the tightest, in steps of sqrt(10)."""
    hi, lo = math.log10(max(rtols)) + 1.0, math.log10(min(rtols)) - 0.5
    return [10.0 ** (hi - 0.5 * i) for i in range(round((hi - lo) / 0.5) + 1)]


def time_at_error(points: list[tuple[float, float]], error: float) -> tuple[float, int]:
    """(time at ``error``, runs used) from a least-squares line of log time against log error through the
    (error, time) ``points`` within a decade of ``error``; (NaN, runs) with fewer than two such runs."""
    near = [(math.log10(e), math.log10(t)) for e, t in points if e > 0 and t > 0 and abs(math.log10(e / error)) <= 1.0]
    if len(near) < 2 or len({x for x, _ in near}) < 2:
        return math.nan, len(near)
    x, y = np.array(near).T
    slope, intercept = np.polyfit(x, y, 1)
    return float(10.0 ** (intercept + slope * math.log10(error))), len(near)


def numbalsoda_peer() -> Callable | None:
    """numbalsoda's dop853 with a cfunc of rhs_nb, or None when numbalsoda is not installed."""
    if importlib.util.find_spec("numbalsoda") is None:
        return None
    from numbalsoda import dop853, lsoda_sig

    @numba.cfunc(lsoda_sig)
    def f(_t, u, du, data):  # pragma: no cover - compiled
        rhs_nb(VISCOUS, numba.carray(data, (9,)), numba.carray(u, (7,)), numba.carray(du, (7,)))

    address, p = f.address, _params(TOP, RUN["mu"])

    def run(t_eval: np.ndarray, rtol: float) -> np.ndarray:
        usol, ok = dop853(address, _y0(), t_eval, data=p, rtol=rtol, atol=ATOL, mxstep=10**8)
        assert ok, "numbalsoda dop853 failed"
        return usol[:, 0]

    return run


def diffrax_peer() -> Callable | None:
    """diffrax's Dopri8 on the printed rhs traced by JAX, or None when diffrax is not installed."""
    if importlib.util.find_spec("diffrax") is None:
        return None
    import diffrax
    import jax
    import jax.numpy as jnp

    jax.config.update("jax_enable_x64", True)
    p = tuple(float(v) for v in _params(TOP, RUN["mu"]))
    formula = rhs_nb.py_func

    class _Out:  # rhs_nb writes out[i] = ...; collect the components for jnp.stack
        def __init__(self):
            self.v = [None] * 7

        def __setitem__(self, i, x):
            self.v[i] = x

    def vf(_t, y, _args):
        out = _Out()
        formula(VISCOUS, p, [y[i] for i in range(7)], out)
        return jnp.stack(out.v)

    cache: dict[tuple, Callable] = {}

    def run(t_eval: np.ndarray, rtol: float) -> np.ndarray:
        key = (rtol, t_eval.size)
        if key not in cache:
            @jax.jit
            def solve(y0):
                return diffrax.diffeqsolve(
                    diffrax.ODETerm(vf), diffrax.Dopri8(), t0=0.0, t1=float(t_eval[-1]), dt0=None, y0=y0,
                    saveat=diffrax.SaveAt(ts=jnp.asarray(t_eval)), max_steps=10**6,
                    stepsize_controller=diffrax.PIDController(rtol=rtol, atol=ATOL)).ys[:, 0]
            cache[key] = solve
            cache[key](jnp.asarray(_y0())).block_until_ready()  # trace and compile, untimed
        return np.asarray(cache[key](jnp.asarray(_y0())).block_until_ready())

    return run


def scipy_peer(t_eval: np.ndarray, rtol: float) -> np.ndarray:
    """solve_ivp DOP853 with the compiled rhs called from Python."""
    from scipy.integrate import solve_ivp

    p = _params(TOP, RUN["mu"])

    def f(_t, y):
        out = np.empty(7)
        rhs_nb(VISCOUS, p, y, out)
        return out

    sol = solve_ivp(f, (0.0, float(t_eval[-1])), _y0(), method="DOP853", t_eval=t_eval, rtol=rtol, atol=ATOL)
    assert sol.status == 0, sol.message
    return sol.y[0]


def _ratio(a: float, b: float) -> float:
    """a / b, or NaN where the CPU clock saw no time for b (a tiny run)."""
    return a / b if b > 0 else math.nan


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="interleaved rounds (best is kept)")
    parser.add_argument("--rtol", nargs="+", type=float, default=[1e-6, 1e-8, 1e-10, 1e-12])
    parser.add_argument("--t-end", type=float, default=12.0, help="length of the run, s")
    parser.add_argument("--scipy", action="store_true", help="also SciPy's DOP853 (about 1 s a run)")
    args = parser.parse_args(argv)
    print(f"machine : {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"numpy {np.__version__}, numba {numba.__version__}, load average "
          + ", ".join(f"{x:.2f}" for x in os.getloadavg()))
    t_eval = output_times(args.t_end, 1e-3)
    peers: dict[str, Callable] = {"simulate": run_simulate, "simulate, PI": run_simulate_pi}
    for name, make, how in (("numbalsoda dop853", numbalsoda_peer, "pip install numbalsoda (needs gfortran)"),
                            ("diffrax Dopri8", diffrax_peer, "pip install diffrax")):
        peer = make()
        if peer is None:
            print(f"skipped : {name} ({name.split()[0]} is not installed: {how})")
        else:
            peers[name] = peer
    if args.scipy:
        peers["scipy DOP853"] = scipy_peer
    reference = tippetop.simulate(TOP, **RUN, t_end=args.t_end, rtol=1e-13, atol=1e-15).theta
    print(f"run     : Example 1, Fig. 3 start, t_end {args.t_end:g} s, {t_eval.size} output times, atol {ATOL:g}; "
          f"error max |theta - theta_ref| against simulate at rtol 1e-13, atol 1e-15; CPU time, best of "
          f"{args.repeat} interleaved rounds")
    steps = ladder(args.rtol)
    rtols = sorted(set(args.rtol) | set(steps), reverse=True)  # every method runs at all of them
    best = {(n, r): math.inf for n in peers for r in rtols}
    err: dict[tuple[str, float], float] = {}
    for name, fn in peers.items():  # one untimed call each: numba's cache, JAX's trace
        for rtol in rtols:
            err[name, rtol] = float(np.max(np.abs(fn(t_eval, rtol) - reference)))
    for _ in range(args.repeat):
        for rtol in rtols:
            for name, fn in peers.items():
                if name == "scipy DOP853" and math.isfinite(best[name, rtol]):
                    continue  # one timing is enough for the slow one
                t0 = time.process_time()
                fn(t_eval, rtol)
                best[name, rtol] = min(best[name, rtol], time.process_time() - t0)
    width = max(len(n) for n in peers)
    print(f"{'method':<{width}} " + " ".join(f"{'rtol ' + format(r, 'g'):>22}" for r in args.rtol))
    for name in peers:
        cells = [f"{best[name, r] * 1e3:8.2f} ms ({err[name, r]:.1e})" for r in args.rtol]
        print(f"{name:<{width}} " + " ".join(f"{c:>22}" for c in cells))
    for name in peers:
        if name != "simulate":
            print(f"ratio   : {name} / simulate: "
                  + ", ".join(f"{_ratio(best[name, r], best['simulate', r]):.2f} at rtol {r:g}" for r in args.rtol))
    print("table   : CPU time (max |dtheta| rad against the reference) at each rtol")
    print("ladder  : every method also at rtol " + ", ".join(f"{r:.3g}" for r in steps))
    points = {n: [(err[n, r], best[n, r]) for r in rtols] for n in peers}
    for name in peers:
        if name in OURS:
            continue
        for ours in OURS:
            cells = []
            for r in args.rtol:
                (t_peer, k_peer), (t_ours, k_ours) = (time_at_error(points[n], err[name, r]) for n in (name, ours))
                ratio = _ratio(t_peer, t_ours) if math.isfinite(t_peer) and math.isfinite(t_ours) else math.nan
                cells.append(f"{ratio:.2f} at {err[name, r]:.1e} ({k_peer}, {k_ours} runs)" if math.isfinite(ratio)
                             else f"n/a at {err[name, r]:.1e} ({k_peer}, {k_ours} runs)")
            print(f"matched : {name} / {ours} at {name}'s errors at rtol {', '.join(format(r, 'g') for r in args.rtol)}: "
                  + ", ".join(cells))


if __name__ == "__main__":
    main()
