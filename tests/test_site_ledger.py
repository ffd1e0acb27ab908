"""The verification ledger and the introduction's results box as a reader sees them, in a real browser.

Headless Debian chromium opens the built site (``$TIPPETOP_SITE``, default ``_build/html``) at a
desktop width (1280 px) and a phone's (390 px) and measures:

* no formula, word or table of the ledger runs out of its cell or the text column (every chapter's
  folded table opened first); no word is broken across lines;
* the page is short with the chapter tables folded, as they are when it opens;
* on a phone every row is a card: its cells stacked, each as wide as the row;
* the ledger's summary lists every erratum of the errata page once, linked to it, and its counts
  and the introduction's box agree with the errata page and with the ledger's own rows.
"""

from __future__ import annotations

import re

import pytest

WIDTHS = (1280, 390)
# The page with every chapter table folded. Unfolded it was 28 000 px (1280) and 58 000 px (390).
MAX_HEIGHT = {1280: 5000, 390: 10000}


def _open(browser, url: str, width: int):
    context = browser.new_context(viewport={"width": width, "height": 900})
    page = context.new_page()
    page.set_default_timeout(30_000)
    response = page.goto(url, wait_until="load")
    assert response is not None and response.ok, f"{url}: HTTP {response and response.status}"
    page.evaluate("""async () => {
        const t0 = Date.now();
        while (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) {
            if (Date.now() - t0 > 15000) break;
            await new Promise(r => setTimeout(r, 50));
        }
        if (window.MathJax && MathJax.startup) await MathJax.startup.promise;
        await document.fonts.ready;
    }""")
    return context, page


_OPEN_ALL = """() => { document.querySelectorAll('details.ledger-chapter').forEach(d => d.open = true); }"""

_MEASURE = r"""() => {
    const article = document.querySelector('article.bd-article') || document.querySelector('main');
    const col = article.getBoundingClientRect();
    const out = {cells: 0, overflow: [], broken: [], tables: []};
    const NUMBER = /^[(\[]*[-+\u2212]?\d[\d.,]*(e[-+\u2212]?\d+)?[)\],;:%]*$/i;
    const lines = range => new Set([...range.getClientRects()].filter(b => b.width > 0).map(b => Math.round(b.top))).size;
    for (const table of article.querySelectorAll('table.ledger-table')) {
        const t = table.getBoundingClientRect();
        if (t.right > col.right + 1 || t.left < col.left - 1)
            out.tables.push(`table ${Math.round(t.width)} px in a ${Math.round(col.width)} px column`);
        for (const td of table.querySelectorAll('td, th')) {
            if (td.offsetParent === null) continue;        // not displayed (the phone's hidden header)
            out.cells++;
            const r = td.getBoundingClientRect();
            const where = td.cellIndex + ': ' + (td.closest('tr').innerText || '').slice(0, 50).replace(/\s+/g, ' ');
            if (td.scrollWidth > td.clientWidth + 1)
                out.overflow.push(`cell scrolls ${td.scrollWidth} > ${td.clientWidth}: ${where}`);
            for (const el of td.querySelectorAll('mjx-container, img, code, a, span, p')) {
                const e = el.getBoundingClientRect();
                if (e.width === 0) continue;
                if (e.right > r.right + 1 || e.left < r.left - 1) {
                    const text = (el.querySelector('mjx-assistive-mml') || el).textContent.slice(0, 40);
                    out.overflow.push(`${el.tagName.toLowerCase()} past its cell (${Math.round(e.left - r.left)}..` +
                                      `${Math.round(e.right - r.left)} of ${Math.round(r.width)} px): ${text}`);
                }
            }
            // a word broken across two lines: a word's range with boxes on two lines
            const walker = document.createTreeWalker(td, NodeFilter.SHOW_TEXT, {acceptNode: n =>
                n.parentElement.closest('mjx-container') ? NodeFilter.FILTER_REJECT : NodeFilter.FILTER_ACCEPT});
            for (let node = walker.nextNode(); node; node = walker.nextNode()) {
                const re = /\S+/g;
                let m;
                while ((m = re.exec(node.data)) !== null) {
                    const range = document.createRange();
                    range.setStart(node, m.index);
                    range.setEnd(node, m.index + m[0].length);
                    if (lines(range) <= 1) continue;
                    // a number must stay on one line; a word may break only where Unicode allows (after a hyphen, dash, slash or bar: "non-deforming")
                    if (NUMBER.test(m[0])) { out.broken.push(`"${m[0]}" in: ${where}`); continue; }
                    let at = m.index;
                    for (const piece of m[0].split(/(?<=[-\u2010-\u2014\/|])/)) {
                        const part = document.createRange();
                        part.setStart(node, at);
                        part.setEnd(node, at + piece.length);
                        at += piece.length;
                        if (lines(part) > 1) { out.broken.push(`"${m[0]}" in: ${where}`); break; }
                    }
                }
            }
        }
    }
    return out;
}"""


