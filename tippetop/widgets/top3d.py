"""The oscillation chapter's 3-D view of the top turning over: a time slider and a choice of run.

Two runs of Example 1's top from Fig. 3's start (theta(0) = 0.1 rad, theta_dot = phi_dot = 0, v_A = 0):
the paper's viscous friction at mu = 0.3, omega3(0) = 155 rad/s, and Coulomb friction
(``friction="coulomb"``) at mu = 0.025, omega3(0) = 120 rad/s (a Coulomb top at mu = 0.3 rolls without
inverting; this one inverts, as in the "Beyond the paper" chapter). Each run stops when theta reaches
pi - 0.1 (:func:`tippetop.laws.law_run`); the slider ``progress`` moves through the run
(0 its start, 1 its end), the title says the time and theta.
"""

from __future__ import annotations

import ipywidgets

from ..laws import LawRun, law_run
from ..model import TippeTop
from ..plotting.top3d import ContactTrack, contact_track, draw_top3d
from . import Explorer

__all__ = ["RUNS", "TopView3D"]

#: the runs to choose from: name -> (friction, mu, omega3(0) rad/s, t_end s)
RUNS = {"viscous μ = 0.3, ω3(0) = 155": ("viscous", 0.3, 155.0, 12.0),
        "Coulomb μ = 0.025, ω3(0) = 120": ("coulomb", 0.025, 120.0, 20.0)}


class TopView3D(Explorer):
    """A choice of run (``RUNS``) and a slider ``progress`` in [0, 1] (t = progress x the run's end time):
    the ball, its axis and stem, the centre of mass, the contact point and its track, at that time
    (:func:`tippetop.plotting.top3d.draw_top3d`), beside the whole track seen from above.

    Parameters
    ----------
    top : TippeTop, optional
        The top (default Example 1's).
    run : str, optional
        Initial run, a key of ``RUNS`` (default the first).
    progress : float, optional
        Initial progress, on the slider [0, 1] (default 0).

    Raises
    ------
    ValueError
        ``run`` is not a key of ``RUNS``, or ``progress`` is outside [0, 1].
    """

    alt = ("The tippe top in 3-D at the chosen time of a run: the ball with its symmetry axis and stem, the centre "
           "of mass (red), the contact point (green) with its track on the plane, and the whole track seen from above.")
    caption = ("Blue: the symmetry axis, thick where the stem leaves the ball; red: the centre of mass; green: "
               "the contact point A and its track (the last second in 3-D, the whole run from above).")
    #: the static site plays the progress slider (play/pause) and precomputes every run at each of its values
    live_play = "progress"
    live_mode = "product"

    def __init__(self, top: TippeTop | None = None, *, run: str = next(iter(RUNS)), progress: float = 0.0) -> None:
        self.top = self.top_or_example1(top)
        if run not in RUNS:
            raise ValueError(f"run must be one of {tuple(RUNS)}; got run={run!r}")
        self.runs_spec = dict(RUNS)
        self._runs: dict[str, tuple[LawRun, ContactTrack]] = {}
        self.choices = {"run": ipywidgets.Dropdown(options=list(RUNS), value=run, description="run")}
        self._choosing = False  # True while update() sets the run itself (then the choice does not redraw)
        self.choices["run"].observe(self._on_choice, names="value")
        controls = {"progress": ipywidgets.FloatSlider(value=0.0, min=0.0, max=1.0, step=0.01, description="t / t_run",
                                                       readout_format=".2f")}
        super().__init__(controls, figsize=(7.6, 3.9), dpi=80, values={"progress": progress})

    def live_grid(self) -> dict[str, list]:
        """The static site's frames: every run at progress 0, 0.02, ..., 1 (51 values).

        Returns
        -------
        dict
            The values of ``progress`` and ``run`` the site draws, by name.
        """
        return {"progress": [round(k / 50, 2) for k in range(51)], "run": list(RUNS)}

    def values(self) -> dict:
        """The slider value and the run, by name.

        Returns
        -------
        dict
            ``progress`` and ``run``, by name.
        """
        return {**super().values(), "run": self.choices["run"].value}

    def update(self, **values):
        """As :meth:`tippetop.widgets.Explorer.update`, also for ``run`` (a key of ``RUNS``).

        Parameters
        ----------
        **values
            New values of ``progress`` or ``run``.

        Returns
        -------
        matplotlib.figure.Figure
            The redrawn figure.

        Raises
        ------
        ValueError
            An unknown name, ``run`` not a key of ``RUNS`` or ``progress`` outside [0, 1].
        """
        if "run" in values:
            run = values.pop("run")
            if run not in RUNS:
                raise ValueError(f"run must be one of {tuple(RUNS)}; got run={run!r}")
            self._choosing = True
            try:
                self.choices["run"].value = run
            finally:
                self._choosing = False
        return super().update(**values)

    def _on_choice(self, _change: dict) -> None:
        if not self._choosing:
            self.update()

    @property
    def widget(self) -> ipywidgets.Widget:
        """The run choice and the slider above the picture."""
        if self._widget is None:
            box = super().widget
            box.children = (self.choices["run"], *box.children)
        return self._widget

    def run(self, run: str) -> tuple[LawRun, ContactTrack]:
        """The (cached) run and its contact track.

        Parameters
        ----------
        run : str
            A key of ``RUNS``.

        Returns
        -------
        tuple
            (:class:`tippetop.laws.LawRun`, :class:`tippetop.plotting.top3d.ContactTrack`).

        Raises
        ------
        KeyError
            ``run`` is not a key of ``RUNS``.
        """
        if run not in self._runs:
            friction, mu, omega3_0, t_end = RUNS[run]
            r = law_run(self.top, friction, mu, omega3_0, "rolling", t_end=t_end, dt_out=0.005, rtol=1e-10,
                        atol=1e-12)
            self._runs[run] = (r, contact_track(r.traj))
        return self._runs[run]

    def draw(self, progress: float, run: str) -> None:
        """Draw the top at t = progress x (the run's end time).

        Parameters
        ----------
        progress : float
            In [0, 1]: t = progress x the run's end time.
        run : str
            A key of ``RUNS``.

        Raises
        ------
        KeyError
            ``run`` is not a key of ``RUNS``.
        """
        r, track = self.run(run)
        if not self._axes:
            self.figure.set_layout_engine("none")
            self._axes = (self.figure.add_axes((0.0, 0.0, 0.55, 0.9), projection="3d"),
                          self.figure.add_axes((0.64, 0.14, 0.34, 0.72)))
        ax3d, plan = self._axes  # drawn on again: draw_top3d moves its lines (clearing would rebuild every tick)
        t = float(r.traj.t[0] + progress * (r.traj.t[-1] - r.traj.t[0]))
        status = f" (inverted at {r.t_inverted:.2f} s)" if r.outcome == "inverted" else f" ({r.outcome})"
        self.geometry = draw_top3d(ax3d, plan, r.traj, track, t, label=f"{run}{status}: ")
        ax3d.set_title("")
        self.figure.suptitle(self.geometry["title"], fontsize=10.5, x=0.02, y=0.98, ha="left")
