"""pyproject.toml lists what the package imports: ``dependencies`` is what ``import tippetop`` and the
computing modules need, and each module that needs more has its extra (``engine``, ``atlas``,
``plotting``, ``widgets``, ``book``; ``cluster`` for a Dask backend of the atlas). Read from the source
with ``ast`` (as tests/test_layers.py reads the layers), nothing is installed: a new import without its
distribution in pyproject.toml fails here. (The install itself was tried in a clean venv by hand; see
the commit that added this file.)"""

from __future__ import annotations

import ast
import re
import sys
import tomllib
from pathlib import Path

import pytest
from test_layers import PKG, SOURCES, _imports, _unit

ROOT = PKG.parent
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]

#: the distribution that provides each third-party top-level module the package imports
DISTRIBUTION = {
    "numpy": "numpy", "scipy": "scipy", "sympy": "sympy", "numba": "numba", "matplotlib": "matplotlib",
    "ipywidgets": "ipywidgets", "PIL": "pillow", "joblib": "joblib", "tqdm": "tqdm", "mujoco": "mujoco",
    "yaml": "pyyaml", "IPython": "ipython", "myst_nb": "myst-nb",
}

#: the extra of each unit (top-level module or subpackage) that needs more than ``dependencies``
EXTRA_OF = {"engine": "engine", "atlas": "atlas", "laws": "atlas", "plotting": "plotting", "widgets": "widgets",
            "ledger": "book", "notebook": "book"}


def _name(requirement: str) -> tuple[str, set[str]]:
    """(distribution name, its extras) of a requirement string such as ``tippetop[atlas]`` or ``numpy>=2``."""
    m = re.fullmatch(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)\s*(?:\[([^\]]*)\])?\s*([<>=!~;].*)?", requirement)
    assert m, f"cannot read the requirement {requirement!r}"
    extras = {e.strip() for e in (m.group(2) or "").split(",") if e.strip()}
    return m.group(1).lower().replace("_", "-"), extras


def _given(extra: str | None) -> set[str]:
    """The distributions ``pip install tippetop[extra]`` brings (``dependencies`` for None), self-references
    such as ``tippetop[atlas]`` followed."""
    out, todo, seen = set(), [None] if extra is None else [None, extra], set()
    while todo:
        e = todo.pop()
        if e in seen:
            continue
        seen.add(e)
        reqs = PROJECT["dependencies"] if e is None else PROJECT.get("optional-dependencies", {}).get(e)
        assert reqs is not None, f"pyproject.toml has no extra {e!r}"
        for r in reqs:
            name, extras = _name(r)
            if name == PROJECT["name"]:
                todo.extend(extras)
            else:
                out.add(name)
    return out


def _third_party(path: Path) -> dict[str, bool]:
    """The third-party top-level modules a source file imports (anywhere, also inside functions), each with
    True if the import is optional: inside a ``try`` whose ImportError handler goes on without it (does not
    raise; ``engine``'s handler re-raises with a clearer message, so MuJoCo is needed there)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    optional_nodes = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Try) and any(
                h.type is not None and "ImportError" in ast.unparse(h.type)
                and not any(isinstance(n, ast.Raise) for n in ast.walk(h)) for h in node.handlers):
            optional_nodes.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    found: dict[str, bool] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            names = [node.module]
        else:
            continue
        for n in names:
            top = n.split(".")[0]
            if top != "tippetop" and top not in sys.stdlib_module_names and top != "__future__":
                found[top] = found.get(top, True) and id(node) in optional_nodes
    return found


ROOT_INIT = PKG / "__init__.py"
FILES = [*SOURCES, ROOT_INIT]


def _unit_of(path: Path) -> str:
    return "__init__" if path == ROOT_INIT else _unit(path)


def _closure(unit: str) -> set[str]:
    """The units importing ``unit`` loads (its own imports, transitively), with the package root, which
    every ``import tippetop.x`` runs first."""
    files_of = {}
    for p in FILES:
        files_of.setdefault(_unit_of(p), []).append(p)
    seen, todo = set(), [unit, "__init__"]
    while todo:
        u = todo.pop()
        if u in seen or u not in files_of:
            continue
        seen.add(u)
        for p in files_of[u]:
            todo.extend(_imports(p))
    return seen


def _needs(unit: str) -> set[str]:
    """The distributions a unit's code needs: every non-optional third-party import of every file in its closure."""
    closure = _closure(unit)
    return {DISTRIBUTION[m] for p in FILES if _unit_of(p) in closure
            for m, optional in _third_party(p).items() if not optional}


