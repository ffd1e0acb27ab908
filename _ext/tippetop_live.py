"""Sphinx extension: the book's explorers move on the static site, without a kernel.

* At ``config-inited`` it sets the environment variable ``TIPPETOP_LIVE_CACHE`` to
  ``<build dir>/.tippetop_live`` (beside ``html``, never committed). The notebooks are executed in
  kernels started by this process, which inherit it: an explorer displayed there
  (:meth:`tippetop.widgets.Explorer._repr_mimebundle_`) then precomputes its pictures over a grid of
  slider values into that directory (:mod:`tippetop.widgets.static`, keyed by a hash of the library's
  code) and adds a ``text/html`` output that ``_static/live.js`` makes into sliders.
* After the page's outputs are chosen (``doctree-resolved``) the frames an output names
  (``@tt-live/<key>/...``) are copied to ``_static/live/<key>/`` of the site and the placeholder is
  replaced by the relative URL, so the pictures load as ``<img>`` files from ``file://`` and over HTTP.
  A key missing from the cache is a warning (an error under ``-W``).
* An explorer output without that ``text/html`` (a notebook executed without the variable, e.g. a
  jupyter cache made elsewhere) is a warning too: re-execute that chapter (delete its entry in
  ``_build/.jupyter_cache``), or the page shows the static PNG only.
"""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util import logging
from sphinx.util.osutil import relative_uri

logger = logging.getLogger(__name__)

CACHE_ENV = "TIPPETOP_LIVE_CACHE"      # as tippetop.widgets.static.CACHE_ENV
PREFIX = "@tt-live/"                   # as tippetop.widgets.static.URL_PREFIX
_KEY = re.compile(re.escape(PREFIX) + r"([0-9a-f]{16})/")
_WIDGET = "application/vnd.jupyter.widget-view+json"


def cache_dir(app: Sphinx) -> Path:
    return Path(app.outdir).parent / ".tippetop_live"


def set_cache(app: Sphinx, config: Any) -> None:
    """Point the notebook kernels (children of this process) at the frame cache."""
    path = cache_dir(app)
    path.mkdir(parents=True, exist_ok=True)
    os.environ[CACHE_ENV] = str(path)


def check_outputs(app: Sphinx, doctree: nodes.document) -> None:
    """Warn for an explorer output (a widget view) that has no static-site HTML beside it."""
    for bundle in doctree.findall(nodes.container):
        if bundle.get("nb_element") != "mime_bundle":
            continue
        kinds = {c.get("mime_type") for c in bundle.children if isinstance(c, nodes.container)}
        if _WIDGET in kinds and "text/html" not in kinds:
            logger.warning("an explorer output has no static-site sliders (text/html): the chapter was executed "
                           "without %s (a stale jupyter cache?); re-execute it", CACHE_ENV, location=bundle)


def link_frames(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """Copy the frames each explorer output names into the site and point its URLs at them."""
    if app.builder.format != "html":
        return
    base = relative_uri(app.builder.get_target_uri(docname), "_static/live/")
    for raw in list(doctree.findall(nodes.raw)):
        text = raw.astext()
        keys = set(_KEY.findall(text))
        if not keys:
            continue
        for key in keys:
            src = cache_dir(app) / key
            if not (src / "manifest.json").is_file():
                logger.warning("explorer frames %s are missing from %s: delete the chapter's jupyter cache entry "
                               "and rebuild", key, cache_dir(app), location=raw)
                continue
            dest = Path(app.outdir, "_static", "live", key)
            if not dest.is_dir():
                shutil.copytree(src, dest, ignore=shutil.ignore_patterns("manifest.json"))
        new = text.replace(PREFIX, base)
        raw.replace_self(nodes.raw(new, new, format=raw["format"], classes=raw.get("classes", [])))


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("config-inited", set_cache)
    app.connect("doctree-read", check_outputs)
    app.connect("doctree-resolved", link_frames)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
