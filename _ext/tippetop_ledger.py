"""Sphinx extension for the tippetop book's verification ledger: the pages that render recorded checks.

The chapters record their checks while they run (:class:`tippetop.ledger.Ledger`, rows in
``book/_checks``). This extension keeps the build honest about them:

* Before reading, every chapter with a manifest (``book/_manifests/<chapter>.checks``) whose rows on
  disk are not current (missing, recorded by other code of the chapter or of the library, or not
  the checks its manifest lists) has its rows cleared and its entry dropped from the execution
  cache, and is read again, so a cached or incremental build re-runs it instead of rendering rows
  of an earlier run.
* The pages that render rows (``LAST_DOCS``: the introduction's results box and the ledger page)
  are read after every other page, and read again whenever any page is read.
* ``{results-at-a-glance}`` (in the introduction) renders :func:`tippetop.ledger.glance_markdown`
  from the rows on disk, in a box.
* After reading, :func:`tippetop.ledger.audit` runs on the rows: every problem (a check that did not
  run, a duplicate, a stale row, a label without a verified check) is a warning, an error under ``-W``.
* ``_static/ledger.css`` styles the ledger's tables (folded chapter tables, formulas that scroll in
  their cell, rows as stacked cards on a phone) and the results box.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.application import Sphinx
from sphinx.environment import BuildEnvironment
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

logger = logging.getLogger(__name__)

LEDGER_DOC = "book/ledger"
INTRO_DOC = "book/intro"
LAST_DOCS = (INTRO_DOC, LEDGER_DOC)
BOX_CLASS = "results-at-a-glance"


def _book(app: Sphinx) -> Path:
    return Path(app.srcdir) / "book"


def _checks(app: Sphinx) -> Path:
    """Where the chapters record their rows when the book is built: they run in ``book/``."""
    env = os.environ.get("TIPPETOP_CHECKS_DIR")
    return Path(env) if env else _book(app) / "_checks"


def _stale_chapters(app: Sphinx) -> list[str]:
    """The chapters with a manifest whose rows on disk are not those of a run of the current code."""
    from tippetop import ledger

    book = _book(app)
    mans = ledger.manifests(book / "_manifests")
    rows = ledger.recorded_rows(_checks(app)) if _checks(app).is_dir() else []
    hashes = ledger.current_chapter_hashes(set(mans), book)
    library = ledger.library_hash()
    out = []
    for chapter, man in mans.items():
        mine = [r for r in rows if r.chapter == chapter]
        current = (bool(mine) and sorted(r.id for r in mine) == sorted(man.ids)
                   and all(r.chapter_hash == hashes.get(chapter) and r.library_hash == library for r in mine))
        if not current:
            out.append(chapter)
    return out


def _drop_cached_execution(app: Sphinx, docnames: list[str]) -> None:
    """Remove the execution cache's entries of these documents, so that MyST-NB runs them again."""
    if getattr(app.config, "nb_execution_mode", "") != "cache":
        return
    path = Path(app.config.nb_execution_cache_path or Path(app.outdir).parent / ".jupyter_cache")
    if not path.is_dir():
        return
    from jupyter_cache import get_cache

    cache = get_cache(str(path))
    wanted = {tuple(Path(f"{d}.md").parts[-2:]) for d in docnames}
    for record in cache.list_cache_records():
        if tuple(Path(record.uri).parts[-2:]) in wanted:
            cache.remove_cache(record.pk)
            logger.info("[ledger] dropped the cached execution of %s", record.uri)


def refresh_stale(app: Sphinx, env: BuildEnvironment, added: set[str], changed: set[str],
                  removed: set[str]) -> list[str]:
    """Re-run every chapter whose rows are not current; re-read the ledger's pages whenever anything is read."""
    stale = [f"book/{c}" for c in _stale_chapters(app)]
    stale = [d for d in stale if d in env.found_docs]
    if stale:
        logger.info("[ledger] rows not current, re-running: %s", ", ".join(stale))
        for doc in stale:
            (_checks(app) / f"{Path(doc).name}.jsonl").unlink(missing_ok=True)
        _drop_cached_execution(app, stale)
    extra = set(stale)
    if (added | changed | extra) - set(LAST_DOCS):
        extra |= {d for d in LAST_DOCS if d in env.found_docs}
    return sorted(extra)


def ledger_last(app: Sphinx, env: BuildEnvironment, docnames: list[str]) -> None:
    """Read (and so execute) the ledger's pages after every chapter whose checks they render."""
    for doc in LAST_DOCS:
        if doc in docnames:
            docnames.remove(doc)
            docnames.append(doc)


class ResultsAtAGlance(SphinxDirective):
    """``{results-at-a-glance}``: the counts of the recorded checks, in a box (read after every chapter)."""

    has_content = False
    optional_arguments = 0

    def run(self) -> list[nodes.Node]:
        from tippetop import ledger

        book = _book(self.env.app)
        rows = ledger.recorded_rows(_checks(self.env.app)) if _checks(self.env.app).is_dir() else []
        if not rows:
            return [self.state.document.reporter.warning(
                "results-at-a-glance: no recorded checks in book/_checks (the chapters did not run)", line=self.lineno)]
        toc = Path(self.env.app.srcdir) / "_toc.yml"
        text = ledger.glance_markdown(rows, ledger.errata(book / "errata.md"), ledger.book_chapters(toc),
                                      ledger.book_parts(toc), ledger.manifests(book / "_manifests"))
        box = nodes.admonition(classes=["admonition", BOX_CLASS])
        box += nodes.title("Results at a glance", "Results at a glance")
        self.state.nested_parse(StringList(text.splitlines(), source="results-at-a-glance"), self.content_offset,
                                box)
        for chapter in {r.chapter for r in rows}:
            self.env.note_dependency(str(_checks(self.env.app) / f"{chapter}.jsonl"))
        return [box]


def report_problems(app: Sphinx, env: BuildEnvironment) -> None:
    """Every problem of the recorded checks is a warning (an error under ``-W``)."""
    from tippetop import ledger

    if not _checks(app).is_dir():
        logger.warning("the ledger has no recorded checks: %s does not exist", _checks(app), location=LEDGER_DOC)
        return
    for problem in ledger.audit(_checks(app), book=_book(app)):
        logger.warning("ledger: %s", problem, location=LEDGER_DOC)


def css_after_the_site_css(app: Sphinx, config: Any) -> None:
    """Jupyter Book lists every CSS file of ``_static`` in ``html_css_files``, ledger.css before tippetop.css;
    it is dropped there and added by :func:`setup` instead, once, after them (its rules win a tie)."""
    config.html_css_files = [f for f in config.html_css_files
                             if (f[0] if isinstance(f, (tuple, list)) else f) != "ledger.css"]


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("config-inited", css_after_the_site_css)
    app.connect("env-get-outdated", refresh_stale)
    app.connect("env-before-read-docs", ledger_last)
    app.connect("env-check-consistency", report_problems)
    app.add_directive("results-at-a-glance", ResultsAtAGlance)
    app.add_css_file("ledger.css", priority=900)
    return {"version": "0.1", "parallel_read_safe": False, "parallel_write_safe": True}
