"""The built site as a reader uses it, in a real browser with no network.

Headless Debian chromium (driven by Playwright) opens every page of ``_toc.yml`` from a local HTTP
server on 127.0.0.1 and checks: the page loads; every request stays on 127.0.0.1 (anything else is
recorded and blocked); the console shows no error; math is typeset by the site's own MathJax (no
raw TeX left, no MathJax error); every image has loaded and has alt text; every figure has a
caption; every matplotlib animation plays (its frames advance after a click on Play). It also checks
the chapter downloads (.ipynb made by jupytext, .md) and the paper's numbering of Propositions 1-4
and Examples 1-2.

The site is ``$TIPPETOP_SITE`` (default ``<repo>/_build/html``): build it first (README command 1).
"""

from __future__ import annotations

import json
import re
import urllib.request
from pathlib import Path

import jupytext
import pytest
from site_helpers import REPO, site_dir, toc_docnames, watch

PAGES = toc_docnames()
NOTEBOOK_PAGES = [d for d in PAGES if "kernelspec:" in (REPO / f"{d}.md").read_text(encoding="utf-8")[:800]]

# The paper's numbering (sphinx-proof counts each kind through the book in toc order).
PAPER_NUMBERS = {  # label -> (page, caption)
    "rational_convex": ("book/proposition1", "Proposition 1"),
    "local_min": ("book/proposition2", "Proposition 2"),
    "main_example": ("book/proposition2", "Example 1"),
    "T_epsilon": ("book/period", "Proposition 3"),
    "T_upp": ("book/period", "Proposition 4"),
}
UNLABELLED = {("book/period", "Example 2")}  # the paper's second example has no \label
ANIMATED_PAGES = {"book/oscillation"}  # chapters that show a matplotlib to_jshtml animation

RAW_TEX = re.compile(r"\\[A-Za-z]+|\$\$|\\\(|\\\)|\\\[|\\\]")
TABLE_MARKUP = re.compile(r"\|\s*(?:-{3,}|—+)\s*\|")


@pytest.fixture()
def page(browser):
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.set_default_timeout(20_000)
    yield page
    context.close()


def _open(page, url: str):
    log = watch(page)
    response = page.goto(url, wait_until="load")
    assert response is not None and response.ok, f"{url}: HTTP {response and response.status}"
    return log


def _typeset(page) -> dict:
    """Wait for MathJax (if the page has math) and report what is left untypeset."""
    return page.evaluate("""async () => {
        const maths = document.querySelectorAll('.math');
        const out = {maths: maths.length, mathjax: false, containers: 0, errors: [], untypeset: 0, raw: ''};
        if (maths.length === 0) return out;
        const t0 = Date.now();
        while (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) {
            if (Date.now() - t0 > 15000) return out;
            await new Promise(r => setTimeout(r, 50));
        }
        await MathJax.startup.promise;
        out.mathjax = true;
        out.containers = document.querySelectorAll('mjx-container').length;
        out.errors = [...document.querySelectorAll('mjx-merror')].map(e => e.getAttribute('data-mjx-error') || e.textContent);
        out.untypeset = [...maths].filter(m => !m.querySelector('mjx-container')).length;
        const body = document.querySelector('main') || document.body;
        const clone = body.cloneNode(true);
        clone.querySelectorAll('pre, code, script, style, textarea, mjx-container, .highlight').forEach(e => e.remove());
        out.raw = clone.textContent;
        return out;
    }""")


def _images(page) -> list[dict]:
    return page.evaluate("""async () => {
        const imgs = [...document.querySelectorAll('img')];
        for (const img of imgs) {
            img.scrollIntoView();
            if (!img.complete) {
                await new Promise(r => { img.addEventListener('load', r, {once: true});
                                         img.addEventListener('error', r, {once: true});
                                         setTimeout(r, 5000); });
            }
        }
        return imgs.map(img => ({src: (img.currentSrc || img.src).slice(0, 120), alt: img.getAttribute('alt'),
                                 complete: img.complete, width: img.naturalWidth}));
    }""")


