"""Bring book/api.md in step with the library: each module section lists exactly its ``__all__``.

    .venv/bin/python .ci/api-page.py

For every module of ``tippetop`` with an ``__all__``: its ``{eval-rst}`` block's autosummary table is
rewritten to list ``__all__`` in order, the ``auto*`` directive of each name is kept as written (its
options included) or added by the kind of the object, and the directives of names no longer
public are dropped. A module without a section gets one at the end of the page. The prose of the
page is not touched. tests/test_api_reference.py fails when the page is out of step.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import tippetop

PAGE = Path(__file__).resolve().parent.parent / "book" / "api.md"
BLOCK = re.compile(r"```\{eval-rst\}\n(.*?)```", re.DOTALL)
DIRECTIVE = re.compile(r"^\.\. auto(function|class|exception|data):: (\S+)\n((?:   .*\n|\n(?=   ))*)", re.MULTILINE)


def _directive(mod, name: str) -> str:
    obj = getattr(mod, name)
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return f".. autoexception:: {name}\n"
    if inspect.isclass(obj):
        return f".. autoclass:: {name}\n   :members:\n   :undoc-members:\n   :show-inheritance:\n"
    if callable(obj) and (inspect.isfunction(obj) or inspect.isbuiltin(obj) or hasattr(obj, "__wrapped__")):
        return f".. autofunction:: {name}\n"
    return f".. autodata:: {name}\n   :no-value:\n"


def _block(mod, old: str | None) -> str:
    kept = {}
    if old:
        for m in DIRECTIVE.finditer(old):
            kept[m.group(2)] = m.group(0).rstrip("\n") + "\n"
    names = list(mod.__all__)
    out = [f".. automodule:: {mod.__name__}\n   :no-members:\n", ".. autosummary::\n   :nosignatures:\n",
           "".join(f"   {n}\n" for n in names)]
    out += [kept.get(n) or _directive(mod, n) for n in names]
    return "\n".join(out) + "\n"


def main() -> int:
    text = PAGE.read_text(encoding="utf-8")
    seen: set[str] = set()

    def replace(m: re.Match) -> str:
        body = m.group(1)
        mm = re.search(r"^\.\. automodule:: (\S+)", body, re.MULTILINE)
        if not mm:
            return m.group(0)
        mod = importlib.import_module(mm.group(1))
        seen.add(mod.__name__)
        if not hasattr(mod, "__all__"):
            return m.group(0)
        return "```{eval-rst}\n" + _block(mod, body) + "```"

    text = BLOCK.sub(replace, text)
    for _, name, _ in pkgutil.walk_packages(tippetop.__path__, "tippetop."):
        mod = importlib.import_module(name)
        if name in seen or not hasattr(mod, "__all__"):
            continue
        first = (inspect.getdoc(mod) or name).splitlines()[0].rstrip(".")
        text = text.rstrip("\n") + f"\n\n### `{name}`: {first}\n\n```{{eval-rst}}\n" + _block(mod, None) + "```\n"
    PAGE.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
