"""Benchmark of the MuJoCo tippe top (tippetop.engine.simulate_mujoco) beside tippetop.simulate
on the Fig. 3 (quadplot) run of Example 1: mu = 0.3, theta(0) = 0.1 rad,
omega3(0) = 155 rad/s, t_end = 12 s, output every 1 ms.

MuJoCo runs at its converged settings (tippetop.engine.CONVERGED, RK4, Newton, elliptic cone);
simulate at its defaults (rtol 1e-10, atol 1e-12) with each friction law it offers. Every run is
warm (one untimed run first: numba's cache and MuJoCo's model compile) and timed as the best of
``--repeat`` wall-clock runs in this one process; the CPU time of that best run is printed too,
because the machine may be shared. Run from the repository root:

    python benchmarks/bench_engine.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import inspect
import platform
import time

import mujoco

import tippetop
from tippetop.engine import CONVERGED, simulate_mujoco

RUN = {"mu": 0.3, "theta0": 0.1, "omega3_0": 155.0, "t_end": 12.0}


def best_time(fn, repeat: int) -> tuple[float, float, object]:
    """(best wall seconds, CPU seconds of that run, its result) over ``repeat`` calls after one warm-up."""
    fn()
    best = (float("inf"), 0.0, None)
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        if wall < best[0]:
            best = (wall, cpu, out)
    return best


def main(repeat: int) -> None:
    top = tippetop.TippeTop.example1()
    print(f"Python {platform.python_version()}, MuJoCo {mujoco.__version__}, {platform.machine()}; "
          f"Fig. 3 run of Example 1, mu = {RUN['mu']}, {RUN['t_end']:g} s; best of {repeat} warm runs")
    laws = ["viscous"]
    if "friction" in inspect.signature(tippetop.simulate).parameters:
        laws.append("coulomb")
    lib = {}
    for law in laws:
        kw = {} if law == "viscous" and len(laws) == 1 else {"friction": law}
        wall, cpu, run = best_time(lambda kw=kw: tippetop.simulate(top, **RUN, **kw), repeat)
        lib[law] = (wall, cpu)
        print(f"tippetop.simulate ({law:7s})          : {wall * 1e3:8.1f} ms wall, {cpu * 1e3:8.1f} ms CPU, "
              f"{run.info.get('nsteps', '?')} steps")
    if len(laws) == 1:
        print("tippetop.simulate (coulomb)          : not in this library version (no friction= parameter)")
    dt = CONVERGED["timestep"]
    wall, cpu, run = best_time(lambda: simulate_mujoco(top, **RUN), repeat)
    print(f"simulate_mujoco (timestep {dt:.3g} s)  : {wall * 1e3:8.1f} ms wall, {cpu * 1e3:8.1f} ms CPU, "
          f"{run.info['nsteps']} steps, {wall / run.info['nsteps'] * 1e6:.1f} us/step")
    for law, (w, c) in lib.items():
        # a tiny run's CPU time can fall below process_time's resolution (0.0 ms): say so, never divide by it
        cpu_ratio = f"{cpu / c:.0f}" if c > 0 else "n/a (simulate's CPU time below the clock's resolution)"
        print(f"ratio MuJoCo / simulate ({law}): {wall / w:.0f} (wall), {cpu_ratio} (CPU)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--t-end", type=float, default=RUN["t_end"], help="length of the run, s")
    args = parser.parse_args()
    RUN["t_end"] = args.t_end
    main(args.repeat)
