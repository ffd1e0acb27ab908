"""Sphinx extension for the tippetop book: how a reader gets and runs each chapter, and the paper's numbering.

* Every notebook page (a MyST text notebook with a ``kernelspec``) gets, right under its title, a
  note "Run this chapter interactively" with links to the chapter as ``.ipynb`` and as ``.md``, and
  the command that opens it live in JupyterLab. Authors do not write this note.
* The ``.ipynb`` is made from the ``.md`` with jupytext at build time (cells only, no outputs: the
  notebook a reader runs) and written to ``_sources/`` beside the ``.md`` that Sphinx copies there;
  it is also added to the theme's download menu.
* Repeated script tags are dropped from every page (sphinx-thebe adds its inline config twice, and
  the second ``const`` declaration is a console error).
* ``tippetop_paper_numbers`` maps a paper label to the number the paper gives it (e.g.
  ``rational_convex: "proposition 1"``). After numbering, a sphinx-proof directive whose label is in
  the map but whose number differs raises a warning (an error under ``-W``), and so does any
  numbered proposition or example beyond the paper's count, so the book cannot drift from the
  paper's numbering silently (``tippetop_paper_counts`` gives the paper's count of each type, for
  statements the paper does not label). A kind is checked once all its labels are in the book;
  missing labels are reported by the browser test (tests/test_site.py).
* The paper's printed numbers. ``book/_data/paper_numbers.json`` maps every ``\\label`` of the
  paper to the number the printed paper shows ("(3)", "Fig. 3", "Proposition 2"). The role
  ``{paper}`ddth3``` renders that number, linked to the book's copy of the item (its equation,
  figure, statement, or ``check-<label>`` target) when there is one. After Sphinx numbers figures
  and display equations, a display equation or figure whose label is a paper label takes the
  paper's number, and the book's own ones are numbered B1, B2, ... through the book in reading
  order, so that "(3)" and "Fig. 3" always mean the paper's and the two can never be confused.

The ledger's pages (read last, the results box, stale rows) are the business of ``tippetop_ledger``.
"""

from __future__ import annotations

import html
import json
import posixpath
import re
from pathlib import Path
from typing import Any

import jupytext
from docutils import nodes
from sphinx.application import Sphinx
from sphinx.environment import BuildEnvironment
from sphinx.util import logging

logger = logging.getLogger(__name__)

RUN_NOTE_CLASS = "tippetop-run-note"

# matplotlib's to_jshtml() links Font Awesome 4 from a CDN for its buttons; the theme already ships
# Font Awesome (which knows the v4 names), so the link is dropped and the page stays offline.
_MPL_FONT_AWESOME = re.compile(r'<link\s+rel="stylesheet"\s+href="https://maxcdn\.bootstrapcdn\.com/font-awesome/[^"]*"\s*/?>')
_REMOTE = re.compile(r'<(?:script|link|img|iframe)\b[^>]*\b(?:src|href)\s*=\s*["\']?(?:https?:)?//', re.IGNORECASE)
_IMG_WITHOUT_ALT = re.compile(r'<img\b(?![^>]*\balt=)([^>]*)>', re.IGNORECASE)


def _is_notebook(env: BuildEnvironment, docname: str) -> bool:
    return "kernelspec" in env.metadata.get(docname, {})


def _rel(docname: str, target: str) -> str:
    """URL of ``target`` (relative to the html root) from the page of ``docname``."""
    return posixpath.relpath(target, posixpath.dirname(docname) or ".")


def _source_name(env: BuildEnvironment, docname: str) -> str:
    return docname + Path(env.doc2path(docname)).suffix


