"""Mutation testing of the numerical core: how many deliberate bugs does each module's own test file catch?

For each module of the numerical core (``tippetop/model.py``, ``integrals.py``, ``mett.py``,
``minimum.py``, ``period.py``, ``oscillation.py``) this runs mutmut 3 with only that module mutated and
only that module's tests selected: ``tests/test_<module>.py`` (which holds the checks added to kill
survivors). mutmut changes one thing at a
time (a constant, an operator, a comparison, a keyword argument, ...), runs the tests that cover the
changed function, and calls the mutant *killed* when a test fails, *survived* when all pass, *timeout*
when it ran past its CPU limit, *no tests* when no selected test calls the changed function. The score
printed is ``(killed + timeout) / (killed + survived + timeout + no tests)``: a mutant in code that no
test runs counts as not caught.

Each module runs in its own scratch project under ``benchmarks/results/mutation/<module>/`` (git-ignored):
a copy of ``tippetop/``, the selected test files and a ``pyproject.toml`` holding the mutmut settings, so
neither the repository's ``pyproject.toml`` nor its tree is touched, and mutmut's ``mutants/`` folder lives
there too. Hypothesis runs with a fixed seed and no example database, so a rerun tries the same examples, and
without shrinking (a failure is a kill as it stands).

Needs mutmut (``requirements-dev.txt``) in an environment that also has the project's requirements,
e.g. its own virtual environment (the mutants run with ``PYTHONPATH`` removed, so that mutmut's copy of
``tippetop`` is the one imported)::

    python -m venv .mutvenv && .mutvenv/bin/pip install -r requirements.txt -r requirements-dev.txt
    nice -n 19 .mutvenv/bin/python benchmarks/mutation.py model integrals potential
    nice -n 19 .mutvenv/bin/python benchmarks/mutation.py period --sample 4 --budget 1200

``--sample K`` runs only the mutants whose number within their function is 1 or 1 + a multiple of K
(a deterministic sample, the same on every run); ``--budget`` bounds each module's wall time (mutants
not run by then are reported as not checked). The run is slow (minutes per module on two cores) and is
not part of CI.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODULES = ("model", "integrals", "mett", "minimum", "period", "oscillation")
HELPERS = ("tops.py", "independent.py")  # test helpers imported by the test files
# mutmut's exit codes (mutmut.stats.status_by_exit_code)
STATUS = {1: "killed", 3: "killed", 0: "survived", 36: "timeout", -24: "timeout", 24: "timeout", 152: "timeout",
          255: "timeout", 33: "no tests", 5: "no tests", 34: "skipped", None: "not checked", -11: "segfault",
          -9: "segfault"}

# A failing Hypothesis test is a kill as soon as it fails: skip the shrinking (which can run past the
# mutant's time limit) and the example database (so a run does not depend on the runs before it).
HYPOTHESIS_PROFILE = """from hypothesis import Phase, settings

