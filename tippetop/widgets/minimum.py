"""The explorer of the Proposition 2 chapter: eps and C = lambda/lambda_thres sliders redrawing the
minimum z_min(D) of the rational potential with the eps-intervals and the D windows."""

from __future__ import annotations

import base64
import io
from typing import Any

import ipywidgets
import PIL.Image
import PIL.PngImagePlugin
from matplotlib.ticker import MaxNLocator

from ..model import TippeTop
from ..plotting import png_text
from ..plotting.minimum import WindowsPlot, window_axes
from ..validate import real
from . import Explorer

__all__ = ["WindowExplorer"]


class WindowExplorer(Explorer):
    """Sliders for eps in (0, 1) and C = lambda/lambda_thres > 1 redrawing z_min(D) with the windows of
    Proposition 2 (local_min) around D1 and D0; no simulation. The top is Example 1 unless given.

    Parameters
    ----------
    top : TippeTop, optional
        A rational top (default Example 1's).
    eps : float, optional
        Initial eps, on the log slider [0.001, 0.89] (default 0.1).
    C : float, optional
        Initial C = lambda/lambda_thres, on the slider [1.05, 6] (default 2).

    Raises
    ------
    ValueError
        The top is not rational, or a value outside its slider's range.
    """

    caption = WindowsPlot.key

    alt = ("The minimum z_min of the rational potential as a function of D, moving from z = -1 at D1 "
           "to z = +1 at D0, with the eps-intervals near the poles and the D windows of Proposition 2.")

    def __init__(self, top: TippeTop | None = None, eps: float = 0.1, C: float = 2.0) -> None:
        self.top = self.top_or_example1(top)
        self.top.require_rational("WindowExplorer")
        controls = {
            "eps": ipywidgets.FloatLogSlider(value=0.1, base=10, min=-3, max=-0.05, step=0.05,
                                             description="ε", readout_format=".3f"),
            "C": ipywidgets.FloatSlider(value=2.0, min=1.05, max=6.0, step=0.05, description="C = λ/λ_thres"),
        }
        self._plot: WindowsPlot | None = None
        # text near body size in the picture
        super().__init__(controls, figsize=(7.2, 5.0), dpi=90, values={"eps": eps, "C": C})

    def draw(self, eps: float, C: float) -> None:
        """Redraw for 0 < ``eps`` < 1 and ``C`` > 1 (the hypotheses of Proposition 2).

        The figure's artists are made on the first call and moved afterwards
        (:class:`~tippetop.plotting.minimum.WindowsPlot`): at three axes, making them anew on every
        slider move measured about 20 ms of a 75 ms update.

        Parameters
        ----------
        eps : float
            eps in (0, 1).
        C : float
            C = lambda/lambda_thres > 1.

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        C = real("C", C, 1.0, 1e6, lo_open=True,
                 hint="C = lambda/lambda_thres; Proposition 2 assumes lambda > lambda_thres")
        if self._plot is None:
            # fixed margins, not constrained layout: the layout solver would be most of the redraw time
            self.figure.set_layout_engine("none")
            axes = window_axes(self.figure, left=0.09, right=0.98, bottom=0.1, top=0.94, hspace=0.45, wspace=0.22)
            for ax in axes:  # at most five x ticks: tick labels are most of the drawing time
                ax.xaxis.set_major_locator(MaxNLocator(5))
            # axis labels at fixed places (the y ranges are fixed, so the tick labels beside them
            # keep their size) instead of measuring the tick labels on every draw; the colour key is
            # under the picture (``caption``), not drawn: text is most of the drawing time
            for ax in axes:
                ax.xaxis.set_label_coords(0.5, -0.12 if ax is axes[0] else -0.17)
                ax.yaxis.set_label_coords(-0.07 if ax is axes[0] else -0.12, 0.5)
            self._plot = WindowsPlot(axes, n=160, with_key=False)
        self._plot.update(self.top, eps, C * self.top.lambda_thres)

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        """The widget bundle, its static PNG carrying the ``Tippetop-Data`` chunk of
        :func:`tippetop.plotting.data_summary` (as figures do), so the site's test can see it plots data."""
        bundle = super()._repr_mimebundle_(**kwargs)
        info = PIL.PngImagePlugin.PngInfo()
        for key, value in png_text(self.figure).items():
            info.add_text(key, value)
        buf = io.BytesIO()
        with PIL.Image.open(io.BytesIO(base64.b64decode(bundle["image/png"]))) as im:
            im.save(buf, format="png", pnginfo=info)
        bundle["image/png"] = base64.b64encode(buf.getvalue()).decode("ascii")
        return bundle