def add_run_note(app: Sphinx, doctree: nodes.document) -> None:
    """Insert the "run this chapter interactively" note under the page title of a notebook page."""
    env = app.env
    docname = env.docname
    if not _is_notebook(env, docname):
        return
    section = next(iter(doctree.findall(nodes.section)), None)
    if section is None or not section.children or not isinstance(section[0], nodes.title):
        return
    stem = Path(docname).name
    source = _source_name(env, docname)

    def link(text: str, target: str) -> nodes.reference:
        ref = nodes.reference("", "", internal=False, refuri=_rel(docname, target))
        ref["classes"].append("tippetop-download")
        ref += nodes.literal(text, text)
        return ref

    para = nodes.paragraph()
    para += nodes.Text("This page is a Jupyter notebook. Download it as ")
    para += link(f"{stem}.ipynb", f"_sources/{docname}.ipynb")
    para += nodes.Text(" or as the MyST text notebook ")
    para += link(Path(source).name, f"_sources/{source}")
    para += nodes.Text(" (also in the download menu at the top of the page) and open it in Jupyter. "
                       "In a clone of the repository, after README command 1, run ")
    cmd = ".venv/bin/jupyter lab"
    para += nodes.literal(cmd, cmd)
    para += nodes.Text(", right-click the file in JupyterLab's file browser, choose Open With → "
                       "Jupytext Notebook (jupytext reads the .md as a notebook) and run all cells. "
                       "There the sliders are live; on this page every widget is shown as a static picture.")
    note = nodes.admonition(classes=["tip", RUN_NOTE_CLASS])
    note += nodes.title("Run this chapter interactively", "Run this chapter interactively")
    note += para
    section.insert(1, note)


def _cell_metadata(node: nodes.Node) -> dict[str, Any]:
    while node is not None:
        if isinstance(node, nodes.container) and node.get("nb_element") == "cell_code":
            return node.get("cell_metadata", {}) or {}
        node = node.parent
    return {}


def fix_html_outputs(app: Sphinx, doctree: nodes.document) -> None:
    """Keep notebook HTML outputs offline and accessible.

    Drops matplotlib's CDN Font Awesome link from ``to_jshtml`` animations, gives every ``<img>`` in
    an HTML output the cell's ``mystnb: image: alt:`` text, and warns (an error under ``-W``) where an
    HTML output still loads something from another host or an image has no alt text to take."""
    for raw in list(doctree.findall(nodes.raw)):
        if "html" not in raw.get("format", "").split():
            continue
        text = raw.astext()
        new = _MPL_FONT_AWESOME.sub("", text)
        meta = _cell_metadata(raw)
        alt = ((meta.get("mystnb") or {}).get("image") or {}).get("alt")
        if _IMG_WITHOUT_ALT.search(new):
            if alt:
                alt_attr = html.escape(str(alt), quote=True)
                new = _IMG_WITHOUT_ALT.sub(lambda m, a=alt_attr: f'<img alt="{a}"{m.group(1)}>', new)
            else:
                logger.warning("an HTML output has an <img> without alt text: give the cell "
                               "'mystnb: image: alt: ...' metadata", location=raw)
        if _REMOTE.search(new):
            logger.warning("an HTML output loads a resource from another host (%s): the site must work offline",
                           _REMOTE.search(new).group(0)[:120], location=raw)
        if new != text:
            raw.replace_self(nodes.raw(new, new, format=raw["format"]))


def write_ipynb_and_button(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any],
                           doctree: nodes.document | None) -> None:
    """Write ``_sources/<page>.ipynb`` (jupytext) for a notebook page and add it to the download menu."""
    env = app.env
    if app.builder.format != "html" or doctree is None or pagename not in env.all_docs:
        return
    if not _is_notebook(env, pagename):
        return
    target = Path(app.outdir, "_sources", pagename + ".ipynb")
    target.parent.mkdir(parents=True, exist_ok=True)
    notebook = jupytext.read(env.doc2path(pagename))
    jupytext.write(notebook, target, fmt="ipynb")
    for group in context.get("header_buttons", []):
        if group.get("label") != "download-buttons":
            continue
        buttons = group["buttons"]
        if any(b.get("label") == "download-notebook-button" for b in buttons):
            return
        buttons.insert(0, {
            "type": "link",
            "url": f"{context['pathto']('_sources', 1)}/{pagename}.ipynb",
            "text": ".ipynb",
            "icon": "fas fa-code",
            "tooltip": "Download notebook file",
            "label": "download-notebook-button",
        })


