"""The "Beyond the paper" chapter's explorer: switch the friction law (the paper's viscous law or
Coulomb stick-slip), mu, omega3(0), the start (Fig. 3's rolling start or spun in place) and the
length of the run, and see theta(t) with the Coulomb run's rolling phases shaded."""

from __future__ import annotations

import math

import ipywidgets

from ..cache import RUNS
from ..dynamics import SimulationError
from ..laws import STARTS, LawRun, law_run, sampled_phases
from ..model import TippeTop
from ..motion import FRICTION_LAWS
from ..plotting.beyond import draw_phases
from ..validate import choice
from . import Explorer

__all__ = ["FrictionLawExplorer"]

#: log10 of the ends of the mu slider
_LOG_MU = (math.log10(0.002), math.log10(0.5))
#: the slider ranges, (min, max) of each numeric control, as :meth:`Explorer.slider_range` gives them
#: (for the log slider 10**min, 10**max, which may differ from 0.002 and 0.5 in the last bit)
#: the tolerances of the explorer's runs (with the PI step-size rule)
RTOL, ATOL = 3e-6, 3e-9
RANGES = {"mu": (10 ** _LOG_MU[0], 10 ** _LOG_MU[1]), "omega3_0": (80.0, 250.0), "t_end": (12.0, 200.0)}


