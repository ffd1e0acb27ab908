"""Interactive figures for the book: a common :class:`Explorer` base and one module per chapter.

An explorer owns a matplotlib :class:`~matplotlib.figure.Figure` (no pyplot, so nothing is shown
twice), a dict of ipywidgets ``controls`` and a plain method :meth:`Explorer.draw` that redraws
the figure from control values. :meth:`Explorer.update` is what sliders call; tests and
benchmarks call it directly. Displayed in Jupyter, an explorer is a live widget; rendered into the
static site, its output bundle also carries a PNG of the current figure and a text description,
so a reader without a kernel still sees the picture.
"""

from __future__ import annotations

import base64
import functools
import html
import io
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import ipywidgets
import matplotlib
import numpy as np
import PIL.Image
import PIL.PngImagePlugin
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.font_manager import fontManager, get_font
from matplotlib.layout_engine import ConstrainedLayoutEngine

from ..model import TippeTop, check_top
from ..plotting import png_text as _png_text
from ..validate import ArgumentError, real, size

__all__ = ["MAX_WIDGET_RUN_SAMPLES", "Explorer", "run_length"]

#: the most output samples one simulating explorer's run may have (t_end / dt_out): a tenth of the
#: library's :data:`tippetop.validate.MAX_RUN_SAMPLES`, since every slider value is one cached run
MAX_WIDGET_RUN_SAMPLES = 100_000


def run_length(t_end: object, dt_out: object, t_end_max: float) -> tuple[float, float]:
    """(t_end, dt_out) of a simulating explorer, checked: 0 < t_end <= ``t_end_max`` s,
    1e-5 <= dt_out <= t_end, and at most ``MAX_WIDGET_RUN_SAMPLES`` = 10**5 samples per run (every slider
    value is one cached run: ``OscillationExplorer(t_end=1e7)`` asked for 15 GB).

    Parameters
    ----------
    t_end : float
        Length of each run in (0, ``t_end_max``], s.
    dt_out : float
        Output interval in [1e-5, t_end], s.
    t_end_max : float
        The longest run the explorer allows, s.

    Returns
    -------
    t_end, dt_out : float
        The two values, checked.

    Raises
    ------
    ValueError
        A value outside its range, or more than ``MAX_WIDGET_RUN_SAMPLES`` samples (an
        :class:`~tippetop.validate.ArgumentError` naming the parameter).
    """
    t_end = real("t_end", t_end, 0.0, t_end_max, lo_open=True)
    dt_out = real("dt_out", dt_out, 1e-5, t_end)
    size("t_end", t_end / dt_out, MAX_WIDGET_RUN_SAMPLES,
         hint="an explorer caches every run it draws: raise dt_out or lower t_end, or call tippetop.simulate for one "
              "long run")
    return t_end, dt_out


#: the most rendered strings an explorer keeps (a few hundred bytes of glyph images each)
_TEXT_CACHE_SIZE = 512


class _GlyphRecorder:
    """Stands in for the Agg renderer's C object while one string is drawn: forwards every call and
    keeps the arguments of each ``draw_text_image`` (one per glyph) and ``draw_path`` (math text's boxes)."""

    def __init__(self, inner: Any) -> None:
        self._inner = inner
        self.calls: list[tuple] = []
        #: False once a call was seen that cannot be kept (a matplotlib before 3.11 pastes the font itself)
        self.replayable = True

    def draw_text_image(self, image: Any, x: int, y: int, angle: float, gc: Any) -> None:
        if isinstance(image, np.ndarray):
            self.calls.append((None, image.copy(), x, y, angle))
        else:
            self.replayable = False
        self._inner.draw_text_image(image, x, y, angle, gc)

    def draw_path(self, gc: Any, path: Any, transform: Any, rgb_face: Any = None) -> None:
        # the boxes of math text (fraction bars, roots), each with a graphics context of its own
        self.calls.append((gc, path, transform.frozen(), rgb_face, None))
        self._inner.draw_path(gc, path, transform, rgb_face)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


