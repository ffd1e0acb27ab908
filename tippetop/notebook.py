"""The numbers of a chapter's prose, shown in the notebook as well as in the book.

A chapter's prose takes its numbers from the cell that computes them: the cell glues each value
(MyST-NB's ``glue``) and the text shows it with the ``{glue:text}`` role. The book's build renders the
role; JupyterLab does not (a Markdown cell shows the role's raw text), so a reader of the notebook
would miss the numbers. :func:`glue` is MyST-NB's ``glue`` which, run in a kernel of a Jupyter server
(JupyterLab or Notebook, where ``JPY_SESSION_NAME`` is set), also shows one readable line per value
under the cell that computed it, e.g. ``eps_max = 0.0432166``: all the values of one cell in one output,
updated as the cell glues more (JupyterLab shows only a cell's first 50 outputs, and every glue is one).
In the book's build and under nbval it only glues, so the site shows nothing more.
"""

from __future__ import annotations

import numbers
import os
from typing import Any

from IPython import get_ipython
from IPython.display import display as _display
from myst_nb import glue as _myst_glue  # the `book` extra of pyproject.toml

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
