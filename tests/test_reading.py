"""The book as a reader sees it, measured in a real browser on the built site (issue 13).

Every page of ``_toc.yml`` is opened in headless Debian chromium at a desktop width (1280 px) and
at a phone's width (390 px), and in dark mode, and the rendered boxes are measured:

* every figure is on the page: no ``<Figure size ...>`` text where a figure should be, no figure
  caption without its loaded image, and no PNG of the site with an axes that plots nothing (each
  PNG made by ``tippetop.plotting.figure_png`` or an explorer carries a ``Tippetop-Data`` text chunk);
* every display equation lies inside the text column: at 1280 px at its full size (the site's
  fitting script may shrink it by at most 10 %), at 390 px after the script has shrunk it, with
  nothing cut off; no page is wider than a 390 px screen;
* the reader sees the paper's printed numbers, never a LaTeX label of the paper's source;
* code steps aside: at least half of each chapter's code cells are folded;
* in dark mode every text has a contrast of at least 4.5:1 against what is behind it;
* the introduction links the paper.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import PIL.Image
import pytest
from site_helpers import REPO, site_dir, toc_docnames, watch

import tippetop

PAGES = toc_docnames()
NOTEBOOK_PAGES = [d for d in PAGES if "kernelspec:" in (REPO / f"{d}.md").read_text(encoding="utf-8")[:800]]
LABELS = (REPO / "book" / "_data" / "paper_labels.txt").read_text().split()
FIGURE_REPR = re.compile(r"<Figure size \d+x\d+ with \d+ Axes>")
# a label of the paper as a reader would read it: "(ddth3)" or the bare name, outside code
# labels that are also names of the library (tippetop.T_upp, tippetop.dyn_sys_theta) are code, not labels,
# when they stand alone; in parentheses they are always the paper's label
_LIBRARY_NAMES = {lab for lab in LABELS if re.fullmatch(r"[A-Za-z_]\w*", lab) and hasattr(tippetop, lab)}
LABEL_TEXT = re.compile(r"\((?:{})\)|\b(?:{})\b".format(
    "|".join(map(re.escape, LABELS)),
    "|".join(re.escape(lab) for lab in LABELS
             if re.search(r"[_0-9]|[a-z][A-Z]", lab) and lab not in _LIBRARY_NAMES)))
MIN_SCALE_DESKTOP = 0.9
DOI = "doi.org/10.3842/SIGMA.2014.017"


def _open(browser, url: str, width: int, scheme: str = "light"):
    context = browser.new_context(viewport={"width": width, "height": 900}, color_scheme=scheme)
    page = context.new_page()
    page.set_default_timeout(30_000)
    log = watch(page)
    response = page.goto(url, wait_until="load")
    assert response is not None and response.ok, f"{url}: HTTP {response and response.status}"
    page.wait_for_function("() => document.documentElement.hasAttribute('data-equations-fitted')", timeout=30_000)
    return context, page, log


_EQUATIONS = """() => {
    const article = document.querySelector('article.bd-article') || document.querySelector('main');
    const col = article.getBoundingClientRect();
    return [...article.querySelectorAll('mjx-container[display="true"]')].map(box => {
        const r = box.getBoundingClientRect();
        const holder = box.closest('div.math, div.cell_output, .math-wrapper') || box.parentElement;
        const eqno = holder.querySelector(':scope > span.eqno');
        const e = eqno ? eqno.getBoundingClientRect() : null;
        return {id: holder.id || (box.closest('[id]') || {}).id || '', scale: parseFloat(box.getAttribute('data-fit-scale') || '1'),
                left: r.left, right: r.right, colLeft: col.left, colRight: col.right,
                scroll: box.scrollWidth, client: box.clientWidth,
                overlap: e ? !(e.left >= r.right - 1 || e.right <= r.left + 1) : false,
                tex: (box.querySelector('mjx-assistive-mml') || {textContent: ''}).textContent.slice(0, 60)};
    });
}"""

_VISIBLE_TEXT = """() => {
    const article = (document.querySelector('article.bd-article') || document.querySelector('main')).cloneNode(true);
    article.querySelectorAll('pre, code, script, style, mjx-container, .cell_input, .highlight, .sig, span.pre').forEach(e => e.remove());
    return article.innerText || article.textContent;
}"""

_FIGURES = """async () => {
    const out = [];
    for (const fig of document.querySelectorAll('article figure, article div.figure')) {
        const cap = fig.querySelector('figcaption, .caption');
        const img = fig.querySelector('img');
        if (img) { img.scrollIntoView(); if (!img.complete) await new Promise(r => { img.onload = r; img.onerror = r; setTimeout(r, 5000); }); }
        out.push({id: fig.id, caption: cap ? cap.textContent.trim().slice(0, 60) : '',
                  img: !!img, loaded: !!img && img.complete && img.naturalWidth > 0, w: img ? img.naturalWidth : 0});
    }
    return out;
}"""

_CELLS = """() => [...document.querySelectorAll('article div.cell')].filter(c => c.querySelector('.cell_input')).map(c => ({
    folded: c.classList.contains('tag_hide-input') || c.classList.contains('tag_remove-input')
            || !!c.querySelector('details.hide, .toggle-hidden, button.toggle-button')}))"""

_CONTRAST = """() => {
    function rgba(s) { const m = s.match(/rgba?\\(([^)]+)\\)/); if (!m) return [0, 0, 0, 0];
        const p = m[1].split(/[ ,\\/]+/).filter(Boolean).map(Number); return [p[0], p[1], p[2], p.length > 3 ? p[3] : 1]; }
    function lum(c) { const f = v => { v /= 255; return v <= 0.03928 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); };
        return 0.2126 * f(c[0]) + 0.7152 * f(c[1]) + 0.0722 * f(c[2]); }
    function over(top, bottom) { const a = top[3]; return [0, 1, 2].map(i => top[i] * a + bottom[i] * (1 - a)).concat([1]); }
    function background(el) {
        const layers = [];
        for (let e = el; e; e = e.parentElement) { const c = rgba(getComputedStyle(e).backgroundColor); if (c[3] > 0) layers.push(c); if (c[3] >= 1) break; }
        let bg = [255, 255, 255, 1];
        if (layers.length && layers[layers.length - 1][3] >= 1) bg = layers.pop();
        for (let i = layers.length - 1; i >= 0; i--) bg = over(layers[i], bg);
        return bg;
    }
    const article = document.querySelector('article.bd-article') || document.querySelector('main');
    const bad = []; let n = 0;
    const walker = document.createTreeWalker(article, NodeFilter.SHOW_TEXT);
    const seen = new Set();
    while (walker.nextNode()) {
        const t = walker.currentNode; if (!t.textContent.trim()) continue;
        const el = t.parentElement; if (!el || seen.has(el) || el.closest('mjx-container, script, style')) continue;
        seen.add(el);
        const r = el.getBoundingClientRect(); const st = getComputedStyle(el);
        if (r.width === 0 || r.height === 0 || st.visibility === 'hidden' || parseFloat(st.opacity) === 0) continue;
        const bg = background(el); const fg = over(rgba(st.color), bg);
        const L1 = lum(fg), L2 = lum(bg); const ratio = (Math.max(L1, L2) + 0.05) / (Math.min(L1, L2) + 0.05);
        n++;
        if (ratio < 4.5) bad.push({text: t.textContent.trim().slice(0, 40), ratio: Math.round(ratio * 100) / 100,
                                   tag: el.tagName + '.' + el.className.toString().slice(0, 40), fg: st.color});
    }
    return {n, bad, theme: document.documentElement.dataset.theme};
}"""


@pytest.mark.parametrize("docname", PAGES)
def test_desktop_page_reads_as_the_paper(browser, base_url, docname):
    """At 1280 px: every figure present, every equation in the column at full size, no LaTeX label, code folded."""
    context, page, log = _open(browser, f"{base_url}{docname}.html", 1280)
    try:
        problems: list[str] = []
        text = page.evaluate(_VISIBLE_TEXT)
        problems += [f"figure shown as text: {m}" for m in FIGURE_REPR.findall(text)]
        labels = sorted(set(LABEL_TEXT.findall(text)))
        problems += [f"a LaTeX label of the paper stands in the text: {lab!r}" for lab in labels]
        for fig in page.evaluate(_FIGURES):
            if fig["caption"] and not fig["loaded"]:
                problems.append(f"figure {fig['id'] or fig['caption']!r} has a caption but no loaded image")
        for eq in page.evaluate(_EQUATIONS):
            where = f"equation {eq['id'] or eq['tex']!r}"
            if eq["scale"] < MIN_SCALE_DESKTOP:
                problems.append(f"{where} is {1 / eq['scale']:.2f}x too wide for the column at 1280 px: break it")
            if eq["right"] > eq["colRight"] + 1 or eq["left"] < eq["colLeft"] - 1:
                problems.append(f"{where} sticks out of the text column")
            if eq["scroll"] > eq["client"] + 1:
                problems.append(f"{where} is cut off ({eq['scroll']} px in a {eq['client']} px box)")
            if eq["overlap"]:
                problems.append(f"{where}: its number overlaps the equation")
        if docname in NOTEBOOK_PAGES:
            cells = page.evaluate(_CELLS)
            folded = sum(c["folded"] for c in cells)
            if cells and folded * 2 < len(cells):
                problems.append(f"only {folded} of {len(cells)} code cells are folded (at least half should be)")
        if docname == PAGES[0]:
            hrefs = page.evaluate("() => [...document.querySelectorAll('article a')].map(a => a.href)")
            if not any(DOI in h for h in hrefs):
                problems.append(f"the introduction does not link the paper ({DOI})")
        assert not problems, f"{docname}:\n  " + "\n  ".join(problems)
        assert not log.problems(), f"{docname}:\n" + "\n".join(log.problems())
    finally:
        context.close()


@pytest.mark.parametrize("docname", PAGES)
def test_phone_page_fits_the_screen(browser, base_url, docname):
    """At 390 px: no page wider than the screen, every display equation inside the column, nothing cut off."""
    context, page, _ = _open(browser, f"{base_url}{docname}.html", 390)
    try:
        problems: list[str] = []
        width = page.evaluate("() => document.documentElement.scrollWidth")
        if width > 390:
            wide = page.evaluate("""() => [...document.querySelectorAll('article *')].filter(e => e.getBoundingClientRect().right > 391)
                .slice(0, 3).map(e => e.tagName + '.' + e.className.toString().slice(0, 40))""")
            problems.append(f"the page is {width} px wide on a 390 px screen (widest: {wide})")
        for eq in page.evaluate(_EQUATIONS):
            where = f"equation {eq['id'] or eq['tex']!r}"
            if eq["right"] > eq["colRight"] + 1:
                problems.append(f"{where} sticks out of the column at 390 px")
            if eq["scroll"] > eq["client"] + 1:
                problems.append(f"{where} is cut off at 390 px even at scale {eq['scale']}")
        assert not problems, f"{docname}:\n  " + "\n  ".join(problems)
    finally:
        context.close()


@pytest.mark.parametrize("docname", PAGES)
def test_dark_mode_contrast(browser, base_url, docname):
    """In dark mode every visible text of the page has a contrast of at least 4.5:1 (WCAG AA), tables included."""
    context, page, _ = _open(browser, f"{base_url}{docname}.html", 1280, scheme="dark")
    try:
        found = page.evaluate(_CONTRAST)
        assert found["theme"] == "dark", f"{docname}: the page did not switch to dark mode ({found['theme']})"
        assert found["n"] > 0
        assert not found["bad"], f"{docname}: {len(found['bad'])} of {found['n']} texts below 4.5:1, e.g. {found['bad'][:5]}"
    finally:
        context.close()


def _png_texts(path: Path) -> dict[str, str]:
    with PIL.Image.open(path) as im:
        return {k: v for k, v in im.info.items() if isinstance(v, str)}


def test_every_plot_of_the_site_shows_data():
    """Every PNG of the site says (Tippetop-Data) that none of its axes is empty; every figure image carries the chunk."""
    site = site_dir()
    pngs = sorted((site / "_images").glob("*.png"))
    assert pngs, "the site has no PNG images"
    missing, empty = [], []
    for png in pngs:
        data = _png_texts(png).get("Tippetop-Data")
        if data is None:
            missing.append(png.name)
            continue
        fields = dict(part.split("=") for part in data.split())
        if int(fields["empty"]) > 0:
            empty.append(f"{png.name}: {data}")
    assert not empty, f"plots with an empty axes: {empty}"
    assert not missing, (f"{len(missing)} of {len(pngs)} PNGs were not made by tippetop.plotting.figure_png or an "
                         f"explorer, so their data cannot be checked: {missing[:5]}")


def test_ledger_rows_that_differ_are_marked(browser, base_url):
    """The ledger renders recorded rows; each 'differs' row is highlighted and links to an erratum."""
    context, page, _ = _open(browser, f"{base_url}book/ledger.html", 1280)
    try:
        rows = page.evaluate("""() => [...document.querySelectorAll('article tbody tr')].map(tr => ({
            differs: !!tr.querySelector('.ledger-differs'), holds: !!tr.querySelector('.ledger-holds'),
            erratum: [...tr.querySelectorAll('a')].some(a => /errata/.test(a.getAttribute('href') || '')),
            bg: getComputedStyle(tr).backgroundColor}))""")
        assert len(rows) >= 40 and all(r["differs"] or r["holds"] for r in rows)
        differs = [r for r in rows if r["differs"]]
        assert differs and all(r["erratum"] for r in differs)
        assert {r["bg"] for r in differs}.isdisjoint({r["bg"] for r in rows if r["holds"]})
    finally:
        context.close()


def test_screenshot_command_is_documented():
    contributing = (REPO / "CONTRIBUTING.md").read_text(encoding="utf-8")
    assert "tests/screenshots.py" in contributing
    json.dumps(PAGES)  # the screenshot command covers the same pages (it imports toc_docnames)
