"""The oscillation chapter's explorer: mu, omega3(0), theta(0) sliders that re-run the simulation
and redraw theta(t) inside its nutational band (Section 5)."""

from __future__ import annotations

import math

import ipywidgets

from ..cache import RUNS, cached_run, run_key
from ..dynamics import Trajectory
from ..model import TippeTop
from ..oscillation import InversionTimes, inversion_times, nutational_band, run_lambda
from ..plotting.oscillation import draw_band
from ..runs import check_run
from ..validate import real
from . import Explorer, run_length

__all__ = ["OscillationExplorer", "theta0_max"]


def theta0_max(top: TippeTop) -> float:
    """The largest theta(0) on the slider for ``top``: 1.2 rad, or less where lambda > 0 needs
    theta(0) < arccos(alpha): the last 0.05 step below arccos(alpha) - 0.01 (at least 0.05).

    Parameters
    ----------
    top : TippeTop
        The top.

    Returns
    -------
    float
        The slider's end, rad.
    """
    edge = math.acos(top.alpha) - 0.01
    return max(0.05, min(1.2, 0.05 * math.floor(edge / 0.05 + 1e-9)))


#: what the explorer reads from its seed: its start values, its band and its inversion times
_SEED_FIELDS = ("top", "mu", "t", "theta", "omega3", "jellett", "routh", "modified_energy")
_SEED_METHODS = ("at", "locate", "extrema")
_SEED = (f"None or a run with the fields {', '.join(_SEED_FIELDS)} and the dense-output methods "
         f"{', '.join(_SEED_METHODS)} (a Trajectory of tippetop.simulate)")


def _inversion_or_none(tr: Trajectory) -> InversionTimes | None:
    """The inversion times of a run (:func:`tippetop.inversion_times`), None if it does not invert."""
    try:
        return inversion_times(tr)
    except ValueError:
        return None


