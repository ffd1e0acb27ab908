"""The explorer of the period chapter: h1, h3, k^2 and the bound on the period for chosen eps, w."""

from __future__ import annotations

import math

import ipywidgets
import numpy as np

from ..cache import RUNS, cached_run, run_key
from ..dynamics import Trajectory
from ..model import TippeTop, check_open_interval
from ..period import run_periods
from ..plotting.period import draw_gliding_vs_rolling, draw_h_functions
from ..rolling import RollingTrajectory
from ..validate import real
from . import Explorer, run_length

__all__ = ["GlidingExplorer", "PeriodExplorer"]


#: the settings of the explorer's runs (the rolling run is checked tighter: its period is the reference)
_GLIDE_SETTINGS = {"rtol": 1e-9, "atol": 1e-11}
_ROLL_SETTINGS = {"rtol": 1e-10, "atol": 1e-12}


def _rolling_ratio(roll) -> float:
    """Median measured / frozen period of a rolling run (NaN if it has fewer than two maxima of theta)."""
    try:
        return float(np.median(run_periods(roll, swing=False).ratio))
    except ValueError:
        return float("nan")


def _period_ratios(glide, roll, roll_key: tuple | None = None) -> dict[str, float]:
    """Medians over the nutations of the runs: ``"gliding"`` and ``"rolling"`` are measured period /
    frozen period T(E~, D) of (Integral_for_period) for the gliding and the rolling run,
    ``"smooth"`` is the gliding run's measured period / smooth-plane period, and ``"T_glide"``,
    ``"T_smooth"``, ``"T_frozen"`` (s) are the gliding run's measured, smooth-plane and frozen
    (rolling) periods. NaN, shown as such, where a run has fewer than two maxima of theta. With
    ``roll_key`` (the rolling run's key in :data:`tippetop.cache.RUNS`) the rolling ratio, shared by every
    mu, is measured once per rolling run."""
    ratios = dict.fromkeys(("gliding", "rolling", "smooth", "T_glide", "T_smooth", "T_frozen"), float("nan"))
    try:
        p = run_periods(glide, swing=False)
        ratios.update(gliding=float(np.median(p.ratio)), smooth=float(np.median(p.smooth_ratio)),
                      T_glide=float(np.median(p.measured)), T_smooth=float(np.median(p.smooth)),
                      T_frozen=float(np.median(p.frozen)))
    except ValueError:  # fewer than two maxima of theta in the run
        pass
    ratios["rolling"] = (_rolling_ratio(roll) if roll_key is None
                         else RUNS.get(("rolling_ratio", roll_key), lambda: _rolling_ratio(roll)))
    return ratios


