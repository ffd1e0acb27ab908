"""Explorers on the static site: their pictures precomputed over a grid of slider values.

A reader of the static site has no kernel. :func:`precompute` moves an explorer's controls over a
grid of values (:func:`default_grid`: all combinations where they are few, else one control at a time
from the constructor's values), draws each picture with the explorer's own :meth:`~tippetop.widgets.Explorer.draw`
(the same figure as in JupyterLab, no second plotting code) and writes it as a WebP file at the
figure's displayed size. :func:`live_html` wraps the frames into an HTML output that the book's
``_static/live.js`` turns into sliders: a slider snaps to the precomputed values and shows the
picture for its value. Without JavaScript the default picture and its caption stay.

The frames are cached on disk, keyed by a hash of the library's code (:func:`code_version`: every
module of ``tippetop``, its source without docstrings, whole-line comments and blank lines, by
:func:`tippetop.cache.source_digest`, as :func:`tippetop.atlas.code_version` hashes the atlas's
modules), the explorer's class and state and the grid: changed code recomputes them, an edited
docstring or comment line does not. The cache lives in the directory named
by the environment variable ``TIPPETOP_LIVE_CACHE``, which the book's Sphinx extension
``_ext/tippetop_live.py`` sets for the build (under ``_build``, never committed); without it
(JupyterLab, nbval) explorers show only their live widget and PNG.
"""

from __future__ import annotations

import hashlib
import html
import io
import itertools
import json
import math
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import ipywidgets
import numpy as np
import PIL.Image

from ..cache import source_digest
from ..validate import ArgumentError, integer

__all__ = ["CACHE_ENV", "LiveFrames", "code_version", "default_grid", "live_html", "precompute"]

#: the environment variable naming the frame cache directory (set by the book's build)
CACHE_ENV = "TIPPETOP_LIVE_CACHE"
#: at most this many combinations are precomputed as a full product; more go one control at a time
MAX_PRODUCT = 100
#: values per numeric slider in :func:`default_grid` (both ends included, the start value added)
N_VALUES = 9
#: the placeholder that ``_ext/tippetop_live.py`` replaces by the relative URL of the copied frames
URL_PREFIX = "@tt-live/"


def code_version() -> str:
    """SHA-256 (first 16 hex digits) of the code of every module of the ``tippetop`` package (the frames
    depend on the computation, the plotting and the explorers alike).

    The code is the source without docstrings, comments and blank lines (:func:`tippetop.cache.source_digest`):
    editing the documentation keeps the cached frames current.

    Returns
    -------
    str
        16 hex digits.
    """
    root = Path(__file__).resolve().parents[1]
    return source_digest(sorted(root.rglob("*.py")), root)[:16]


def _choices(explorer: Any) -> dict[str, ipywidgets.ValueWidget]:
    return dict(getattr(explorer, "choices", {}) or {})


def _snap(control: ipywidgets.ValueWidget, x: float) -> float:
    """``x`` moved to the nearest position the slider can take (its ``step``), as the slider would show it."""
    lo, hi, step = float(control.min), float(control.max), float(control.step or 0.0)
    if isinstance(control, ipywidgets.FloatLogSlider):
        e = math.log(x, control.base)
        if step > 0:
            e = lo + round((e - lo) / step) * step
        e = min(max(e, lo), hi)
        return float(control.base ** round(e, 12))
    if step > 0:
        x = lo + round((x - lo) / step) * step
    return float(round(min(max(x, lo), hi), 12))


def _slider_values(control: ipywidgets.ValueWidget, n: int, start: float) -> list[float]:
    """``n`` values over the slider's range (both ends; geometric for a log slider), snapped to its
    step, with ``start`` added; sorted, without repeats."""
    lo, hi = float(control.min), float(control.max)
    if isinstance(control, ipywidgets.FloatLogSlider):
        grid = [float(control.base ** e) for e in np.linspace(lo, hi, n)]
    else:
        grid = [float(x) for x in np.linspace(lo, hi, n)]
    values = {_snap(control, x) for x in grid}
    values.add(float(start))
    return sorted(values)


