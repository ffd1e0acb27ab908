"""House rules of the library's code that ruff does not check: no function in ``tippetop/`` is longer
than :data:`MAX_LINES` lines, and every public callable has its numpydoc sections, each but for an
allow-list that can only shrink.

A function's length is counted from its ``def`` line to its last line (``end_lineno - lineno + 1`` of
the ast; decorators not counted) less the lines of its docstring, so that a numpydoc docstring, which
grows with the parameters, does not count against the code, and less the functions nested in it (with
their decorators), which are counted by themselves: a closure's factory is as long as its own code.

A public callable is a function or class of a module's ``__all__`` defined in that module, and each
public method (staticmethod and classmethod included) of such a class. It has a ``Parameters``
section naming exactly its parameters (but ``self``, ``cls`` and those starting with ``_``) when it
takes any, and a function has a ``Returns`` (or ``Yields``) section unless its return annotation is
None."""

from __future__ import annotations

import ast
import enum
import importlib
import inspect
import pkgutil
import re
import types
from pathlib import Path

import tippetop

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "tippetop"
MAX_LINES = 60

#: the functions allowed to be longer, as "path:qualified name" (none: a new one needs a reason here)
ALLOWED_LONG: set[str] = set()


def _docstring_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    first = node.body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        return first.end_lineno - first.lineno + 1
    return 0


def _nested_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """Lines of the functions defined in ``node`` but not inside another of them (decorators included)."""
    n, todo = 0, list(ast.iter_child_nodes(node))
    while todo:
        child = todo.pop()
        if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
            n += child.end_lineno - min([child.lineno] + [d.lineno for d in child.decorator_list]) + 1
        else:
            todo.extend(ast.iter_child_nodes(child))
    return n


def function_lengths(package: Path = PACKAGE) -> dict[str, int]:
    """"path:qualified name" -> lines without the docstring, for every function and method (nested ones
    too, as "outer.inner") of the modules below ``package``."""
    out: dict[str, int] = {}

    def visit(node: ast.AST, prefix: str, path: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                name = f"{prefix}{child.name}"
                out[f"{path}:{name}"] = (child.end_lineno - child.lineno + 1 - _docstring_lines(child)
                                          - _nested_lines(child))
                visit(child, f"{name}.", path)
            elif isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.", path)
            else:
                visit(child, prefix, path)

    for file in sorted(package.rglob("*.py")):
        visit(ast.parse(file.read_text(encoding="utf-8")), "", file.relative_to(package.parent).as_posix())
    return out


def test_the_length_count_sees_nested_functions_and_methods_and_leaves_out_docstrings(tmp_path):
    """f's four lines less its docstring's two less g's two (g counts for itself), and g's two."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "m.py").write_text('def f():\n    """One\n    two."""\n    def g():\n        return 1\n    return g\n\n\n'
                              "class C:\n    @staticmethod\n    def h():\n        pass\n", encoding="utf-8")
    assert function_lengths(pkg) == {"pkg/m.py:f": 2, "pkg/m.py:f.g": 2, "pkg/m.py:C.h": 2}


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


# ----------------------------------------------------------------------------- numpydoc sections
#: the modules (a name covers its submodules) whose public callables may still lack a section; a
#: module leaves the list when it is done, so that it cannot lose a section again
ALLOWED_UNDOCUMENTED: tuple[str, ...] = ()
SECTION = re.compile(r"^(Parameters|Returns|Yields|Raises|Attributes|Other Parameters|See Also|Notes|Examples|References)\n-{3,}$",
                     re.MULTILINE)


def public_callables(module: types.ModuleType) -> list[tuple[str, object, object]]:
    """(qualified name, callable, its function) of the module's public functions, classes (the function
    is the class) and the public methods of those classes."""
    out = []
    for name in getattr(module, "__all__", []):
        obj = getattr(module, name)
        if getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isclass(obj):
            out.append((f"{module.__name__}.{name}", obj, obj))
            for mname, member in vars(obj).items():
                if mname.startswith("_"):
                    continue
                if isinstance(member, staticmethod | classmethod):
                    out.append((f"{module.__name__}.{name}.{mname}", getattr(obj, mname), member.__func__))
                elif inspect.isfunction(member):
                    out.append((f"{module.__name__}.{name}.{mname}", member, member))
        elif inspect.isfunction(obj):
            out.append((f"{module.__name__}.{name}", obj, obj))
    return out


def _sections(doc: str) -> dict[str, str]:
    """Section title -> its text, of a dedented numpydoc docstring."""
    marks = list(SECTION.finditer(doc))
    return {m.group(1): doc[m.end():marks[i + 1].start() if i + 1 < len(marks) else len(doc)]
            for i, m in enumerate(marks)}


def _documented_names(section: str) -> list[str]:
    """The names of a Parameters section: its unindented lines, "name : type" or "a, b : type"."""
    names = []
    for line in section.splitlines():
        if line and not line[0].isspace():
            names += [n.strip().lstrip("*").replace("\\", "") for n in line.split(" : ")[0].split(",")]
    return names


def missing_sections(module: types.ModuleType) -> list[str]:
    """What the module's public callables lack: "name: Parameters", "name: Returns" or "name: Parameters
    names [...] but the signature has [...]"."""
    out = []
    for qualname, obj, fn in public_callables(module):
        sections = _sections(inspect.getdoc(obj) or "")
        try:
            params = [p.name for p in inspect.signature(obj).parameters.values() if p.name not in ("self", "cls")]
        except (TypeError, ValueError):
            params = []
        if inspect.isclass(obj) and issubclass(obj, enum.Enum):
            # a member is looked up as Reason(value); the signature of the class call is the functional API that
            # makes a new enum (and differs between Python versions); Sphinx shows the lookup, (value)
            params = ["value"]
        if params and "Parameters" not in sections:
            out.append(f"{qualname}: Parameters")
        elif params:
            public = [p for p in params if not p.startswith("_")]
            documented = _documented_names(sections["Parameters"])
            if documented != public:
                out.append(f"{qualname}: Parameters names {documented} but the signature has {public}")
        if not inspect.isclass(obj):
            returns = inspect.signature(fn).return_annotation
            if returns not in (None, "None", inspect.Signature.empty) and not {"Returns", "Yields"} & set(sections):
                out.append(f"{qualname}: Returns")
    return out