class FrictionLawExplorer(Explorer):
    """Controls for the law, mu (log slider), omega3(0), the start and t_end; each change runs
    :func:`tippetop.laws.law_run` (theta(0) = 0.1 rad, output every 20 ms, until
    theta >= pi - 0.1 or t_end) and redraws theta(t). The runs take the PI step-size rule
    (``controller="pi"`` of :func:`tippetop.simulate`) at rtol 3e-6, atol 3e-9, so that the longest moves
    (200 s of a top that rolls, about 60 000 to 120 000 steps) take a few tenths of a second; most moves
    take far less (``benchmarks/bench_simulate.py`` prints the slowest moves, and the slowest setting on a grid
    over every control's whole range). A Coulomb run's gliding stops at |v_A| = 10 atol = 3e-8 m/s
    (:func:`tippetop.dynamics.slip_stop`). Measured against runs at rtol 1e-11, atol 1e-13 on 120 settings
    of 200 s (each law and start, mu = 0.002, 0.032, 0.5, 0.0182 and 0.006, omega3(0) = 80, 165 and
    250 rad/s): the same outcome and the same number of gliding and rolling phases in every one, theta
    within 1.6e-3 rad, inversion times within 3.1e-3 s (19 inversions). At atol 3e-8 (3 % fewer steps over
    those settings) one stick-slip run lost 4 of its 26 phases and was 0.095 rad off. Runs are
    kept in the library's run cache (:data:`tippetop.cache.RUNS`, keyed by the exact control values and
    bounded by 64 entries and 256 MiB, dense output included), not by this explorer: 40 moves of mu at
    200 s and 250 rad/s grew the process by 1 GB when each explorer kept its own runs.
    The constructor refuses values outside the controls' ranges with the same ``ValueError`` as
    :meth:`update` (a slider would clip them silently).

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    friction : {"viscous", "coulomb"}, optional
        Initial friction law (default ``"coulomb"``).
    mu : float, optional
        Initial friction coefficient, on the log slider [0.002, 0.5] (default 0.3).
    omega3_0 : float, optional
        Initial omega3(0), on the slider [80, 250] rad/s (default 155).
    start : {"rolling", "in place"}, optional
        Initial start (:data:`tippetop.laws.STARTS`; default ``"rolling"``).
    t_end : float, optional
        Initial length of the run, on the slider [12, 200] s (default 12).

    Raises
    ------
    ValueError
        A value outside its control's range or not among its choices.
    """

    alt = ("theta(t) of a simulated tippe top under the chosen friction law (viscous or Coulomb), "
           "with the stretches where the Coulomb top rolls shaded blue.")
    caption = "Blue band: the Coulomb top rolls (v_A = 0); elsewhere it glides. Dotted line: θ = π − 0.1."

    def __init__(self, top: TippeTop | None = None, *, friction: str = "coulomb", mu: float = 0.3,
                 omega3_0: float = 155.0, start: str = "rolling", t_end: float = 12.0) -> None:
        self.top = self.top_or_example1(top)
        choice("friction", friction, tuple(FRICTION_LAWS))  # an array is named, not compared
        choice("start", start, STARTS)
        self.last: LawRun | None = None
        # the two choices are toggle buttons kept apart from ``controls``, which holds the sliders only
        # (tests/test_widgets.py moves every control by a quarter of its range)
        self.choices: dict[str, ipywidgets.ToggleButtons] = {
            "friction": ipywidgets.ToggleButtons(options=list(FRICTION_LAWS), value=friction, description="law"),
            "start": ipywidgets.ToggleButtons(options=list(STARTS), value=start, description="start"),
        }
        for toggle in self.choices.values():
            toggle.observe(self._on_change, names="value")
        controls = {
            "mu": ipywidgets.FloatLogSlider(value=RANGES["mu"][1], base=10, min=_LOG_MU[0],
                                            max=_LOG_MU[1], step=0.05, description="μ"),
            "omega3_0": ipywidgets.FloatSlider(value=RANGES["omega3_0"][0], min=RANGES["omega3_0"][0], max=RANGES["omega3_0"][1],
                                               step=5.0, description="ω3(0) rad/s"),
            "t_end": ipywidgets.FloatSlider(value=RANGES["t_end"][0], min=RANGES["t_end"][0], max=RANGES["t_end"][1], step=4.0,
                                            description="t_end s"),
        }
        # the asked-for values are checked by the base exactly as update() checks them (a slider would clip)
        super().__init__(controls, figsize=(7.0, 3.4), dpi=90, values={"mu": mu, "omega3_0": omega3_0, "t_end": t_end})

    def values(self) -> dict:
        """The slider values and the two choices, by name.

        Returns
        -------
        dict
            The value of every slider and choice, by name.
        """
        return {**super().values(), **{name: c.value for name, c in self.choices.items()}}

    def update(self, **values):
        """As :meth:`tippetop.widgets.Explorer.update`, also for the choices ``friction`` and ``start``, which must be among
        their options.

        Parameters
        ----------
        **values
            New values of some sliders or choices, by name.

        Returns
        -------
        matplotlib.figure.Figure
            The redrawn figure.

        Raises
        ------
        ValueError
            An unknown name, a value outside its range or not among its choices, or one :meth:`draw` refuses.
        """
        chosen = {}
        for name, options in (("friction", tuple(FRICTION_LAWS)), ("start", STARTS)):
            if name in values:
                chosen[name] = choice(name, values.pop(name), options)
        if set(values) - set(self.controls):
            return super().update(**values)  # refuses the unknown names, naming the valid ones
        for name, value in chosen.items():
            control = self.choices[name]
            control.unobserve(self._on_change, names="value")
            try:
                control.value = value
            finally:
                control.observe(self._on_change, names="value")
        return super().update(**values)

    @property
    def widget(self) -> ipywidgets.Widget:
        """The choices and the sliders above the picture."""
        if self._widget is None:
            box = super().widget
            box.children = (ipywidgets.HBox(list(self.choices.values()), layout=ipywidgets.Layout(flex_flow="row wrap")),
                            *box.children)
        return self._widget

    def run(self, friction: str, mu: float, omega3_0: float, start: str, t_end: float) -> LawRun:
        """The (cached) run for these control values.

        Parameters
        ----------
        friction : {"viscous", "coulomb"}
            The friction law.
        mu : float
            Friction coefficient in [0, 1e6].
        omega3_0 : float
            omega3(0) > 0, rad/s.
        start : {"rolling", "in place"}
            The start (:data:`tippetop.laws.STARTS`).
        t_end : float
            The longest run, s.

        Returns
        -------
        tippetop.laws.LawRun
            The run and its outcome (:func:`tippetop.laws.law_run`).

        Raises
        ------
        ValueError
            Bad input (:func:`tippetop.laws.law_run`), or a run that the integrator could not finish (its
            :class:`~tippetop.dynamics.SimulationError` as the cause): :meth:`update` then shows why and
            goes back to the last picture.
        """
        key = ("law_run", self.top, friction, float(mu), float(omega3_0), start, float(t_end))
        try:
            return RUNS.get(key, lambda: law_run(self.top, friction, mu, omega3_0, start, t_end=t_end, dt_out=0.02,
                                                 rtol=RTOL, atol=ATOL, controller="pi"))
        except SimulationError as exc:  # a slider callback must not raise past the picture
            raise ValueError(f"the integrator could not finish this run ({exc}); the picture is the last one "
                             "that drew") from exc

    def draw(self, friction: str, mu: float, omega3_0: float, start: str, t_end: float) -> None:
        """Run (or fetch) and draw theta(t), shading the rolling phases.

        Parameters
        ----------
        friction : {"viscous", "coulomb"}
            The friction law.
        mu : float
            Friction coefficient in [0, 1e6].
        omega3_0 : float
            omega3(0) > 0, rad/s.
        start : {"rolling", "in place"}
            The start (:data:`tippetop.laws.STARTS`).
        t_end : float
            The longest run, s.

        Raises
        ------
        ValueError
            A value outside its range (an :class:`~tippetop.validate.ArgumentError` naming it); the
            explorer's :meth:`~tippetop.widgets.Explorer.update` then redraws the last good picture.
        """
        r = self.run(friction, mu, omega3_0, start, t_end)
        self.last = r
        (ax,) = self.fresh_axes()
        if r.traj is not None and r.traj.t.size >= 2:
            draw_phases(ax, sampled_phases(r.traj), label=False)
            ax.plot(r.traj.t, r.traj.theta, color="black" if friction == "viscous" else "tab:orange", lw=1.3)
        ax.axhline(math.pi - 0.1, color="grey", lw=0.8, ls=":")
        ax.set_xlim(0, t_end)
        ax.set_ylim(0, 3.3)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("θ (rad)")
        if r.outcome == "inverted":
            status = f"inverted at {r.t_inverted:.2f} s"
        elif r.outcome == "lost contact":
            status = f"lost contact at {r.t_end:.2f} s"
        elif r.outcome == "stick-slip":
            status = f"sticks and slips: stopped after 2000 switches at {r.t_end:.1f} s"
        else:
            status = f"not inverted by {r.t_end:.0f} s"
        rolled = sum(b - a for a, b, m in sampled_phases(r.traj) if m == "rolling") if r.traj is not None else 0.0
        ax.set_title(f"{friction}, μ = {mu:.3g}, ω3(0) = {omega3_0:g} rad/s, {start} start: {status}; "
                     f"rolls {rolled:.1f} s", loc="left", fontsize=9)
