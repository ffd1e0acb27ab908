"""Where numba may cache the compiled integrator: a fallback for read-only installations.

numba caches a ``cache=True`` function next to its source (``__pycache__``) or in the user's cache
directory, and raises ``RuntimeError: cannot cache function ...: no locator available`` at import
when neither is writable (a package installed read-only, run by a user without a writable home).
:func:`ensure_numba_cache` runs once, before any compiled function is defined, and then points numba
at a fresh temporary directory (``NUMBA_CACHE_DIR``) with one warning: the import works and the first
run compiles (about 10 s of CPU a friction law) instead of loading the cache.
"""

from __future__ import annotations

import os
import tempfile
import warnings
from pathlib import Path


def ensure_numba_cache() -> str | None:
    """None when numba can cache ``tippetop``'s compiled functions where it looks by itself; else the
    temporary directory it was pointed to (``NUMBA_CACHE_DIR`` and ``numba.config.CACHE_DIR``), with a
    ``UserWarning`` saying so."""
    try:
        from numba.core import caching, config

        locators = caching.CacheImpl._locator_classes
    except (ImportError, AttributeError):  # pragma: no cover - numba internals moved: leave numba alone
        return None
    probe = str(Path(__file__).with_name("motion.py"))

    def probe_function() -> None:  # pragma: no cover - never called, only located
        return None

    for locator in locators:
        try:
            if locator.from_function(probe_function, probe) is not None:
                return None
        except (OSError, RuntimeError):
            continue
    where = tempfile.mkdtemp(prefix="tippetop-numba-")
    os.environ["NUMBA_CACHE_DIR"] = where
    config.CACHE_DIR = where
    warnings.warn(f"tippetop: no writable numba cache location (the package directory and the user's cache "
                  f"are read-only); compiling into the temporary cache {where} (the first run compiles, "
                  "about 10 s of CPU a friction law; set NUMBA_CACHE_DIR to keep the cache)", UserWarning, stacklevel=2)
    return where