UNITS = sorted({_unit_of(p) for p in FILES})


def test_every_imported_module_has_a_distribution():
    unknown = {m: str(p.relative_to(PKG)) for p in FILES for m in _third_party(p) if m not in DISTRIBUTION}
    assert not unknown, (f"new third-party imports {unknown}: add each to DISTRIBUTION here and to pyproject.toml "
                         "(dependencies, or the extra of its module)")


@pytest.mark.parametrize("unit", UNITS)
def test_pyproject_gives_each_module_what_it_imports(unit):
    extra = EXTRA_OF.get(unit)
    missing = _needs(unit) - _given(extra)
    where = f"the extra {extra!r}" if extra else "dependencies"
    assert not missing, f"tippetop.{unit} imports {sorted(missing)}, which {where} of pyproject.toml does not list"


def test_dependencies_are_only_what_the_modules_without_an_extra_need():
    """Nothing in ``dependencies`` that only an extra's module uses (``import tippetop`` stays light to install)."""
    core_needs = set().union(*(_needs(u) for u in UNITS if u not in EXTRA_OF))
    assert _given(None) == core_needs, f"dependencies {sorted(_given(None))}, the core imports {sorted(core_needs)}"


def test_every_extra_is_needed_and_the_cluster_extra_brings_dask():
    extras = set(PROJECT["optional-dependencies"])
    assert set(EXTRA_OF.values()) | {"cluster", "all"} == extras
    for unit, extra in EXTRA_OF.items():
        assert _needs(unit) - _given(None), f"the extra {extra!r} adds nothing tippetop.{unit} needs"
    # joblib's dask backend (tippetop.atlas on a cluster, tests/test_atlas_dask.py) needs dask.distributed,
    # which no module imports by name: the backend is chosen by a string
    assert {"dask", "distributed"} | _given("atlas") <= _given("cluster")
    assert _given("all") == set().union(*(_given(e) for e in extras - {"all"}))


def test_the_checker_sees_imports():
    """The readers find what they police (else the tests above would pass vacuously)."""
    assert _third_party(PKG / "engine.py") == {"mujoco": False, "numpy": False}
    assert _third_party(PKG / "ledger.py") == {"yaml": False}  # an import inside a function counts
    assert _third_party(PKG / "plotting" / "__init__.py")["IPython"] is True  # in try/except ImportError
    assert "atlas" in _closure("plotting") and "joblib" in _needs("plotting")
    assert _needs("widgets") >= {"ipywidgets", "matplotlib", "pillow"}
    assert _name("tippetop[engine, book]") == ("tippetop", {"engine", "book"})
    assert _name("numpy>=2.0") == ("numpy", set())


# ----------------------------------------------------------------- the module mett and the function potential


def test_mett_is_the_module_and_potential_is_its_function():
    """``tippetop.mett`` is the module of the METT (by every form of import); ``tippetop.potential`` is
    the function V, the same object as ``tippetop.mett.potential``, not a module."""
    import importlib
    import types

    import numpy as np

    import tippetop as tt
    import tippetop.mett as m

    assert isinstance(m, types.ModuleType) and m is sys.modules["tippetop.mett"]
    assert m is tt.mett and m is importlib.import_module("tippetop.mett")
    from tippetop import mett

    assert mett is m
    assert callable(tt.potential) and not isinstance(tt.potential, types.ModuleType)
    assert tt.potential is m.potential and tt.potential.__module__ == "tippetop.mett"
    from tippetop.mett import potential as V
    from tippetop.mett import z_min

    assert V is tt.potential and z_min is tt.z_min is m.z_min
    top = tt.TippeTop.example1()
    lam = 2.0 * top.lambda_thres
    assert np.isfinite(tt.potential(top, 0.3, 0.0, lam))
    assert "tippetop.potential" not in sys.modules  # no module of that name: the name is the function's alone


def test_no_name_of_the_package_hides_its_module():
    """Every submodule of tippetop is what its name in the package gives (a function named like its module
    would hide the module, and fail here)."""
    import importlib
    import pkgutil
    import types

    import tippetop as tt

    hidden = set()
    for info in pkgutil.iter_modules(tt.__path__):
        module = importlib.import_module(f"tippetop.{info.name}")
        value = getattr(tt, info.name)
        if value is not module:
            assert not isinstance(value, types.ModuleType), f"tippetop.{info.name} is another module"
            hidden.add(info.name)
    assert hidden == set()
