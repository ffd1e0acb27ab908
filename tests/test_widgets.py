"""Every explorer of the book: built with its defaults, a slider moved and moved back gives the same
picture pixel for pixel (an update depends on the control values only, even though the artists are
reused between moves), and bad values are refused with a ValueError naming the parameter."""

from __future__ import annotations

import importlib
import inspect
import io
import math
import pkgutil

import ipywidgets
import matplotlib
import matplotlib.figure
import matplotlib.text
import numpy as np
import PIL.Image
import pytest
from matplotlib.colors import to_rgba

import tippetop.widgets as widgets_pkg
from tippetop import TippeTop, z_min
from tippetop.plotting.minimum import WindowsPlot, window_geometry
from tippetop.widgets import Explorer
from tippetop.widgets.minimum import WindowExplorer
from tippetop.widgets.model import TopExplorer
from tippetop.widgets.period import GlidingExplorer
from tippetop.widgets.potential import PotentialExplorer, QExplorer


def _explorer_classes() -> list[type[Explorer]]:
    found = []
    for info in pkgutil.iter_modules(widgets_pkg.__path__):
        mod = importlib.import_module(f"tippetop.widgets.{info.name}")
        for _, cls in inspect.getmembers(mod, inspect.isclass):
            if issubclass(cls, Explorer) and cls is not Explorer and cls.__module__ == mod.__name__:
                found.append(cls)
    return found


CLASSES = _explorer_classes()


def _pixels(ex: Explorer) -> np.ndarray:
    return np.asarray(PIL.Image.open(io.BytesIO(ex.png())))


def test_every_explorer_is_found():
    names = {c.__name__ for c in CLASSES}
    assert {"WindowExplorer", "TopExplorer", "OscillationExplorer", "PeriodExplorer", "PotentialExplorer",
            "QExplorer", "GlidingExplorer"} <= names


def _far_value(control):
    """A valid value of the slider well away from the current one (a quarter of the range)."""
    if isinstance(control, ipywidgets.FloatLogSlider):
        x = math.log(control.value, control.base)
        y = x + 0.25 * (control.max - control.min)
        y = y if y <= control.max else x - 0.25 * (control.max - control.min)
        return control.base ** (control.min + round((y - control.min) / control.step) * control.step)
    v = control.value + 0.25 * (control.max - control.min)
    v = v if v <= control.max else control.value - 0.25 * (control.max - control.min)
    return control.min + round((v - control.min) / control.step) * control.step


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_move_and_back_gives_the_same_picture(cls):
    ex = cls()
    first = _pixels(ex)
    for name, control in ex.controls.items():
        old = control.value
        ex.update(**{name: _far_value(control)})
        moved = _pixels(ex)
        ex.update(**{name: old})
        back = _pixels(ex)
        assert moved.shape == first.shape
        assert np.any(moved != first), f"moving {name} of {cls.__name__} did not change the picture"
        assert np.array_equal(back, first), f"moving {name} of {cls.__name__} and back left a trace"


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_replayed_strings_draw_the_same_picture(cls):
    """The strings an explorer's renderer replays from its cache give the picture drawn from scratch."""
    ex = cls()
    for name, control in ex.controls.items():
        ex.update(**{name: _far_value(control)})
        ex.png()  # every string drawn now was drawn before: all replayed
        replayed = np.asarray(ex.figure.canvas.buffer_rgba()).copy()
        assert ex._text_cache, f"{cls.__name__} kept no strings"
        ex._text_cache.clear()
        ex.png()
        assert np.array_equal(np.asarray(ex.figure.canvas.buffer_rgba()), replayed), (
            f"moving {name} of {cls.__name__}: the replayed strings differ from the drawn ones")


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_the_looked_up_line_heights_draw_the_same_picture(cls):
    """An explorer's renderer looks each font's line height up once (matplotlib's hook for it); the
    picture is the one drawn with matplotlib reading the font's tables for every text, and so are the
    text boxes of every moved picture."""
    ex = cls()
    renderer = ex.figure.canvas.get_renderer()
    for name, control in ex.controls.items():
        ex.update(**{name: _far_value(control)})
        looked_up = _pixels(ex)
        boxes = [t.get_window_extent(renderer).bounds for t in ex.figure.findobj(matplotlib.text.Text) if t.get_text()]
        assert boxes, f"{cls.__name__} drew no text"
        hook = renderer.__dict__.pop("_get_font_height_metrics")
        try:
            ex._text_cache.clear()
            assert np.array_equal(_pixels(ex), looked_up), f"moving {name} of {cls.__name__}: the line heights differ"
            assert [t.get_window_extent(renderer).bounds for t in ex.figure.findobj(matplotlib.text.Text)
                    if t.get_text()] == boxes
        finally:
            renderer._get_font_height_metrics = hook


