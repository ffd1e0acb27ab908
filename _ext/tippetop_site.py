"""Sphinx extension for the tippetop book: how a reader gets and runs each chapter, and the paper's numbering.

* Every notebook page whose code cells import an explorer (``tippetop.widgets``) or ipywidgets gets,
  right under its title, a one-line note that its sliders move over precomputed values here, with a link to the
  chapter as ``.ipynb`` to run in JupyterLab. Pages without widgets get no note (the download menu
  offers every chapter as ``.ipynb`` and ``.md``). Authors do not write this note.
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
* Every admonition titled "Erratum ..." gets the one erratum style (class ``erratum``) and must be
  titled "Erratum N — title" as entry N of the errata page, whose title it starts (a warning, an
  error under ``-W``, otherwise).
* The bibliography style ``author_year`` labels the list of references as the text cites them
  ("[Cohen, 1977]"), not with alpha keys ("[Coh77]").
* The site's search ranks every chapter hit above every hit on the API reference (book/api/):
  the scorer ``_ext/tippetop_search.js``.
* Every ``<img>`` of a PNG that carries a ``Tippetop-Text`` chunk (the size of its smallest text,
  written by ``tippetop.plotting.png_text``) gets that text as ``data-tippetop-text`` once the site is
  written, so the site's script can keep the figure readable on a phone without reading the PNG (a
  ``fetch`` of a local file is refused when the site is opened from disk).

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


_WIDGET_IMPORT = re.compile(r"^\s*(?:from|import)\s+(?:tippetop\.widgets|ipywidgets)\b", re.MULTILINE)


def has_widgets(path: str | Path) -> bool:
    """True when a code cell of the MyST notebook at ``path`` imports an explorer (``tippetop.widgets``)
    or ipywidgets: the page shows sliders that are live only in a running notebook."""
    notebook = jupytext.read(path)
    return any(cell.cell_type == "code" and _WIDGET_IMPORT.search(cell.source) for cell in notebook.cells)


def add_run_note(app: Sphinx, doctree: nodes.document) -> None:
    """Insert the one-line "run this chapter" note under the title of a notebook page with widgets."""
    env = app.env
    docname = env.docname
    if not _is_notebook(env, docname) or not has_widgets(env.doc2path(docname)):
        return
    section = next(iter(doctree.findall(nodes.section)), None)
    if section is None or not section.children or not isinstance(section[0], nodes.title):
        return
    stem = Path(docname).name
    ref = nodes.reference("", "", internal=False, refuri=_rel(docname, f"_sources/{docname}.ipynb"))
    ref["classes"].append("tippetop-download")
    ref += nodes.literal(f"{stem}.ipynb", f"{stem}.ipynb")
    para = nodes.paragraph(classes=[RUN_NOTE_CLASS])
    para += nodes.Text("Precomputed sliders: run ")
    para += ref
    para += nodes.Text(" in JupyterLab for every value.")
    section.insert(1, para)


# A token of a table cell (text between spaces) that the browser could break inside: anything but a
# plain or hyphenated word, e.g. a number ("-6.0063e-04", "131/140", "0–0.039"), "E~(t)" or a name
# with underscores. Plain words never break (tippetop.css: overflow-wrap normal); a hyphenated word
# ("right-hand") may still break after its hyphen.
_UNBREAKABLE = re.compile(r"\S+")
_WORD_HYPHEN = re.compile(r"[(\[\"“‘]*[^\W\d_]+(?:[-–][^\W\d_]+)*[,.;:!?)\]\"”’]*")
NOWRAP_CLASS = "tippetop-nowrap"


def nowrap_table_tokens(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """Keep every number and other breakable token of a table cell on one line.

    Browsers break a line after a hyphen or a slash even inside a number ("6.88e-" / "6"); each such
    token of a table cell's text is wrapped in a ``span.tippetop-nowrap`` (``white-space: nowrap``).
    Code and math are left alone (they do not wrap inside a cell: tippetop.css)."""
    for entry in list(doctree.findall(nodes.entry)):
        for text in list(entry.findall(nodes.Text)):
            parent = text.parent
            if isinstance(parent, (nodes.literal, nodes.math, nodes.raw, nodes.literal_block)) or \
                    NOWRAP_CLASS in parent.get("classes", []):
                continue
            value = str(text)
            pieces: list[nodes.Node] = []
            last = 0
            for m in _UNBREAKABLE.finditer(value):
                if _WORD_HYPHEN.fullmatch(m.group(0)):
                    continue
                if m.start() > last:
                    pieces.append(nodes.Text(value[last:m.start()]))
                pieces.append(nodes.inline(m.group(0), m.group(0), classes=[NOWRAP_CLASS]))
                last = m.end()
            if not pieces:
                continue
            if last < len(value):
                pieces.append(nodes.Text(value[last:]))
            index = parent.index(text)
            parent.remove(text)
            for offset, piece in enumerate(pieces):
                parent.insert(index + offset, piece)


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


ERRATA_DOC = "book/errata"
ERRATUM_CLASS = "erratum"
_ERRATUM_TITLE = re.compile(r"Erratum\b\s*(?P<number>\d+)?\s*(?:—\s*(?P<title>.*))?", re.DOTALL)


def mark_errata(app: Sphinx, doctree: nodes.document) -> None:
    """One style and one numbering for every erratum box.

    An admonition whose title starts with "Erratum" gets the class ``erratum`` (one style:
    tippetop.css) and must be titled "Erratum N — title" with N its number on the errata page;
    the numbers and titles are recorded here and compared with the errata page's once every page is
    read (:func:`check_errata`)."""
    env = app.env
    found = env.__dict__.setdefault("tippetop_errata", {})
    found[env.docname] = []
    for box in doctree.findall(nodes.admonition):
        if not box.children or not isinstance(box[0], nodes.title):
            continue
        title = box[0].astext().strip()
        if not title.startswith("Erratum"):
            continue
        if ERRATUM_CLASS not in box["classes"]:
            box["classes"].append(ERRATUM_CLASS)
        m = _ERRATUM_TITLE.match(title)
        if not (m and m.group("number") and m.group("title")):
            logger.warning("an erratum box must be titled 'Erratum N — title', N its number on the errata page "
                           "(%r)", title, location=box)
            continue
        found[env.docname].append((int(m.group("number")), " ".join(m.group("title").split()), box.line or 0))


def merge_errata(app: Sphinx, env: BuildEnvironment, docnames: set[str], other: BuildEnvironment) -> None:
    env.__dict__.setdefault("tippetop_errata", {}).update(
        {d: v for d, v in other.__dict__.get("tippetop_errata", {}).items() if d in docnames})


def purge_errata(app: Sphinx, env: BuildEnvironment, docname: str) -> None:
    env.__dict__.get("tippetop_errata", {}).pop(docname, None)


def check_errata(app: Sphinx, env: BuildEnvironment) -> None:
    """Warn where a chapter's erratum box has a number the errata page does not have, or a title that
    is not the start of that entry's title there (so "Erratum 4" means the same thing everywhere)."""
    found: dict[str, list[tuple[int, str, int]]] = env.__dict__.get("tippetop_errata", {})
    if ERRATA_DOC not in found:
        return
    page = {number: title for number, title, _ in found[ERRATA_DOC]}
    for docname, boxes in found.items():
        if docname == ERRATA_DOC:
            continue
        for number, title, line in boxes:
            if number not in page:
                logger.warning("Erratum %d: the errata page has no entry %d", number, number,
                               location=(docname, line))
            elif not page[number].startswith(title):
                logger.warning("Erratum %d is titled %r here but %r on the errata page", number, title,
                               page[number], location=(docname, line))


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
        for figtype in list(own):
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


