"""Bring the API reference (book/api/) in step with the library: one page per module, each listing exactly its ``__all__``.

    .venv/bin/python .ci/api-page.py

The reference is an index page, ``book/api/index.md``, and one page per module of ``tippetop`` with an
``__all__``, ``book/api/<module>.md`` (``tippetop.symbolic.eom`` -> ``symbolic-eom.md``), plus
``types.md`` for the types of other libraries that the signatures use. For every module page, its
``{eval-rst}`` block's autosummary table is rewritten to list ``__all__`` in order, the ``auto*``
directive of each name is kept as written (its options included) or added by the kind of the object,
and the directives of names no longer public are dropped. A module without a page gets one. The
index page's list of modules (between its ``<!-- modules -->`` markers) and the "Using the library"
part of ``_toc.yml`` are rewritten from the pages, grouped as :data:`GROUPS` says. The prose of the
pages is not touched. tests/test_api_reference.py fails when the pages are out of step.

A single page ``book/api.md``, if there is one, is first split into these pages.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import tippetop

ROOT = Path(__file__).resolve().parent.parent
PAGES = ROOT / "book" / "api"
OLD_PAGE = ROOT / "book" / "api.md"
TOC = ROOT / "_toc.yml"
TOC_CAPTION = "  - caption: Using the library\n"
BLOCK = re.compile(r"```\{eval-rst\}\n(.*?)```", re.DOTALL)
DIRECTIVE = re.compile(r"^\.\. auto(function|class|exception|data):: (\S+)\n((?:   .*\n|\n(?=   ))*)", re.MULTILINE)
MARKERS = ("<!-- modules -->\n", "<!-- /modules -->\n")

_NAMESPACE = ("Every name of these modules is importable from `tippetop` itself (`import tippetop as tt; "
              "tt.simulate(...)`, and `tt.figure3` from `tippetop.plotting.oscillation`), so both `tippetop.simulate` "
              "and `tippetop.dynamics.simulate` link to its entry.")
#: the index page's groups, in order: (title, prose, test on the module name); a module is in the first that takes it
GROUPS = (
    ("The top-level namespace `tippetop`", _NAMESPACE, lambda name: _in_namespace(name)),
    ("Modules outside the top-level namespace", "", lambda name: not name.startswith(("tippetop.symbolic",
                                                                                     "tippetop.plotting",
                                                                                     "tippetop.widgets"))),
    ("`tippetop.symbolic`: SymPy derivations", "", lambda name: name.startswith("tippetop.symbolic")),
    ("`tippetop.plotting`: figures", "", lambda name: name.startswith("tippetop.plotting")),
    ("`tippetop.widgets`: interactive explorers", "", lambda name: name.startswith("tippetop.widgets")),
)


def _in_namespace(name: str) -> bool:
    """True for a module whose every public name is importable from ``tippetop`` itself."""
    mod = importlib.import_module(name)
    return name.count(".") == 1 and all(getattr(tippetop, n, None) is getattr(mod, n) for n in mod.__all__)


def page_name(module: str) -> str:
    """``tippetop.symbolic.eom`` -> ``symbolic-eom`` (the page's file stem)."""
    return module.removeprefix("tippetop.").replace(".", "-") if module != "tippetop" else "tippetop"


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


def _module_of(text: str) -> str | None:
    m = re.search(r"^\.\. automodule:: (\S+)", text, re.MULTILINE)
    return m.group(1) if m else None


def _relative_docs(text: str) -> str:
    """``{doc}`model``` -> ``{doc}`../model```: a chapter seen from book/api/."""
    return re.sub(r"\{doc\}`([^`/<]+)`", r"{doc}`../\1`", text)


def split_old_page() -> None:
    """Split the single book/api.md into book/api/index.md, one page per module and types.md."""
    text = OLD_PAGE.read_text(encoding="utf-8")
    heads = list(re.finditer(r"^(##|###) (.*)\n", text, re.MULTILINE))
    intro = text[: heads[0].start()]
    PAGES.mkdir(exist_ok=True)
    for k, head in enumerate(heads):
        body = text[head.end(): heads[k + 1].start() if k + 1 < len(heads) else len(text)]
        if head.group(1) == "##":
            if head.group(2).startswith("Types from other libraries"):
                page = f"(api-types)=\n# {head.group(2)}\n" + body.replace("The signatures above", "The signatures of "
                                                                            "the reference")
                (PAGES / "types.md").write_text(_relative_docs(page).rstrip("\n") + "\n", encoding="utf-8")
            continue
        module = _module_of(body) or re.match(r"`([^`]+)`", head.group(2)).group(1)
        title = head.group(2)
        page = f"(api-{page_name(module)})=\n# {title}\n{body}"
        (PAGES / f"{page_name(module)}.md").write_text(_relative_docs(page).rstrip("\n") + "\n", encoding="utf-8")
    index = intro.rstrip("\n") + "\n\n" + MARKERS[0] + MARKERS[1]
    (PAGES / "index.md").write_text(index, encoding="utf-8")
    OLD_PAGE.unlink()


def _modules() -> list[str]:
    return [name for _, name, _ in pkgutil.walk_packages(tippetop.__path__, "tippetop.")
            if hasattr(importlib.import_module(name), "__all__")]


def main() -> int:
    if OLD_PAGE.exists():
        split_old_page()
    for name in _modules():
        mod = importlib.import_module(name)
        path = PAGES / f"{page_name(name)}.md"
        if path.exists():
            text = path.read_text(encoding="utf-8")
            text = BLOCK.sub(lambda m, mod=mod: "```{eval-rst}\n" + _block(mod, m.group(1)) + "```"
                             if _module_of(m.group(1)) == mod.__name__ else m.group(0), text)
        else:
            first = (inspect.getdoc(mod) or name).splitlines()[0].rstrip(".")
            text = (f"(api-{page_name(name)})=\n# `{name}`: {first}\n\n```{{eval-rst}}\n" + _block(mod, None)
                    + "```\n")
        path.write_text(text, encoding="utf-8")
    # the index's list of modules and the toc, in the order of the groups (within a group: the toc's order)
    old_toc = TOC.read_text(encoding="utf-8")
    order = re.findall(r"file: book/api/(\S+)", old_toc)
    stems = {page_name(name): name for name in _modules()}
    ranked = sorted(stems, key=lambda s: (order.index(s) if s in order else len(order), s))
    listing, toc = [], []
    for title, prose, member in GROUPS:
        stems_here = [s for s in ranked if member(stems[s]) and s not in {x for _, x in toc}]
        if not stems_here:
            continue
        listing.append(f"\n## {title}\n")
        if prose:
            listing.append(f"\n{prose}\n")
        listing.append("\n" + "".join(f"- {{doc}}`{s}`\n" for s in stems_here))
        toc += [(title, s) for s in stems_here]
    listing.append("\n## Types from other libraries\n\n- {doc}`types`: the types of NumPy, Matplotlib, SymPy, "
                   "ipywidgets and the standard library in the signatures\n\n")
    index = (PAGES / "index.md").read_text(encoding="utf-8")
    start, end = index.index(MARKERS[0]) + len(MARKERS[0]), index.index(MARKERS[1])
    (PAGES / "index.md").write_text(index[:start] + "".join(listing) + index[end:], encoding="utf-8")
    head = old_toc[: old_toc.index(TOC_CAPTION)]
    sections = "".join(f"          - file: book/api/{s}\n" for _, s in toc) + "          - file: book/api/types\n"
    TOC.write_text(head + TOC_CAPTION + "    chapters:\n      - file: book/api/index\n        sections:\n" + sections,
                   encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
