"""The Fig. 1 explorer of the model chapter: the top drawn at a chosen inclination and offset."""

from __future__ import annotations

import ipywidgets

from ..model import TippeTop, check_open_interval
from ..plotting.model import draw_top
from . import Explorer

__all__ = ["TopExplorer"]


class TopExplorer(Explorer):
    """Sliders for theta and alpha redrawing Fig. 1 (TT_diagram_3); no simulation.

    Parameters
    ----------
    top : TippeTop, optional
        The top whose alpha the slider starts at (default Example 1's).
    theta : float, optional
        Initial inclination, on the slider [0, 3.14159] rad (default 0.6).

    Raises
    ------
    ValueError
        A value outside its slider's range.
    """

    alt = "The tippe top of Fig. 1 drawn at the chosen inclination theta and centre-of-mass offset alpha."

    def __init__(self, top: TippeTop | None = None, theta: float = 0.6) -> None:
        self.top = self.top_or_example1(top)
        controls = {
            "theta": ipywidgets.FloatSlider(value=0.6, min=0.0, max=3.14159, step=0.01, description="θ (rad)"),
            "alpha": ipywidgets.FloatSlider(value=0.3, min=0.05, max=0.95, step=0.01, description="α"),
        }
        super().__init__(controls, figsize=(6.4, 4.6), dpi=100, values={"theta": theta, "alpha": self.top.alpha})

    def draw(self, theta: float, alpha: float) -> None:
        """Redraw Fig. 1 for inclination ``theta`` in [0, pi] and offset ``alpha`` in (0, 1).

        Parameters
        ----------
        theta : float
            Inclination in [0, pi], rad.
        alpha : float
            Centre-of-mass offset in (0, 1).

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        check_open_interval("alpha", alpha, 0.0, 1.0)
        (ax,) = self.fresh_axes()
        draw_top(ax, alpha, theta)
