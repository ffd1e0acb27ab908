"""The explorers on the static site: precomputed pictures behind sliders (tippetop.widgets.static,
_ext/tippetop_live.py, _static/live.js).

Library part (no site needed): the grid holds both ends and the start value of every slider; the frames are
the explorer's own pictures, cached by key; the HTML output carries the default picture, its caption
and the precomputed values.

Browser part (the built site, ``$TIPPETOP_SITE``): on every page with an explorer, over HTTP and from
``file://``, each slider is moved to both ends of its range and back to its default; the picture and the
value shown change to the precomputed ones (the picture is the frame the library drew for those values,
and it loads); choices and the Play button work; no request leaves the machine. With JavaScript
disabled the default picture and its caption are still there.
"""

from __future__ import annotations

import html as html_lib
import io
import json
import re
from urllib.parse import urlsplit

import numpy as np
import PIL.Image
import pytest
from site_helpers import is_local, site_dir, toc_docnames, watch

from tippetop.widgets import static
from tippetop.widgets.model import TopExplorer
from tippetop.widgets.potential import PotentialExplorer


def _explorer_classes():
    from test_widgets import CLASSES

    return CLASSES


# the chapters whose explorers must move on the site
LIVE_PAGES = {"book/model": 1, "book/main_equation": 1, "book/proposition1": 1, "book/proposition2": 1,
              "book/oscillation": 2, "book/period": 2, "book/beyond": 1}


# --------------------------------------------------------------------------- library
def test_default_grid_has_the_ends_and_the_start():
    ex = PotentialExplorer(s=0.5, lam_ratio=2.0, eps=0.13)
    grid = static.default_grid(ex)
    for name, control in ex.controls.items():
        values = grid[name]
        assert values[0] == control.min and values[-1] == control.max
        assert ex.values()[name] in values and values == sorted(set(values))
    assert 0.13 in grid["eps"]


def test_precompute_draws_the_explorers_pictures_and_caches_them(tmp_path):
    ex = TopExplorer(theta=0.6)
    grid = {"theta": [0.0, 0.6, 3.14159], "alpha": [0.3, 0.9]}
    frames = static.precompute(ex, grid, cache_dir=tmp_path)
    m = frames.manifest
    assert m["mode"] == "product" and len(m["frames"]) == 6
    assert ex.values() == {"theta": 0.6, "alpha": 0.3}  # drawn back at the start values
    # the frame at (theta = 3.14159, alpha = 0.9) is the explorer's own picture for those values
    ex.update(theta=3.14159, alpha=0.9)
    want = np.asarray(PIL.Image.open(io.BytesIO(ex.png())).convert("RGB"), dtype=float)
    got = np.asarray(PIL.Image.open(frames.directory / m["frames"]["2,1"]).convert("RGB"), dtype=float)
    assert got.shape == want.shape == (m["height"], m["width"], 3)
    assert np.abs(got - want).mean() < 3.0  # lossy WebP of the same picture
    other = np.asarray(PIL.Image.open(frames.directory / m["frames"]["0,0"]).convert("RGB"), dtype=float)
    assert np.abs(other - want).mean() > 3 * np.abs(got - want).mean()  # ... and not of another one
    ex.update(theta=0.6, alpha=0.3)
    # a second call reuses the files; another grid is another key
    mtime = (frames.directory / "manifest.json").stat().st_mtime_ns
    again = static.precompute(ex, grid, cache_dir=tmp_path)
    assert again.key == frames.key and (again.directory / "manifest.json").stat().st_mtime_ns == mtime
    assert static.precompute(ex, {**grid, "alpha": [0.3]}, cache_dir=tmp_path).key != frames.key


def test_one_control_at_a_time_when_the_product_is_large(tmp_path):
    ex = PotentialExplorer()
    grid = static.default_grid(ex, 5)
    frames = static.precompute(ex, grid, cache_dir=tmp_path, mode="axes")
    start = [c["default"] for c in frames.manifest["controls"]]
    keys = {tuple(int(i) for i in k.split(",")) for k in frames.manifest["frames"]}
    # the start, then each control over its values with the others at the start
    assert all(sum(a != b for a, b in zip(k, start)) <= 1 for k in keys)
    assert len(keys) == 1 + sum(len(v) - 1 for v in grid.values())


