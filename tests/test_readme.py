"""The README is true: its example prints what it says, and its layout table names every module of the library."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")


def test_example_prints_what_the_readme_says():
    """The ```python block of "An example", run in a fresh interpreter, prints the ```text block under it."""
    section = README.split("## An example", 1)[1].split("\n## ", 1)[0]
    code, shown = re.findall(r"```(?:python|text)\n(.*?)```", section, flags=re.DOTALL)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True).stdout
    assert out == shown


def _modules_in_table() -> set[str]:
    """The module names (``name.py``) and subpackages (``name/``) in the first column of the layout table."""
    section = README.split("## Where things are", 1)[1].split("\n## ", 1)[0]
    first_cells = re.findall(r"^\| (`tippetop/[^|]*)\|", section, flags=re.MULTILINE)
    return {name for cell in first_cells for name, _ in re.findall(r"(\w+)(\.py|/)", cell.replace("tippetop/", "", 1))}


def test_layout_table_names_every_module():
    """Every public module and subpackage of tippetop/ is in the table, and the table names no other."""
    pkg = ROOT / "tippetop"
    actual = {p.stem for p in pkg.glob("*.py") if not p.name.startswith("_")}
    actual |= {p.name for p in pkg.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert _modules_in_table() == actual