def default_grid(explorer: Any, n: int | Mapping[str, int] = N_VALUES) -> dict[str, list]:
    """The values to precompute for each control of ``explorer``: ``n`` values over each numeric
    slider (``n`` an int, or a mapping from control name to count; both ends and the current value
    included, snapped to the slider's step) and every option of each choice (``explorer.choices``).

    Parameters
    ----------
    explorer : Explorer
        The explorer whose controls are moved.
    n : int or collections.abc.Mapping
        Values per numeric slider, in [2, 1000] (default ``N_VALUES`` = 9): one count for all, or a
        mapping from control name to count (a slider left out takes ``N_VALUES``).

    Returns
    -------
    dict
        Control name to the list of its values.

    Raises
    ------
    ValueError
        A count outside [2, 1000].
    """
    counts = dict.fromkeys(explorer.controls, n) if isinstance(n, int) else dict(n)
    current = explorer.values()
    grid: dict[str, list] = {}
    for name, control in explorer.controls.items():
        k = integer(f"n[{name!r}]", counts.get(name, N_VALUES), 2, 1000)
        grid[name] = _slider_values(control, k, current[name])
    for name, control in _choices(explorer).items():
        grid[name] = list(control.options)
    return grid


def _combinations(grid: Mapping[str, Sequence], start: Mapping[str, Any], mode: str) -> list[dict[str, Any]]:
    names = list(grid)
    if mode == "product":
        return [dict(zip(names, combo)) for combo in itertools.product(*(grid[n] for n in names))]
    combos: list[dict[str, Any]] = [dict(start)]
    for name in names:
        for value in grid[name]:
            if value != start[name]:
                combos.append({**start, name: value})
    return combos


def _label(control: ipywidgets.ValueWidget | None, value: Any) -> str:
    """The value as the ipywidgets slider's readout shows it (its ``readout_format``)."""
    if isinstance(value, str) or control is None:
        return str(value)
    fmt = getattr(control, "readout_format", None) or ".2f"
    try:
        return format(float(value), fmt)
    except ValueError:
        return f"{float(value):g}"


@dataclass(frozen=True)
class LiveFrames:
    """The precomputed pictures of one explorer: ``directory`` holds ``manifest.json`` and the frames.

    ``manifest`` has ``controls`` (name, label, values, their readouts, the index of the start value,
    kind ``"slider"`` or ``"choice"``), ``mode`` (``"product"`` or ``"axes"``: one control at a time),
    ``frames`` (index tuple ``"i,j,..."`` to file name), ``width``, ``height``, ``seconds`` and ``wall_seconds``
    (the CPU and wall-clock time of drawing them).

    Parameters
    ----------
    key : str
        The cache key (16 hex digits): the name of ``directory`` in the cache.
    directory : pathlib.Path
        The directory of ``manifest.json`` and the WebP frames.
    manifest : dict
        The contents of ``manifest.json``, as above.
    """

    key: str
    directory: Path
    manifest: dict

    @property
    def default_frame(self) -> str:
        """The file name of the picture at the start values."""
        idx = ",".join(str(c["default"]) for c in self.manifest["controls"])
        return self.manifest["frames"][idx]


def _state(explorer: Any) -> str:
    """A text identifying what the explorer draws, besides its control values: its class, its top and
    its run settings (e.g. t_end, dt_out)."""
    parts = [type(explorer).__module__, type(explorer).__qualname__]
    for attr in ("top", "t_end", "dt_out", "runs_spec"):
        if hasattr(explorer, attr):
            parts.append(f"{attr}={getattr(explorer, attr)!r}")
    figure = explorer.figure
    parts.append(f"size={tuple(figure.get_size_inches())!r} dpi={figure.dpi!r}")
    return "|".join(parts)


def _encode(rgb: np.ndarray, quality: int) -> bytes:
    buf = io.BytesIO()
    PIL.Image.fromarray(rgb).save(buf, format="webp", quality=quality, method=2)
    return buf.getvalue()


