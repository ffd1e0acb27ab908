"""Figure functions for the book, one module per chapter. They return matplotlib Figures built
without pyplot state where possible, so notebooks and tests can call them freely.

Importing this package does two things for every chapter at once:

* it sets the book's figure style (:data:`STYLE`: text near the size of the body text for figures
  about 8 in wide, shown at about 100 dpi);
* inside IPython (a notebook kernel, as when the book is built or tested), it registers the PNG
  display of :class:`matplotlib.figure.Figure`, so a cell whose last value is a figure shows the
  figure, whatever matplotlib backend the kernel started with. Each PNG carries a text chunk
  ``Tippetop-Data`` saying how many axes the figure has and how many of them show no data
  (:func:`data_summary`); the site's browser test reads it and fails on an empty plot.
"""

from __future__ import annotations

import io

import matplotlib as mpl
from matplotlib.axes import Axes
from matplotlib.figure import Figure


def _check_axes(ax: object, name: str = "ax"):
    """``ax`` if it is a matplotlib Axes, else an ``ArgumentError`` naming the argument."""
    from matplotlib.axes import Axes

    from ..validate import ArgumentError

    if not isinstance(ax, Axes):
        raise ArgumentError(name, "a matplotlib Axes (e.g. Figure().add_subplot())", ax)
    return ax


__all__ = ["STYLE", "axes_has_data", "data_summary", "figure_png"]

#: the book's figure style, applied on import
STYLE = {
    "font.size": 12.0,
    "axes.titlesize": 12.5,
    "axes.labelsize": 12.0,
    "xtick.labelsize": 11.0,
    "ytick.labelsize": 11.0,
    "legend.fontsize": 11.0,
    "figure.titlesize": 13.0,
}
mpl.rcParams.update(STYLE)


def axes_has_data(ax: Axes) -> bool:
    """True when ``ax`` draws data: a line with two finite points, a non-empty collection, an image,
    a patch other than the axes' own background, or (3-D) any of these."""
    import numpy as np

    for line in ax.get_lines():
        x, y = (np.asarray(v, dtype=float) for v in line.get_data())
        if np.count_nonzero(np.isfinite(x) & np.isfinite(y)) >= 2 or (line.get_marker() not in (None, "None", "")
                                                                       and np.isfinite(x).any()):
            return True
    for coll in ax.collections:
        offsets = coll.get_offsets()
        if (offsets is not None and len(offsets) > 0 and np.isfinite(np.asarray(offsets, dtype=float)).any()) \
                or len(coll.get_paths()) > 0:
            return True
    return bool(ax.images) or bool(ax.patches)


def data_summary(fig: Figure) -> str:
    """``"axes=N empty=K"``: the visible axes, and how many of them show no data (a panel of text
    only counts as empty: put its text in the caption)."""
    shown = [ax for ax in fig.axes if ax.get_visible()]
    empty = sum(not axes_has_data(ax) for ax in shown)
    return f"axes={len(shown)} empty={empty}"


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (tight bounding box), with its :func:`data_summary` as a ``Tippetop-Data`` text chunk."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if fig.canvas is None or not hasattr(fig.canvas, "print_png"):
        FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", metadata={"Tippetop-Data": data_summary(fig)})
    return buf.getvalue()


def _register() -> None:
    """Register :func:`figure_png` as IPython's PNG formatter for Figures (again before each cell,
    since activating matplotlib's inline backend replaces the formatter with its own)."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython is a dependency of the book, not of the library
        return
    shell = get_ipython()
    if shell is None:
        return

    def install(*_args: object) -> None:
        shell.display_formatter.formatters["image/png"].for_type(Figure, figure_png)

    install()
    if install.__name__ not in {getattr(f, "__name__", "") for f in shell.events.callbacks.get("pre_run_cell", [])}:
        shell.events.register("pre_run_cell", install)


_register()