def test_precompute_refuses_a_grid_without_the_start(tmp_path):
    ex = TopExplorer(theta=0.6)
    with pytest.raises(ValueError, match="start value"):
        static.precompute(ex, {"theta": [0.0, 1.0], "alpha": [0.3]}, cache_dir=tmp_path)
    with pytest.raises(ValueError, match="each control"):
        static.precompute(ex, {"theta": [0.6]}, cache_dir=tmp_path)
    with pytest.raises(ValueError, match="mode"):
        static.precompute(ex, None, cache_dir=tmp_path, mode="diagonal")


def test_html_output_only_for_the_site(tmp_path, monkeypatch):
    ex = TopExplorer()
    monkeypatch.delenv(static.CACHE_ENV, raising=False)
    assert "text/html" not in ex._repr_mimebundle_()  # JupyterLab and tests: the widget and its PNG only
    monkeypatch.setenv(static.CACHE_ENV, str(tmp_path))
    html = ex._repr_mimebundle_()["text/html"]
    assert html.startswith('<div class="tt-live"') and f'src="{static.URL_PREFIX}' in html
    assert 'alt="' in html and "Precomputed pictures" in html and "http" not in html
    data = json.loads(re.search(r'<script type="application/json" class="tt-live-data">(.*?)</script>', html).group(1))
    assert [c["name"] for c in data["controls"]] == ["theta", "alpha"]


# --------------------------------------------------------------------------- browser
def _live_pages() -> list[str]:
    site = site_dir()
    return [d for d in toc_docnames() if 'class="tt-live"' in (site / f"{d}.html").read_text(encoding="utf-8")]


def test_every_explorer_chapter_has_live_sliders():
    """Each chapter with an explorer shows it with live sliders on the site (none left as a still PNG)."""
    site = site_dir()
    for docname, count in LIVE_PAGES.items():
        text = (site / f"{docname}.html").read_text(encoding="utf-8")
        found = text.count('<div class="tt-live"')
        assert found == count, f"{docname}: {found} live explorers, expected {count}"
        assert "@tt-live/" not in text  # every frame URL was linked to the copied frames
    assert set(_live_pages()) == set(LIVE_PAGES)


_STATE = """root => {
    const img = root.querySelector('img.tt-live-img');
    return {src: img.getAttribute('src'), complete: img.complete, width: img.naturalWidth,
            values: [...root.querySelectorAll('output.tt-live-value')].map(o => o.textContent),
            inputs: [...root.querySelectorAll('.tt-live-input')].map(i => i.value)};
}"""

_SET = """([root, k, i]) => {
    const input = root.querySelectorAll('.tt-live-input')[k];
    input.value = String(i);
    input.dispatchEvent(new Event('input', {bubbles: true}));
}"""


def _wait_loaded(page, root) -> dict:
    page.wait_for_function("root => { const im = root.querySelector('img.tt-live-img');"
                           " return im.complete && im.naturalWidth > 0; }", arg=root, timeout=10_000)
    return root.evaluate(_STATE)


def _frame_bytes(site, src: str) -> bytes:
    key, name = src.split("/_static/live/")[-1].split("/")
    return (site / "_static" / "live" / key / name).read_bytes()


def _exercise(page, site, docname: str) -> int:
    """Move every control of every explorer on the page to both ends and back to its default."""
    roots = page.locator("div.tt-live")
    n = roots.count()
    for r in range(n):
        root = roots.nth(r).element_handle()
        roots.nth(r).scroll_into_view_if_needed()
        data = json.loads(root.eval_on_selector("script.tt-live-data", "s => s.textContent"))
        start = _wait_loaded(page, root)
        assert start["values"] == [c["labels"][c["default"]] for c in data["controls"]], f"{docname}: start values"
        assert start["src"].endswith("/" + data["frames"][",".join(str(c["default"]) for c in data["controls"])])
        for k, c in enumerate(data["controls"]):
            ends = [0, len(c["values"]) - 1, c["default"]]
            seen = {}
            for i in ends:
                page.evaluate(_SET, [root, k, i])
                state = _wait_loaded(page, root)
                idx = [int(v) for v in state["inputs"]]
                assert idx[k] == i
                if data["mode"] == "axes":  # the other controls went back to their start values
                    assert all(idx[j] == cc["default"] for j, cc in enumerate(data["controls"]) if j != k)
                want = data["frames"][",".join(map(str, idx))]
                assert state["src"].endswith("/" + want), f"{docname}: {c['name']} at {c['labels'][i]}: {state['src']}"
                assert state["values"][k] == c["labels"][i], f"{docname}: {c['name']} shows {state['values'][k]}"
                seen[i] = _frame_bytes(site, state["src"])
            low, high = seen[0], seen[len(c["values"]) - 1]
            assert low != high, f"{docname}: moving {c['name']} from one end to the other did not change the picture"
        if data.get("play"):
            before = root.evaluate(_STATE)["src"]
            button = roots.nth(r).locator("button.tt-live-play")
            button.click()
            page.wait_for_function("([root, s]) => root.querySelector('img.tt-live-img').getAttribute('src') !== s",
                                   arg=[root, before], timeout=10_000)
            assert button.text_content() == "Pause"
            button.click()
            assert button.text_content() == "Play"
    return n