@functools.cache
def _mathtext_keys() -> tuple[str, ...]:
    """The names of the math text settings (``mathtext.*``), which a math string's glyphs depend on."""
    return tuple(k for k in matplotlib.rcParams if k.startswith("mathtext."))


def _text_key(renderer: Any, gc: Any, x: float, y: float, s: str, prop: Any, angle: float, ismath: bool,
              mtext: Any) -> tuple | None:
    """Everything the Agg renderer's ``draw_text`` reads for a plain or math string; None where it
    cannot be told (a clip path, an unhashable property)."""
    clippath, _ = gc.get_clip_path()
    if clippath is not None:
        return None
    rect = gc.get_clip_rectangle()
    key = (s, x, y, angle, tuple(prop.__dict__.items()), tuple(gc.get_rgb()), gc.get_alpha(), gc.get_forced_alpha(),
           gc.get_antialiased(), None if rect is None else tuple(rect.bounds), renderer.dpi, renderer.height,
           renderer.width, matplotlib.rcParams["text.hinting"], matplotlib.rcParams["text.hinting_factor"],
           matplotlib.rcParams["text.kerning_factor"],
           None if mtext is None else (repr(getattr(mtext, "get_fontfeatures", lambda: None)()),
                                       repr(getattr(mtext, "get_language", lambda: None)())),
           ismath and tuple(repr(matplotlib.rcParams[k]) for k in _mathtext_keys()))
    try:
        hash(key)
    except TypeError:
        return None
    return key


#: the font tables matplotlib reads for a text's line height: (table, line gap, ascent, descent)
_HEIGHT_TABLES = (("OS/2", "sTypoLineGap", "sTypoAscender", "sTypoDescender"), ("hhea", "lineGap", "ascent", "descent"))
#: the settings matplotlib's font lookup (``findfont``) reads besides the font properties
_FONT_LISTS = ("font.serif", "font.sans-serif", "font.cursive", "font.fantasy", "font.monospace")
#: line-height metrics by font properties, resolution and font lists (:func:`_font_height_metrics`)
_HEIGHTS: dict[tuple, tuple[float | None, float | None, float | None]] = {}


def _font_height_metrics(prop: Any, dpi: float) -> tuple[float | None, float | None, float | None]:
    """(ascent, descent, line gap) in pixels of the font of ``prop`` at ``dpi``: what matplotlib's
    ``Text._get_layout`` reads from the font's tables for every text it lays out (a font lookup and
    three table reads each time, about a sixth of an explorer's redraw), the same arithmetic on the
    same tables, looked up once per font properties (keyed by their hash, as matplotlib's own font
    lookup is), resolution and font lists; (None, None, None) where the font has neither table
    (matplotlib then measures the text instead)."""
    key = (hash(prop), dpi, tuple(tuple(matplotlib.rcParams[k]) for k in _FONT_LISTS))
    found = _HEIGHTS.get(key)
    if found is not None:
        return found
    found = None, None, None
    font = get_font(fontManager._find_fonts_by_props(prop))
    for table_name, gap_key, ascent_key, descent_key in _HEIGHT_TABLES:
        table = font.get_sfnt_table(table_name)
        if table is None:
            continue
        scale = 1 / font.get_sfnt_table("head")["unitsPerEm"] * prop.get_size_in_points() * dpi / 72
        found = table[ascent_key] * scale, -table[descent_key] * scale, table[gap_key] * scale
        break
    if len(_HEIGHTS) >= 256:
        _HEIGHTS.clear()
    _HEIGHTS[key] = found
    return found


