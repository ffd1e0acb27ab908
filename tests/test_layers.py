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


# ----------------------------------------------------------------- a figure never hides a computation
#: the modules that run the equations of motion; their functions named ``simulate*`` or ``integrate*``
#: are the simulators
RUNNERS = ("integrator", "dynamics", "engine", "vector_model", "rolling", "motion")
SIMULATOR_PREFIXES = ("simulate", "integrate")


def _key(path: Path, pkg: Path) -> str:
    """``dynamics`` for tippetop/dynamics.py, ``plotting/beyond`` for tippetop/plotting/beyond.py,
    ``plotting`` for tippetop/plotting/__init__.py."""
    rel = path.relative_to(pkg).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return "/".join(parts)


def _bindings(tree: ast.Module, path: Path, pkg: Path) -> dict[str, tuple[str, str | None]]:
    """Local name -> (module key, name in that module, or None for the module itself) of the
    tippetop imports of a source file (anywhere in it, also inside functions)."""
    package = list(path.relative_to(pkg).parts[:-1])  # the package the file is in, relative to tippetop/
    out: dict[str, tuple[str, str | None]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                mod = alias.name.split(".")
                if mod[0] == "tippetop" and (alias.asname or len(mod) == 1):
                    out[alias.asname or "tippetop"] = ("/".join(mod[1:]), None)  # "" is the package root
            continue
        if not isinstance(node, ast.ImportFrom):
            continue
        if node.level:
            if node.level - 1 > len(package):
                continue
            mod = package[: len(package) - (node.level - 1)] + (node.module.split(".") if node.module else [])
        elif node.module and node.module.split(".")[0] == "tippetop":
            mod = node.module.split(".")[1:]
        else:
            continue
        for alias in node.names:
            sub = pkg.joinpath(*mod, alias.name)
            is_module = sub.with_suffix(".py").exists() or (sub / "__init__.py").exists()
            out[alias.asname or alias.name] = ("/".join([*mod, alias.name]), None) if is_module else ("/".join(mod),
                                                                                                        alias.name)
    return out


def _definitions(tree: ast.Module) -> dict[str, ast.AST]:
    """The module-level functions and classes of a source file, by name."""
    return {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef)}


def _references(node: ast.AST, tree_defs: dict[str, ast.AST], binds: dict, key: str) -> set[tuple[str, str]]:
    """(module key, name) of every tippetop function or class a definition refers to (calls it, or passes
    it on, as ``delayed(run_point)`` does): local names, imported names and ``module.name``."""
    found = set()
    for sub in ast.walk(node):
        if isinstance(sub, ast.Name):
            if sub.id in binds and binds[sub.id][1] is not None:
                found.add(binds[sub.id])
            elif sub.id in tree_defs:
                found.add((key, sub.id))
        elif isinstance(sub, ast.Attribute) and isinstance(sub.value, ast.Name):
            target = binds.get(sub.value.id)
            if target is not None and target[1] is None:
                found.add((target[0], sub.attr))
    return found