def test_line_heights_are_matplotlibs_and_follow_the_font_settings(monkeypatch):
    """The looked-up line height of a font is the one matplotlib lays a text out with (a text's box
    height from the font's tables), at each resolution and size, and a change of the font lists that
    matplotlib's font lookup reads is a new lookup, not the old answer."""
    import matplotlib.font_manager as fm
    from matplotlib.backends.backend_agg import RendererAgg

    for dpi, size in ((72.0, 9.0), (90.0, 12.0), (200.0, 7.5)):
        prop = fm.FontProperties(size=size)
        ascent, descent, gap = widgets_pkg._font_height_metrics(prop, dpi)
        fig = matplotlib.figure.Figure(dpi=dpi)
        text = fig.text(0, 0, "x", fontproperties=prop)  # one line, below the ascent: its box is the font's height
        h = text.get_window_extent(RendererAgg(100, 100, dpi)).height
        assert math.isclose(h, ascent + descent, rel_tol=1e-12) and gap is not None
    prop = fm.FontProperties(family="serif", size=10.0)
    first = widgets_pkg._font_height_metrics(prop, 90.0)
    monkeypatch.setitem(matplotlib.rcParams, "font.serif", ["DejaVu Sans"])
    widgets_pkg._font_height_metrics(prop, 90.0)
    assert len({k[2] for k in widgets_pkg._HEIGHTS if k[:2] == (hash(prop), 90.0)}) == 2, first


def test_string_cache_is_bounded_and_keyed_by_place(monkeypatch):
    import tippetop.widgets as w

    monkeypatch.setattr(w, "_TEXT_CACHE_SIZE", 3)
    ex = GlidingExplorer()
    assert len(ex._text_cache) == 3
    keys = list(ex._text_cache)
    assert len({k[:3] for k in keys}) == 3  # (string, x, y): a string drawn elsewhere is another entry


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_unknown_control_is_refused(cls):
    ex = cls()
    with pytest.raises(ValueError, match=r"unknown control\(s\) \['nope'\]; valid names are"):
        ex.update(nope=1.0)


def test_caption_is_under_the_picture():
    ex = WindowExplorer()
    assert ex.caption == WindowsPlot.key
    labels = [w for w in ex.widget.children if isinstance(w, ipywidgets.Label)]
    assert [w.value for w in labels] == [WindowsPlot.key]
    assert not any(isinstance(w, ipywidgets.Label) for w in TopExplorer().widget.children)


def test_window_plot_draws_the_library_numbers():
    """The Proposition 2 explorer's curves are z_min on the top panel and (1 -+ z_min)/eps on the
    zooms, and its windows are those of window_geometry."""
    top, eps, C = TippeTop.example1(), 0.05, 2.5
    ex = WindowExplorer(top, eps=eps, C=C)
    lam = C * top.lambda_thres
    geo = window_geometry(top, eps, lam, 160)
    ax, axl, axr = ex.figure.axes
    for a, (D, z), y in ((ax, geo.curves[0], lambda z: z), (axl, geo.curves[1], lambda z: (1 + z) / eps),
                         (axr, geo.curves[2], lambda z: (1 - z) / eps)):
        (curve,) = [line for line in a.lines if line.get_color() == "k"]
        x, yy = curve.get_data()
        np.testing.assert_array_equal(x, D * 1e4)
        np.testing.assert_allclose(yy, y(z_min(top, D, lam)), rtol=0, atol=1e-15 / eps)
        orange = to_rgba("tab:orange", 0.35)
        windows = sorted((p.get_x(), p.get_x() + p.get_width()) for p in a.patches if p.get_facecolor() == orange)
        np.testing.assert_allclose(windows, [np.array(geo.w1) * 1e4, np.array(geo.w0) * 1e4], rtol=1e-15)