def _cache_text(renderer: Any, cache: dict) -> None:
    """Make ``renderer`` (an Agg renderer) replay strings it has drawn before.

    Drawing a string costs its layout and a Python loop over its glyphs (matplotlib 3.11 renders
    each glyph separately), and the tick labels, axis labels and unchanged titles are the same strings
    at the same places on every redraw: about three quarters of a redraw. The first time, the
    glyph images the renderer pastes are kept (keyed by everything ``draw_text`` reads: string, place,
    font, colour, clipping, resolution); later the same pastes are made, so the picture is the same
    to the bit. TeX and clipped strings are drawn as usual."""
    if getattr(renderer, "_tippetop_text_cache", None) is cache:
        return
    draw = type(renderer).draw_text.__get__(renderer)

    def draw_text(gc: Any, x: float, y: float, s: str, prop: Any, angle: float, ismath: Any = False,
                  mtext: Any = None) -> None:
        key = None if ismath not in (False, True) else _text_key(renderer, gc, x, y, s, prop, angle, ismath, mtext)
        if key is None:
            return draw(gc, x, y, s, prop, angle, ismath=ismath, mtext=mtext)
        calls = cache.get(key)
        if calls is None:
            inner = renderer._renderer
            renderer._renderer = recorder = _GlyphRecorder(inner)
            try:
                draw(gc, x, y, s, prop, angle, ismath=ismath, mtext=mtext)
            finally:
                renderer._renderer = inner
            if recorder.replayable:
                if len(cache) >= _TEXT_CACHE_SIZE:
                    cache.pop(next(iter(cache)))
                cache[key] = recorder.calls
            return None
        cache[key] = cache.pop(key)  # most recently used last
        for box_gc, a, b, c, d in calls:
            if box_gc is None:
                renderer._renderer.draw_text_image(a, b, c, d, gc)
            else:
                renderer._renderer.draw_path(box_gc, a, b, c)
        return None

    renderer.draw_text = draw_text
    # matplotlib's own hook for the line-height metrics (the PDF and PS renderers have one; Agg reads
    # the tables each time): the same numbers, looked up once per font, size and resolution
    renderer._get_font_height_metrics = lambda prop: _font_height_metrics(prop, renderer.dpi)
    renderer._tippetop_text_cache = cache


def _draws_after(init: Callable[..., None]) -> Callable[..., None]:
    """``init`` wrapped so that the first picture is drawn when the outermost constructor returns (the
    subclass's ``__init__`` included), not inside ``Explorer.__init__``; the signature is kept (``wraps``)."""
    if getattr(init, "_draws_after", False):
        return init

    @functools.wraps(init)
    def __init__(self: Explorer, *args: Any, **kwargs: Any) -> None:
        depth = self.__dict__.get("_init_depth", 0)
        self._init_depth = depth + 1
        try:
            init(self, *args, **kwargs)
        finally:
            self._init_depth = depth
        if depth == 0:
            self._first_draw()

    __init__._draws_after = True
    return __init__


