"""Benchmark of long runs past the inversion: the cost per simulated second of ``tippetop.simulate``,
which changes from the Euler angles (singular at the pole theta = pi) to the polar chart inside the
polar cap, against the same top integrated in the vector form (no pole) by numbalsoda's DOP853.

The run is Example 1's Fig. 3 run (mu = 0.3, theta(0) = 0.1 rad, omega3(0) = 155 rad/s), continued
from its state at ``--t-start`` (default 12 s, after the inversion) for ``--t-long`` seconds at rtol
1e-10, atol 1e-12, output at 1001 times:

- ``simulate``: restarted from the Euler-angle state at t-start (``tippetop.Start``), no dense output;
  ``--euler-only`` also times it with the polar chart switched off (the Euler angles throughout, as
  before the chart existed: about 14 ms per simulated second);
- ``numbalsoda dop853, vector form`` (optional; ``pip install numbalsoda``, which builds from source
  and needs a Fortran compiler, e.g. ``apt-get install gfortran``): the vector form's right-hand side
  (:func:`tippetop.motion.vector_form`, the equations ``simulate`` integrates inside the cap) in a numba
  ``cfunc``, from the vector state of the same Euler state (``vector_state_from_euler``); no events.

Each prints its CPU time (``time.process_time``, best of ``--repeat``), accepted steps where known,
the relative drift of Jellett's integral lambda over the run and the smallest pi - theta on the
output grid. Run from the repository root:

    python benchmarks/bench_pole.py [--t-start 12] [--t-long 1000] [--repeat 3] [--euler-only]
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
from tippetop import dynamics, vector_model
from tippetop.motion import vector_form

TOP = tippetop.TippeTop.example1()
MU, THETA0, OMEGA3_0 = 0.3, 0.1, 155.0
RTOL, ATOL = 1e-10, 1e-12


def euler_state(t_start: float) -> tippetop.Start:
    """The Fig. 3 run's state at ``t_start``, as a Start."""
    tr = tippetop.simulate(TOP, MU, THETA0, OMEGA3_0, t_end=t_start)
    return tippetop.Start(tr.theta[-1], tr.omega3[-1], tr.theta_dot[-1], tr.phi_dot[-1], tr.nu_x[-1], tr.nu_y[-1])


def jellett_vector(Y: np.ndarray) -> np.ndarray:
    """lambda = -L.a from vector states (10, n): L = I1 omega + (I3 - I1)(3-hat.omega) 3-hat, a = R (alpha 3-hat - z)."""
    e, w = Y[:3], Y[3:6]
    a = TOP.R * np.array([TOP.alpha * e[0], TOP.alpha * e[1], TOP.alpha * e[2] - 1.0])
    L = TOP.I1 * w + (TOP.I3 - TOP.I1) * np.sum(e * w, axis=0) * e
    return -np.sum(L * a, axis=0)


def run_simulate(start: tippetop.Start, t_long: float, *, euler_only: bool = False) -> dict:
    """simulate from ``start``; with ``euler_only`` in the Euler angles throughout (no polar chart)."""
    dynamics._POLAR_CHART = not euler_only
    try:
        tr = tippetop.simulate(TOP, MU, start=start, t_end=t_long, dt_out=t_long / 1000, rtol=RTOL, atol=ATOL,
                               dense=False)
    finally:
        dynamics._POLAR_CHART = True
    lam = tr.jellett
    return {"steps": tr.info["nsteps"], "lam_drift": float(np.max(np.abs(lam / lam[0] - 1))),
            "pole": float(np.min(np.pi - tr.theta))}


def vector_peer() -> Callable | None:
    """numbalsoda's dop853 on the compiled vector form, or None when numbalsoda is not installed."""
    if importlib.util.find_spec("numbalsoda") is None:
        return None
    from numbalsoda import dop853, lsoda_sig

    m, R, al, I1, I3, g = TOP.m, TOP.R, TOP.alpha, TOP.I1, TOP.I3, TOP.g

    @numba.cfunc(lsoda_sig)
    def f(_t, u, du, _data):  # pragma: no cover - compiled
        d = vector_form(m, R, al, I1, I3, g, MU, u[0], u[1], u[2], u[3], u[4], u[5], u[8], u[9])
        du[0], du[1], du[2], du[3], du[4], du[5] = d[0], d[1], d[2], d[3], d[4], d[5]
        du[6], du[7], du[8], du[9] = u[8], u[9], d[6], d[7]

    def run(start: tippetop.Start, t_long: float) -> dict:
        y0 = vector_model.vector_state_from_euler(TOP, start.theta0, 0.0, start.theta_dot0, start.phi_dot0,
                                                  start.omega3_0, start.nu_x0, start.nu_y0)
        Y, ok = dop853(f.address, np.ascontiguousarray(y0, dtype=float), np.linspace(0.0, t_long, 1001),
                       rtol=RTOL, atol=ATOL, mxstep=10**8)
        assert ok, "numbalsoda dop853 failed"
        Y = Y.T
        lam = jellett_vector(Y)
        return {"steps": None, "lam_drift": float(np.max(np.abs(lam / lam[0] - 1))),
                "pole": float(np.min(np.arctan2(np.hypot(Y[0], Y[1]), -Y[2])))}

    return run


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--t-start", type=float, default=12.0)
    ap.add_argument("--t-long", type=float, default=100.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--euler-only", action="store_true", help="also time simulate in the Euler angles throughout")
    a = ap.parse_args(argv)
    print(f"machine : {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"numpy {np.__version__}, numba {numba.__version__}, load average "
          f"{', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    start = euler_state(a.t_start)
    print(f"run     : Example 1, Fig. 3 start, continued from t = {a.t_start:g} s (pi - theta = "
          f"{math.pi - start.theta0:.3g}) for {a.t_long:g} s; rtol {RTOL:g}, atol {ATOL:g}; CPU time, best of {a.repeat}")
    methods: list[tuple[str, Callable]] = [("simulate", run_simulate)]
    if a.euler_only:
        methods.append(("simulate, Euler angles only", lambda s, t: run_simulate(s, t, euler_only=True)))
    peer = vector_peer()
    if peer is None:
        print("skipped : numbalsoda dop853, vector form (numbalsoda is not installed: pip install numbalsoda, "
              "needs gfortran)")
    else:
        methods.append(("numbalsoda dop853, vector form", peer))
    times = {}
    for name, run in methods:
        out = run(start, a.t_long)  # the first call compiles
        best = math.inf
        for _ in range(a.repeat):
            c = time.process_time()
            run(start, a.t_long)
            best = min(best, time.process_time() - c)
        times[name] = best
        steps = "" if out["steps"] is None else f", {out['steps']} steps"
        print(f"{name:32s} {1e3 * best:10.1f} ms ({1e3 * best / a.t_long:.3f} ms per simulated s{steps}); "
              f"lambda drift {out['lam_drift']:.1e}; min pi - theta {out['pole']:.1e}")
    base = times["simulate"]
    for name, t in times.items():
        if name != "simulate":
            ratio = f"{t / base:.2f}" if base > 0 else "not measurable (a time below the clock's resolution)"
            print(f"ratio   : {name} / simulate: {ratio}")


if __name__ == "__main__":
    main()
