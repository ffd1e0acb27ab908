"""The whole book as one PDF (README command 1 prints it to ``_build/html/tippetop.pdf``, see .ci/pdf.py).

Read back with poppler-utils (``pdfinfo``, ``pdftotext``, ``pdfimages``; .ci/build installs them): a
page count in a plausible range, every chapter's title in the text, the same equation and figure
numbers as the html site in the same order (the paper's "(3)", "Fig. 3" and the book's "(B2)",
"Fig. B19"), no raw TeX or unrendered MyST role, no missing glyph, every table whole (no column cut at the
margin), every figure of the site as an image, and a link to the PDF in the download menu of every page.
"""

from __future__ import annotations

import html
import re
import shutil
import subprocess
from collections import Counter
from functools import cache
from pathlib import Path

import pytest
from site_helpers import REPO, site_dir, toc_docnames

PDF_NAME = "tippetop.pdf"
PAGES = (100, 800)  # 292 pages with the one-page API reference; a book of 15 chapters, never a handful
# TeX that MathJax did not typeset, or a MyST role shown as text (not \label: the ledger and the API name it).
RAW = re.compile(r"\\(?:frac|begin|end|mathrm|mathbf|boldsymbol|theta|omega|lambda|sqrt|left|right|cdot|ddot|"
                 r"dot|tilde|hat|eqref|partial|sum|int|tfrac|dfrac|text|quad)\b|\\\(|\\\[|\$\$|"
                 r"\{(?:glue:text|glue|eq|doc|ref|numref|paper|prf:ref|cite:p|cite:t)\}`")
# a missing glyph: U+FFFD (replacement), U+25A1 (white square, the usual "tofu")
TOFU = re.compile("[\ufffd\u25a1]")
PRIVATE_USE = range(0xE000, 0xF900)  # the icons of the theme's Font Awesome (admonitions), drawn by that font


def _tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        pytest.fail(f"{name} not found: apt-get install poppler-utils (.ci/build does this as root)", pytrace=False)
    return path


@cache
def pdf() -> Path:
    path = site_dir() / PDF_NAME
    if not path.is_file():
        pytest.fail(f"no {path}: README command 1 (bash .ci/build) prints it with .ci/pdf.py", pytrace=False)
    return path


@cache
def text(layout: bool = True) -> str:
    """The PDF's text: laid out as printed (lines of a display end with its number), or in reading order
    (``layout=False``: the lines of one table cell stay together)."""
    return subprocess.run([_tool("pdftotext"), *(["-layout"] if layout else []), str(pdf()), "-"], check=True,
                          capture_output=True, text=True).stdout


def _words(s: str) -> str:
    """White space folded; pdftotext puts a space between a code span and the colon or parenthesis
    beside it ("tippetop.model : the top ...", "( book/_data )"), which the page's <title> does not have,
    and keeps the hyphen of a word broken at a line's end ("cross- check")."""
    s = " ".join(s.split()).replace(" :", ":").replace("( ", "(").replace(" )", ")")
    return re.sub(r"(?<=\w)- (?=\w)", "-", s)  # a word broken at its hyphen at a line's end


def _site_page(doc: str) -> str:
    return (site_dir() / f"{doc}.html").read_text(encoding="utf-8")


def test_page_count_in_range():
    info = subprocess.run([_tool("pdfinfo"), str(pdf())], check=True, capture_output=True, text=True).stdout
    pages = int(re.search(r"^Pages:\s+(\d+)", info, re.MULTILINE).group(1))
    assert PAGES[0] <= pages <= PAGES[1], f"{pages} pages"
    last = f"page {pages} of {pages}"  # the footer numbers every page
    assert last in _words(text()), f"no footer {last!r} on the last page"


@pytest.mark.parametrize("doc", toc_docnames())
def test_every_chapter_title_is_in_the_pdf(doc):
    """Each chapter's title is in the PDF twice: in the contents and as the chapter's heading."""
    title = re.search(r"<title>(.*?) &#8212; ", _site_page(doc))
    assert title, f"no <title> in {doc}.html"
    plain = _words(html.unescape(title.group(1)))
    times = _words(text()).count(plain)
    assert times >= (1 if doc == toc_docnames()[0] else 2), f"the title of {doc}, {plain!r}, is {times} times in the PDF"


def _site_numbers() -> list[str]:
    """Every display equation's and figure's number on the site, through the book in reading order."""
    found = []
    for doc in toc_docnames():
        found += re.findall(r'<span class="(?:eqno|caption-number)">\s*((?:Fig\. )?\(?[A-Z]?\d+\)?)', _site_page(doc))
    return [_words(n) for n in found]


