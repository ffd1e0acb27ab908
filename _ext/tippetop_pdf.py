"""Sphinx extension for the tippetop book: the whole book as one PDF in every page's download menu.

README command 1 prints the book to ``_build/html/tippetop.pdf`` after the html build (``.ci/pdf.py``:
the single-page html build printed by headless chromium). This extension adds a link to that file,
"whole book (.pdf)", to the download menu at the top of every page of the html site.
"""

from __future__ import annotations

from typing import Any

from docutils import nodes
from sphinx.application import Sphinx

PDF_NAME = "tippetop.pdf"  # .ci/pdf.py writes it to the root of the html site
BUTTON_LABEL = "download-book-pdf-button"


def add_pdf_button(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any],
                   doctree: nodes.document | None) -> None:
    """Add "whole book (.pdf)" to the page's download menu (html and dirhtml builds only)."""
    if app.builder.name not in ("html", "dirhtml"):
        return
    for group in context.get("header_buttons", []):
        if group.get("label") != "download-buttons":
            continue
        buttons = group["buttons"]
        if not any(b.get("label") == BUTTON_LABEL for b in buttons):
            buttons.append({
                "type": "link",
                "url": context["pathto"](PDF_NAME, 1),
                "text": "whole book (.pdf)",
                "icon": "fas fa-book",
                "tooltip": "Download the whole book as one PDF",
                "label": BUTTON_LABEL,
            })


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("html-page-context", add_pdf_button, priority=503)
    return {"version": "0.1", "parallel_read_safe": True, "parallel_write_safe": True}
