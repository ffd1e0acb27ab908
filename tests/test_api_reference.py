"""The API reference chapter (book/api.md) covers every public name: each module's section lists exactly
its ``__all__`` in the summary table and documents each; every module of the package with an ``__all__``
has a section; every name of the top-level namespace is documented in its defining module's section (the
site's ``tippetop.X`` alias points there). And the docstring escaping of _ext/tippetop_api.py."""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import sys
from pathlib import Path

import pytest

import tippetop

ROOT = Path(__file__).resolve().parent.parent
PAGE = (ROOT / "book" / "api.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"```\{eval-rst\}\n(.*?)```", PAGE, re.DOTALL)


def sections() -> dict[str, tuple[list[str], list[str]]]:
    """module -> (names of its autosummary table, names given an auto* directive)."""
    out = {}
    for block in BLOCKS:
        m = re.search(r"^\.\. automodule:: (\S+)", block, re.MULTILINE)
        if not m:
            continue
        table = re.search(r"\.\. autosummary::\n(?:   :\S+:.*\n)*\n((?:   \S+\n)+)", block)
        listed = table.group(1).split() if table else []
        documented = re.findall(r"^\.\. auto(?:function|class|exception|data):: (\S+)", block, re.MULTILINE)
        out[m.group(1)] = (listed, documented)
    return out


SECTIONS = sections()
MODULES = sorted(name for _, name, _ in pkgutil.walk_packages(tippetop.__path__, "tippetop."))


def test_page_is_in_the_toc():
    assert "file: book/api" in (ROOT / "_toc.yml").read_text()


@pytest.mark.parametrize("modname", MODULES)
def test_every_module_with_public_names_has_its_section(modname):
    mod = importlib.import_module(modname)
    if not hasattr(mod, "__all__"):
        pytest.skip(f"{modname} has no __all__")
    assert modname in SECTIONS, f"book/api.md has no section for {modname} (run .venv/bin/python .ci/api-page.py)"
    listed, documented = SECTIONS[modname]
    assert listed == list(mod.__all__), f"{modname}: the summary table must list __all__ in order (.ci/api-page.py)"
    assert set(mod.__all__) <= set(documented)


def test_every_top_level_name_is_documented_where_it_is_defined():
    missing = []
    for name in dir(tippetop):
        obj = getattr(tippetop, name)
        if name.startswith("_") or inspect.ismodule(obj):
            continue
        module = getattr(obj, "__module__", None)
        if module is None or not module.startswith("tippetop"):  # constants: documented in the module exporting them
            assert any(name in doc for _, doc in SECTIONS.values()), name
            continue
        if name not in SECTIONS.get(module, ([], []))[1]:
            missing.append(f"{name} ({module})")
    assert not missing, missing


def test_the_checker_sees_sections():
    """The parser finds what it polices (else the tests above would pass vacuously)."""
    assert len(SECTIONS) >= 25
    assert "simulate" in SECTIONS["tippetop.dynamics"][0]
    assert "DOP853" in SECTIONS["tippetop.integrator"][1]


def test_escape_prose():
    sys.path.insert(0, str(ROOT / "_ext"))
    from tippetop_api import escape_prose

    assert escape_prose("|D - D0| < delta_+ and delta_-") == r"\|D - D0\| < delta\_+ and delta\_-"
    assert escape_prose("theta_dot and ``a|b_`` and :func:`x_` and `y|z`") == "theta_dot and ``a|b_`` and :func:`x_` and `y|z`"
    assert escape_prose("E~ (E_)") == r"E~ (E\_)"
    # the paper's labels in parentheses become its printed numbers; "Fig. 3 (quadplot)" keeps one "Fig. 3"
    assert escape_prose("g_n, eq. (equ_for_g_n)") == "g_n, eq. :paper:`equ_for_g_n`"
    assert escape_prose("Fig. 3 (quadplot) of the paper") == "Fig. 3 of the paper"