@pytest.mark.parametrize("docname", PAGES)
def test_page_renders_offline(page, base_url, docname):
    """The page opens, typesets its math, loads its images (with alt text), and stays on 127.0.0.1."""
    log = _open(page, f"{base_url}{docname}.html")
    math = _typeset(page)
    if math["maths"]:
        assert math["mathjax"], f"{docname}: {math['maths']} math elements but MathJax never started"
        assert math["untypeset"] == 0, f"{docname}: {math['untypeset']} of {math['maths']} math elements not typeset"
        assert not math["errors"], f"{docname}: MathJax errors {math['errors']}"
        assert math["containers"] >= math["maths"]
    text = math["raw"] if math["maths"] else page.evaluate(
        "() => { const c = (document.querySelector('main') || document.body).cloneNode(true);"
        " c.querySelectorAll('pre, code, script, style, .highlight').forEach(e => e.remove());"
        " return c.textContent; }")
    leftover = RAW_TEX.findall(text)
    assert not leftover, f"{docname}: raw TeX left in the text: {sorted(set(leftover))[:10]}"
    # a Markdown table printed as text ("| a | b |" then "|---|---|", dashes perhaps made into em dashes)
    # instead of a table: cell outputs must be parsed with tables (nb_render_markdown_format: myst)
    tables_as_text = TABLE_MARKUP.findall(text)
    assert not tables_as_text, f"{docname}: table markup shown as text: {tables_as_text[:3]}"

    images = _images(page)
    broken = [i for i in images if not (i["complete"] and i["width"] > 0)]
    assert not broken, f"{docname}: images not loaded: {broken}"
    no_alt = [i["src"] for i in images if not (i["alt"] or "").strip()]
    assert not no_alt, f"{docname}: images without alt text: {no_alt}"

    figures = page.evaluate("""() => [...document.querySelectorAll('figure')].map(f => ({
        id: f.id, caption: (f.querySelector('figcaption') || {textContent: ''}).textContent.trim()}))""")
    uncaptioned = [f["id"] for f in figures if not f["caption"]]
    assert not uncaptioned, f"{docname}: figures without a caption: {uncaptioned}"

    page.wait_for_timeout(200)  # let late scripts report
    assert not log.problems(), f"{docname}:\n" + "\n".join(log.problems())


def _animations_play(page, docname: str) -> int:
    count = page.locator("div.animation").count()
    for i in range(count):
        anim = page.locator("div.animation").nth(i)
        anim.scroll_into_view_if_needed()
        img, slider = anim.locator("img").first, anim.locator("input.anim-slider").first
        frames = int(slider.get_attribute("max") or 0) + 1
        assert frames >= 2, f"{docname}: animation {i} has {frames} frame(s)"
        anim.locator("button[title='First frame']").click()
        first_value, first_src = slider.input_value(), img.get_attribute("src")
        anim.locator("button[title='Play']").click()
        page.wait_for_function(
            "([el, v]) => el.value !== v", arg=[slider.element_handle(), first_value], timeout=10_000)
        page.wait_for_function(
            "([el, s]) => el.getAttribute('src') !== s", arg=[img.element_handle(), first_src], timeout=10_000)
        anim.locator("button[title='Pause']").click()
        assert img.evaluate("el => el.naturalWidth") > 0, f"{docname}: animation {i} frame did not load"
    return count


@pytest.mark.parametrize("docname", sorted(ANIMATED_PAGES))
def test_animations_play(page, base_url, docname):
    """Each matplotlib animation advances its frames after Play is clicked."""
    log = _open(page, f"{base_url}{docname}.html")
    count = _animations_play(page, docname)
    assert count >= 1, f"{docname} shows no matplotlib animation (div.animation): the chapter should have one"
    assert not log.problems(), f"{docname}:\n" + "\n".join(log.problems())


def test_every_animation_in_the_site_plays(page, base_url):
    """Animations on pages not listed in ANIMATED_PAGES play too (found from the html)."""
    site = site_dir()
    for docname in PAGES:
        if docname in ANIMATED_PAGES:
            continue
        if 'class="animation"' in (site / f"{docname}.html").read_text(encoding="utf-8"):
            log = _open(page, f"{base_url}{docname}.html")
            _animations_play(page, docname)
            assert not log.problems(), f"{docname}:\n" + "\n".join(log.problems())