@pytest.mark.parametrize("width", WIDTHS)
def test_nothing_overflows_a_ledger_cell(browser, base_url, width):
    """Every cell of every ledger table holds its formulas and words, with the chapter tables unfolded."""
    context, page = _open(browser, f"{base_url}book/ledger.html", width)
    try:
        page.evaluate(_OPEN_ALL)
        page.wait_for_timeout(300)
        found = page.evaluate(_MEASURE)
        assert found["cells"] > 400, f"only {found['cells']} ledger cells measured"
        assert not found["tables"], found["tables"][:5]
        assert not found["overflow"], f"{len(found['overflow'])} overflows at {width} px: {found['overflow'][:8]}"
        assert not found["broken"], f"{len(found['broken'])} words broken at {width} px: {found['broken'][:8]}"
    finally:
        context.close()


@pytest.mark.parametrize("width", WIDTHS)
def test_the_ledger_opens_short_with_its_tables_folded(browser, base_url, width):
    context, page = _open(browser, f"{base_url}book/ledger.html", width)
    try:
        folded = page.evaluate("""() => [...document.querySelectorAll('details.ledger-chapter')].map(d => d.open)""")
        assert len(folded) >= 10 and not any(folded), f"chapter tables open on load: {folded}"
        height = page.evaluate("() => document.documentElement.scrollHeight")
        assert height <= MAX_HEIGHT[width], f"the ledger is {height} px long at {width} px"
        # the summary comes before the folded tables
        order = page.evaluate("""() => {
            const s = document.querySelector('table.ledger-summary'), d = document.querySelector('details.ledger-chapter');
            return s && d ? !!(s.compareDocumentPosition(d) & Node.DOCUMENT_POSITION_FOLLOWING) : null; }""")
        assert order is True
    finally:
        context.close()


def test_rows_are_stacked_cards_on_a_phone(browser, base_url):
    context, page = _open(browser, f"{base_url}book/ledger.html", 390)
    try:
        page.evaluate(_OPEN_ALL)
        cards = page.evaluate("""() => [...document.querySelectorAll('table.ledger-table tbody tr')].map(tr => {
            const r = tr.getBoundingClientRect();
            const tds = [...tr.querySelectorAll('td')].filter(td => td.offsetParent !== null);
            return {tr: r.width, summary: !!tr.closest('table.ledger-summary'), cells: tds.map(td => [getComputedStyle(td).display, td.getBoundingClientRect().width,
                                                         getComputedStyle(td, '::before').content])};
        })""")
        head = page.evaluate("""() => [...document.querySelectorAll('table.ledger-table thead')]
                                .map(h => getComputedStyle(h).display)""")
        assert len(cards) > 100 and set(head) == {"none"}
        for card in cards:
            for i, (display, w, label) in enumerate(card["cells"]):
                assert display == "block" and w >= card["tr"] - 4, card
                if not (card["summary"] and i == 0):  # the summary's first cell is the erratum's name
                    assert label not in ("none", "normal", '""'), card  # each cell says which column it is
    finally:
        context.close()


