"""The explorer of the period chapter: h1, h3, k^2 and the bound on the period for chosen eps, w."""

from __future__ import annotations

import math

import ipywidgets
import numpy as np

from ..dynamics import SimulationError, Trajectory, simulate
from ..model import TippeTop, check_open_interval
from ..period import run_periods
from ..plotting.period import draw_gliding_vs_rolling, draw_h_functions
from ..rolling import RollingTrajectory, simulate_rolling
from ..validate import real
from . import Explorer, run_length

__all__ = ["GlidingExplorer", "PeriodExplorer"]


_ROLLING_RATIO: dict[int, tuple[object, float]] = {}


def _rolling_ratio(roll) -> float:
    """Median measured / frozen period of a rolling run, cached by the run (kept alive with it)."""
    hit = _ROLLING_RATIO.get(id(roll))
    if hit is None or hit[0] is not roll:
        try:
            value = float(np.median(run_periods(roll, swing=False).ratio))
        except ValueError:
            value = float("nan")
        if len(_ROLLING_RATIO) > 64:
            _ROLLING_RATIO.clear()
        _ROLLING_RATIO[id(roll)] = hit = (roll, value)
    return hit[1]


def _period_ratios(glide, roll) -> dict[str, float]:
    """Medians over the nutations of the runs: ``"gliding"`` and ``"rolling"`` are measured period /
    frozen period T(E~, D) of (Integral_for_period) for the gliding and the rolling run,
    ``"smooth"`` is the gliding run's measured period / smooth-plane period, and ``"T_glide"``,
    ``"T_smooth"``, ``"T_frozen"`` (s) are the gliding run's measured, smooth-plane and frozen
    (rolling) periods. NaN, shown as such, where a run has fewer than two maxima of theta."""
    ratios = dict.fromkeys(("gliding", "rolling", "smooth", "T_glide", "T_smooth", "T_frozen"), float("nan"))
    try:
        p = run_periods(glide, swing=False)
        ratios.update(gliding=float(np.median(p.ratio)), smooth=float(np.median(p.smooth_ratio)),
                      T_glide=float(np.median(p.measured)), T_smooth=float(np.median(p.smooth)),
                      T_frozen=float(np.median(p.frozen)))
    except ValueError:  # fewer than two maxima of theta in the run
        pass
    ratios["rolling"] = _rolling_ratio(roll)
    return ratios


