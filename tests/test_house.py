"""House rules of the library's code that ruff does not check: no function in ``tippetop/`` is longer
than :data:`MAX_LINES` lines, but for an allow-list that can only shrink.

A function's length is counted from its ``def`` line to its last line (``end_lineno - lineno + 1`` of
the ast; decorators not counted) less the lines of its docstring, so that a numpydoc docstring, which
grows with the parameters, does not count against the code."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "tippetop"
MAX_LINES = 60

#: the functions allowed to be longer, as "path:qualified name". Each is in a module hashed
#: byte-for-byte into the cached data (book/_data/*.npz), so splitting it recomputes the data.
ALLOWED_LONG = {
    "tippetop/integrator.py:run",  # the compiled DOP853 loop with its events and dense output
}


def _docstring_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    first = node.body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        return first.end_lineno - first.lineno + 1
    return 0


def function_lengths(package: Path = PACKAGE) -> dict[str, int]:
    """"path:qualified name" -> lines without the docstring, for every function and method (nested ones
    too, as "outer.inner") of the modules below ``package``."""
    out: dict[str, int] = {}

    def visit(node: ast.AST, prefix: str, path: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                name = f"{prefix}{child.name}"
                out[f"{path}:{name}"] = child.end_lineno - child.lineno + 1 - _docstring_lines(child)
                visit(child, f"{name}.", path)
            elif isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.", path)
            else:
                visit(child, prefix, path)

    for file in sorted(package.rglob("*.py")):
        visit(ast.parse(file.read_text(encoding="utf-8")), "", file.relative_to(package.parent).as_posix())
    return out


def test_the_length_count_sees_nested_functions_and_methods_and_leaves_out_docstrings(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "m.py").write_text('def f():\n    """One\n    two."""\n    def g():\n        return 1\n    return g\n\n\n'
                              "class C:\n    @staticmethod\n    def h():\n        pass\n", encoding="utf-8")
    assert function_lengths(pkg) == {"pkg/m.py:f": 4, "pkg/m.py:f.g": 2, "pkg/m.py:C.h": 2}


def test_no_function_is_longer_than_60_lines_but_the_allowed_ones():
    lengths = function_lengths()
    long = {name: n for name, n in lengths.items() if n > MAX_LINES}
    new = sorted(f"{name} ({n} lines)" for name, n in long.items() if name not in ALLOWED_LONG)
    assert not new, f"functions longer than {MAX_LINES} lines (without the docstring): split them: {new}"


def test_the_allow_list_only_shrinks():
    """An allowed function that is gone or now short leaves the list, so that it cannot grow back."""
    lengths = function_lengths()
    stale = sorted(name for name in ALLOWED_LONG if lengths.get(name, 0) <= MAX_LINES)
    assert not stale, f"remove from ALLOWED_LONG (gone, or now at most {MAX_LINES} lines): {stale}"