def _author_year(entry: Any) -> str:
    """"Cohen, 1977", "Ueda and Watanabe, 2005", "Bou-Rabee et al., 2004": the label sphinxcontrib-bibtex's
    ``author_year`` reference style puts in the text, so the bibliography list shows the same one."""
    from pybtex.richtext import Text

    persons = entry.persons.get("author") or entry.persons.get("editor") or []
    names = [Text(" ").join([*p.rich_prelast_names, *p.rich_last_names]).render_as("text") for p in persons]
    if not names:
        who = entry.fields.get("organization") or entry.fields.get("title", entry.key)
    elif len(names) == 1:
        who = names[0]
    elif len(names) == 2:
        who = f"{names[0]} and {names[1]}"
    else:
        who = f"{names[0]} et al."
    return f"{who}, {entry.fields.get('year', 'n.d.')}"


def register_bibliography_style() -> None:
    """The pybtex style ``author_year`` (``bibtex_default_style``): pybtex's unsrt formatting, sorted by
    author and year, with author-year labels, so that a citation reads "[Cohen, 1977]" in the text
    (``bibtex_reference_style: author_year``) and in the list of the bibliography page alike."""
    from pybtex.plugin import register_plugin
    from pybtex.style.formatting.unsrt import Style as UnsrtStyle
    from pybtex.style.labels import BaseLabelStyle

    class AuthorYearLabels(BaseLabelStyle):
        def format_labels(self, sorted_entries):
            labels = [_author_year(e) for e in sorted_entries]
            seen: dict[str, int] = {}
            for label in labels:
                seen[label] = seen.get(label, 0) + 1
            count: dict[str, int] = {}
            for label in labels:
                if seen[label] > 1:  # "Rutstam, 2012a", "Rutstam, 2012b"
                    count[label] = count.get(label, 0) + 1
                    yield label + "abcdefghijklmnopqrstuvwxyz"[count[label] - 1]
                else:
                    yield label

    class AuthorYearStyle(UnsrtStyle):
        default_label_style = "author_year"
        default_sorting_style = "author_year_title"

    register_plugin("pybtex.style.labels", "author_year", AuthorYearLabels, force=True)
    register_plugin("pybtex.style.formatting", "author_year", AuthorYearStyle, force=True)