def precompute(explorer: Any, grid: Mapping[str, Sequence] | None = None, *, cache_dir: str | Path,
               mode: str | None = None, quality: int = 82) -> LiveFrames:
    """Draw ``explorer`` at every combination of ``grid`` (default :func:`default_grid`) and write the
    pictures as WebP files (lossy, ``quality`` in [50, 100]) into ``cache_dir/<key>/``, with a
    ``manifest.json``; a directory made before for the same key is reused as is.

    ``mode``: ``"product"`` (all combinations), ``"axes"`` (the start values, then one control at a
    time), or None: product when it has at most ``MAX_PRODUCT`` = 100 combinations. The start values
    (the explorer's current ones) must lie on the grid. The explorer is drawn back at its start
    values afterwards. The key hashes :func:`code_version`, the explorer's state and the grid.

    Parameters
    ----------
    explorer : Explorer
        The explorer to draw.
    grid : collections.abc.Mapping, optional
        Control name to the sequence of its values, one entry for each control, each holding the
        control's current value (default :func:`default_grid`).
    cache_dir : str or pathlib.Path
        The cache directory; the frames go into ``cache_dir/<key>/``.
    mode : {"product", "axes"}, optional
        All combinations or one control at a time (default: product when at most ``MAX_PRODUCT``).
    quality : int
        WebP quality in [50, 100] (default 82).

    Returns
    -------
    LiveFrames
        The frames and their manifest.

    Raises
    ------
    ValueError
        ``explorer`` not an explorer, a grid missing a control or its start value, a bad ``mode`` or
        ``quality``.
    """
    if not hasattr(explorer, "controls") or not hasattr(explorer, "update"):
        raise ArgumentError("explorer", "a tippetop.widgets.Explorer", explorer)
    quality = integer("quality", quality, 50, 100)
    start = explorer.values()
    grid = _checked_grid(explorer, grid, start)
    size = math.prod(len(v) for v in grid.values())
    if mode is None:
        mode = "product" if size <= MAX_PRODUCT else "axes"
    if mode not in ("product", "axes"):
        raise ArgumentError("mode", "'product', 'axes' or None", mode)
    spec = json.dumps({"grid": grid, "mode": mode, "quality": quality}, sort_keys=True, default=str)
    key = hashlib.sha256(f"{code_version()}|{_state(explorer)}|{spec}".encode()).hexdigest()[:16]
    directory = Path(cache_dir) / key
    manifest_path = directory / "manifest.json"
    if manifest_path.is_file():
        return LiveFrames(key, directory, json.loads(manifest_path.read_text(encoding="utf-8")))
    tmp = directory.with_name(directory.name + f".tmp{os.getpid()}")
    tmp.mkdir(parents=True, exist_ok=True)
    t0, w0 = time.process_time(), time.perf_counter()
    frames, width, height = _draw_frames(explorer, grid, start, mode, quality, tmp)
    manifest = {
        "controls": _manifest_controls(explorer, grid, start),
        "mode": mode, "frames": frames, "width": width, "height": height,
        "seconds": round(time.process_time() - t0, 3), "wall_seconds": round(time.perf_counter() - w0, 3),
    }
    (tmp / "manifest.json").write_text(json.dumps(manifest, indent=1), encoding="utf-8")
    if directory.exists():  # made meanwhile by another process: keep that one
        import shutil

        shutil.rmtree(tmp, ignore_errors=True)
        return LiveFrames(key, directory, json.loads(manifest_path.read_text(encoding="utf-8")))
    tmp.replace(directory)
    return LiveFrames(key, directory, manifest)


def _checked_grid(explorer: Any, grid: Mapping[str, Sequence] | None, start: dict) -> dict[str, list]:
    """``grid`` (default :func:`default_grid`) as lists, one for each control, each holding its start value."""
    grid = default_grid(explorer) if grid is None else {k: list(v) for k, v in grid.items()}
    if set(grid) != set(start):
        raise ArgumentError("grid", f"values for each control {sorted(start)}", sorted(grid))
    for name, values in grid.items():
        if start[name] not in values:
            raise ArgumentError("grid", f"a grid whose {name!r} values include the start value {start[name]!r}",
                                values)
    return grid