def test_bad_values_are_refused():
    with pytest.raises(ValueError, match=r"alpha must be a real number in the slider's range \[0\.05, 0\.95\]; got alpha=1\.2"):
        TopExplorer().update(alpha=1.2)  # the slider alone would clip it to 0.95
    with pytest.raises(ValueError, match=r"alpha must be a finite real number in \(0, 1\); got alpha=1\.2"):
        TopExplorer().draw(theta=0.5, alpha=1.2)
    with pytest.raises(ValueError, match=r"theta must be a real number in the slider's range .*got theta=nan"):
        TopExplorer().update(theta=float("nan"))
    low, high = WindowExplorer().slider_range("eps")
    assert low == pytest.approx(1e-3) and high == pytest.approx(10**-0.05)
    with pytest.raises(ValueError, match=r"eps must be a real number in the slider's range .*got eps=0\.95"):
        WindowExplorer().update(eps=0.95)
    pe = PotentialExplorer()
    with pytest.raises(ValueError, match=r"s must be a finite real number in \[0, 1\]; got s=1\.5; s = \(D0 - D\)/\(D0 - D1\)"):
        pe.draw(s=1.5, lam_ratio=2.0, eps=0.1)
    with pytest.raises(ValueError, match=r"lam_ratio must be a finite real number in \[1, 1e\+06\]; got lam_ratio=0\.5; lam_ratio = lambda/lambda_thres"):
        pe.draw(s=0.5, lam_ratio=0.5, eps=0.1)
    with pytest.raises(ValueError, match=r"eps must be a finite real number in \(0, 1\); got eps=1\.0"):
        pe.draw(s=0.5, lam_ratio=2.0, eps=1.0)
    with pytest.raises(ValueError, match=r"a must be a finite real number in \[-1e\+50, 1e\+50\]; got a=nan"):
        QExplorer().draw(a=float("nan"), b=0.2)


def test_gliding_explorer_compares_with_the_rolling_top():
    ex = GlidingExplorer(t_end=0.1)
    assert 1.16 < ex.ratios["gliding"] < 1.18 and abs(ex.ratios["rolling"] - 1) < 1e-6
    # the three periods side by side: measured, smooth-plane, rolling; the smooth-plane one is an independent
    # quadrature of the run's own integrals, and at mu = 0.3 it is the measured one to 1 %
    assert abs(ex.ratios["T_glide"] / ex.ratios["T_smooth"] - 1) < 1e-2
    assert abs(ex.ratios["T_glide"] / ex.ratios["T_frozen"] - ex.ratios["gliding"]) < 0.02
    ex.update(mu=1000.0)  # strong friction stops the gliding
    assert abs(ex.ratios["gliding"] - 1) < 1e-3
    assert ex.ratios["smooth"] < 0.9  # and the smooth-plane model no longer applies
    with pytest.raises(ValueError, match=r"mu must be a finite real number in \[0, 1e\+06\]; got mu=-0\.1"):
        ex.draw(mu=-0.1, theta0=0.1, omega3_0=155.0)
    with pytest.raises(ValueError, match=r"theta0 must be a finite real number in \(0, 3\.14159\)"):
        ex.draw(mu=0.3, theta0=3.2, omega3_0=155.0)
    with pytest.raises(ValueError, match=r"omega3_0 must be"):
        ex.draw(mu=0.3, theta0=0.1, omega3_0=0.0)
