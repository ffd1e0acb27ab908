"""Figure functions for the book, one module per chapter. They return matplotlib Figures built
without pyplot state where possible, so notebooks and tests can call them freely.

Importing this package does two things for every chapter at once:

* it sets the book's figure style (:data:`STYLE`: text near the size of the body text for figures
  about 8 in wide, shown at about 100 dpi);
* inside IPython (a notebook kernel, as when the book is built or tested), it registers the PNG
  display of :class:`matplotlib.figure.Figure`, so a cell whose last value is a figure shows the
  figure, whatever matplotlib backend the kernel started with. Each PNG carries a text chunk
  ``Tippetop-Data`` saying how many axes the figure has and how many of them show no data inside
  their limits (:func:`data_summary`), and ``Tippetop-Text`` with the size of its smallest text
  (:func:`smallest_text_px`); the site's browser test reads them and fails on an empty plot or on
  text shown smaller than 9 px.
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


__all__ = ["MIN_TEXT_PX", "STYLE", "axes_has_data", "data_summary", "figure_png", "png_text", "smallest_text_px"]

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


#: how far (display pixels) inside the axes frame data must reach to count as shown: a curve squeezed
#: onto the frame (all its points within this of an edge) is hidden by the frame's line
FRAME_PX = 1.5
#: the least length (display pixels) of a curve's visible part, or extent of a patch, that shows data
MIN_SHOWN_PX = 3.0
#: the smallest text the site may show, in CSS pixels
MIN_TEXT_PX = 9.0


def _inner_box(ax: Axes) -> tuple[float, float, float, float]:
    x0, y0, x1, y1 = ax.bbox.extents
    return x0 + FRAME_PX, y0 + FRAME_PX, x1 - FRAME_PX, y1 - FRAME_PX


def _visible_length(xy, box: tuple[float, float, float, float]) -> float:
    """Total length (px) of the polyline ``xy`` (display coordinates, NaN breaks it) inside ``box``
    (Liang-Barsky clipping of each segment)."""
    import numpy as np

    p, q = xy[:-1], xy[1:]
    ok = np.isfinite(p).all(axis=1) & np.isfinite(q).all(axis=1)
    p, q = p[ok], q[ok]
    if p.size == 0:
        return 0.0
    d = q - p
    t0, t1 = np.zeros(len(p)), np.ones(len(p))
    x0, y0, x1, y1 = box
    with np.errstate(divide="ignore", invalid="ignore"):
        for dk, lo, hi, pk in ((d[:, 0], x0, x1, p[:, 0]), (d[:, 1], y0, y1, p[:, 1])):
            for num, den in ((pk - lo, -dk), (hi - pk, dk)):
                # the segment enters/leaves the half-plane at t = num / den
                parallel = den == 0
                t0 = np.where(parallel & (num < 0), 2.0, t0)  # parallel and outside: nothing visible
                r = num / den
                t0 = np.where(~parallel & (den < 0), np.maximum(t0, r), t0)
                t1 = np.where(~parallel & (den > 0), np.minimum(t1, r), t1)
    seen = np.clip(t1 - t0, 0.0, None)
    return float(np.sum(seen * np.hypot(d[:, 0], d[:, 1])))


def _points_inside(xy, box: tuple[float, float, float, float]):
    import numpy as np

    x0, y0, x1, y1 = box
    return np.isfinite(xy).all(axis=1) & (xy[:, 0] > x0) & (xy[:, 0] < x1) & (xy[:, 1] > y0) & (xy[:, 1] < y1)


def _extent_inside(xy, box: tuple[float, float, float, float]) -> float:
    """The larger side (px) of the part of the bounding box of ``xy`` that lies inside ``box``."""
    import numpy as np

    xy = xy[np.isfinite(xy).all(axis=1)]
    if xy.size == 0:
        return 0.0
    x0, y0, x1, y1 = box
    w = min(x1, xy[:, 0].max()) - max(x0, xy[:, 0].min())
    h = min(y1, xy[:, 1].max()) - max(y0, xy[:, 1].min())
    return 0.0 if w < 0 or h < 0 else float(max(w, h))


def axes_has_data(ax: Axes) -> bool:
    """True when ``ax`` shows data inside its frame: a line with finite points whose visible part
    inside the axes limits is at least ``MIN_SHOWN_PX`` long (or a marker inside them), a collection,
    patch or image that reaches into the axes, or (3-D) any data at all.

    A curve squeezed onto the frame (every point within ``FRAME_PX`` of an edge, as when the x range
    is a thousand times too wide for the data) shows nothing: it counts as no data.

    Parameters
    ----------
    ax : matplotlib.axes._axes.Axes
        The axes (2-D or 3-D).

    Returns
    -------
    bool
        Whether ``ax`` shows data.
    """
    import numpy as np
    from matplotlib.transforms import IdentityTransform

    if getattr(ax, "name", "") == "3d":
        return _axes_has_any_data(ax)
    ax.get_xlim(), ax.get_ylim()  # autoscale now, so the transforms see the final limits
    box = _inner_box(ax)
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        x, y = (np.asarray(v, dtype=float) for v in line.get_data())
        if x.size == 0:
            continue
        xy = line.get_transform().transform(np.column_stack(np.broadcast_arrays(x, y)))
        if line.get_linestyle() not in ("None", "", " ", "none") and _visible_length(xy, box) >= MIN_SHOWN_PX:
            return True
        if line.get_marker() not in (None, "None", "", " ", "none") and _points_inside(xy, box).any():
            return True
    for coll in ax.collections:
        if not coll.get_visible():
            continue
        offsets = np.asarray(coll.get_offsets(), dtype=float)
        if offsets.size and not isinstance(coll.get_offset_transform(), IdentityTransform):  # markers (scatter)
            if _points_inside(coll.get_offset_transform().transform(offsets), box).any():
                return True
            continue
        lim = coll.get_datalim(ax.transData)
        if np.isfinite(lim.extents).all() and \
                _extent_inside(ax.transData.transform(lim.get_points()), box) >= MIN_SHOWN_PX:
            return True
    for patch in ax.patches:
        verts = patch.get_path().vertices
        if patch.get_visible() and len(verts) and \
                _extent_inside(patch.get_transform().transform(verts), box) >= MIN_SHOWN_PX:
            return True
    for image in ax.images:
        x0, x1, y0, y1 = image.get_extent()
        corners = ax.transData.transform([[x0, y0], [x1, y1]])
        if image.get_visible() and _extent_inside(corners, box) >= MIN_SHOWN_PX:
            return True
    return False


def _axes_has_any_data(ax: Axes) -> bool:
    """The 3-D check: a line with two finite points (or a marker), a non-empty collection, an image or a patch."""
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
    only counts as empty: put its text in the caption).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.

    Returns
    -------
    str
        ``"axes=N empty=K"``.
    """
    shown = [ax for ax in fig.axes if ax.get_visible()]
    empty = sum(not axes_has_data(ax) for ax in shown)
    return f"axes={len(shown)} empty={empty}"