class PeriodExplorer(Explorer):
    """Sliders for eps = 2 beta / b^2 and w = a / b; draws h1, h3, k^2 over the admissible z1 and
    states the resulting bound T b / (R I3 gamma (alpha+1-gamma)) <= 4 sqrt 2 max C1 K. No simulation."""

    alt = ("h1, h3, k squared and C1 K(k squared) plotted against the left turning point z1 for the chosen "
           "epsilon and w, with the bound on the period they give.")

    def __init__(self, eps: float = 0.5, w: float = 0.5) -> None:
        controls = {
            "eps": ipywidgets.FloatSlider(value=0.5, min=0.01, max=0.99, step=0.01, description="ε"),
            "w": ipywidgets.FloatSlider(value=0.5, min=-0.9999, max=0.9999, step=0.0001, description="w",
                                        readout_format=".4f"),
        }
        super().__init__(controls, figsize=(6.8, 4.2), dpi=80, values={"eps": eps, "w": w})

    def draw(self, eps: float, w: float) -> None:
        """Redraw for eps in (0, 1) and w in (-1, 1)."""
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
    frozen-potential (rolling) period. Runs are cached by slider values; a change of mu re-runs only the gliding
    top (a few ms), a change of theta(0) or omega3(0) both (the rolling run about 0.15 s). ``t_end`` is at
    most 10 s and ``t_end / dt_out`` at most ``MAX_RUN_SAMPLES`` = 10**5 samples."""

    caption = ("Black: the gliding top; orange, dashed: the rolling top. T: the gliding run's measured nutation "
               "period | the smooth-plane period of its integrals | the rolling (frozen-potential) period.")
    alt = ("theta(t) of the gliding tippe top (black) and of the purely rolling top (orange, dashed) from the same "
           "start, titled with three nutation periods: the gliding run's measured one, the smooth-plane one and "
           "the rolling (frozen-potential) one.")

    def __init__(self, top: TippeTop | None = None, *, mu: float = 0.3, theta0: float = 0.1, omega3_0: float = 155.0,
                 t_end: float = 0.2, dt_out: float = 2e-4) -> None:
        self.top = self.top_or_example1(top)
        self.t_end, self.dt_out = run_length(t_end, dt_out, t_end_max=10.0)
        self._glide: dict[tuple[float, float, float], Trajectory | None] = {}
        self._roll: dict[tuple[float, float], RollingTrajectory | None] = {}
        self.ratios: dict[str, float] = {}
        self._ratios: dict[tuple[int, int], dict[str, float]] = {}
        controls = {
            "mu": ipywidgets.FloatLogSlider(value=0.3, base=10, min=-3, max=3, step=0.25, description="μ",
                                            readout_format=".3g"),
            "theta0": ipywidgets.FloatSlider(value=0.1, min=0.05, max=1.2, step=0.05, description="θ(0) rad"),
            "omega3_0": ipywidgets.FloatSlider(value=155.0, min=60.0, max=300.0, step=5.0,
                                               description="ω3(0) rad/s"),
        }
        super().__init__(controls, figsize=(7.0, 3.6), dpi=90, values={"mu": mu, "theta0": theta0, "omega3_0": omega3_0})

    def runs(self, mu: float, theta0: float, omega3_0: float) -> tuple[Trajectory | None, RollingTrajectory | None]:
        """The (cached) gliding and rolling runs for these values; None for a run that stops at once."""
        mu = real("mu", mu, 0.0, 1e6)
        theta0 = check_open_interval("theta0", theta0, 0.0, math.pi)
        omega3_0 = real("omega3_0", omega3_0, 0.0, 1e6, lo_open=True)
        key = (round(theta0, 12), round(omega3_0, 12))
        if key not in self._roll:
            try:
                self._roll[key] = simulate_rolling(self.top, theta0, omega3_0, self.t_end, dt_out=self.dt_out,
                                                   rtol=1e-10, atol=1e-12)
            except SimulationError as exc:
                self._roll[key] = exc.trajectory
        gkey = (round(mu, 12), *key)
        if gkey not in self._glide:
            try:
                self._glide[gkey] = simulate(self.top, mu, theta0, omega3_0, self.t_end, dt_out=self.dt_out,
                                             rtol=1e-9, atol=1e-11)
            except SimulationError as exc:
                self._glide[gkey] = exc.trajectory
        return self._glide[gkey], self._roll[key]

    def draw(self, mu: float, theta0: float, omega3_0: float) -> None:
        """Run (or fetch) both tops and draw theta(t), with the period ratios in the legend."""
        glide, roll = self.runs(mu, theta0, omega3_0)
        (ax,) = self.fresh_axes()
        if glide is None or roll is None or glide.t.size < 2 or roll.t.size < 2:
            ax.text(0.5, 0.5, "a run stopped at once (the normal force is not positive)", ha="center",
                    va="center", transform=ax.transAxes)
            ax.set_axis_off()
            self.ratios = {}
            return
        key = (id(glide), id(roll))  # the ratios of cached runs are measured once (about 25 ms)
        if key not in self._ratios:
            self._ratios[key] = _period_ratios(glide, roll)
        self.ratios = self._ratios[key]
        draw_gliding_vs_rolling(ax, glide, roll)
        ax.set_xlim(0, self.t_end)
        r = self.ratios
        ax.set_title(f"μ = {mu:.3g}: T = {1e3 * r['T_glide']:.2f} | {1e3 * r['T_smooth']:.2f} | "
                     f"{1e3 * r['T_frozen']:.2f} ms", fontsize=10)
