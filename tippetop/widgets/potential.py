"""Explorers of the main-equation and Proposition 1 chapters: V(z, D, lambda) with sliders for D between
D1 and D0 and for lambda / lambda_thres; q(z) of Proposition 1 over (a, b). Neither simulates."""

from __future__ import annotations

import ipywidgets

from ..integrals import boundary_values
from ..model import TippeTop, check_open_interval
from ..plotting.potential import draw_potential, draw_q
from ..validate import MAX_MAGNITUDE, real
from . import Explorer

__all__ = ["PotentialExplorer", "QExplorer"]


class PotentialExplorer(Explorer):
    """V(z, D, lambda) (MErTT3) with z_min and the eps-neighbourhoods of the poles. Sliders:
    s = (D0 - D)/(D0 - D1) in [0, 1] (D from D0 to D1), lambda / lambda_thres in [1, 5], eps.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    s : float, optional
        Initial s, on the slider [0, 1] (default 0.5).
    lam_ratio : float, optional
        Initial lambda / lambda_thres, on the slider [1, 5] (default 2).
    eps : float, optional
        Initial eps, on the slider [0.01, 0.5] (default 0.1).

    Raises
    ------
    ValueError
        A value outside its slider's range.
    """

    alt = ("The effective potential V(z, D, lambda) over z = cos theta in (-1, 1), its minimum z_min, "
           "the levels E~0 and E~1 and the eps-neighbourhoods of the poles, for the chosen D and lambda.")

    def __init__(self, top: TippeTop | None = None, s: float = 0.5, lam_ratio: float = 2.0, eps: float = 0.1) -> None:
        self.top = self.top_or_example1(top)
        controls = {
            "s": ipywidgets.FloatSlider(value=0.5, min=0.0, max=1.0, step=0.005, readout_format=".3f",
                                        description="(D0−D)/(D0−D1)", style={"description_width": "initial"}),
            "lam_ratio": ipywidgets.FloatSlider(value=2.0, min=1.0, max=5.0, step=0.05,
                                                description="λ/λ_thres", style={"description_width": "initial"}),
            "eps": ipywidgets.FloatSlider(value=0.1, min=0.01, max=0.5, step=0.01, description="ε"),
        }
        self.z_min: float = float("nan")
        super().__init__(controls, figsize=(6.8, 4.2), dpi=80, values={"s": s, "lam_ratio": lam_ratio, "eps": eps})

    def draw(self, s: float, lam_ratio: float, eps: float) -> None:
        """Redraw for s in [0, 1], lambda / lambda_thres >= 1 and eps in (0, 1).

        Parameters
        ----------
        s : float
            s = (D0 - D)/(D0 - D1) in [0, 1].
        lam_ratio : float
            lambda / lambda_thres >= 1.
        eps : float
            eps in (0, 1).

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        s = real("s", s, 0.0, 1.0, hint="s = (D0 - D)/(D0 - D1)")
        lam_ratio = real("lam_ratio", lam_ratio, 1.0, 1e6, hint="lam_ratio = lambda/lambda_thres")
        eps = check_open_interval("eps", eps, 0.0, 1.0)
        lam = lam_ratio * self.top.lambda_thres
        bv = boundary_values(self.top, lam)
        D = bv.D0 if s == 0.0 else bv.D1 if s == 1.0 else bv.D0 - s * (bv.D0 - bv.D1)
        (ax,) = self.fresh_axes()
        self.z_min = draw_potential(ax, self.top, D, lam, eps)
        where = (r"$\in [1-\epsilon, 1]$" if self.z_min >= 1 - eps else r"$\in [-1, -1+\epsilon]$"
                 if self.z_min <= -1 + eps else r"outside both $\epsilon$-bands")
        ax.set_title(rf"$D$ = {D:.3e}, $\lambda$ = {lam_ratio:g} $\lambda_{{\rm thres}}$: $z_{{\min}}$ "
                     rf"= {self.z_min:.4f} {where}", fontsize=11)


class QExplorer(Explorer):
    """q(z) = 2ab z^3 + 3(a^2 + b^2) z^2 + 6ab z + a^2 + b^2 of Proposition 1 on [-1, 1], sliders a, b.

    Parameters
    ----------
    a : float, optional
        Initial a, on the slider [-1, 1] (default 0.6).
    b : float, optional
        Initial b, on the slider [-1, 1] (default -0.8).

    Raises
    ------
    ValueError
        A value outside its slider's range.
    """

    alt = "The cubic q(z) of the proof of Proposition 1 on [-1, 1] for the chosen a and b; it stays above zero."

    def __init__(self, a: float = 0.6, b: float = -0.8) -> None:
        controls = {
            "a": ipywidgets.FloatSlider(value=0.0, min=-1.0, max=1.0, step=0.01, description="a"),
            "b": ipywidgets.FloatSlider(value=0.0, min=-1.0, max=1.0, step=0.01, description="b"),
        }
        self.q_min: float = float("nan")
        super().__init__(controls, figsize=(6.0, 3.6), dpi=80, values={"a": a, "b": b})

    def draw(self, a: float, b: float) -> None:
        """Redraw q(z) for finite a, b.

        Parameters
        ----------
        a, b : float
            The coefficients, finite.

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        a, b = real("a", a, -MAX_MAGNITUDE, MAX_MAGNITUDE), real("b", b, -MAX_MAGNITUDE, MAX_MAGNITUDE)
        (ax,) = self.fresh_axes()
        self.q_min = draw_q(ax, a, b)
        case = (r"$a = b = 0$: $q \equiv 0$" if a == 0 and b == 0 else r"$a = \pm b$: $q = 2a^2(1 \pm z)^3$"
                if abs(a) == abs(b) else r"$ab = 0$: $q = (a^2 + b^2)(3z^2 + 1)$" if a * b == 0 else
                rf"$ab {'>' if a * b > 0 else '<'} 0$: $S(-1) = S(1) = {1 if a * b > 0 else 2}$")
        ax.set_title(rf"$a$ = {a:.2f}, $b$ = {b:.2f}: min $q$ = {self.q_min:.4g}" + "\n" + case, fontsize=11)