class PeriodExplorer(Explorer):
    """Sliders for eps = 2 beta / b^2 and w = a / b; draws h1, h3, k^2 over the admissible z1 and
    states the resulting bound T b / (R I3 gamma (alpha+1-gamma)) <= 4 sqrt 2 max C1 K. No simulation.

    Parameters
    ----------
    eps : float, optional
        Initial epsilon, on the slider [0.01, 0.99] (default 0.5).
    w : float, optional
        Initial w, on the slider [-0.9999, 0.9999] (default 0.5).

    Raises
    ------
    ValueError
        A value outside its slider's range.
    """

    alt = ("h1, h3, k squared and C1 K(k squared) plotted against the left turning point z1, over its admissible "
           "range from -1 to the potential minimum, for the chosen "
           "epsilon and w, with the bound on the period they give.")

    def __init__(self, eps: float = 0.5, w: float = 0.5) -> None:
        controls = {
            "eps": ipywidgets.FloatSlider(value=0.5, min=0.01, max=0.99, step=0.01, description="ε"),
            "w": ipywidgets.FloatSlider(value=0.5, min=-0.9999, max=0.9999, step=0.0001, description="w",
                                        readout_format=".4f"),
        }
        super().__init__(controls, figsize=(6.8, 4.2), dpi=80, values={"eps": eps, "w": w})

    def draw(self, eps: float, w: float) -> None:
        """Redraw for eps in (0, 1) and w in (-1, 1).

        Parameters
        ----------
        eps : float
            epsilon = 2 beta / b^2 in (0, 1).
        w : float
            w = a / b in (-1, 1).

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        check_open_interval("eps", eps, 0.0, 1.0)
        check_open_interval("w", w, -1.0, 1.0)
        (ax,) = self.fresh_axes()
        m = draw_h_functions(ax, eps, w)
        const = 4 * math.sqrt(2) * m["C1K"]
        ax.set_title(f"max h3 = {m['h3']:.4f}, max k² = {m['k2']:.4f}; T < {const:.3f} RI₃γ(α+1−γ)/b "
                     f"(paper: 21.95)", fontsize=9)


class GlidingExplorer(Explorer):
    """Sliders for mu (log scale, 0.001 to 1000), theta(0) and omega3(0): theta(t) over ``t_end``
    seconds for the gliding top (:func:`tippetop.simulate`, rtol 1e-9) and for the purely rolling top
    (:func:`tippetop.simulate_rolling`) from the same start, with three periods side by side: the
    gliding run's measured nutation period, the smooth-plane (mu = 0) period of its integrals and the
    frozen-potential (rolling) period. Runs and their periods are kept in the library's run cache
    (:data:`tippetop.cache.RUNS`, keyed by the run's inputs); a change of mu re-runs only the gliding
    top (a few ms), a change of theta(0) or omega3(0) both (the rolling run about 0.15 s). ``t_end`` is at
    most 10 s and ``t_end / dt_out`` at most ``MAX_WIDGET_RUN_SAMPLES`` = 10**5 samples.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    mu : float, optional
        Initial friction coefficient, on the log slider [0.001, 1000] (default 0.3).
    theta0 : float, optional
        Initial theta(0), on the slider [0.05, 1.2] rad (default 0.1).
    omega3_0 : float, optional
        Initial omega3(0), on the slider [60, 300] rad/s (default 155).
    t_end : float, optional
        Length of both runs in (0, 10] s (default 0.2).
    dt_out : float, optional
        Output interval of both runs, s (default 2e-4).

    Raises
    ------
    ValueError
        A value outside its slider's range or bad run settings (:func:`~tippetop.widgets.run_length`).
    """

    caption = ("Black: the gliding top; orange, dashed: the rolling top. T: the gliding run's measured nutation "
               "period | the smooth-plane period of its integrals | the rolling (frozen-potential) period.")
    alt = ("theta(t) of the gliding tippe top (black) and of the purely rolling top (orange, dashed) from the same "
           "start, titled with three nutation periods: the gliding run's measured one, the smooth-plane one and "
           "the rolling (frozen-potential) one.")

    def __init__(self, top: TippeTop | None = None, *, mu: float = 0.3, theta0: float = 0.1, omega3_0: float = 155.0,
                 t_end: float = 0.2, dt_out: float = 2e-4) -> None:
        self.top = self.top_or_example1(top)
        self.t_end, self.dt_out = run_length(t_end, dt_out, t_end_max=10.0)
        self.ratios: dict[str, float] = {}
        controls = {
            "mu": ipywidgets.FloatLogSlider(value=0.3, base=10, min=-3, max=3, step=0.25, description="μ",
                                            readout_format=".3g"),
            "theta0": ipywidgets.FloatSlider(value=0.1, min=0.05, max=1.2, step=0.05, description="θ(0) rad"),
            "omega3_0": ipywidgets.FloatSlider(value=155.0, min=60.0, max=300.0, step=5.0,
                                               description="ω3(0) rad/s"),
        }
        super().__init__(controls, figsize=(7.0, 3.6), dpi=90, values={"mu": mu, "theta0": theta0, "omega3_0": omega3_0})

    def runs(self, mu: float, theta0: float, omega3_0: float) -> tuple[Trajectory | None, RollingTrajectory | None]:
        """The (cached) gliding and rolling runs for these values; None for a run that stops at once.

        Parameters
        ----------
        mu : float
            Friction coefficient of the gliding run in [0, 1e6].
        theta0 : float
            theta(0) in (0, pi), rad.
        omega3_0 : float
            omega3(0) in (0, 1e6], rad/s.

        Returns
        -------
        tuple
            (gliding run, rolling run): a :class:`~tippetop.Trajectory` and a
            :class:`~tippetop.RollingTrajectory`, each None if it stops at once.
        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it).
        """
        return self._lookup(mu, theta0, omega3_0)[1]

    def _lookup(self, mu: float, theta0: float, omega3_0: float
                ) -> tuple[tuple[tuple, tuple], tuple[Trajectory | None, RollingTrajectory | None]]:
        """((gliding key, rolling key), (gliding run, rolling run)) from the library's run cache."""
        mu = real("mu", mu, 0.0, 1e6)
        theta0 = check_open_interval("theta0", theta0, 0.0, math.pi)
        omega3_0 = real("omega3_0", omega3_0, 0.0, 1e6, lo_open=True)
        start = (self.top, None, theta0, omega3_0, self.t_end)
        roll, _ = cached_run("rolling", *start, dt_out=self.dt_out, **_ROLL_SETTINGS)
        start = (self.top, mu, theta0, omega3_0, self.t_end)
        glide, _ = cached_run("gliding", *start, dt_out=self.dt_out, **_GLIDE_SETTINGS)
        keys = (run_key("gliding", *start, dt_out=self.dt_out, **_GLIDE_SETTINGS),
                run_key("rolling", *start, dt_out=self.dt_out, **_ROLL_SETTINGS))
        return keys, (glide, roll)

    def draw(self, mu: float, theta0: float, omega3_0: float) -> None:
        """Run (or fetch) both tops and draw theta(t), with the period ratios in the legend.

        Parameters
        ----------
        mu : float
            Friction coefficient of the gliding run in [0, 1e6].
        theta0 : float
            theta(0) in (0, pi), rad.
        omega3_0 : float
            omega3(0) in (0, 1e6], rad/s.

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        (gkey, rkey), (glide, roll) = self._lookup(mu, theta0, omega3_0)
        (ax,) = self.fresh_axes()
        if glide is None or roll is None or glide.t.size < 2 or roll.t.size < 2:
            ax.text(0.5, 0.5, "a run stopped at once (the normal force is not positive)", ha="center",
                    va="center", transform=ax.transAxes)
            ax.set_axis_off()
            self.ratios = {}
            return
        # the ratios of cached runs are measured once (about 25 ms)
        self.ratios = RUNS.get(("period_ratios", gkey, rkey), lambda: _period_ratios(glide, roll, rkey))
        draw_gliding_vs_rolling(ax, glide, roll)
        ax.set_xlim(0, self.t_end)
        r = self.ratios
        ax.set_title(f"μ = {mu:.3g}: T = {1e3 * r['T_glide']:.2f} | {1e3 * r['T_smooth']:.2f} | "
                     f"{1e3 * r['T_frozen']:.2f} ms", fontsize=10)
