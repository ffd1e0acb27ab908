"""Benchmark of the atlas sweep on Dask: runs per second of :func:`tippetop.atlas.sweep`
through joblib's dask backend on a ``distributed.LocalCluster`` with 1 and 2 worker processes (one
thread each), on two grid sizes over the same parameter box, against the in-process sweep
(``n_jobs=1``, no Dask). It prints the throughput, the cost per run and the scaling.

Run from the repository root:

    python benchmarks/bench_atlas.py                    # grids 4x4 and 8x8 over mu 0.2-0.4, omega3(0) 110-200 rad/s
    python benchmarks/bench_atlas.py --grids 2x4 4x8 --t-max 10 --mu 0.05 0.1 --omega 40 100

Each grid point is one run of :func:`tippetop.atlas.run_point` (Example 1's top, theta(0) = 0.1 rad,
until inversion or ``--t-max``). The workers are warmed first (import, numba cache, one run), so the
times are those of the sweeps alone; each configuration is timed ``--repeat`` times and the best is
kept (timeit's rule). The larger grid samples the same box more densely, so its mix of runs, and the
cost per run, should match the smaller one's; a cost per run that grows with the grid would mean
overhead that grows with it. Every sweep's result is checked bit-identical to the in-process one.
``sweep`` hands joblib batches of 4 runs, so grids of a multiple of 4 x workers runs keep every worker busy.
"""

from __future__ import annotations

import argparse
import logging
import os
import platform
import time

import joblib
import numpy as np

import tippetop as tt
from tippetop.atlas import sweep

EX1 = tt.TippeTop.example1()


def _warm() -> int:
    """Import tippetop, load (or compile) the numba cache and make one short run in this process."""
    tt.atlas.run_point(EX1, 0.3, 155.0, t_max=1.0)
    return os.getpid()


def grid(spec: str, mu: tuple[float, float], omega: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    n_mu, n_w = (int(x) for x in spec.lower().split("x"))
    return np.linspace(*mu, n_mu)[:, None], np.linspace(*omega, n_w)[None, :]


def best_time(fn, repeat: int) -> tuple[float, np.ndarray]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def where_the_time_goes(client, fn, n_workers: int) -> tuple[np.ndarray, str]:
    """Run ``fn`` once under Dask's task stream: its result, and a line saying how busy each worker was
    (the sum of its tasks' compute times over the wall time), the longest task (no sweep can end
    before it) and the CPU time of this process, which holds the client and the scheduler."""
    from distributed import get_task_stream

    cpu0, t0 = time.process_time(), time.perf_counter()
    with get_task_stream(client) as ts:
        out = fn()
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    busy: dict[str, float] = {}
    longest = 0.0
    for task in ts.data:
        for ss in task.get("startstops", ()):
            if ss["action"] == "compute":
                d = ss["stop"] - ss["start"]
                busy[task["worker"]] = busy.get(task["worker"], 0.0) + d
                longest = max(longest, d)
    if not ts.data:
        return out, (f"wall {wall:.2f} s; no Dask task: joblib ran the sweep in this process "
                     f"({cpu:.2f} s CPU), as its dask backend does when the cluster has one worker")
    shares = ", ".join(f"{100 * b / wall:.0f} %" for b in sorted(busy.values(), reverse=True))
    return out, (f"wall {wall:.2f} s; {len(ts.data)} tasks; workers busy {shares} of it "
                 f"({sum(busy.values()):.2f} s computing in all, ideal wall {sum(busy.values()) / n_workers:.2f} s); "
                 f"longest task {longest:.2f} s; client and scheduler {cpu:.2f} s CPU")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grids", nargs=2, default=["4x4", "8x8"], help="two grid sizes, mu points x omega points")
    parser.add_argument("--workers", nargs="+", type=int, default=[1, 2], help="worker processes of the LocalCluster")
    parser.add_argument("--t-max", type=float, default=20.0, help="longest run, s")
    parser.add_argument("--mu", nargs=2, type=float, default=[0.2, 0.4], help="friction range")
    parser.add_argument("--omega", nargs=2, type=float, default=[110.0, 200.0], help="omega3(0) range, rad/s")
    parser.add_argument("--repeat", type=int, default=2, help="timings of each configuration (best is kept)")
    args = parser.parse_args()

    import dask
    import distributed

    print(f"machine      : {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"numpy {np.__version__}, dask {dask.__version__}, distributed {distributed.__version__}, "
          f"joblib {joblib.__version__}, load average {os.getloadavg()[0]:.1f}")
    print(f"runs         : Example 1, theta(0) 0.1 rad, mu {args.mu[0]:g}-{args.mu[1]:g} x omega3(0) "
          f"{args.omega[0]:g}-{args.omega[1]:g} rad/s, t_max {args.t_max:g} s, best of {args.repeat}")
    _warm()
    grids = {g: grid(g, args.mu, args.omega) for g in args.grids}
    rows = []
    notes: list[str] = []
    reference = {}
    for g, (mus, ws) in grids.items():
        t, out = best_time(lambda mus=mus, ws=ws: sweep(EX1, mus, ws, n_jobs=1, progress=False, t_max=args.t_max),
                           args.repeat)
        reference[g] = out
        statuses = {tt.atlas.STATUS[int(s)]: int(np.sum(out[..., 0] == s)) for s in np.unique(out[..., 0])}
        print(f"grid {g:<7} : {out[..., 0].size} runs, outcomes {statuses}")
        rows.append(("in process", g, out[..., 0].size, t))
    for n in args.workers:
        with distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                      host="127.0.0.1", silence_logs=logging.ERROR) as cluster, \
                distributed.Client(cluster) as client:
            pids = client.run(_warm)
            assert len(pids) == n and os.getpid() not in pids.values()
            for g, (mus, ws) in grids.items():
                with joblib.parallel_config(backend="dask"):
                    t, out = best_time(lambda mus=mus, ws=ws: sweep(EX1, mus, ws, progress=False, t_max=args.t_max),
                                       args.repeat)
                assert out.tobytes() == reference[g].tobytes(), f"dask sweep with {n} workers differs on grid {g}"
                rows.append((f"dask, {n} worker{'s' if n > 1 else ''}", g, out[..., 0].size, t))
                with joblib.parallel_config(backend="dask"):
                    _, line = where_the_time_goes(
                        client, lambda mus=mus, ws=ws: sweep(EX1, mus, ws, progress=False, t_max=args.t_max), n)
                notes.append(f"where it goes : dask, {n} worker{'s' if n > 1 else ''}, grid {g}: {line}")
    print(f"{'backend':<16} {'grid':<6} {'runs':>5} {'time':>8} {'runs/s':>7} {'ms/run':>7} {'vs dask 1 worker':>17}")
    one = {g: t for name, g, _, t in rows if name == "dask, 1 worker"}
    for name, g, n_runs, t in rows:
        scale = f"{one[g] / t:.2f}x" if g in one else ""
        print(f"{name:<16} {g:<6} {n_runs:>5} {t:>7.2f}s {n_runs / t:>7.2f} {1e3 * t / n_runs:>7.0f} {scale:>17}")
    for name in dict.fromkeys(r[0] for r in rows):
        per_run = [1e3 * t / n_runs for nm, _, n_runs, t in rows if nm == name]
        print(f"cost per run : {name}: {per_run[0]:.0f} ms on grid {args.grids[0]}, {per_run[1]:.0f} ms on grid "
              f"{args.grids[1]} (ratio {per_run[1] / per_run[0]:.2f})")
    for line in notes:
        print(line)
    print("results      : every dask sweep bit-identical to the in-process sweep of the same grid")


if __name__ == "__main__":
    main()
