"""The numbers of a chapter's prose, shown in the notebook as well as in the book.

A chapter's prose takes its numbers from the cell that computes them: the cell glues each value
(MyST-NB's ``glue``) and the text shows it with the ``{glue:text}`` role. The book's build renders the
role; JupyterLab does not (a Markdown cell shows the role's raw text), so a reader of the notebook
would miss the numbers. :func:`glue` is MyST-NB's ``glue`` which, run in a kernel of a Jupyter server
(JupyterLab or Notebook, where ``JPY_SESSION_NAME`` is set), also prints one readable line per value
under the cell that computed it, e.g. ``eps_max = 0.0432166``. In the book's build and under nbval it
only glues, so the site shows nothing more.
"""

from __future__ import annotations

import numbers
import os
from typing import Any

from myst_nb import glue as _myst_glue  # the `book` extra of pyproject.toml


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
    in a Jupyter server's kernel a value glued with ``display=False`` is also printed as
    ``name = value`` (see :func:`readable`), since JupyterLab does not render the role."""
    _myst_glue(name, variable, display=display)
    if not display and in_jupyter_server():
        text = readable(variable)
        if text is not None:
            print(f"{name} = {text}")