def test_no_page_references_another_host():
    """No html file of the site loads a script, stylesheet, image or frame from another host."""
    remote = re.compile(r"<(?:script|link|img|iframe)\b[^>]*\b(?:src|href)\s*=\s*[\"']?(?:https?:)?//[^\"' >]*", re.IGNORECASE)
    offenders = {}
    site = site_dir()
    for html in site.rglob("*.html"):
        hits = [h for h in remote.findall(html.read_text(encoding="utf-8", errors="replace"))
                if not re.search(r'rel="?(?:canonical|alternate)', h)]
        if hits:
            offenders[str(html.relative_to(site))] = hits[:3]
    assert not offenders, f"pages referencing other hosts: {offenders}"


def test_index_redirects_to_the_root_page(page, base_url):
    log = _open(page, base_url + "index.html")
    page.wait_for_url(re.compile(re.escape(PAGES[0]) + r"\.html"), timeout=10_000)
    assert not log.problems(), "\n".join(log.problems())


@pytest.mark.parametrize("docname", NOTEBOOK_PAGES)
def test_chapter_downloads(base_url, docname):
    """Each notebook page offers itself as .md and as .ipynb (jupytext of that .md) in the download menu;
    a page with sliders says, in its run note, where they are live (test_reading measures the note)."""
    import sys

    sys.path.insert(0, str(REPO / "_ext"))
    from tippetop_site import has_widgets

    site = site_dir()
    html = (site / f"{docname}.html").read_text(encoding="utf-8")
    assert ("tippetop-run-note" in html) == has_widgets(REPO / f"{docname}.md"), \
        f"{docname}: a run note must be there exactly when the page has sliders"
    assert "download-notebook-button" in html, f"{docname}: .ipynb missing from the download menu"
    stem = Path(docname).name
    bodies = {}
    for suffix in (".md", ".ipynb"):
        assert f'href="../_sources/{docname}{suffix}"' in html, f"{docname}: no {suffix} download link"
        with urllib.request.urlopen(f"{base_url}_sources/{docname}{suffix}", timeout=10) as r:
            assert r.status == 200
            bodies[suffix] = r.read().decode("utf-8")
    md = bodies[".md"]
    assert md.startswith("---") and "jupytext:" in md[:800] and f"({stem})=" in md, f"{stem}.md is not the chapter"
    nb = json.loads(bodies[".ipynb"])
    source = jupytext.reads(md, fmt="md:myst")
    assert nb["nbformat"] == 4, f"{stem}.ipynb is not an nbformat-4 notebook"
    assert [(c["cell_type"], "".join(c["source"])) for c in nb["cells"]] == [
        (c.cell_type, c.source) for c in source.cells], f"{stem}.ipynb does not hold the cells of {stem}.md"
    assert nb["metadata"]["kernelspec"]["name"] == source.metadata["kernelspec"]["name"]


def _captions(site: Path, docname: str) -> dict[str, str]:
    html = (site / f"{docname}.html").read_text(encoding="utf-8")
    # ledger targets placed just before a directive land as empty spans ahead of its title
    found = re.findall(r'<div class="proof (\w+) admonition" id="([^"]+)">\s*(?:<span id="[^"]*"></span>\s*)*'
                       r'<p class="admonition-title"><span class="caption-number">([^<]*)</span>', html)
    return {ident: caption.strip() for _kind, ident, caption in found}


@pytest.mark.parametrize("label", sorted(PAPER_NUMBERS))
def test_paper_numbering(label):
    """Propositions 1-4 and Examples 1-2 carry the paper's numbers, on the chapter that owns them."""
    docname, caption = PAPER_NUMBERS[label]
    captions = _captions(site_dir(), docname)
    assert label in captions, (f"{docname} has no sphinx-proof directive labelled {label!r} "
                               f"(the paper's {caption}); found {captions}")
    assert captions[label] == caption, f"{label}: the book says {captions[label]!r}, the paper {caption!r}"


@pytest.mark.parametrize("where", sorted(UNLABELLED))
def test_paper_numbering_unlabelled(where):
    docname, caption = where
    assert caption in _captions(site_dir(), docname).values(), f"{docname} shows no {caption}"