class OscillationExplorer(Explorer):
    """Sliders for mu, omega3(0) and theta(0); each change re-runs :func:`~tippetop.simulate` for
    the chosen top (theta_dot = phi_dot = nu_x = nu_y = 0 at t = 0) over ``t_end`` seconds with the
    lighter settings ``rtol`` = 1e-8, ``atol`` = 1e-10, output every ``dt_out`` = 5 ms, and redraws
    theta(t) with its band. Runs and their bands are kept in the library's run cache
    (:data:`tippetop.cache.RUNS`, keyed by the run's inputs, shared with the other explorers); ``seed`` (a
    run of the same top, e.g. Fig. 3's) is used as is for its own slider values, so the first picture
    costs no simulation (it stays with this explorer: its settings are not the explorer's).

    A run that loses contact (g_n reaches 0) is drawn up to that moment and says so. ``t_end`` is at
    most 120 s and ``t_end / dt_out`` at most ``MAX_WIDGET_RUN_SAMPLES`` = 10**5 samples (every run is cached);
    constructor values outside a slider's range are refused as :meth:`~tippetop.widgets.Explorer.update` refuses them.
    The theta(0) slider ends below arccos(alpha) (:func:`theta0_max`), where lambda > 0 holds.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    mu : float, optional
        Initial friction coefficient, on the slider [0.05, 0.6] (default 0.3).
    omega3_0 : float, optional
        Initial omega3(0), on the slider [60, 300] rad/s (default 155).
    theta0 : float, optional
        Initial theta(0), on the slider [0.05, ``theta0_max(top)``] rad (default 0.1).
    t_end : float, optional
        Length of every run in (0, 120] s (default 12).
    dt_out : float, optional
        Output interval of every run, s (default 5e-3).
    seed : Trajectory, optional
        A run of ``top`` drawn as is for its own slider values: a run with the fields ``top``, ``mu``,
        ``t``, ``theta``, ``omega3``, ``jellett``, ``routh``, ``modified_energy`` and the dense-output
        methods ``at``, ``locate``, ``extrema`` (a :class:`~tippetop.Trajectory` of :func:`~tippetop.simulate`).

    Raises
    ------
    ValueError
        A value outside its slider's range or bad run settings (:func:`~tippetop.widgets.run_length`),
        or a ``seed`` that is not a run (it lacks a field, named in the message) or not a run of ``top``.
    """

    alt = ("theta(t) of a simulated tippe top (black) inside its nutational band (orange) for the slider "
           "values of mu, omega3(0) and theta(0).")

    def __init__(self, top: TippeTop | None = None, *, mu: float = 0.3, omega3_0: float = 155.0,
                 theta0: float = 0.1, t_end: float = 12.0, dt_out: float = 5e-3,
                 seed: Trajectory | None = None) -> None:
        self.top = self.top_or_example1(top)
        self.t_end, self.dt_out = run_length(t_end, dt_out, t_end_max=120.0)
        self._seed: tuple[tuple[float, float, float], Trajectory] | None = None
        self._seed_band: tuple | None = None
        self.last: Trajectory | None = None
        self.message = ""
        if seed is not None:
            check_run(seed, _SEED_FIELDS + _SEED_METHODS, name="seed", what=_SEED)
            if seed.top != self.top:
                raise ValueError("seed must be a run of the explorer's top")
            key = (round(seed.mu, 12), round(float(seed.omega3[0]), 12), round(float(seed.theta[0]), 12))
            self._seed = (key, seed)
        controls = {
            "mu": ipywidgets.FloatSlider(value=0.3, min=0.05, max=0.6, step=0.05, description="μ"),
            "omega3_0": ipywidgets.FloatSlider(value=155.0, min=60.0, max=300.0, step=5.0,
                                               description="ω3(0) rad/s"),
            "theta0": ipywidgets.FloatSlider(value=0.1, min=0.05, max=theta0_max(self.top), step=0.05,
                                             description="θ(0) rad"),
        }
        super().__init__(controls, figsize=(7.0, 3.6), dpi=90, values={"mu": mu, "omega3_0": omega3_0, "theta0": theta0})

    def run(self, mu: float, omega3_0: float, theta0: float) -> tuple[Trajectory | None, str]:
        """The (cached) run for these values and a message ('' or why it stopped early).

        Parameters
        ----------
        mu : float
            Friction coefficient in [0, 1e6].
        omega3_0 : float
            omega3(0) in (0, 1e6], rad/s.
        theta0 : float
            theta(0) in (0, arccos(alpha)), rad.

        Returns
        -------
        tuple
            (run, message): the :class:`~tippetop.Trajectory` (None if it stopped at once) and ''
            or why it stopped early.
        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it).
        """
        return self._lookup(mu, omega3_0, theta0)[1]

    def _lookup(self, mu: float, omega3_0: float, theta0: float) -> tuple[tuple | None, tuple[Trajectory | None, str]]:
        """(cache key, (run, message)): the seed for its own values (key None), else the library's run cache."""
        mu = real("mu", mu, 0.0, 1e6)
        omega3_0 = real("omega3_0", omega3_0, 0.0, 1e6, lo_open=True)
        theta0 = real("theta0", theta0, 0.0, math.acos(self.top.alpha), lo_open=True, hi_open=True,
                      hint="theta0 < arccos(alpha) so that lambda > 0")
        if self._seed is not None and self._seed[0] == (round(mu, 12), round(omega3_0, 12), round(theta0, 12)):
            return None, (self._seed[1], "")
        settings = {"dt_out": self.dt_out, "rtol": 1e-8, "atol": 1e-10}
        key = run_key("gliding", self.top, mu, theta0, omega3_0, self.t_end, **settings)
        return key, cached_run("gliding", self.top, mu, theta0, omega3_0, self.t_end, **settings)

    def draw(self, mu: float, omega3_0: float, theta0: float) -> None:
        """Re-run (or fetch) the simulation and draw theta(t) with its band [theta_-(t), theta_+(t)].

        Parameters
        ----------
        mu : float
            Friction coefficient in [0, 1e6].
        omega3_0 : float
            omega3(0) in (0, 1e6], rad/s.
        theta0 : float
            theta(0) in (0, arccos(alpha)), rad.

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        key, (tr, msg) = self._lookup(mu, omega3_0, theta0)
        self.last, self.message = tr, msg
        (ax,) = self.fresh_axes()
        if tr is None or tr.t.size < 2:
            ax.text(0.5, 0.5, msg or "no run", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            return
        # the band and the inversion times of a cached run are computed once (about 15 and 25 ms)
        if key is None:
            if self._seed_band is None:
                self._seed_band = (nutational_band(tr), _inversion_or_none(tr))
            band, it = self._seed_band
        else:
            band = RUNS.get(("nutational_band", key), lambda: nutational_band(tr))
            it = RUNS.get(("inversion_times", key), lambda: _inversion_or_none(tr))
        draw_band(ax, tr, band)
        ax.set_ylim(0, 3.3)
        ax.set_xlim(0, self.t_end)
        if it is not None:
            status = f"inverted (θ ≥ π − 0.1) at {it.t_inverted:.2f} s; lowest θ at {it.t_min:.2f} s"
        else:
            status = f"not inverted by {tr.t[-1]:.1f} s"
        if msg:
            status = msg
            ax.axvline(tr.t[-1], color="tab:red", lw=1)
        ax.set_title(f"μ = {mu:g}, ω3(0) = {omega3_0:g} rad/s, θ(0) = {theta0:g} rad, "
                     f"λ/λ_thres = {run_lambda(tr):.3f}\n{status}", fontsize=9)
        ax.legend(loc="center right", fontsize=8)
