"""The numbers of a chapter's prose, shown in the notebook as well as in the book.

A chapter's prose takes its numbers from the cell that computes them: the cell glues each value
(MyST-NB's ``glue``) and the text shows it with the ``{glue:text}`` role. The book's build renders the
role; JupyterLab does not (a Markdown cell shows the role's raw text), so a reader of the notebook
would miss the numbers. :func:`glue` is MyST-NB's ``glue`` which, run in a kernel of a Jupyter server
(JupyterLab or Notebook, where ``JPY_SESSION_NAME`` is set), also shows one readable line per value
under the cell that computed it, e.g. ``eps_max = 0.0432166``: all the values of one cell in one output,
updated as the cell glues more (JupyterLab shows only a cell's first 50 outputs, and every glue is one).
In the book's build and under nbval it only glues, so the site shows nothing more.

Imported in a Jupyter server's kernel (a chapter's first cell imports :func:`glue`), the module also
says in one line when numba's cache of the compiled integrator is cold (:func:`cold_friction_laws`):
the chapter's first simulation then compiles it, for 10 to 13 s of CPU a law, where a warm cache (README
command 1 warms it) gives the first figure in seconds.
"""

from __future__ import annotations

import numbers
import os
from typing import Any

from IPython import get_ipython
from IPython.display import display as _display
from myst_nb import glue as _myst_glue  # the `book` extra of pyproject.toml

# what a cold cache costs: the CPU time of the first simulation that compiles the integrator (about 10 s of
# CPU measured for the paper's law, 13 s for Coulomb's, 2 to 3 s more for the first root finding)
COLD_CACHE_NOTE = ("tippetop: numba's cache of the compiled integrator is cold for {laws} friction, so the first "
                   "simulation with it compiles first: some 10 s of CPU, once (README command 1 warms the cache; "
                   "warm, the first figure comes in seconds).")

# the lines shown under the cell that runs now: (its execution count, the lines, their display handle)
_shown: dict[str, Any] = {"cell": None, "lines": [], "handle": None}


def in_jupyter_server() -> bool:
    """True in a kernel started by a Jupyter server (JupyterLab, Notebook): it sets ``JPY_SESSION_NAME``."""
    return bool(os.environ.get("JPY_SESSION_NAME"))


def readable(value: Any) -> str | None:
    """A short text for a glued value: an integer as it is, a real number to 6 significant digits, a
    string as it is, a rich-display object (e.g. ``IPython.display.Markdown``) by its text; None for
    anything else (a figure), which the notebook shows where it is drawn."""
    if isinstance(value, bool | str):
        return str(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return f"{float(value):.6g}"
    data = getattr(value, "data", None)
    if isinstance(data, str) and hasattr(value, "_repr_markdown_"):
        return data
    return None


def glue(name: str, variable: Any, display: bool = True) -> None:
    """Glue ``variable`` under ``name`` for ``{glue:text}`name``` (MyST-NB's ``glue``, same arguments);
    in a Jupyter server's kernel a value glued with ``display=False`` is also shown as ``name = value``
    (see :func:`readable`) in the one output that lists the cell's values, since JupyterLab does not
    render the role."""
    _myst_glue(name, variable, display=display)
    if display or not in_jupyter_server():
        return
    text = readable(variable)
    if text is None:
        return
    shell = get_ipython()
    cell = shell.execution_count if shell is not None else None
    if _shown["cell"] != cell or _shown["handle"] is None:
        _shown.update(cell=cell, lines=[], handle=None)
    _shown["lines"].append(f"{name} = {text}")
    bundle = {"text/plain": "\n".join(_shown["lines"])}
    if _shown["handle"] is None:
        _shown["handle"] = _display(bundle, raw=True, display_id=True)
    else:
        _shown["handle"].update(bundle, raw=True)


def cold_friction_laws() -> list[str]:
    """The friction laws whose compiled integrator is not in numba's on-disk cache.

    Their first simulation compiles the integrator (numba drops a cached entry whose source file changed,
    and every entry of another numba or Python version). Reads only the small cache index of each law's
    entry point, in well under a millisecond.

    Returns
    -------
    list of str
        The names (keys of :data:`tippetop.motion.FRICTION_LAWS`) of the cold laws; empty when the cache
        is warm, or when numba's internals moved and the index cannot be read.
    """
    from . import integrator
    from .motion import FRICTION_LAWS

    cold = []
    for name, law in FRICTION_LAWS.items():
        try:
            index = integrator._ENTRIES[law]._cache._cache_file._load_index()
        except Exception:  # noqa: BLE001 - numba internals moved (or an unreadable index): say nothing
            return []
        if not index:
            cold.append(name)
    return cold


def _note_cold_cache() -> None:
    """Print :data:`COLD_CACHE_NOTE` in a Jupyter server's kernel when some law's integrator is cold."""
    if in_jupyter_server():
        cold = cold_friction_laws()
        if cold:
            print(COLD_CACHE_NOTE.format(laws=" and ".join(cold)))


_note_cold_cache()