def _draw_frames(explorer: Any, grid: dict[str, list], start: dict, mode: str, quality: int,
                 tmp: Path) -> tuple[dict[str, str], int, int]:
    """Draw the explorer at each combination and write its WebP into ``tmp``: (frames, width, height),
    frames mapping the comma-joined grid indices to file names; the explorer is drawn back at ``start``."""
    names = list(grid)
    frames: dict[str, str] = {}
    width = height = 0
    try:
        for combo in _combinations(grid, start, mode):
            idx = ",".join(str(grid[n].index(combo[n])) for n in names)
            explorer.update(**combo)  # draws the canvas (for the widget's PNG): its buffer is this picture
            rgb = np.asarray(explorer.figure.canvas.buffer_rgba())[..., :3]
            height, width = rgb.shape[:2]
            name = f"f{len(frames):03d}.webp"
            (tmp / name).write_bytes(_encode(np.ascontiguousarray(rgb), quality))
            frames[idx] = name
    finally:
        explorer.update(**start)
    return frames, width, height


def _manifest_controls(explorer: Any, grid: dict[str, list], start: dict) -> list[dict]:
    """The manifest's entry of each control: name, label, kind, grid values and their labels, default index."""
    controls = {**explorer.controls, **_choices(explorer)}
    choices = _choices(explorer)
    return [{"name": n, "label": str(getattr(controls[n], "description", n) or n),
             "kind": "choice" if n in choices else "slider",
             "values": grid[n], "labels": [_label(controls.get(n) if n not in choices else None, v) for v in grid[n]],
             "default": grid[n].index(start[n])} for n in grid]


def _note(manifest: dict) -> str:
    """Which values are precomputed, in words."""
    parts = []
    for c in manifest["controls"]:
        labels, values = c["labels"], c["values"]
        steps = np.diff(values) if c["kind"] == "slider" and len(values) > 12 else np.empty(0)
        if steps.size and np.allclose(steps, steps[0], rtol=1e-9, atol=0):  # evenly spaced: say so, not all of them
            parts.append(f"{c['label']}: {labels[0]} to {labels[-1]} in steps of {steps[0]:g} ({len(values)} values)")
        else:
            parts.append(f"{c['label']}: {', '.join(labels)}")
    how = ("every combination of these values" if manifest["mode"] == "product" else
           "one control at a time, the others at their start values (moving one control puts the others back)")
    return f"Precomputed pictures, {how}. {'; '.join(parts)}. In JupyterLab every value of the sliders is drawn live."


def live_html(explorer: Any, frames: LiveFrames) -> str:
    """The HTML output of an explorer on the static site: the default picture with its caption and the
    precomputed values, and the frame table that ``_static/live.js`` makes into sliders.

    Parameters
    ----------
    explorer : Explorer
        The explorer (its ``alt``, ``caption`` and ``live_play``, where it has them).
    frames : LiveFrames
        Its precomputed frames (:func:`precompute`).

    Returns
    -------
    str
        The HTML, the frames' URLs starting with ``URL_PREFIX``.
    """
    m = frames.manifest
    data = {"key": frames.key, "controls": m["controls"], "mode": m["mode"], "frames": m["frames"],
            "play": getattr(explorer, "live_play", None)}
    # the data sits in a JSON script element: nothing is fetched (a page opened from file:// can't fetch)
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    src = f"{URL_PREFIX}{frames.key}/{frames.default_frame}"
    alt = html.escape(getattr(explorer, "alt", "interactive figure"), quote=True)
    caption = getattr(explorer, "caption", "") or ""
    cap = f'<p class="tt-live-caption">{html.escape(caption)}</p>' if caption else ""
    return (f'<div class="tt-live" data-tt-live="{frames.key}">'
            f'<script type="application/json" class="tt-live-data">{payload}</script>'
            f'<div class="tt-live-controls"></div>'
            f'<img class="tt-live-img" src="{src}" alt="{alt}" width="{m["width"]}" height="{m["height"]}">'
            f'{cap}<p class="tt-live-note">{html.escape(_note(m))}</p></div>')


def static_bundle(explorer: Any) -> str | None:
    """The ``text/html`` output for the static site, or None when ``TIPPETOP_LIVE_CACHE`` is not set
    (JupyterLab, tests): then the explorer shows its live widget and its PNG only."""
    cache = os.environ.get(CACHE_ENV)
    if not cache:
        return None
    grid = getattr(explorer, "live_grid", None)
    grid = grid() if callable(grid) else None
    return live_html(explorer, precompute(explorer, grid, cache_dir=cache, mode=getattr(explorer, "live_mode", None)))
