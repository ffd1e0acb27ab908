"""The book as a reader sees it, measured in a real browser on the built site (issue 13).

Every page of ``_toc.yml`` is opened in headless Debian chromium at a desktop width (1280 px) and
at a phone's width (390 px), and in dark mode, and the rendered boxes are measured:

* every figure is on the page: no ``<Figure size ...>`` text where a figure should be, no figure
  caption without its loaded image, and no PNG of the site with an axes that shows no data inside its
  limits (each PNG made by ``tippetop.plotting.figure_png`` or an explorer carries a ``Tippetop-Data``
  text chunk; a curve squeezed onto the frame counts as no data);
* figures at the size shown: the smallest text of every picture (its ``Tippetop-Text`` chunk, or the
  ``data-tippetop-text`` of an animation), scaled by the size the page shows it at, is at least 9 px at 1280 px;
* every table fits its column at 1280 px (none scrolls, none sticks out), and at 390 px a table wider
  than the screen scrolls inside its own box; at both widths no word or number of a cell is broken
  across lines (a hyphenated word may break after its hyphen), and no formula of a cell is cut off;
* every display equation lies inside the text column: at 1280 px at its full size (the site's
  fitting script may shrink it by at most 10 %), at 390 px after the script has shrunk it, with
  nothing cut off; no page is wider than a 390 px screen;
* the reader sees the paper's printed numbers, never a LaTeX label of the paper's source;
* code steps aside: at least half of each chapter's code cells are folded;
* in dark mode every text has a contrast of at least 4.5:1 against what is behind it;
* the introduction links the paper;
* the book's own equations and figures are numbered B1, B2, ... with no gap, and every "(Bn)" or
  "Fig. Bn" the text cites exists;
* every erratum box has the one erratum style and its number ("Erratum N — ...").
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import PIL.Image
import pytest
from site_helpers import REPO, site_dir, toc_docnames, watch

import tippetop
from tippetop.plotting import MIN_TEXT_PX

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


# -- tables ---------------------------------------------------------------------------------------------

_TABLES = """() => {
    const article = document.querySelector('article.bd-article') || document.querySelector('main');
    const col = article.getBoundingClientRect();
    // a plain or hyphenated word may break after its hyphen; anything else broken is a defect
    const wordHyphen = /[-–]/;
    const out = [];
    article.querySelectorAll('table').forEach((t, i) => {
        const r = t.getBoundingClientRect();
        let box = null;  // the box that scrolls the table, if any
        for (let e = t.parentElement; e && e !== article; e = e.parentElement) {
            const ox = getComputedStyle(e).overflowX;
            if ((ox === 'auto' || ox === 'scroll') && e.scrollWidth > e.clientWidth + 1) { box = e; break; }
        }
        const broken = [];
        t.querySelectorAll('th, td').forEach(cell => {
            const walker = document.createTreeWalker(cell, NodeFilter.SHOW_TEXT);
            while (walker.nextNode()) {
                const node = walker.currentNode;
                if (node.parentElement.closest('mjx-container')) continue;
                const re = /\\S+/g; let m;
                while ((m = re.exec(node.textContent))) {
                    const range = document.createRange();
                    range.setStart(node, m.index); range.setEnd(node, m.index + m[0].length);
                    const lines = new Set([...range.getClientRects()].filter(x => x.width > 0).map(x => Math.round(x.top)));
                    if (lines.size < 2) continue;
                    const plainWord = /^[(\\["“‘]*[\\p{L}]+([-–][\\p{L}]+)*[,.;:!?)\\]"”’]*$/u.test(m[0]);
                    if (!(plainWord && wordHyphen.test(m[0]))) broken.push(m[0]);
                }
            }
            const c = cell.getBoundingClientRect();
            cell.querySelectorAll('mjx-container').forEach(mj => {
                // a formula may scroll in its own box; one that sticks out of its cell or is clipped is cut off
                const q = mj.getBoundingClientRect();
                const ox = getComputedStyle(mj).overflowX;
                const clipped = mj.scrollWidth > mj.clientWidth + 1 && !(ox === 'auto' || ox === 'scroll');
                if (clipped || q.right > c.right + 1)
                    broken.push('formula ' + (mj.querySelector('mjx-assistive-mml') || mj).textContent.slice(0, 30));
            });
        });
        const head = (t.querySelector('caption, th') || {textContent: ''}).textContent.trim().slice(0, 40);
        out.push({i, head, width: Math.round(r.width), colLeft: col.left, colRight: col.right, left: r.left, right: r.right,
                  scrolls: box ? [box.scrollWidth, box.clientWidth] : null,
                  boxRight: box ? box.getBoundingClientRect().right : r.right, broken});
    });
    return out;
}"""


def _table_problems(tables: list[dict], width: int) -> list[str]:
    problems = []
    for t in tables:
        where = f"table {t['i']} ({t['head']!r}, {t['width']} px)"
        if width >= 1280 and t["scrolls"]:
            problems.append(f"{where} is wider than its column at {width} px ({t['scrolls'][0]} px in "
                            f"{t['scrolls'][1]} px): its last columns are off-screen")
        if not t["scrolls"] and (t["right"] > t["colRight"] + 1 or t["left"] < t["colLeft"] - 1):
            problems.append(f"{where} sticks out of the column at {width} px")
        if t["boxRight"] > t["colRight"] + 1:
            problems.append(f"{where}: its scrolling box sticks out of the column at {width} px")
        if t["broken"]:
            problems.append(f"{where}: {len(t['broken'])} words or numbers broken across lines at {width} px, "
                            f"e.g. {t['broken'][:5]}")
    return problems


@pytest.mark.parametrize("width", [1280, 390])
@pytest.mark.parametrize("docname", PAGES)
def test_tables_show_every_column(browser, base_url, docname, width):
    """Every table on the page: in its column at 1280 px, in its own scrolling box at most at 390 px;
    no word, number or formula of a cell broken or cut off."""
    context, page, _ = _open(browser, f"{base_url}{docname}.html", width)
    try:
        problems = _table_problems(page.evaluate(_TABLES), width)
        assert not problems, f"{docname}:\n  " + "\n  ".join(problems)
    finally:
        context.close()


# -- figures at the size shown ---------------------------------------------------------------------------

_PICTURES = """async () => {
    const out = [];
    const article = document.querySelector('article.bd-article') || document.querySelector('main');
    for (const img of article.querySelectorAll('img')) {
        img.scrollIntoView();
        if (!img.complete) await new Promise(r => { img.onload = r; img.onerror = r; setTimeout(r, 5000); });
        const anim = img.closest('div.animation');
        const fig = img.closest('figure');
        const num = fig ? (fig.querySelector('.caption-number') || {textContent: ''}).textContent.trim() : '';
        out.push({src: img.getAttribute('src') || '', shown: img.getBoundingClientRect().width,
                  natural: img.naturalWidth, anim: anim ? anim.getAttribute('data-tippetop-text') || '' : null,
                  name: num || (anim ? 'animation' : (img.getAttribute('alt') || '').slice(0, 40))});
    }
    return out;
}"""


def _min_px(text: str) -> float | None:
    m = re.search(r"minpx=([0-9.]+)", text or "")
    return float(m.group(1)) if m else None


def _png_chunk(site: Path, page_url_dir: str, src: str) -> dict[str, str]:
    if src.startswith("data:image/png;base64,"):
        import base64
        import io

        with PIL.Image.open(io.BytesIO(base64.b64decode(src.split(",", 1)[1]))) as im:
            return {k: v for k, v in im.info.items() if isinstance(v, str)}
    path = (site / page_url_dir / src).resolve()
    return _png_texts(path) if path.suffix == ".png" and path.is_file() else {}


@pytest.mark.parametrize("width", [1280, 390])
@pytest.mark.parametrize("docname", PAGES)
def test_figure_text_is_readable_at_the_size_shown(browser, base_url, docname, width):
    """The smallest text of every picture, as the page shows it, is at least 9 px (the PNG's
    Tippetop-Text says its smallest text in pixels of the PNG; the page may show the PNG smaller). At
    1280 px the figures' own sizes do it; on a phone the site's script keeps a picture wide enough and
    lets it scroll sideways in its box (the page itself stays 390 px wide: test_phone_page_fits_the_screen)."""
    site = site_dir()
    context, page, _ = _open(browser, f"{base_url}{docname}.html", width)
    try:
        problems = []
        # the script reads each PNG's chunk (copied onto the <img> by the build) before it sizes the picture
        page.wait_for_function("""() => [...document.querySelectorAll('article img')].filter(i => {
                const src = i.getAttribute('src') || '';
                return src.endsWith('.png') || src.startsWith('data:image/png') || i.closest('div.animation'); })
            .every(i => i.hasAttribute('data-min-text-px'))""", timeout=30_000)
        for pic in page.evaluate(_PICTURES):
            if not pic["natural"] or not pic["shown"]:
                continue
            if pic["anim"] is not None:
                minpx = _min_px(pic["anim"])
            else:
                minpx = _min_px(_png_chunk(site, str(Path(docname).parent), pic["src"]).get("Tippetop-Text", ""))
            if minpx is None:
                if pic["src"].endswith(".png") or pic["src"].startswith("data:image/png"):
                    problems.append(f"{pic['name']}: the picture does not say its text size (no Tippetop-Text)")
                continue
            shown = minpx * pic["shown"] / pic["natural"]
            if minpx and shown < MIN_TEXT_PX - 0.05:
                problems.append(f"{pic['name']}: smallest text {shown:.1f} px as shown ({minpx:.1f} px in a "
                                f"{pic['natural']} px picture shown {pic['shown']:.0f} px wide)")
        assert not problems, f"{docname}:\n  " + "\n  ".join(problems)
    finally:
        context.close()


def test_a_curve_squeezed_onto_the_frame_shows_no_data():
    """The figure check is not fooled by curves drawn on the frame: the static picture of the period
    explorer once plotted its curves over z1 in (-1, -0.9997) on axes from -1 to 1 (an empty picture
    with a legend), which Tippetop-Data must call empty; the explorer's picture now shows its data."""
    import numpy as np
    from matplotlib.figure import Figure

    from tippetop.period import z_min_normalised
    from tippetop.plotting import data_summary
    from tippetop.widgets.period import PeriodExplorer

    fig = Figure(figsize=(6.8, 4.2), dpi=80)
    ax = fig.add_subplot()
    zm = float(z_min_normalised(0.9999, 0.9))
    z1 = np.linspace(-1 + 1e-9, zm, 400)
    ax.plot(z1, 3 * (1 - np.exp(-(z1 + 1) * 1e5)), label="h3")
    ax.axvline(zm)
    ax.set_xlim(-1, 1)
    ax.legend()
    assert data_summary(fig) == "axes=1 empty=1"
    ax.set_xlim(-1, zm)
    assert data_summary(fig) == "axes=1 empty=0"
    explorer = PeriodExplorer(eps=0.9, w=0.9999)
    with PIL.Image.open(__import__("io").BytesIO(explorer.png(data_summary=True))) as im:
        assert im.info["Tippetop-Data"] == "axes=1 empty=0"
        assert _min_px(im.info["Tippetop-Text"]) >= MIN_TEXT_PX


# -- numbering, errata, the run note ---------------------------------------------------------------------

_OWN = re.compile(r"\(B(\d+)\)|Fig\.\s*B(\d+)")


def test_the_books_own_numbers_run_from_B1_without_gaps():
    """The book's own equations are (B1), (B2), ... and its figures Fig. B1, B2, ... with no number
    skipped, and every "(Bn)" and "Fig. Bn" the pages cite is one of them."""
    site = site_dir()
    equations, figures, cited = set(), set(), []
    for docname in PAGES:
        html = (site / f"{docname}.html").read_text(encoding="utf-8")
        equations |= {int(n) for n in re.findall(r'<span class="eqno">\(B(\d+)\)', html)}
        figures |= {int(n) for n in re.findall(r'<span class="caption-number">Fig\. B(\d+) </span>', html)}
        text = re.sub(r"<[^>]+>", "", html)
        cited += [(docname, m.group(0)) for m in _OWN.finditer(text)]
    assert equations and figures
    assert sorted(equations) == list(range(1, len(equations) + 1)), f"equations: {sorted(equations)}"
    assert sorted(figures) == list(range(1, len(figures) + 1)), f"figures: {sorted(figures)}"
    missing = [(d, c) for d, c in cited if (c.startswith("(") and int(c[2:-1]) not in equations)
               or (c.startswith("Fig") and int(re.sub(r"\D", "", c)) not in figures)]
    assert not missing, f"cited numbers that do not exist: {missing}"


_ERRATA = """() => [...document.querySelectorAll('article div.admonition')].filter(
    a => /^\\s*Erratum/.test((a.querySelector('.admonition-title') || {textContent: ''}).textContent)).map(a => ({
        title: a.querySelector('.admonition-title').textContent.trim().slice(0, 80),
        erratum: a.classList.contains('erratum'),
        border: getComputedStyle(a).borderLeftColor,
        titleBg: getComputedStyle(a.querySelector('.admonition-title')).backgroundColor}))"""


def test_every_erratum_box_has_one_style_and_its_number(browser, base_url):
    """Every box titled "Erratum" on every page is "Erratum N — ...", with the erratum class and the
    same colours as every other; N is an entry of the errata page."""
    boxes = []
    for docname in PAGES:
        context, page, _ = _open(browser, f"{base_url}{docname}.html", 1280)
        try:
            boxes += [(docname, b) for b in page.evaluate(_ERRATA)]
        finally:
            context.close()
    assert len(boxes) >= 13
    numbers_on_errata_page = {int(re.match(r"Erratum (\d+)", b["title"]).group(1))
                              for d, b in boxes if d == "book/errata"}
    problems = [f"{d}: {b['title']!r} has no number" for d, b in boxes if not re.match(r"Erratum \d+ —", b["title"])]
    problems += [f"{d}: {b['title']!r} is not styled as an erratum" for d, b in boxes if not b["erratum"]]
    problems += [f"{d}: {b['title']!r} is not an entry of the errata page" for d, b in boxes
                 if re.match(r"Erratum (\d+)", b["title"])
                 and int(re.match(r"Erratum (\d+)", b["title"]).group(1)) not in numbers_on_errata_page]
    styles = {(b["border"], b["titleBg"]) for _, b in boxes}
    assert not problems, "\n".join(problems)
    assert len(styles) == 1, f"erratum boxes in {len(styles)} styles: {styles}"


@pytest.mark.parametrize("docname", NOTEBOOK_PAGES)
def test_run_note_only_where_the_page_has_sliders(browser, base_url, docname):
    """The "run this chapter" note is one line (at 1280 px), and only on a page whose code imports an explorer."""
    import sys

    sys.path.insert(0, str(REPO / "_ext"))
    from tippetop_site import has_widgets

    context, page, _ = _open(browser, f"{base_url}{docname}.html", 1280)
    try:
        notes = page.evaluate("""() => [...document.querySelectorAll('article .tippetop-run-note')].map(n => {
            const style = getComputedStyle(n);
            return {height: n.getBoundingClientRect().height, line: parseFloat(style.lineHeight) || 1.5 * parseFloat(style.fontSize)};
        })""")
        if has_widgets(REPO / f"{docname}.md"):
            assert len(notes) == 1, f"{docname} has sliders but {len(notes)} run notes"
            assert notes[0]["height"] <= 1.6 * notes[0]["line"], f"{docname}: the run note is {notes[0]['height']:.0f} px high"
        else:
            assert not notes, f"{docname} has no sliders but a run note"
    finally:
        context.close()


# -- search ----------------------------------------------------------------------------------------------


def test_search_lists_chapters_before_the_api_reference(browser, base_url):
    """A search for a word of both the chapters and the API reference lists every chapter first."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    try:
        watch(page)
        page.goto(f"{base_url}search.html?q=potential", wait_until="load")
        page.wait_for_function("() => document.querySelectorAll('#search-results li').length > 3", timeout=30_000)
        page.wait_for_timeout(1500)  # results are appended in batches
        hrefs = page.evaluate("() => [...document.querySelectorAll('#search-results li a')].map(a => a.getAttribute('href'))")
        kinds = ["api" if "book/api/" in h else "chapter" for h in hrefs if h]
        assert "chapter" in kinds and "api" in kinds, kinds
        first_api = kinds.index("api")
        assert "chapter" not in kinds[first_api:], f"an API entry comes before a chapter: {hrefs[:12]}"
    finally:
        context.close()


@pytest.mark.parametrize("width", [1280, 390])
def test_one_search_box(browser, base_url, width):
    """One visible search field or button on a page, at 1280 px and on a phone."""
    context, page, _ = _open(browser, f"{base_url}{PAGES[1]}.html", width)
    try:
        shown = page.evaluate("""() => [...document.querySelectorAll('.search-button-field, .search-button, form.bd-search')]
            .filter(e => { const r = e.getBoundingClientRect(); const s = getComputedStyle(e);
                           return r.width > 0 && r.height > 0 && s.visibility !== 'hidden' && s.display !== 'none'; })
            .map(e => e.className.toString().slice(0, 60))""")
        assert len(shown) == 1, f"{len(shown)} search boxes at {width} px: {shown}"
    finally:
        context.close()