settings.register_profile("mutation", phases=[Phase.explicit, Phase.generate], database=None)
settings.load_profile("mutation")
"""


def _toml_list(values: list[str]) -> str:
    return "[" + ", ".join(json.dumps(v) for v in values) + "]"


def prepare(module: str, workdir: Path, timeout_multiplier: float) -> list[str]:
    """Lay out the scratch project for ``module``; return the test files selected."""
    if workdir.exists():
        shutil.rmtree(workdir)
    (workdir / "tests").mkdir(parents=True)
    shutil.copytree(ROOT / "tippetop", workdir / "tippetop", ignore=shutil.ignore_patterns("__pycache__"))
    tests = [f"tests/test_{module}.py"]
    for name in [t.removeprefix("tests/") for t in tests] + list(HELPERS):
        shutil.copy2(ROOT / "tests" / name, workdir / "tests" / name)
    (workdir / "tests" / "conftest.py").write_text(HYPOTHESIS_PROFILE, encoding="utf-8")
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    filterwarnings = project["tool"]["pytest"]["ini_options"].get("filterwarnings", [])
    (workdir / "pyproject.toml").write_text(
        "[tool.mutmut]\n"
        'source_paths = ["tippetop"]\n'
        f'only_mutate = ["tippetop/{module}.py"]\n'
        f"pytest_add_cli_args_test_selection = {_toml_list(tests)}\n"
        f'pytest_add_cli_args = ["-p", "no:cacheprovider", "--hypothesis-seed=0", "-q"]\n'
        f"timeout_multiplier = {timeout_multiplier}\n"
        "timeout_constant = 2.0\n"
        "use_git_change_detection = false\n\n"
        "[tool.pytest.ini_options]\n"
        f"filterwarnings = {_toml_list(filterwarnings)}\n",
        encoding="utf-8",
    )
    return tests


def mutant_names(module: str, workdir: Path) -> list[str]:
    """The names of the mutants mutmut generated for ``module`` (read from the mutated copy)."""
    text = (workdir / "mutants" / "tippetop" / f"{module}.py").read_text(encoding="utf-8")
    return sorted(set(re.findall(r"^\s*def (x\S*?__mutmut_\d+)\(", text, flags=re.MULTILINE)))


def results(module: str, workdir: Path) -> dict[str, int | None]:
    meta = workdir / "mutants" / "tippetop" / f"{module}.py.meta"
    if not meta.exists():
        return {}
    return json.loads(meta.read_text(encoding="utf-8"))["exit_code_by_key"]


def run_mutmut(args: list[str], workdir: Path, budget: float, log) -> bool:
    """Run mutmut in ``workdir`` at the lowest CPU priority; stop it (its whole process group) after
    ``budget`` seconds. Return True when it finished in time."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # mutmut puts mutants/ first on sys.path
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    mutmut = Path(sys.executable).with_name("mutmut")
    proc = subprocess.Popen(["nice", "-n", "19", str(mutmut), "run", *args], cwd=workdir, env=env,
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        proc.wait(timeout=budget)
        return True
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        return False


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("modules", nargs="*", default=list(MODULES), choices=MODULES, metavar="module",
                        help=f"modules to mutate (default: all of {', '.join(MODULES)})")
    parser.add_argument("--sample", type=int, default=1, metavar="K",
                        help="run mutant numbers 1, 1+K, 1+2K, ... of each function (default 1: all)")
    parser.add_argument("--budget", type=float, default=1800.0, help="wall seconds per module (default 1800)")
    parser.add_argument("--max-children", type=int, default=1, help="mutants run in parallel (default 1)")
    parser.add_argument("--timeout-multiplier", type=float, default=5.0,
                        help="a mutant's CPU limit is 2 x this x (its tests' clean time + 2 s) (default 5)")
    parser.add_argument("--workdir", type=Path, default=ROOT / "benchmarks" / "results" / "mutation")
    opts = parser.parse_args()

    summary = {}
    for module in opts.modules:
        workdir = opts.workdir / module
        tests = prepare(module, workdir, opts.timeout_multiplier)
        print(f"== tippetop/{module}.py against {' + '.join(tests)}", flush=True)
        start = time.monotonic()
        with open(workdir / "mutmut.log", "w", encoding="utf-8") as log:
            if opts.sample > 1:
                # a first call that only generates the mutants and collects the coverage: mutmut stops with
                # "nothing matches" for an unknown name (logged in mutmut.log), having run no mutant
                finished = run_mutmut([f"tippetop.{module}.no_such_function__mutmut_0"], workdir, opts.budget, log)
                names = [n for n in mutant_names(module, workdir)
                         if (int(n.rsplit("_", 1)[1]) - 1) % opts.sample == 0]
                pattern_args = [f"tippetop.{module}.{n}" for n in names]
                left = opts.budget - (time.monotonic() - start)
                finished = finished and run_mutmut(pattern_args, workdir, left, log)
            else:
                finished = run_mutmut([], workdir, opts.budget, log)
        seconds = time.monotonic() - start
        codes = results(module, workdir)
        if opts.sample > 1:
            wanted = {f"tippetop.{module}.{n}" for n in names}
            codes = {k: v for k, v in codes.items() if k in wanted}
        counts: dict[str, int] = {}
        for code in codes.values():
            status = STATUS.get(code, "suspicious")
            counts[status] = counts.get(status, 0) + 1
        killed, survived, timeout, untested = (counts.get(s, 0) for s in ("killed", "survived", "timeout", "no tests"))
        tried = killed + survived + timeout + untested  # a mutant in code no selected test runs is not caught
        score = (killed + timeout) / tried if tried else float("nan")
        survivors = sorted(k for k, v in codes.items() if STATUS.get(v) in ("survived", "no tests"))
        summary[module] = {"tests": tests, "mutants": len(codes), "counts": counts, "score": score,
                           "seconds": round(seconds), "finished": finished, "sample": opts.sample,
                           "survivors": survivors}
        print(f"   {len(codes)} mutants{f' (sample 1 in {opts.sample})' if opts.sample > 1 else ''}: "
              + ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
              + f"; score {100 * score:.1f} %; {seconds:.0f} s" + ("" if finished else " (budget reached)"),
              flush=True)
        for name in survivors:
            print(f"   {STATUS.get(codes[name])}: {name}")
        (workdir / "summary.json").write_text(json.dumps(summary[module], indent=1), encoding="utf-8")

    print("\n| module | tests | mutants | killed | timeout | survived | no tests | not run | score | time |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for module, s in summary.items():
        c = s["counts"]
        other = s["mutants"] - sum(c.get(k, 0) for k in ("killed", "survived", "timeout", "no tests"))
        sample = f" (1 in {s['sample']})" if s["sample"] > 1 else ""
        print(f"| {module} | {', '.join(Path(t).name for t in s['tests'])} | {s['mutants']}{sample}"
              f" | {c.get('killed', 0)} | {c.get('timeout', 0)} | {c.get('survived', 0)} | {c.get('no tests', 0)}"
              f" | {other}"
              f" | {100 * s['score']:.1f} % | {s['seconds']} s |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
