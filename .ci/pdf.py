"""The whole book as one PDF, numbered like the site: ``_build/html/tippetop.pdf``.

README command 1 (``bash .ci/build``) runs this after the html build:

1. ``jupyter-book build . --builder singlehtml -W -n --keep-going`` writes every chapter, in the order
   of ``_toc.yml``, into one page, ``_build/singlehtml/book/intro.html``. It reads the executed notebooks from the same
   execution cache as the html build (``_build/.jupyter_cache``), so nothing is computed again, and the
   site's own extensions give the figures and equations the same numbers as on the site (the paper's
   "(3)", "Fig. 3"; the book's "(B2)", "Fig. B19").
2. Debian's chromium (headless, driven by Playwright, no network) opens that page from a local HTTP
   server, waits until MathJax has typeset every formula and every image has loaded, and prints it
   (A4, print style sheet, page numbers "page n of N" in the footer).

The site links the PDF from every page's download menu (``_ext/tippetop_pdf.py``).
``tests/test_pdf.py`` reads it back (page count, chapter titles, equation numbers, no raw TeX, no
missing glyph, figures).

Usage: ``.venv/bin/python .ci/pdf.py [--no-build]`` (``--no-build``: print an existing singlehtml build).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
from site_helpers import CHROMIUM_ARGS, chromium_path, serve  # the browser tests' chromium and server

SINGLE = REPO / "_build" / "singlehtml"
PDF = REPO / "_build" / "html" / "tippetop.pdf"
ROOT_PAGE = "book/intro.html"
PAGE = "tippetop.html"  # the copy of ROOT_PAGE that is printed
FOOTER = ('<div style="width: 100%; font-size: 8px; font-family: DejaVu Sans, sans-serif; color: #555;'
          ' text-align: center;">Dynamics of an Inverting Tippe Top, re-derived &#8212; page '
          '<span class="pageNumber"></span> of <span class="totalPages"></span></div>')
# What the printed page leaves out: the theme's navigation (sidebars, header, footer, prev/next links),
# the "run this chapter" notes (their links point into the site), the folded code cells ("Show code cell
# source": a printed page cannot unfold them; their outputs stay), and the play/step buttons of an
# animation (the printed page shows its first frame).
# Display equations may not be cut at the right margin: a wide one is scaled down instead (below).
PRINT_WIDTH_PX = round((210 - 14 - 14) / 25.4 * 96)  # A4's width less @page's side margins, in CSS px
PRINT_CSS = """
@page { size: A4; margin: 16mm 14mm 18mm 14mm; }
.bd-header, .bd-sidebar-primary, .bd-sidebar-secondary, .bd-footer, .bd-footer-article,
.bd-footer-content, .prev-next-area, .header-article, .tippetop-run-note, .skip-link,
.bd-header-announcement, #pst-back-to-top, .search-button-field, .sidebar-toggle, .toggle-hidden,
.cell_input.toggle-hidden, details.hide.above-input, .anim-controls, .anim-slider, .anim-state
{ display: none !important; }
.bd-main .bd-content .bd-article-container { max-width: 100% !important; }
.bd-page-width { max-width: 100% !important; }
html { font-size: 14px; }
body { background: white !important; }
figure, img, .MathJax, mjx-container[display="true"], table, .cell_output img { break-inside: avoid; }
h1, h2, h3, h4 { break-after: avoid; break-inside: avoid; }  /* a heading never split by a page break */
mjx-container[display="true"] { overflow: visible !important; }
.pst-scrollable-table-container, div.highlight, .cell_output .output { overflow: visible !important; }
table { max-width: none !important; }
th, td { overflow-wrap: normal !important; word-break: normal !important; hyphens: manual !important; }  /* "paper", not "pape/r" */
"""


def build_singlehtml() -> None:
    """The book on one page (the executed notebooks come from the html build's cache)."""
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    subprocess.run([str(jupyter_book), "build", ".", "--builder", "singlehtml", "-W", "-n", "--keep-going"],
                   cwd=REPO, check=True)
    if not (SINGLE / ROOT_PAGE).is_file():
        sys.exit(f"error: the singlehtml build wrote no {SINGLE / ROOT_PAGE}")


def print_pdf(out: Path = PDF) -> Path:
    """Print the singlehtml page to ``out`` with Debian's chromium; returns ``out``."""
    from playwright.sync_api import sync_playwright

    out.parent.mkdir(parents=True, exist_ok=True)
    # Sphinx writes the single page as book/intro.html (the root document's name) but with every link
    # relative to the build's root (_static/..., _images/...): a copy at the root reads them right.
    (SINGLE / PAGE).write_text((SINGLE / ROOT_PAGE).read_text(encoding="utf-8"), encoding="utf-8")
    with serve(SINGLE) as base, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_ARGS, headless=True)
        try:
            # The window is as wide as the printed column (A4 less the margins, 182 mm = 688 CSS px), so that
            # what is measured below is the layout that is printed.
            context = browser.new_context(viewport={"width": PRINT_WIDTH_PX, "height": 1000}, color_scheme="light")
            page = context.new_page()
            page.set_default_timeout(180_000)
            # Nothing leaves the machine: every request to another host is refused.
            page.route("**/*", lambda route: route.continue_() if route.request.url.startswith(base)
                       or route.request.url.startswith("data:") else route.abort())
            page.goto(base + PAGE, wait_until="load")
            page.add_style_tag(content=PRINT_CSS)
            page.emulate_media(media="print")
            page.evaluate("() => document.documentElement.dataset.theme = 'light'")
            # MathJax typesets the whole page (thousands of formulas) asynchronously after load.
            page.wait_for_function("() => window.MathJax && MathJax.startup && MathJax.startup.promise"
                                   " && MathJax.typesetPromise", polling=200)
            page.evaluate("() => MathJax.startup.promise.then(() => MathJax.typesetPromise())")
            page.wait_for_function("() => [...document.images].every(i => i.complete)", polling=200)
            # Folded dropdowns (the ledger's per-chapter tables) print open: a printed page cannot unfold them.
            # The folded code cells (details.hide) stay folded, as on the site.
            page.evaluate("() => document.querySelectorAll('details.sd-dropdown').forEach(d => { d.open = true; })")
            # A display equation, table or code block wider than the printed column is scaled to fit
            # (a printed page cannot scroll: the columns beyond the margin would be lost).
            page.evaluate("""() => {
                for (const m of document.querySelectorAll('mjx-container[display="true"]')) {
                    const box = m.parentElement.getBoundingClientRect().width;
                    const inner = m.firstElementChild ? m.firstElementChild.getBoundingClientRect().width : 0;
                    if (box > 0 && inner > box) m.style.fontSize = (100 * box / inner).toFixed(1) + '%';
                }
                for (const el of document.querySelectorAll('table, div.highlight pre, .cell_output pre')) {
                    const column = document.querySelector('.bd-article').getBoundingClientRect().width;
                    // a table whose last column runs past its own box (a scroll wrapper) is as wide as its cells;
                    // the wrapper must not clip it on paper
                    for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
                        p.style.overflow = 'visible';
                    }
                    el.style.maxWidth = 'none';
                    const left = el.getBoundingClientRect().left;
                    const cells = [...el.querySelectorAll('th, td')].map(c => c.getBoundingClientRect().right - left);
                    const wide = Math.max(el.scrollWidth, ...cells);
                    if (column > 0 && wide > column) el.style.zoom = (column / wide).toFixed(3);
                }
            }""")
            page.pdf(path=str(out), format="A4", print_background=True, display_header_footer=True,
                     header_template="<span></span>", footer_template=FOOTER, prefer_css_page_size=True,
                     outline=True, tagged=True)
        finally:
            browser.close()
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--no-build", action="store_true", help="print the existing _build/singlehtml")
    parser.add_argument("--out", type=Path, default=PDF, help=f"where to write the PDF (default {PDF})")
    args = parser.parse_args()
    if not args.no_build:
        build_singlehtml()
    out = print_pdf(args.out)
    print(f"The book as one PDF: {out.relative_to(REPO) if out.is_relative_to(REPO) else out} "
          f"({out.stat().st_size / 1e6:.1f} MB)")


if __name__ == "__main__":
    main()