def dedupe_scripts(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any],
                   doctree: nodes.document | None) -> None:
    """Drop repeated script tags: sphinx-thebe registers its inline ``const THEBE_JS_URL = ...`` once
    per read phase, and the second copy is an uncaught SyntaxError in the browser console."""
    seen: set[tuple] = set()
    unique = []
    for js in context.get("script_files", []):
        if hasattr(js, "attributes"):  # an inline script may come back from the pickled env with filename ''
            key = (getattr(js, "filename", None) or "", tuple(sorted((k, str(v)) for k, v in js.attributes.items())))
        else:
            key = (str(js), ())
        if key not in seen:
            seen.add(key)
            unique.append(js)
    context["script_files"] = unique


def check_paper_numbering(app: Sphinx, env: BuildEnvironment) -> None:
    """Warn where a sphinx-proof number differs from the paper's (``tippetop_paper_numbers``)."""
    expected: dict[str, str] = app.config.tippetop_paper_numbers
    counts: dict[str, int] = dict(app.config.tippetop_paper_counts)
    for spec in expected.values():
        kind, number = spec.split()
        counts[kind] = max(counts.get(kind, 0), int(number))
    proofs = getattr(env, "proof_list", {})
    # While a chapter is still missing, the numbers after it shift; check a kind only once every
    # labelled statement of that kind is in the book (the browser test reports the missing ones).
    complete = {kind for kind in counts
                if all(label in proofs for label, spec in expected.items() if spec.split()[0] == kind)}
    for docname, by_type in env.toc_fignumbers.items():
        for kind, targets in by_type.items():
            for target, number in targets.items():
                shown = ".".join(map(str, number))
                if kind not in complete:
                    continue
                if target in expected:
                    want_kind, want = expected[target].split()
                    if (kind, shown) != (want_kind, want):
                        logger.warning("%s is numbered %s %s in the book but %s %s in the paper",
                                       target, kind, shown, want_kind, want, location=docname)
                elif kind in counts and target in proofs and len(number) == 1 and number[0] > counts[kind]:
                    logger.warning("%s %s (%s) has no counterpart in the paper, which has %d; use "
                                   "prf:remark or :nonumber: for the book's own statements",
                                   kind, shown, target, counts[kind], location=docname)


_PAPER_NUMBERS = Path(__file__).resolve().parent.parent / "book" / "_data" / "paper_numbers.json"


def paper_numbers() -> dict[str, str]:
    return json.loads(_PAPER_NUMBERS.read_text(encoding="utf-8"))


class paper_ref(nodes.Inline, nodes.TextElement):
    """A reference to an item of the paper by its label, resolved to its printed number."""


def paper_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    label = text.strip()
    numbers = paper_numbers()
    if label not in numbers:
        msg = inliner.reporter.error(f"{{paper}}: {label!r} is not a label of the paper "
                                     f"(book/_data/paper_numbers.json)", line=lineno)
        return [inliner.problematic(rawtext, rawtext, msg)], [msg]
    node = paper_ref(rawtext, numbers[label], label=label)
    node["classes"].append("paper-number")
    return [node], []


def book_names(label: str) -> list[str]:
    """The names the book may give a paper label: the label itself, and with '+' spelt '-plus-'
    (MyST labels and HTML ids cannot hold '+'; docutils would turn 'delta+1' into 'delta-1')."""
    return [label.replace("+", "-plus-")] if "+" in label else [label]


def _visit_paper_ref(self, node: paper_ref) -> None:
    """A paper reference that reached the writer unresolved (e.g. copied by a directive after
    ``doctree-resolved``) still shows the printed number, unlinked."""
    self.body.append(self.starttag(node, "span", "", CLASS="paper-number"))


def _depart_paper_ref(self, node: paper_ref) -> None:
    self.body.append("</span>")


def _visit_plain(self, node: nodes.Node) -> None:
    pass


def _depart_plain(self, node: nodes.Node) -> None:
    pass


def _std_target(env: BuildEnvironment, name: str) -> tuple[str, str] | None:
    std = env.get_domain("std")
    for key in (name, name.lower()):
        if key in std.labels:
            docname, labelid, _ = std.labels[key]
            return docname, labelid
        if key in std.anonlabels:
            return std.anonlabels[key]
    return None


