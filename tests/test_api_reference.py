"""The API reference (book/api/: an index page and one page per module) covers every public name: each
module's page lists exactly its ``__all__`` in the summary table and documents each; every module of the
package with an ``__all__`` has its page, in the toc; every name of the top-level namespace is documented
on its defining module's page (the site's ``tippetop.X`` alias points there). And the docstring escaping
and plain-text maths of _ext/tippetop_api.py, and (on the built site) no value shown as an object's repr."""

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
API = ROOT / "book" / "api"
PAGE_FILES = sorted(API.glob("*.md"))
BLOCKS = [(path, block) for path in PAGE_FILES
          for block in re.findall(r"```\{eval-rst\}\n(.*?)```", path.read_text(encoding="utf-8"), re.DOTALL)]
TOC = (ROOT / "_toc.yml").read_text()


def sections() -> dict[str, tuple[list[str], list[str]]]:
    """module -> (names of its autosummary table, names given an auto* directive)."""
    out = {}
    for _path, block in BLOCKS:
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


def test_every_page_is_in_the_toc():
    assert not (ROOT / "book" / "api.md").exists(), "the API reference is book/api/, one page per module"
    assert "file: book/api/index" in TOC
    for path in PAGE_FILES:
        assert f"file: book/api/{path.stem}\n" in TOC, f"{path.name} is not in _toc.yml (run .ci/api-page.py)"


def test_one_module_per_page():
    """Each module page documents one module, named in its title; the index lists every page."""
    index = (API / "index.md").read_text(encoding="utf-8")
    for path, block in BLOCKS:
        modules = re.findall(r"^\.\. automodule:: (\S+)", block, re.MULTILINE)
        assert len(modules) <= 1, f"{path.name} documents {modules}"
        if modules:
            assert f"`{modules[0]}`" in path.read_text(encoding="utf-8").splitlines()[1], path.name
            assert f"{{doc}}`{path.stem}`" in index, f"the index does not list {path.name}"


@pytest.mark.parametrize("modname", MODULES)
def test_every_module_with_public_names_has_its_section(modname):
    mod = importlib.import_module(modname)
    if not hasattr(mod, "__all__"):
        pytest.skip(f"{modname} has no __all__")
    assert modname in SECTIONS, f"book/api/ has no page for {modname} (run .venv/bin/python .ci/api-page.py)"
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


def test_prose_maths():
    sys.path.insert(0, str(ROOT / "_ext"))
    from tippetop_api import prose_maths

    assert prose_maths("sqrt(d(1))/(R(1-alpha)) and omega3 <= 5") == "√(d(1))/(R(1-α)) and ω₃ ≤ 5"
    assert prose_maths("theta_dot, E~ and z^2 -> 0") == "θ̇, Ẽ and z² → 0"
    # literals, roles and the name of a parameter's definition are left as the code spells them
    assert prose_maths("``alpha`` and :func:`mu`") == "``alpha`` and :func:`mu`"
    assert prose_maths("mu : float") == "mu : float"
    assert prose_maths("    theta0 : float, the angle theta") == "    theta0 : float, the angle θ"
    assert prose_maths("lambda_thres and theta0") == "lambda_thres and theta0"


def test_no_value_is_shown_as_an_object_repr():
    """On the built site no API page shows a value as ``<module.Class object>`` (SYM = <...Symbols object>)."""
    from site_helpers import site_dir

    pages = sorted((site_dir() / "book" / "api").glob("*.html"))
    assert len(pages) >= 25
    reprs = {p.name: m for p in pages
             for m in re.findall(r"&lt;[\w.]+(?:</span> <span class=\"pre\">)?\s*object(?:\s+at\s+0x[0-9a-f]+)?&gt;",
                                 p.read_text(encoding="utf-8"))}
    assert not reprs, reprs
