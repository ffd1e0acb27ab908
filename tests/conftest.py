"""Fixtures shared by the test files: the paper's two tops, the two Fig. 3 runs, and the built site
served on 127.0.0.1 with a headless chromium for the browser tests (test_site.py, test_reading.py)."""

from __future__ import annotations

import pytest

import tippetop as tt


@pytest.fixture(scope="session")
def ex1() -> tt.TippeTop:
    """Example 1's top (Section 4)."""
    return tt.TippeTop.example1()


@pytest.fixture(scope="session")
def cohen() -> tt.TippeTop:
    """Cohen's top."""
    return tt.TippeTop.cohen()


@pytest.fixture(scope="session")
def fig3_runs() -> tuple[tt.Trajectory, tt.Trajectory]:
    """The two runs of Fig. 3 (Example 1 at 155 rad/s, Cohen at 100 rad/s; mu 0.3, theta(0) 0.1 rad)."""
    from tippetop.oscillation import figure3_runs

    return figure3_runs()


@pytest.fixture(scope="module")
def base_url():
    """The built site (``$TIPPETOP_SITE``, default ``_build/html``) served on 127.0.0.1."""
    from site_helpers import serve, site_dir

    with serve(site_dir()) as url:
        yield url


@pytest.fixture(scope="module")
def browser():
    """Debian's headless chromium under Playwright; fails first, and clearly, when the site is not built."""
    from playwright.sync_api import sync_playwright
    from site_helpers import chromium, site_dir

    site_dir()
    with sync_playwright() as p, chromium(p) as b:
        yield b
