"""Screenshot every page of the built site at 1280 px and 390 px, in light and dark mode.

    .venv/bin/python tests/screenshots.py [OUTDIR] [--pages intro,period] [--full]

writes ``OUTDIR/<page>-<width>-<mode>.png`` (default OUTDIR ``_build/screenshots``) with headless
Debian chromium, as the browser tests use it, from the site in ``$TIPPETOP_SITE`` (default
``_build/html``; build it first with README command 1). By default each screenshot is the first
screen of the page (900 px high); ``--full`` takes the whole page. Look at them before calling a
page done.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from playwright.sync_api import TimeoutError as PlaywrightTimeout
from playwright.sync_api import sync_playwright
from site_helpers import REPO, chromium, serve, site_dir, toc_docnames, watch

WIDTHS = (1280, 390)
MODES = ("light", "dark")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("outdir", nargs="?", default=str(REPO / "_build" / "screenshots"))
    parser.add_argument("--pages", default="", help="comma-separated page stems, or api/<module> for an API page (default: every page of _toc.yml)")
    parser.add_argument("--full", action="store_true", help="the whole page, not only its first screen")
    args = parser.parse_args(argv)
    out = Path(args.outdir)
    out.mkdir(parents=True, exist_ok=True)
    pages = toc_docnames()
    if args.pages:
        wanted = set(args.pages.split(","))
        pages = [p for p in pages if Path(p).name in wanted or p.removeprefix("book/") in wanted]
    site = site_dir()
    with serve(site) as base, sync_playwright() as p, chromium(p) as browser:
        for width in WIDTHS:
            for mode in MODES:
                for docname in pages:  # a fresh context per page, as the browser tests open them
                    context = browser.new_context(viewport={"width": width, "height": 900}, color_scheme=mode)
                    page = context.new_page()
                    watch(page)  # as the browser tests: every request leaving 127.0.0.1 is blocked, none hangs
                    page.goto(f"{base}{docname}.html", wait_until="load")
                    try:
                        page.wait_for_function("() => document.documentElement.hasAttribute('data-equations-fitted')",
                                               timeout=30_000)
                    except PlaywrightTimeout:
                        print(f"{docname} ({width} px, {mode}): the page's fitting script did not finish in 30 s",
                              file=sys.stderr)
                    target = out / f"{docname.removeprefix('book/').replace('/', '-')}-{width}-{mode}.png"
                    page.screenshot(path=str(target), full_page=args.full)
                    print(target)
                    context.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