def test_equation_and_figure_numbers_as_on_the_site():
    site = _site_numbers()
    assert len(site) > 50 and "(3)" in site and "Fig. 3" in site, site[:20]
    pattern = re.compile(r"\((?:B?\d+)\)(?=\s*$)|Fig\. B?\d+", re.MULTILINE)  # (n) ends a line of a display
    in_pdf = [_words(m.group(0)) for m in pattern.finditer(text())]
    # The site's numbers, in the site's order, are a subsequence of the numbers the PDF shows.
    it = iter(in_pdf)
    missing = [n for n in site if not any(n == m for m in it)]
    assert not missing, f"{len(missing)} of the site's {len(site)} numbers missing or out of order in the PDF, " \
                        f"first {missing[:10]}"


def test_no_raw_tex_and_no_missing_glyph():
    body = text()
    raw = sorted({m.group(0) for m in RAW.finditer(body)})
    assert not raw, f"raw TeX or MyST in the PDF's text: {raw[:20]}"
    tofu = [(m.start(), body[max(0, m.start() - 40):m.start() + 40]) for m in TOFU.finditer(body)]
    assert not tofu, f"{len(tofu)} missing glyphs, e.g. {tofu[:5]}"
    # Every other character is one that an installed font has (chromium draws an empty box otherwise,
    # and the text still reads right); the icons are in the embedded Font Awesome.
    fc_list = _tool("fc-list")
    uncovered = [c for c in sorted({c for c in body if ord(c) > 127 and ord(c) not in PRIVATE_USE})
                 if not subprocess.run([fc_list, f":charset={ord(c):x}", "family"], check=True, capture_output=True,
                                       text=True).stdout.strip()]
    assert not uncovered, f"characters no installed font has: {[f'U+{ord(c):04X} {c}' for c in uncovered]}"
    fonts = subprocess.run([_tool("pdffonts"), str(pdf())], check=True, capture_output=True, text=True).stdout
    if any(ord(c) in PRIVATE_USE for c in body):
        assert "FontAwesome" in fonts, fonts


def _together(words: list[str], stream: list[str]) -> bool:
    """Whether all ``words`` occur in ``stream`` close together, around an occurrence of the first one (a
    table's wrapped headings come out line by line across the row, so not in their order)."""
    need = Counter(words)
    span = 3 * len(words) + 5
    return any(not need - Counter(stream[max(0, k - span):k + span]) for k, w in enumerate(stream) if w == words[0])


def test_every_table_column_is_in_the_pdf():
    """A printed page cannot scroll: a table wider than the column must be shrunk, not cut at the margin
    (chromium leaves the cut columns out of the PDF). The headings of every table of the site are in the
    PDF's text, together."""
    stream = text(layout=False).split()
    cut = []
    for doc in toc_docnames():
        for head in re.findall(r"<thead>(.*?)</thead>", _site_page(doc), re.DOTALL):
            cells = [_words(html.unescape(re.sub(r"<[^>]+>", " ", c))) for c in re.findall(r"<th\b[^>]*>(.*?)</th>", head, re.DOTALL)]
            words = " ".join(c for c in cells if "\\(" not in c).split()
            if words and not _together(words, stream):
                cut.append(f"{doc}: {' | '.join(cells)}")
    assert not cut, f"{len(cut)} tables with columns missing from the PDF: {cut[:8]}"


def test_every_figure_of_the_site_is_an_image_in_the_pdf():
    listing = subprocess.run([_tool("pdfimages"), "-list", str(pdf())], check=True, capture_output=True,
                             text=True).stdout.splitlines()[2:]
    images = [row.split() for row in listing if row.split()[2] == "image" and int(row.split()[3]) >= 150]
    figures = sum(len(re.findall(r"<img\b[^>]*\bsrc=\"(?:\.\./)*_images/", _site_page(doc))) for doc in toc_docnames())
    assert figures > 20, figures
    assert len(images) >= figures, f"{len(images)} images of 150 px or wider in the PDF, {figures} figures on the site"


@pytest.mark.parametrize("doc", toc_docnames())
def test_the_site_links_the_pdf_from_its_download_menu(doc):
    depth = doc.count("/")
    href = "../" * depth + PDF_NAME
    assert f'href="{href}"' in _site_page(doc), f"{doc}.html does not link {href}"
    assert (site_dir() / PDF_NAME).resolve() == pdf().resolve()


def test_the_pdf_is_made_by_command_1():
    assert ".ci/pdf.py" in (REPO / ".ci" / "build").read_text(encoding="utf-8")