def running_definitions(pkg: Path = PKG) -> dict[tuple[str, str], tuple[str, str]]:
    """(module key, name) -> the simulator it reaches, for every module-level function or class of
    ``pkg`` that runs a simulator, directly or through other functions of the package."""
    graph: dict[tuple[str, str], set[tuple[str, str]]] = {}
    for path in sorted(pkg.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        key, defs, binds = _key(path, pkg), _definitions(tree), _bindings(tree, path, pkg)
        for name, node in defs.items():
            graph[(key, name)] = _references(node, defs, binds, key) - {(key, name)}
        for star in (n for n in tree.body if isinstance(n, ast.ImportFrom) and n.module and n.names[0].name == "*"):
            source = pkg.joinpath(*[*path.relative_to(pkg).parts[:-1], *star.module.split(".")]).with_suffix(".py")
            for name in _definitions(ast.parse(source.read_text(encoding="utf-8"))):  # the root's re-exports
                graph.setdefault((key, name), set()).add(("/".join([*key.split("/"), star.module] if key else
                                                                    [star.module]), name))
    runs = {d: d for d in graph if d[0] in RUNNERS and d[1].startswith(SIMULATOR_PREFIXES)}
    changed = True
    while changed:
        changed = False
        for d, refs in graph.items():
            if d not in runs:
                hit = next((runs[r] for r in sorted(refs) if r in runs), None)
                if hit is not None:
                    runs[d] = hit
                    changed = True
    return runs


def figure_violations(pkg: Path = PKG) -> list[str]:
    """What in ``pkg/plotting/`` runs a simulation: a function (or class) that reaches a simulator,
    or a function or module imported from the modules that run the equations of motion (from those,
    a figure takes result types and constants only)."""
    runs = running_definitions(pkg)
    bad = []
    for path in sorted((pkg / "plotting").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        key = _key(path, pkg)
        for (mod, name), sim in sorted(runs.items()):
            if mod == key:
                bad.append(f"{key}.{name} runs {sim[0]}.{sim[1]}")
        for mod, name in sorted(set(_bindings(tree, path, pkg).values()), key=str):
            if mod.split("/")[0] not in RUNNERS:
                continue
            if name is None:
                bad.append(f"{key} imports the module {mod}")
                continue
            source = pkg / f"{mod}.py"
            node = _definitions(ast.parse(source.read_text(encoding="utf-8"))).get(name)
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                bad.append(f"{key} imports the function {mod}.{name}")
    return bad


def test_no_figure_runs_a_simulation():
    """A figure draws the results it is given: no function of ``tippetop/plotting/`` calls a simulator
    (``simulate``, ``simulate_until_inverted``, ``law_scan``, ... of the library, followed through every
    function of the package they call), and plotting imports no function of the modules that run the
    equations of motion (their result types and constants only). The runs and scans a figure draws are
    the library's (``tippetop.laws``, ``tippetop.atlas``, ``tippetop.oscillation``)."""
    assert figure_violations() == []


def test_the_simulation_checker_sees_runs():
    """The call graph finds runs through other modules and through names passed on rather than called,
    and a plotting module that ran one would be reported (else the test above would pass vacuously)."""
    runs = running_definitions()
    assert runs[("dynamics", "simulate")] == ("dynamics", "simulate")
    for reached in (("oscillation", "figure3_runs"), ("laws", "law_scan"), ("laws", "load_or_compute_scans"),
                    ("atlas", "sweep"), ("atlas", "run_point"), ("cache", "cached_run")):
        assert reached in runs, reached
    for pure in (("laws", "sampled_phases"), ("oscillation", "inversion_times"), ("period", "T_upp"),
                 ("dynamics", "Trajectory"), ("plotting/beyond", "figure_three_models")):
        assert pure not in runs, pure


def test_the_simulation_checker_fails_a_figure_that_runs(tmp_path):
    """A copy of the package with one figure that calls ``simulate`` (through a helper of its module)
    and one that imports a simulator fails the check, naming both."""
    import shutil

    copy = tmp_path / "tippetop"
    shutil.copytree(PKG, copy, ignore=shutil.ignore_patterns("__pycache__"))
    (copy / "plotting" / "bad.py").write_text(
        "import tippetop as tt\n\nfrom ..oscillation import figure3_runs\nfrom ..rolling import simulate_rolling\n\n\n"
        "def _runs():\n    return figure3_runs()\n\n\ndef figure():\n    return _runs()\n\n\n"
        "def other(top):\n    return tt.simulate_vector(top, 0.3, 0.1, 155.0, 1.0)\n", encoding="utf-8")
    found = figure_violations(copy)
    assert "plotting/bad.figure runs dynamics.simulate" in found
    assert "plotting/bad imports the function rolling.simulate_rolling" in found
    assert "plotting/bad.other runs vector_model.simulate_vector" in found  # through the package root
