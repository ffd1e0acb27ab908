"""Data flows one way through the library, in the layers of ``tippetop._LAYERS`` (lowest first): no
module imports one of a higher layer, so the equations never depend on a figure and a figure never
hides a computation. The table is read from the source with ``ast`` (nothing is imported), and the
prose copies of it, in the package docstring and CONTRIBUTING.md, must spell the same layers."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "tippetop"
CONTRIBUTING = PKG.parent / "CONTRIBUTING.md"


def _layer_table() -> tuple[tuple[str, ...], ...]:
    """``tippetop._LAYERS``, read from ``tippetop/__init__.py`` without importing it."""
    tree = ast.parse((PKG / "__init__.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "_LAYERS" for t in node.targets):
            return ast.literal_eval(node.value)
    raise AssertionError("tippetop/__init__.py defines no _LAYERS")


TABLE = _layer_table()
# the layer of each module or subpackage, lowest first; a module may import its own layer or lower
LAYERS = {unit: k for k, layer in enumerate(TABLE) for unit in layer}


def layer_prose(table=TABLE) -> str:
    """The layers as the prose writes them: "a, b -> c -> ...", lowest first."""
    return " -> ".join(", ".join(layer) for layer in table)


def _flat(text: str) -> str:
    return re.sub(r"\s+", " ", text)


def _unit(path: Path) -> str:
    """The top-level module or subpackage of tippetop a source file belongs to."""
    rel = path.relative_to(PKG)
    return rel.parts[0].removesuffix(".py")


def _imports(path: Path) -> set[str]:
    """The tippetop units a source file imports (relative or absolute imports)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    depth = len(path.relative_to(PKG).parts) - 1  # 0 for tippetop/x.py, 1 for tippetop/sub/x.py
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                if node.level - 1 > depth:
                    continue
                base = list(path.relative_to(PKG).parts[: depth - (node.level - 1)])
                parts = base + (node.module.split(".") if node.module else [])
                if parts:
                    found.add(parts[0])
                else:  # "from . import x" at the top level
                    found.update(alias.name for alias in node.names)
            elif node.module and node.module.split(".")[0] == "tippetop":
                mod = node.module.split(".")
                found.add(mod[1] if len(mod) > 1 else "__init__")
        elif isinstance(node, ast.Import):
            for alias in node.names:
                mod = alias.name.split(".")
                if mod[0] == "tippetop" and len(mod) > 1:
                    found.add(mod[1])
    return found


SOURCES = sorted(p for p in PKG.rglob("*.py") if p.name != "__init__.py" or p.parent != PKG)


def test_the_layer_table_names_each_unit_once():
    units = [u for layer in TABLE for u in layer]
    assert len(units) == len(set(units)), f"named twice: {sorted(u for u in set(units) if units.count(u) > 1)}"
    assert len(TABLE) >= 6 and LAYERS["model"] < LAYERS["dynamics"] < LAYERS["atlas"] < LAYERS["widgets"]


@pytest.mark.parametrize("where", ["tippetop/__init__.py", "CONTRIBUTING.md"])
def test_the_prose_spells_the_layers_of_the_table(where):
    """The package docstring and CONTRIBUTING.md write the layers out; each must be the table's, in its
    order (paste the line of the message to fix it)."""
    if where == "CONTRIBUTING.md":
        text = CONTRIBUTING.read_text(encoding="utf-8")
    else:
        text = ast.get_docstring(ast.parse((PKG / "__init__.py").read_text(encoding="utf-8"))) or ""
    assert layer_prose() in _flat(text), f"{where} must spell the layers as: {layer_prose()}"


def test_layer_prose_tells_tables_apart():
    """The prose comparison would fail for a table with a module moved to another layer."""
    moved = tuple(tuple(u for u in layer if u != "engine") for layer in TABLE[:4]) + (TABLE[4] + ("engine",),) + TABLE[5:]
    assert layer_prose(moved) != layer_prose()
    assert layer_prose(moved) not in _flat(ast.get_docstring(ast.parse((PKG / "__init__.py").read_text(encoding="utf-8"))))


def test_every_unit_has_a_layer():
    units = {_unit(p) for p in SOURCES}
    assert units == set(LAYERS), f"give these a layer: {sorted(units - set(LAYERS))}; gone: {sorted(set(LAYERS) - units)}"


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(PKG)))
def test_imports_only_go_down(path):
    unit = _unit(path)
    higher = {u for u in _imports(path) - {unit} if u in LAYERS and LAYERS[u] > LAYERS[unit]}
    assert not higher, f"{path.relative_to(PKG)} (layer {LAYERS[unit]}) imports higher layers: " + ", ".join(
        f"{u} ({LAYERS[u]})" for u in sorted(higher))


def test_the_checker_sees_imports():
    """The parser finds the imports it polices (else every test above would pass vacuously)."""
    assert {"model", "integrals", "mett"} <= _imports(PKG / "minimum.py")
    assert "plotting" in _imports(PKG / "widgets" / "minimum.py")
    assert "dynamics" in _imports(PKG / "atlas.py")


def test_the_package_root_imports_only_the_computing_layers():
    """``import tippetop`` star-imports the library up to the oscillation layer; the sweeps
    (atlas), figures (plotting) and widgets are reached lazily or by their own import, so the
    root never loads matplotlib or joblib."""
    root = _imports(PKG / "__init__.py") - {"__init__"}
    assert root, "the checker found no imports in tippetop/__init__.py"
    eager = {u for u in root if u in LAYERS and LAYERS[u] >= LAYERS["atlas"]}
    assert not eager, f"tippetop/__init__.py imports {sorted(eager)} eagerly; make them lazy (module __getattr__)"


def test_import_tippetop_loads_neither_matplotlib_nor_joblib():
    import subprocess
    import sys

    code = "import sys, tippetop; print(sorted(m for m in ('matplotlib', 'joblib') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout + out.stderr


def test_mett_imports_no_run_code():
    """The potential is a function of (z, D, lambda) alone: the run diagnostics that take a Trajectory
    live in ``diagnostics``, so ``mett`` imports only the model, the integrals and the checks."""
    assert _imports(PKG / "mett.py") <= {"model", "integrals", "validate"}
    assert "dynamics" in _imports(PKG / "diagnostics.py")


def _imports_sympy(path: Path) -> bool:
    """True if the source file imports SymPy anywhere (also inside a function)."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
            [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else [])
        if any(n.split(".")[0] == "sympy" for n in names):
            return True
    return False


def test_only_the_symbolic_package_uses_sympy():
    """SymPy derivations live in ``tippetop/symbolic/``: no other module imports SymPy (not even inside
    a function), so the computing layers never depend on it and ``import tippetop`` does not load it."""
    users = sorted(str(p.relative_to(PKG)) for p in SOURCES if _unit(p) != "symbolic" and _imports_sympy(p))
    assert not users, f"move the SymPy code of {users} to tippetop/symbolic/<topic>.py"
    assert _imports_sympy(PKG / "symbolic" / "oscillation.py")  # the checker sees a SymPy import
