"""The library, tests, benchmarks, the site's extensions and the CI scripts are ruff clean (the house style),
checked with the pinned ruff."""

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_clean():
    ruff = shutil.which("ruff", path=str(Path(sys.executable).parent)) or shutil.which("ruff")
    assert ruff, "ruff is pinned in requirements.txt; install the requirements first"
    r = subprocess.run([ruff, "check", "--output-format", "concise", "tippetop", "tests", "benchmarks", "_ext", ".ci", "conftest.py"],
                       cwd=ROOT, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stdout + r.stderr