def smallest_text_px(fig: Figure, dpi: float | None = None) -> float:
    """The size (pixels of the PNG at ``dpi``, default the figure's) of the smallest visible text of
    ``fig``: titles, labels, tick labels, legends and annotations. 0 when the figure has no text.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    dpi : float, optional
        Resolution of the PNG (default the figure's).

    Returns
    -------
    float
        The size, pixels.
    """
    from matplotlib.text import Text

    dpi = fig.dpi if dpi is None else dpi
    sizes = []
    for text in fig.findobj(Text):
        if not (text.get_visible() and text.get_text().strip()):
            continue
        owner = text.axes
        if owner is not None and not owner.get_visible():
            continue
        if owner is not None and not owner.axison and text in owner.xaxis.get_ticklabels() + owner.yaxis.get_ticklabels():
            continue
        sizes.append(text.get_fontsize())
    return min(sizes) * dpi / 72.0 if sizes else 0.0


def png_text(fig: Figure, dpi: float | None = None) -> dict[str, str]:
    """The PNG text chunks of a figure of the site: ``Tippetop-Data`` (:func:`data_summary`) and
    ``Tippetop-Text``, ``"minpx=P"``: the smallest text in pixels of the PNG (:func:`smallest_text_px`),
    which the browser test scales by the size the page shows the picture at (at least 9 CSS px).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    dpi : float, optional
        Resolution of the PNG (default the figure's).

    Returns
    -------
    dict
        The two chunks, by key.
    """
    return {"Tippetop-Data": data_summary(fig), "Tippetop-Text": f"minpx={smallest_text_px(fig, dpi):.2f}"}


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (tight bounding box), with its :func:`png_text` chunks (``Tippetop-Data``,
    ``Tippetop-Text``).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.

    Returns
    -------
    bytes
        The PNG file, at ``savefig.dpi``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if fig.canvas is None or not hasattr(fig.canvas, "print_png"):
        FigureCanvasAgg(fig)
    fig.draw_without_rendering()  # the layout and the limits the PNG will have
    dpi = mpl.rcParams["savefig.dpi"]
    dpi = fig.dpi if dpi == "figure" else float(dpi)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", dpi=dpi, metadata=png_text(fig, dpi))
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