@pytest.fixture(params=[1280, 390], ids=["1280px", "390px"])
def page(request, browser):
    """A page of the browser on a wide and on a phone-sized screen (the sliders must work on both)."""
    context = browser.new_context(viewport={"width": request.param, "height": 900})
    try:
        tab = context.new_page()
        tab.set_default_timeout(20_000)
        yield tab
    finally:
        context.close()


@pytest.mark.parametrize("docname", sorted(LIVE_PAGES))
def test_sliders_move_over_http(page, base_url, docname):
    log = watch(page)
    page.goto(f"{base_url}{docname}.html", wait_until="load")
    assert _exercise(page, site_dir(), docname) == LIVE_PAGES[docname]
    assert not log.problems(), "\n".join(log.problems())
    assert not [u for u in log.remote_requests], log.remote_requests


def _watch_file(page) -> list[str]:
    """Record and abort every request of a page opened from file:// that is neither a local file nor
    a data/blob URL nor 127.0.0.1 (site_helpers.watch treats file:// itself as remote)."""
    remote: list[str] = []

    def on_route(route) -> None:
        url = route.request.url
        if urlsplit(url).scheme == "file" or is_local(url):
            route.continue_()
        else:
            remote.append(url)
            route.abort()

    page.route("**/*", on_route)
    page.on("request", lambda r: None if urlsplit(r.url).scheme == "file" or is_local(r.url) or r.url in remote
            else remote.append(r.url))
    return remote


@pytest.mark.parametrize("docname", sorted(LIVE_PAGES))
def test_sliders_move_from_file(page, docname):
    site = site_dir()
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
    remote = _watch_file(page)
    page.goto((site / f"{docname}.html").as_uri(), wait_until="load")
    assert _exercise(page, site, docname) == LIVE_PAGES[docname]
    assert not remote, remote
    assert not errors, errors


@pytest.mark.parametrize("docname", sorted(LIVE_PAGES))
def test_default_picture_without_javascript(browser, base_url, docname):
    context = browser.new_context(viewport={"width": 1280, "height": 900}, java_script_enabled=False)
    try:
        page = context.new_page()
        page.goto(f"{base_url}{docname}.html", wait_until="load")
        roots = page.locator("div.tt-live")
        assert roots.count() == LIVE_PAGES[docname]
        site = site_dir()
        html = (site / f"{docname}.html").read_text(encoding="utf-8")
        for r in range(roots.count()):
            root = roots.nth(r)
            img = root.locator("img.tt-live-img")
            src = img.get_attribute("src")
            assert (site / "book" / src).resolve().is_file(), src
            assert img.evaluate("i => i.complete && i.naturalWidth > 0"), f"{docname}: the default picture did not load"
            box = img.bounding_box()
            assert box and box["width"] > 100 and box["height"] > 50
            assert (img.get_attribute("alt") or "").strip()
            assert root.locator(".tt-live-input").count() == 0  # no sliders that would do nothing
            assert "Precomputed pictures" in root.locator("p.tt-live-note").text_content()
        # the caption line of the JupyterLab widget is under the picture, as there
        captions = {html_lib.escape(c.caption) for c in _explorer_classes() if c.caption}
        for caption in re.findall(r'<p class="tt-live-caption">(.*?)</p>', html):
            assert caption in captions, caption
    finally:
        context.close()