def _number(pattern: str, text: str) -> int:
    m = re.search(pattern, text)
    assert m, f"{pattern!r} not in {text[:300]!r}"
    return int(m.group(1))


def test_the_summary_lists_the_errata_of_the_errata_page(browser, base_url):
    context, page = _open(browser, f"{base_url}book/errata.html", 1280)
    try:
        boxes = page.evaluate("""() => [...document.querySelectorAll('.admonition.erratum')].map(b => {
            const target = b.previousElementSibling && b.previousElementSibling.id ? b.previousElementSibling.id : '';
            const ids = [b.id, target, ...[...b.querySelectorAll('[id]')].map(e => e.id)];
            return {title: b.querySelector('.admonition-title').textContent, ids};
        })""")
        page.goto(f"{base_url}book/ledger.html", wait_until="load")
        rows = page.evaluate("""() => [...document.querySelectorAll('table.ledger-summary tbody tr')].map(tr => ({
            link: (tr.querySelector('td a') || {href: ''}).href, text: tr.querySelector('td').innerText}))""")
        intro = page.evaluate("""() => { const t = document.querySelector('table.ledger-summary');
                                         return t ? t.closest('section').innerText : ''; }""")
    finally:
        context.close()
    numbers = [int(re.match(r"Erratum (\d+)", b["title"]).group(1)) for b in boxes]
    assert numbers == list(range(1, len(boxes) + 1)) and len(boxes) >= 10
    assert [r["text"].strip() for r in rows] == [f"Erratum {n}" for n in numbers]
    assert [r["link"].split("#")[-1] for r in rows] == [f"erratum-{n}" for n in numbers]
    assert all("errata.html" in r["link"] for r in rows)
    assert _number(r"(\d+) errata", intro) == len(boxes)


def test_the_results_box_counts_match_the_ledger(browser, base_url):
    context, page = _open(browser, f"{base_url}book/ledger.html", 1280)
    try:
        ledger = page.evaluate("""() => {
            const tables = [...document.querySelectorAll('details.ledger-chapter table.ledger-table')];
            const rows = tables.flatMap(t => [...t.querySelectorAll('tbody tr')]);
            return {rows: rows.length, chapters: document.querySelectorAll('details.ledger-chapter').length,
                    differs: rows.filter(r => r.querySelector('.ledger-differs')).length,
                    config: rows.filter(r => r.querySelector('.ledger-config')).length,
                    errata: document.querySelectorAll('table.ledger-summary tbody tr').length};
        }""")
        page.goto(f"{base_url}book/errata.html", wait_until="load")
        n_errata = page.evaluate("() => document.querySelectorAll('.admonition.erratum').length")
        page.goto(f"{base_url}book/intro.html", wait_until="load")
        box = page.evaluate("""() => { const b = document.querySelector('.results-at-a-glance');
                                       return b ? {text: b.innerText, top: b.getBoundingClientRect().top,
                                                   h1: document.querySelector('article h1').getBoundingClientRect().bottom
                                                   } : null; }""")
    finally:
        context.close()
    assert box is not None, "the introduction has no results box"
    text = " ".join(box["text"].split())
    assert box["top"] - box["h1"] < 80, "the results box is not at the top of the introduction"
    assert _number(r"(\d+) checks ran", text) == ledger["rows"]
    assert _number(r"checks ran in (\d+) chapters", text) == ledger["chapters"]
    assert _number(r"(\d+) errata", text) == n_errata == ledger["errata"]
    assert _number(r"(\d+) checks record the differences", text) == ledger["differs"]
    assert _number(r"(\d+) only read a configured value", text) == ledger["config"]
    assert _number(r": (\d+) verify a computed", text) == ledger["rows"] - ledger["config"]
    statements = re.search(r"(\d+) of (\d+) hold as stated", text)
    assert statements and int(statements.group(2)) >= 6  # Propositions 1-4, Examples 1-2
    assert "times faster" not in text
