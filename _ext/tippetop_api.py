"""Sphinx extension for the API reference (book/api.md): the library's prose docstrings read as prose.

The docstrings of ``tippetop`` are written for a reader of the source, in plain text with the paper's
notation, not in reStructuredText. autodoc parses them as reStructuredText, where some of that
notation means markup. This extension, before napoleon sees a docstring (``autodoc-process-docstring``
at priority 400), changes only what would otherwise be misread, outside ``literals`` and roles:

* ``|`` is escaped: ``|D - D0|`` is an absolute value, not a substitution reference;
* a word ending in ``_`` (``delta_`` in "delta_+ and delta_-") is escaped: not a hyperlink reference;
* a data, attribute or property docstring whose first line has a colon starts with an empty comment,
  so napoleon does not take "Fig. 3 (quadplot):" or "Dormand-Prince 8(5,3):" for "type: description";
* a data docstring that is only the docstring of the value's type (a dict's, a tuple's: the constant
  has none of its own) is dropped.

It makes ``tippetop.simulate`` name the entry of ``tippetop.dynamics.simulate`` (and so for every name of the
top-level namespace), so chapters can link the names they call. And it resolves a short cross-reference that a docstring writes relative to the module where the
name is used, not where it is defined (``:func:`simulate``` in ``tippetop.oscillation``): when the
name is one of the top-level ``tippetop`` namespace, the reference goes to that entry, and a method named
outside its class (``:meth:`draw``` in an autosummary line) goes to the one such method of the module
(``missing-reference``). Nothing is ignored: a reference that resolves nowhere still warns.
"""

from __future__ import annotations

import inspect
import re
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx

# ``literal``, :role:`target`, `interpreted`: left as they are
_PROTECTED = re.compile(r"(``.+?``|:[\w:.+-]+:`[^`]*`|`[^`]*`_{0,2})")
_TRAILING_UNDERSCORE = re.compile(r"(?<=\w)(_{1,2})(?=\W|$)")


def _paper_numbers() -> dict[str, str]:
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "book" / "_data" / "paper_numbers.json"
    return json.loads(path.read_text(encoding="utf-8"))


_NUMBERS = _paper_numbers()


def _paper_labels() -> list[str]:
    return sorted(_NUMBERS, key=len, reverse=True)


# "(ddth3)": a label of the paper in parentheses, as the docstrings name the equations they implement;
# the reader of the API page sees the printed number instead, through the {paper} role
_PAPER_LABEL = re.compile(r"\(({})\)|(?<![\w`])({})(?![\w`])".format(
    "|".join(map(re.escape, _paper_labels())),
    # bare labels that cannot be ordinary words or library names ("delta+1 with equality")
    "|".join(re.escape(lab) for lab in _paper_labels() if re.search(r"[+\-]\d", lab))))


def escape_prose(line: str) -> str:
    """Escape ``|`` and word-final underscores of a docstring line outside literals and roles, and
    show a paper label in parentheses, ``(ddth3)``, as the paper's printed number (``:paper:`ddth3```)."""
    parts = _PROTECTED.split(line)
    for i in range(0, len(parts), 2):  # the even parts are outside the protected spans
        pieces = [p or "" for p in _PAPER_LABEL.split(parts[i])]  # [text, label, bare, text, label, bare, ...]
        pieces = [pieces[0]] + [x for k in range(1, len(pieces), 3) for x in (pieces[k] or pieces[k + 1], pieces[k + 2])]
        for j in range(0, len(pieces), 2):
            text = pieces[j].replace("|", r"\|")
            pieces[j] = _TRAILING_UNDERSCORE.sub(lambda m: "\\" + m.group(1), text)
        for j in range(1, len(pieces), 2):
            printed = _NUMBERS[pieces[j]]
            if pieces[j - 1].rstrip().endswith(printed):  # "Fig. 3 (quadplot)": the number is there already
                pieces[j - 1], pieces[j] = pieces[j - 1].rstrip(), ""
            else:
                pieces[j] = f":paper:`{pieces[j]}`"
        parts[i] = "".join(pieces)
    return "".join(parts)


def _process_docstring(app: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    if not name.startswith("tippetop"):
        return
    if what in ("data", "attribute") and not isinstance(obj, type):
        own = inspect.cleandoc(type(obj).__doc__ or "")
        if own and "\n".join(lines).strip() == own.strip():
            lines.clear()
            return
    lines[:] = [escape_prose(line) for line in lines]
    first = next((line for line in lines if line.strip()), "")
    if what in ("data", "attribute", "property") and ":" in _PROTECTED.sub("", first):
        # napoleon reads the first line of such a docstring as "type: description"; an empty comment
        # line first (a line with no colon, which renders as nothing) keeps the prose as it is
        lines[:0] = ["..", ""]


def _resolve_top_level(app: Sphinx, env: Any, node: nodes.Element, contnode: nodes.Element) -> nodes.Element | None:
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    if not target or target.startswith("tippetop.") or "." in target:
        return None
    import tippetop

    domain = env.get_domain("py")
    if hasattr(tippetop, target):
        full = f"tippetop.{target}"
    else:  # a member named from outside its class (an autosummary line): the one such name in the module
        module = node.get("py:module") or ""
        found = [n for n in domain.objects if module and n.startswith(module + ".")
                 and n[len(module) + 1:].count(".") == 1 and n.endswith("." + target)]
        if len(found) != 1:
            return None
        full = found[0]
    return domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], full, node, contnode)


def _alias_top_level(app: Sphinx, doctree: nodes.document) -> None:
    """Let ``tippetop.X`` name the entry of ``tippetop.<module>.X`` for every top-level name X (aliases lose to
    the canonical entry where a short reference matches both)."""
    domain = app.env.get_domain("py")
    objects = domain.objects
    if not any(entry.docname == app.env.docname for entry in objects.values()):
        return
    import tippetop

    for name in dir(tippetop):
        obj = getattr(tippetop, name)
        module = getattr(obj, "__module__", None)
        alias = f"tippetop.{name}"
        if name.startswith("_") or inspect.ismodule(obj) or alias in objects or not module:
            continue
        canonical = objects.get(f"{module}.{name}")
        if canonical is not None and canonical.docname == app.env.docname:
            domain.note_object(alias, canonical.objtype, canonical.node_id, aliased=True)


def setup(app: Sphinx) -> dict[str, Any]:
    app.setup_extension("sphinx.ext.autodoc")
    app.connect("autodoc-process-docstring", _process_docstring, priority=400)
    app.connect("missing-reference", _resolve_top_level)
    app.connect("doctree-read", _alias_top_level)
    return {"version": "0.1", "parallel_read_safe": True, "parallel_write_safe": True}
