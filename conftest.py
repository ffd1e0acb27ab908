"""Hand every MyST text notebook in book/ to nbval, with no conversion step on disk.

nbval collects ``.ipynb`` files and reads them with ``nbformat.read``; here the book's ``.md``
notebooks (those with a jupytext header) are collected too, and read through jupytext. The
options in pyproject.toml run nbval in lax mode (a cell fails when it raises, e.g. a failing
``assert``; stored outputs are not compared, as text notebooks have none) in this environment.
"""

from __future__ import annotations

import os
from pathlib import Path

import jupytext
import nbformat
import nbval.plugin

BOOK = Path(__file__).parent / "book"

# matplotlib's font cache holds absolute paths into the environment that wrote it: a cache left in
# ~/.cache/matplotlib by an environment since deleted makes every kernel print findfont warnings. The
# tests (and the kernels and JupyterLab they start) keep the cache in this checkout's .venv, which
# README command 1 uses too, so it lives and dies with the environment it describes.
if (Path(__file__).parent / ".venv").is_dir():
    os.environ.setdefault("MPLCONFIGDIR", str(Path(__file__).parent / ".venv" / "mplconfig"))


class _NbformatWithJupytext:
    """``nbformat`` as nbval sees it, but reading ``.md`` notebooks through jupytext."""

    def __getattr__(self, name):
        return getattr(nbformat, name)

    @staticmethod
    def read(path, as_version=4, **kwargs):
        if str(path).endswith(".md"):
            return jupytext.read(path, as_version=as_version)
        return nbformat.read(path, as_version=as_version, **kwargs)


nbval.plugin.nbformat = _NbformatWithJupytext()


def _is_text_notebook(path: Path) -> bool:
    if path.suffix != ".md" or BOOK not in path.parents:
        return False
    head = path.read_text(encoding="utf-8")[:600]
    return head.startswith("---") and "jupytext:" in head and "kernelspec:" in head


def pytest_collect_file(file_path: Path, parent):
    opt = parent.config.option
    if (opt.nbval or opt.nbval_lax) and _is_text_notebook(file_path):
        return nbval.plugin.IPyNbFile.from_parent(parent, path=file_path)
    return None


LAST_NOTEBOOKS = ("ledger.md",)  # pages that render what the other chapters' checks recorded


# Test files by what they need; every chapter (nbval) is slow too. `pytest -m "not slow"` runs the fast library tests.
BROWSER_FILES = {"test_site.py", "test_reading.py", "test_site_ledger.py", "test_site_live.py", "test_jupyterlab.py",
                 "test_pdf.py"}
DASK_FILES = {"test_atlas_dask.py"}
SLOW_FILES = BROWSER_FILES | DASK_FILES | {"test_bad_input.py", "test_benchmarks.py", "test_engine.py", "test_atlas.py",
                                           "test_beyond.py", "test_packaging.py", "test_coulomb.py", "test_faults.py",
                                           "test_top3d.py", "test_requirements.py"}


def _mark(items) -> None:
    import pytest

    for it in items:
        name = Path(str(it.fspath)).name
        if BOOK in Path(str(it.fspath)).parents or name in SLOW_FILES:
            it.add_marker(pytest.mark.slow)
        if name in BROWSER_FILES:
            it.add_marker(pytest.mark.browser)
        if name in DASK_FILES:
            it.add_marker(pytest.mark.dask)


def pytest_collection_modifyitems(session, config, items):
    """Mark the slow, browser and Dask tests; run the ledger page after every other chapter, as the book build
    reads it last (_ext/tippetop_ledger.py)."""
    _mark(items)
    last = [it for it in items if Path(str(it.fspath)).name in LAST_NOTEBOOKS and BOOK in Path(str(it.fspath)).parents]
    if last:
        items[:] = [it for it in items if it not in last] + last