SEARCH_SCORER = Path(__file__).resolve().parent / "tippetop_search.js"


def use_search_scorer(app: Sphinx, config: Any) -> None:
    """Search: chapters before API entries (``html_search_scorer``, an absolute path: Sphinx opens it
    relative to the working directory)."""
    if not config.html_search_scorer:
        config.html_search_scorer = str(SEARCH_SCORER)


_IMG = re.compile(r'<img\b[^>]*>', re.IGNORECASE)
_IMG_SRC = re.compile(r'\bsrc="([^"]+)"')


def png_text_chunks(data: bytes) -> dict[str, str]:
    """The text chunks of a PNG (keyword -> text) as Pillow reads them; {} for bytes that are not a PNG."""
    import io

    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(io.BytesIO(data)) as im:
            return {k: v for k, v in im.info.items() if isinstance(v, str)} if im.format == "PNG" else {}
    except UnidentifiedImageError:
        return {}


def _png_bytes(page: Path, src: str) -> bytes | None:
    """The bytes of the PNG an ``<img src>`` on ``page`` shows (a file beside it or a data URI)."""
    import base64
    from urllib.parse import unquote

    src = html.unescape(src)
    if src.startswith("data:image/png;base64,"):
        return base64.b64decode(src.split(",", 1)[1])
    if "://" in src or src.startswith("data:") or not src.split("?")[0].endswith(".png"):
        return None
    path = page.parent / unquote(src.split("?")[0])
    return path.read_bytes() if path.is_file() else None


def tag_png_text_sizes(app: Sphinx, exception: Exception | None) -> None:
    """After an HTML build, give every ``<img>`` of a PNG with a ``Tippetop-Text`` chunk the attribute
    ``data-tippetop-text`` with that text (pages already tagged are left as they are)."""
    if exception is not None or app.builder.format != "html":
        return
    for page in Path(app.outdir).rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        if "<img" not in text:
            continue

        def tag(m: re.Match[str], page: Path = page) -> str:
            tag_html = m.group(0)
            src = _IMG_SRC.search(tag_html)
            if "data-tippetop-text=" in tag_html or src is None:
                return tag_html
            data = _png_bytes(page, src.group(1))
            chunk = png_text_chunks(data).get("Tippetop-Text") if data else None
            if not chunk:
                return tag_html
            return tag_html[:4] + f' data-tippetop-text="{html.escape(chunk)}"' + tag_html[4:]

        new = _IMG.sub(tag, text)
        if new != text:
            page.write_text(new, encoding="utf-8")


def setup(app: Sphinx) -> dict[str, Any]:
    register_bibliography_style()
    app.connect("build-finished", tag_png_text_sizes)
    app.connect("config-inited", use_search_scorer)
    app.add_node(paper_ref, html=(_visit_paper_ref, _depart_paper_ref), latex=(_visit_plain, _depart_plain),
                 text=(_visit_plain, _depart_plain), man=(_visit_plain, _depart_plain),
                 texinfo=(_visit_plain, _depart_plain))
    app.add_role("paper", paper_role)
    app.connect("doctree-resolved", resolve_paper_refs)
    app.connect("doctree-resolved", nowrap_table_tokens, priority=900)
    app.connect("env-get-updated", renumber_to_paper, priority=900)
    app.add_config_value("tippetop_paper_numbers", {}, "env", types=[dict])
    app.add_config_value("tippetop_paper_counts", {}, "env", types=[dict])
    app.connect("doctree-read", add_run_note)
    app.connect("doctree-read", fix_html_outputs)
    app.connect("html-page-context", write_ipynb_and_button, priority=502)
    app.connect("html-page-context", dedupe_scripts, priority=900)
    app.connect("env-check-consistency", check_paper_numbering)
    app.connect("doctree-read", mark_errata)
    app.connect("env-merge-info", merge_errata)
    app.connect("env-purge-doc", purge_errata)
    app.connect("env-check-consistency", check_errata)
    return {"version": "0.1", "parallel_read_safe": True, "parallel_write_safe": True}
