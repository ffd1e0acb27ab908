"""Every benchmark in benchmarks/ runs, at a tiny size, so that none of them rots (a benchmark that
patches or calls a function the library no longer has fails here, not on the day it is next run).

Nothing is timed and no speed is asserted: each benchmark runs in a fresh interpreter with small
arguments and must exit cleanly and print its ratios and tables. A benchmark that needs an optional
package (numbalsoda, diffrax, MuJoCo, Dask, mutmut) reports it as skipped rather than failing.
"""

from __future__ import annotations

import importlib.util
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
from cpu_limit import cpu_limited

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "benchmarks"
# each benchmark with the arguments that make it tiny, and what its output must contain
TINY = {
    "bench_simulate.py": (["--t-end", "0.05", "--repeat", "1", "--baseline-repeat", "1", "--widget-repeat", "1",
                           "--no-cold", "--explorers", "model", "oscillation", "--positions", "2", "--range-points", "2"],
                          ["speed-up", "public rhs", "Jellett drift", "Cohen run",
                           "widgets.model.TopExplorer: non-simulating moves",
                           "OscillationExplorer: simulating moves", "OscillationExplorer: range grid (8 settings",
                           "machine stalls"]),
    "bench_peers.py": (["--t-end", "0.05", "--repeat", "1", "--rtol", "1e-6", "1e-8", "--scipy"],
                       ["simulate", "simulate, PI", "scipy DOP853", "ratio   : scipy DOP853 / simulate", "table",
                        "ladder  : ", "matched : scipy DOP853 / simulate, PI"]),
    "bench_atlas.py": (["--grids", "1x2", "1x4", "--workers", "1", "--t-max", "0.5", "--repeat", "1"],
                       ["cost per run : dask, 1 worker", "where it goes : dask, 1 worker", "bit-identical"]),
    "bench_engine.py": (["--repeat", "1", "--t-end", "1.0"], ["ratio MuJoCo / simulate (viscous)"]),
    "bench_pole.py": (["--t-start", "1", "--t-long", "0.5", "--repeat", "1", "--euler-only"],
                      ["simulate ", "simulate, Euler angles only", "ratio   : simulate, Euler angles only / simulate",
                       "lambda drift", "min pi - theta"]),
}
NEEDS = {"bench_atlas.py": ("dask", "distributed"), "bench_engine.py": ("mujoco",)}
# not run here, with the reason: each is a study, not a timing, and has no small size
NOT_RUN = {
    "converge_engine.py": "a convergence study of the MuJoCo engine (minutes); its module is loaded",
    "mutation.py": "mutation testing in its own virtual environment with mutmut (hours); its --help is checked",
}


def test_every_benchmark_is_run_here_or_says_why_not():
    on_disk = {p.name for p in BENCH.glob("*.py")}
    assert on_disk == set(TINY) | set(NOT_RUN), on_disk ^ (set(TINY) | set(NOT_RUN))


def _run(args: list[str], cpu_limit: int = 900) -> subprocess.CompletedProcess:
    """Run a benchmark in a fresh interpreter from the repository root, its CPU time limited (not timed)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])),
               MPLBACKEND="Agg")
    return subprocess.run([sys.executable, *args], cwd=ROOT, env=env, capture_output=True, text=True,
                          preexec_fn=cpu_limited(cpu_limit, grace=0), check=False)


@pytest.mark.parametrize("name", sorted(TINY))
def test_benchmark_runs_at_a_tiny_size_and_prints_its_ratios(name):
    args, expected = TINY[name]
    missing = [m for m in NEEDS.get(name, ()) if importlib.util.find_spec(m) is None]
    if missing:
        pytest.skip(f"{name} needs {', '.join(missing)}")
    out = _run([str(BENCH / name), *args])
    assert out.returncode == 0, f"{name} failed:\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}"
    for text in expected:
        assert text in out.stdout, f"{name} printed no {text!r}:\n{out.stdout[-3000:]}"
    assert "Traceback" not in out.stderr


def test_peers_benchmark_says_how_to_install_a_missing_peer():
    out = _run([str(BENCH / "bench_peers.py"), "--t-end", "0.02", "--repeat", "1", "--rtol", "1e-6"])
    assert out.returncode == 0, out.stderr[-3000:]
    for peer, package in (("numbalsoda dop853", "numbalsoda"), ("diffrax Dopri8", "diffrax")):
        if importlib.util.find_spec(package) is None:
            assert f"skipped : {peer}" in out.stdout and f"pip install {package}" in out.stdout
        else:
            assert f"ratio   : {peer} / simulate" in out.stdout


def test_the_studies_not_run_here_still_load():
    if importlib.util.find_spec("mujoco") is not None:  # its imports and module-level set-up, not its study
        out = _run(["-c", "import runpy, sys; runpy.run_path(sys.argv[1], run_name='loaded')",
                    str(BENCH / "converge_engine.py")])
        assert out.returncode == 0, out.stderr[-2000:]
    out = _run([str(BENCH / "mutation.py"), "--help"])
    assert out.returncode == 0 and "usage" in out.stdout, out.stderr[-2000:]


def test_bench_peers_reads_the_time_at_an_error_off_the_runs_within_a_decade():
    """The matched-error reading of bench_peers.py: on runs that follow t = 2 e^(-1/8) exactly it returns
    that law's time, it ignores runs more than a decade away, and it says n/a with fewer than two runs."""
    spec = importlib.util.spec_from_file_location("bench_peers", BENCH / "bench_peers.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    law = [(e, 2.0 * e ** -0.125) for e in (1e-4, 2e-5, 5e-6, 1e-6, 1e-7)]
    t, used = bench.time_at_error([*law, (1e-12, 1e6)], 4e-6)  # the far run would bend the line
    assert used == 3 and t == pytest.approx(2.0 * 4e-6 ** -0.125, rel=1e-12)
    t, used = bench.time_at_error(law, 1e-10)
    assert used == 0 and math.isnan(t)
    steps = bench.ladder([1e-6, 1e-8, 1e-10, 1e-12])
    assert steps[0] == pytest.approx(1e-5) and steps[-1] == pytest.approx(10 ** -12.5) and len(steps) == 16