def _paper_target(env: BuildEnvironment, label: str) -> tuple[str, str] | None:
    """(docname, anchor id) of the book's copy of a paper item, or None."""
    math = env.get_domain("math")
    label = book_names(label)[0]
    if label in math.equations:
        docname = math.equations[label][0]
        return docname, nodes.make_id(f"equation-{label}")
    found = _std_target(env, label)
    if found:
        return found
    proofs = getattr(env, "proof_list", {})
    if label in proofs:
        return proofs[label]["docname"], label
    return _std_target(env, f"check-{label}")


def resolve_paper_refs(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    for node in list(doctree.findall(paper_ref)):
        text = node.astext()
        target = _paper_target(app.env, node["label"])
        inner = nodes.inline(text, text, classes=["paper-number"])
        if target is None or app.builder.format != "html":
            node.replace_self(inner)
            continue
        target_doc, anchor = target
        uri = app.builder.get_relative_uri(docname, target_doc) + "#" + anchor
        ref = nodes.reference("", "", internal=True, refuri=uri, reftitle=f"the paper's {text}")
        ref += inner
        node.replace_self(ref)


def _toc_order(env: BuildEnvironment) -> list[str]:
    order: list[str] = []

    def walk(doc: str) -> None:
        if doc in order:
            return
        order.append(doc)
        for child in env.toctree_includes.get(doc, []):
            walk(child)

    walk(env.config.root_doc)
    return order + sorted(d for d in env.toc_fignumbers if d not in order)


def _paper_number_tuple(printed: str) -> tuple[str, ...]:
    return (re.sub(r"[^0-9]", "", printed),)


def renumber_to_paper(app: Sphinx, env: BuildEnvironment) -> list[str]:
    """Give the paper's figures and equations the paper's numbers, the book's own B1, B2, ..."""
    numbers = paper_numbers()
    by_id = {}
    for label, printed in numbers.items():
        for name in book_names(label):  # a label with '+' is written '-plus-' in the book ('delta-plus-1')
            if printed.startswith("("):
                by_id[("displaymath", nodes.make_id(f"equation-{name}"))] = _paper_number_tuple(printed)
            elif printed.startswith("Fig."):
                by_id[("figure", nodes.make_id(name))] = _paper_number_tuple(printed)
    std = env.get_domain("std")
    for label, printed in numbers.items():  # a figure's id is its normalised name
        if printed.startswith("Fig.") and label.lower() in std.labels:
            by_id[("figure", std.labels[label.lower()][1])] = _paper_number_tuple(printed)
    own = {"displaymath": 0, "figure": 0}
    for docname in _toc_order(env):
        per_type = env.toc_fignumbers.get(docname, {})
        for figtype in own:
            targets = per_type.get(figtype)
            if not targets:
                continue
            for node_id, _ in sorted(targets.items(), key=lambda kv: tuple(int(x) for x in kv[1] if str(x).isdigit())):
                if (figtype, node_id) in by_id:
                    targets[node_id] = by_id[(figtype, node_id)]
                else:
                    own[figtype] += 1
                    targets[node_id] = (f"B{own[figtype]}",)
    return []


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_node(paper_ref, html=(_visit_paper_ref, _depart_paper_ref), latex=(_visit_plain, _depart_plain),
                 text=(_visit_plain, _depart_plain), man=(_visit_plain, _depart_plain),
                 texinfo=(_visit_plain, _depart_plain))
    app.add_role("paper", paper_role)
    app.connect("doctree-resolved", resolve_paper_refs)
    app.connect("env-get-updated", renumber_to_paper, priority=900)
    app.add_config_value("tippetop_paper_numbers", {}, "env", types=[dict])
    app.add_config_value("tippetop_paper_counts", {}, "env", types=[dict])
    app.connect("doctree-read", add_run_note)
    app.connect("doctree-read", fix_html_outputs)
    app.connect("html-page-context", write_ipynb_and_button, priority=502)
    app.connect("html-page-context", dedupe_scripts, priority=900)
    app.connect("env-check-consistency", check_paper_numbering)
    return {"version": "0.1", "parallel_read_safe": True, "parallel_write_safe": True}