MODULES = [importlib.import_module(name) for _, name, _ in pkgutil.walk_packages(tippetop.__path__, "tippetop.")
           if not name.rsplit(".", 1)[-1].startswith("_")]


def _allowed(name: str) -> str | None:
    return next((a for a in ALLOWED_UNDOCUMENTED if name == a or name.startswith(a + ".")), None)


def test_every_public_callable_has_its_numpydoc_sections():
    missing = [m for module in MODULES if _allowed(module.__name__) is None for m in missing_sections(module)]
    assert not missing, f"numpydoc sections missing (house form: tippetop/dynamics.py simulate): {missing}"


def test_the_undocumented_allow_list_only_shrinks():
    """An allowed module (with its submodules) that lacks no section any more leaves the list."""
    done = [a for a in ALLOWED_UNDOCUMENTED
            if not any(missing_sections(m) for m in MODULES if _allowed(m.__name__) == a)]
    assert not done, f"remove from ALLOWED_UNDOCUMENTED (nothing missing any more): {done}"


def _module_with(*functions) -> types.ModuleType:
    module = types.ModuleType("tippetop_house_probe")
    for fn in functions:
        fn.__module__ = module.__name__
        setattr(module, fn.__name__, fn)
    module.__all__ = [fn.__name__ for fn in functions]
    return module


def _copy(fn, doc: str):
    new = types.FunctionType(fn.__code__, fn.__globals__, fn.__name__, fn.__defaults__, fn.__closure__)
    new.__doc__, new.__annotations__, new.__kwdefaults__ = doc, dict(fn.__annotations__), fn.__kwdefaults__
    return new


def test_the_section_check_fails_when_a_done_module_loses_a_section():
    """tippetop.mett.potential as it is passes; without its Parameters or Returns section, or with a
    parameter misnamed, it fails."""
    from tippetop import mett

    fn = mett.potential
    doc = fn.__doc__
    assert missing_sections(_module_with(_copy(fn, doc))) == []
    no_params = re.sub(r"\n\s*Parameters\n\s*-+\n.*?(?=\n\s*Returns\n)", "", doc, flags=re.DOTALL)
    no_returns = re.sub(r"\n\s*Returns\n\s*-+\n.*?(?=\n\s*Raises\n)", "", doc, flags=re.DOTALL)
    assert no_params != doc and no_returns != doc
    assert missing_sections(_module_with(_copy(fn, no_params))) == ["tippetop_house_probe.potential: Parameters"]
    assert missing_sections(_module_with(_copy(fn, no_returns))) == ["tippetop_house_probe.potential: Returns"]
    renamed = missing_sections(_module_with(_copy(fn, doc.replace("    lam : ", "    lambda_ : "))))
    assert len(renamed) == 1 and "Parameters names" in renamed[0]


def test_a_function_returning_none_needs_no_returns_and_one_without_parameters_no_parameters():
    def f() -> None:
        """Nothing."""

    def g(x: float) -> float:
        """No sections."""
        return x

    assert missing_sections(_module_with(f, g)) == ["tippetop_house_probe.g: Parameters",
                                                    "tippetop_house_probe.g: Returns"]


def test_an_enum_documents_its_lookup_value():
    """An enum is called as Reason(value): its Parameters section names ``value`` (not the arguments of the
    functional API that makes a new enum); without the section it is reported."""

    class Reason(enum.Enum):
        """Why."""

        A = "a"

    class Documented(enum.Enum):
        """Why.

        Parameters
        ----------
        value : str
            The reason in words.
        """

        A = "a"

    assert missing_sections(_module_with(Reason, Documented)) == ["tippetop_house_probe.Reason: Parameters"]
