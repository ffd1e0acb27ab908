"""Sphinx extension for the API reference (book/api/): the library's prose docstrings read as prose.

The docstrings of ``tippetop`` are written for a reader of the source, in plain text with the paper's
notation, not in reStructuredText. autodoc parses them as reStructuredText, where some of that
notation means markup. This extension, before napoleon sees a docstring (``autodoc-process-docstring``
at priority 400), changes only what would otherwise be misread, outside ``literals`` and roles:

* ``|`` is escaped: ``|D - D0|`` is an absolute value, not a substitution reference;
* a word ending in ``_`` (``delta_`` in "delta_+ and delta_-") is escaped: not a hyperlink reference;
* a data, attribute or property docstring whose first line has a colon starts with an empty comment,
  so napoleon does not take "Fig. 3 (quadplot):" or "Dormand-Prince 8(5,3):" for "type: description";
* a data docstring that is only the docstring of the value's type (a dict's, a tuple's: the constant
  has none of its own) is dropped;
* the plain-text maths of the prose is shown as maths (:func:`prose_maths`: α for "alpha", ω₃ for
  "omega3", √( for "sqrt(", ≤ for "<=", ...), the names of parameter definitions left as spelt;
* a constant or attribute whose value prints as an object (``SYM = <tippetop.symbolic.Symbols object>``)
  is shown without its value, and a default of a signature that prints as one
  (``Trajectory(..., normal_force=<tippetop.dynamics._Derived object>)``) is shown as ``...``.

After napoleon (priority 600), the entry of every public callable that checks its arguments ends with
an "Accepts" list (:func:`accepts_lines`): what each argument must be, as the callable's own checks say
it, read from ``book/api/accepts.json`` (written by ``tests/accepts_table.py`` from what each callable
refuses).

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


def _accepts() -> dict[str, dict]:
    """``module.qualname`` -> {"arguments": {name: what it must be}, "size_limit": text}."""
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "book" / "api" / "accepts.json"
    return json.loads(path.read_text(encoding="utf-8"))["callables"]


_ACCEPTS = _accepts()
_RST_SPECIAL = re.compile(r"([\\*`|])")


_QUOTED = re.compile(r"((?<!\w)'[^'`]*'(?!\w))")


def _literal_text(text: str) -> str:
    """``text`` shown as it is spelt: a quoted option (``'viscous'``) as a literal, reStructuredText markup
    characters elsewhere escaped."""
    parts = _QUOTED.split(text)
    for i in range(0, len(parts), 2):
        parts[i] = _TRAILING_UNDERSCORE.sub(lambda m: "\\" + m.group(1), _RST_SPECIAL.sub(r"\\\1", parts[i]))
    for i in range(1, len(parts), 2):
        parts[i] = f"``{parts[i]}``"
    return "".join(parts)


def accepts_lines(obj: object) -> list[str]:
    """The "Accepts" rubric of a callable's entry: one item per argument, saying what it must be, and
    the size limit if there is one; no lines for a callable without an entry in ``accepts.json``."""
    entry = _ACCEPTS.get(f"{getattr(obj, '__module__', '')}.{getattr(obj, '__qualname__', '')}")
    if entry is None:
        return []
    intro = ("Checked on entry; any other value raises :class:`~tippetop.validate.ArgumentError` naming the "
             "argument (:ref:`how to read these ranges <api-accepts>`).")
    lines = ["", ".. rubric:: Accepts", "", intro, ""]
    lines += [f"- ``{arg}``: {_literal_text(text)}" for arg, text in entry["arguments"].items()]
    if entry["size_limit"]:
        lines.append(f"- size: {_literal_text(entry['size_limit'])}")
    return lines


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


_GREEK = {"alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "eps": "ε", "theta": "θ",
          "lambda": "λ", "lam": "λ", "mu": "μ", "nu": "ν", "sigma": "σ", "rho": "ρ", "omega": "ω", "phi": "φ", "psi": "ψ",
          "kappa": "κ", "tau": "τ", "pi": "π"}
_SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")
_SUP = {"2": "²", "3": "³", "4": "⁴", "-1": "⁻¹", "-2": "⁻²"}
_MATHS = [
    # (pattern, replacement) in order; applied to prose outside literals and roles
    (re.compile(r"\b(alpha|beta|gamma|delta|epsilon|eps|theta|lambda|mu|nu|sigma|rho|omega|phi|psi|kappa|tau)_?dot\b"),
     lambda m: _GREEK[m.group(1)] + "\u0307"),
    (re.compile(r"\b(omega|nu|I)([0-9])\b"), lambda m: _GREEK.get(m.group(1), m.group(1)) + m.group(2).translate(_SUB)),
    (re.compile(r"\b(alpha|beta|gamma|delta|epsilon|theta|lambda|lam|mu|nu|sigma|rho|omega|phi|psi|kappa|tau|pi)\b"),
     lambda m: _GREEK[m.group(1)]),
    (re.compile(r"\bE~"), lambda m: "Ẽ"),
    (re.compile(r"\bsqrt\b ?(?=\()"), lambda m: "√"),
    (re.compile(r"(?<=[\w)])\^(-?[0-9])\b"), lambda m: _SUP.get(m.group(1), m.group(0))),
    (re.compile(r"<="), lambda m: "≤"),
    (re.compile(r">="), lambda m: "≥"),
    (re.compile(r"!="), lambda m: "≠"),
    (re.compile(r"(?<![-<])->(?!>)"), lambda m: "→"),
    (re.compile(r"(?<=\S) \* (?=\S)"), lambda m: " · "),
]
# a numpydoc/Google definition line: "name : type" or "name (type): text"; its name stays as the code writes it
_DEFINITION = re.compile(r"^(\s*\**[A-Za-z_][\w, *]*\s*(?:\([^)]*\))?\s*:)(?=\s|$)")


def prose_maths(line: str) -> str:
    """The plain-text maths of a docstring line as typeset maths in Unicode, outside literals and roles:
    Greek names as Greek letters ("alpha" -> α, "omega3" -> ω₃, "theta_dot" -> θ̇), "E~" -> Ẽ,
    "sqrt(" -> "√(", "^2" -> ², "<=" -> ≤, ">=" -> ≥, "!=" -> ≠, "->" -> →. The name of a parameter's
    definition line ("mu : float") is left as the signature spells it."""
    head = ""
    m = _DEFINITION.match(line)
    if m:
        head, line = m.group(1), line[m.end():]
    parts = _PROTECTED.split(line)
    for i in range(0, len(parts), 2):
        for pattern, repl in _MATHS:
            parts[i] = pattern.sub(repl, parts[i])
    return head + "".join(parts)


def _process_docstring(app: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    if not name.startswith("tippetop"):
        return
    if what in ("data", "attribute") and not isinstance(obj, type):
        own = inspect.cleandoc(type(obj).__doc__ or "")
        if own and "\n".join(lines).strip() == own.strip():
            lines.clear()
            return
    lines[:] = [escape_prose(line) for line in lines]
    literal_indent: int | None = None  # inside a literal block (after "::"): the indent of the line before it
    for k, line in enumerate(lines):
        indent = len(line) - len(line.lstrip())
        if literal_indent is not None and line.strip() and indent <= literal_indent:
            literal_indent = None
        if literal_indent is None and not line.lstrip().startswith((">>>", "...")):
            lines[k] = prose_maths(line)
        if line.rstrip().endswith("::"):
            literal_indent = indent
    first = next((line for line in lines if line.strip()), "")
    if what in ("data", "attribute", "property") and ":" in _PROTECTED.sub("", first):
        # napoleon reads the first line of such a docstring as "type: description"; an empty comment
        # line first (a line with no colon, which renders as nothing) keeps the prose as it is
        lines[:0] = ["..", ""]


def _add_accepts(app: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    if name.startswith("tippetop") and what in ("function", "class"):
        lines.extend(accepts_lines(obj))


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


def _is_object_repr(value: object) -> bool:
    """True when ``repr(value)`` says nothing to a reader: ``<tippetop.symbolic.Symbols object at ...>``."""
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a repr that fails says nothing either
        return True
    return text.startswith("<") and text.endswith(">")


_OBJECT_REPR = re.compile(r"<[\w.]+ object(?: at 0x[0-9a-f]+)?>")


def _signature_without_object_reprs(app: Sphinx, what: str, name: str, obj: object, options: object,
                                    signature: str | None, return_annotation: str | None):
    """A signature's defaults that print as ``<module.Class object>`` are shown as ``...``."""
    if signature and _OBJECT_REPR.search(signature):
        return _OBJECT_REPR.sub("...", signature), return_annotation
    return None


def _value_free(base: type) -> type:
    class Documenter(base):  # type: ignore[misc, valid-type]
        """The same documenter, without the "= <... object>" of a value whose repr is an object's."""

        def should_suppress_value_header(self) -> bool:
            return super().should_suppress_value_header() or _is_object_repr(self.object)

    Documenter.__name__ = base.__name__
    return Documenter


def setup(app: Sphinx) -> dict[str, Any]:
    from sphinx.ext.autodoc import AttributeDocumenter, DataDocumenter

    app.setup_extension("sphinx.ext.autodoc")
    app.add_autodocumenter(_value_free(DataDocumenter), override=True)
    app.add_autodocumenter(_value_free(AttributeDocumenter), override=True)
    app.connect("autodoc-process-docstring", _process_docstring, priority=400)
    app.connect("autodoc-process-docstring", _add_accepts, priority=600)
    app.connect("autodoc-process-signature", _signature_without_object_reprs)
    app.connect("missing-reference", _resolve_top_level)
    app.connect("doctree-read", _alias_top_level)
    return {"version": "0.1", "parallel_read_safe": True, "parallel_write_safe": True}