class Explorer:
    """Base class: subclasses build ``controls`` and implement :meth:`draw`.

    ``alt`` is the text description used as the static picture's alternative text.

    The first picture is drawn lazily, when the constructor of the subclass has returned: a subclass may
    set the state its :meth:`draw` needs before or after calling ``super().__init__`` (which checks the
    initial values and builds the figure, but draws nothing). A constructed explorer has been drawn once
    (its ``figure`` and whatever ``draw`` records are there).

    Parameters
    ----------
    controls : collections.abc.Mapping
        The ipywidgets controls (sliders) by name, as :meth:`draw` takes them.
    figsize : tuple of float, optional
        Size of the figure in inches (default (7, 4)).
    dpi : int, optional
        Resolution of the picture (default 100).
    values : collections.abc.Mapping, optional
        The initial control values the caller asked for, checked as :meth:`update` checks them.

    Raises
    ------
    ValueError
        An unknown control name or a value outside its slider's range (:meth:`check_values`).
    """

    alt: str = "interactive figure"
    #: a line of text under the picture in the live widget (e.g. a colour key that need not be redrawn)
    caption: str = ""

    def __init__(self, controls: Mapping[str, ipywidgets.ValueWidget], figsize: tuple[float, float] = (7.0, 4.0),
                 dpi: int = 100, values: Mapping[str, Any] | None = None) -> None:
        """``values``: the initial control values the caller asked for, checked exactly as
        :meth:`update` checks them (a slider would clip an out-of-range value and draw another one),
        before anything is drawn, and then set. Draws nothing: the first :meth:`update` runs when the
        subclass's constructor has returned (or earlier, if the constructor calls :meth:`update`)."""
        self.controls: dict[str, ipywidgets.ValueWidget] = dict(controls)
        if values:
            self.check_values(values)
            for name, value in values.items():
                self.controls[name].value = value
        self.figure = Figure(figsize=figsize, dpi=dpi, layout="constrained")
        FigureCanvasAgg(self.figure)
        self._image = ipywidgets.Image(format="png", layout=ipywidgets.Layout(max_width="100%"))
        #: why the last update was refused ('' after a good one); the live widget shows it under the picture
        self.refused = ""
        self._status = ipywidgets.HTML("")
        self._good: dict[str, Any] | None = None
        for control in self.controls.values():
            control.observe(self._on_change, names="value")
        self._widget: ipywidgets.Widget | None = None
        self._layouts: dict[tuple[str, ...], list] = {}
        self._frozen_engine: object | None = None
        self._axes: tuple[Axes, ...] = ()
        self._drawn = False
        self._text_cache: dict[tuple, list] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "__init__" in cls.__dict__:
            cls.__init__ = _draws_after(cls.__dict__["__init__"])

    def _first_draw(self) -> None:
        """The first picture, unless the constructor drew one already."""
        if not self.__dict__.get("_drawn", True):
            self.update()

    # -- subclass API -----------------------------------------------------------------------
    def draw(self, **values: Any) -> None:  # pragma: no cover - abstract
        """Redraw ``self.figure`` for the given control values (all controls are passed).

        Parameters
        ----------
        **values
            The value of every control, by name.

        Raises
        ------
        ValueError
            A value the subclass refuses (:meth:`update` then goes back to the last picture).
        NotImplementedError
            Always, here: a subclass implements it.
        """
        raise NotImplementedError

    def fresh_axes(self, build: Callable[[Figure], Sequence[Axes]] | None = None) -> tuple[Axes, ...]:
        """Empty axes for :meth:`draw`: built by ``build(figure)`` (default: one subplot) the first
        time, then reused with their data artists, legend and titles removed.

        Rebuilding axes on every slider move re-creates every tick, which measured about half of a
        redraw; reused axes keep them. ``draw`` must set up the axes the same way each time.

        Parameters
        ----------
        build : collections.abc.Callable, optional
            ``build(figure)`` returns the axes the first time (default: one subplot).

        Returns
        -------
        tuple of matplotlib.axes._axes.Axes
            The axes, empty.
        """
        axes = self._axes
        if not axes or any(a not in self.figure.axes for a in axes):
            self.figure.clear()
            axes = self._axes = tuple(build(self.figure)) if build else (self.figure.add_subplot(),)
            for a in axes:  # titles at a fixed height: see the loop below
                for loc in ("left", "center", "right"):
                    a.set_title("", loc=loc, y=1.0)
            return axes
        for a in axes:
            for artist in [*a.lines, *a.patches, *a.collections, *a.texts, *a.images, *a.tables, *a.artists]:
                artist.remove()
            if a.get_legend() is not None:
                a.get_legend().remove()
            for loc in ("left", "center", "right"):
                # y given: the title stays at the top edge instead of being re-placed above the
                # tick labels on every draw, which measures them all (about a tenth of a redraw)
                a.set_title("", loc=loc, y=1.0)
            a.set_prop_cycle(None)
            a.set_axis_on()
            a.relim()
            a.autoscale(True)
        return axes

    # -- plumbing ---------------------------------------------------------------------------
    def values(self) -> dict[str, Any]:
        """The current control values by name.

        Returns
        -------
        dict
            The value of every control, by name.
        """
        return {name: c.value for name, c in self.controls.items()}

    def update(self, **values: Any) -> Figure:
        """Set the named controls (without triggering a second redraw), redraw, and return the figure.

        Unknown names and values outside a slider's range (which the slider would clip without a word)
        raise ``ValueError``; the subclass's :meth:`draw` checks the hypotheses on the values. A value
        that :meth:`draw` refuses (``ValueError``) is re-raised after the controls are set back to the
        last values that drew and that picture is redrawn, so the explorer stays usable; ``refused``
        (and the line under the live picture) says why.

        Parameters
        ----------
        **values
            New values of some controls, by name (none: redraw as is).

        Returns
        -------
        matplotlib.figure.Figure
            The redrawn figure.

        Raises
        ------
        ValueError
            An unknown name, a value outside its slider's range, or a value :meth:`draw` refuses.
        """
        self.check_values(values)
        self._set(values)
        try:
            self.draw(**self.values())
        except ValueError as exc:
            self.refused = f"refused: {exc}"
            self._status.value = html.escape(self.refused[:300])
            if self._good is not None:
                self._set(self._good)
                self.draw(**self.values())
                self._image.value = self.png()
            raise
        self._good = {name: c.value for name, c in self.controls.items()}
        self.refused = self._status.value = ""
        self._drawn = True
        self._image.value = self.png()
        return self.figure

    def _set(self, values: Mapping[str, Any]) -> None:
        """Set the named controls without triggering a redraw."""
        for name, value in values.items():
            control = self.controls[name]
            control.unobserve(self._on_change, names="value")
            try:
                control.value = value
            finally:
                control.observe(self._on_change, names="value")

    def check_values(self, values: Mapping[str, Any]) -> None:
        """Raise ``ArgumentError`` (a ``ValueError``) for an unknown control name or a value that is
        not a finite real number in the slider's range (which the slider would clip without a word).

        Parameters
        ----------
        values : collections.abc.Mapping
            Control values by name.

        Raises
        ------
        ValueError
            An unknown name or a value outside its slider's range (an
            :class:`~tippetop.validate.ArgumentError` naming it).
        """
        unknown = set(values) - set(self.controls)
        if unknown:
            raise ArgumentError(min(unknown), f"one of the controls {sorted(self.controls)}", values,
                                f"unknown control(s) {sorted(unknown)}; valid names are {sorted(self.controls)}")
        for name, value in values.items():
            lo, hi = self.slider_range(name)
            if lo is not None:
                # the ends of a slider are computed (base**min of a log slider, min + k step), so a
                # documented end such as 0.002 may lie a few ulps outside them: 1e-12 relative is accepted
                tol = 1e-12 * max(abs(lo), abs(hi))
                try:
                    real(name, value, lo - tol, hi + tol)
                except ArgumentError:
                    raise ArgumentError(name, f"a real number in the slider's range [{lo!r}, {hi!r}]", value) from None

    @staticmethod
    def top_or_example1(top: object) -> TippeTop:
        """``top``, checked to be a :class:`~tippetop.TippeTop`, or Example 1's top for None.

        Parameters
        ----------
        top : TippeTop or None
            The top, or None for Example 1's.

        Returns
        -------
        TippeTop
            The top.

        Raises
        ------
        ValueError
            ``top`` is neither None nor a :class:`~tippetop.TippeTop`.
        """
        return TippeTop.example1() if top is None else check_top(top)

    def slider_range(self, name: str) -> tuple[float | None, float | None]:
        """The (min, max) values of control ``name`` (for a log slider, ``base**min``, ``base**max``),
        or (None, None) for a control without a range.

        Parameters
        ----------
        name : str
            A control's name.

        Returns
        -------
        lo, hi : float or None
            The ends of the slider's range.

        Raises
        ------
        KeyError
            No control is named ``name``.
        """
        control = self.controls[name]
        lo, hi = getattr(control, "min", None), getattr(control, "max", None)
        if lo is None or hi is None:
            return None, None
        if isinstance(control, ipywidgets.FloatLogSlider):
            return control.base**lo, control.base**hi
        return lo, hi

    def _on_change(self, _change: dict) -> None:
        try:
            self.update()
        except ValueError:  # a refused slider value: the explorer is back at its last picture, ``refused`` says why
            pass

    def _reuse_layout(self) -> None:
        """Solve the constrained layout once per arrangement of axes, then reuse it.

        The layout solver is about 40 % of a redraw. The first picture of each arrangement (the
        number and kinds of axes) is laid out by the solver and its axes positions are kept; later
        redraws with the same arrangement get those positions and skip the solver. Figures whose
        ``draw`` chose another layout engine are left alone."""
        fig = self.figure
        engine = fig.get_layout_engine()
        mine = engine is not None and engine is self._frozen_engine
        if not (mine or isinstance(engine, ConstrainedLayoutEngine)):
            return
        key = tuple(type(ax).__name__ for ax in fig.axes)
        if key not in self._layouts:
            if mine:
                fig.set_layout_engine("constrained")
            fig.canvas.draw()
            self._layouts[key] = [ax.get_position() for ax in fig.axes]
        if not mine or fig.get_layout_engine() is not self._frozen_engine:
            fig.set_layout_engine("none")
            self._frozen_engine = fig.get_layout_engine()
        for ax, pos in zip(fig.axes, self._layouts[key]):
            ax.set_position(pos)

    def png(self, *, data_summary: bool = False) -> bytes:
        """The current figure as PNG bytes: one Agg draw and a fast PNG encoding (``savefig`` would
        draw twice under the constrained layout and compress harder; measured 1.2-2x slower).
        With ``data_summary`` the PNG carries the ``Tippetop-Data`` and ``Tippetop-Text`` chunks of
        :func:`tippetop.plotting.png_text` (the static picture of the site does; slider moves don't).

        Parameters
        ----------
        data_summary : bool, optional
            Add the text chunks (default False).

        Returns
        -------
        bytes
            The PNG file.
        """
        _cache_text(self.figure.canvas.get_renderer(), self._text_cache)
        self._reuse_layout()
        self.figure.canvas.draw()
        rgba = np.asarray(self.figure.canvas.buffer_rgba())
        buf = io.BytesIO()
        info = None
        if data_summary:
            info = PIL.PngImagePlugin.PngInfo()
            for key, value in _png_text(self.figure).items():
                info.add_text(key, value)
        PIL.Image.fromarray(rgba[..., :3]).save(buf, format="png", compress_level=1, pnginfo=info)
        return buf.getvalue()

    @property
    def widget(self) -> ipywidgets.Widget:
        """The controls above the picture, as one ipywidgets container."""
        if self._widget is None:
            parts = [ipywidgets.HBox(list(self.controls.values()), layout=ipywidgets.Layout(flex_flow="row wrap")),
                     self._image, self._status]
            if self.caption:
                parts.append(ipywidgets.Label(self.caption))
            self._widget = ipywidgets.VBox(parts)
        return self._widget

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        bundle = dict(self.widget._repr_mimebundle_(**kwargs) or {})
        bundle["image/png"] = base64.b64encode(self.png(data_summary=True)).decode("ascii")
        bundle["text/plain"] = self.alt
        from .static import static_bundle  # the static site's sliders (only when the book's build asks)

        live = static_bundle(self)
        if live is not None:
            bundle["text/html"] = live
        return bundle


Explorer.__init__ = _draws_after(Explorer.__init__)  # a subclass without its own __init__
