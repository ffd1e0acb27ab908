"""Tests of the "Beyond the paper" chapter's code: tippetop.laws (runs, scans, their cache),
tippetop.plotting.beyond (figures) and tippetop.widgets.beyond.FrictionLawExplorer (refusing bad values,
redrawing)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tippetop as tt
from tippetop import laws
from tippetop.plotting import beyond as bp
from tippetop.plotting import data_summary
from tippetop.validate import ArgumentError
from tippetop.widgets.beyond import RANGES, FrictionLawExplorer

EX1 = tt.TippeTop.example1()


@pytest.fixture(scope="module")
def explorer() -> FrictionLawExplorer:
    return FrictionLawExplorer()


# --------------------------------------------------------------------------- runs
def test_viscous_run_inverts_at_the_time_of_the_precise_run():
    """law_run (rtol 1e-8, stop event) times the viscous inversion of Fig. 3 a as the oscillation chapter's
    12 s run at rtol 1e-10 does (inversion_times on its dense output), to 1e-3 s."""
    r = laws.law_run(EX1, "viscous", 0.3, 155.0, "rolling")
    ref = tt.inversion_times(tt.figure3_runs()[0]).t_inverted
    assert r.outcome == "inverted"
    assert abs(r.t_inverted - ref) < 1e-3
    assert r.traj.theta[-1] >= math.pi - laws.MARGIN  # the run ends just past the level


def test_coulomb_rolling_start_rolls_and_in_place_start_glides_first():
    """At mu = 0.3 Fig. 3's rolling start rolls from t = 0 to 12 s; spun in place the top glides first
    (its contact moves at R omega3 sin theta(0)) and rolls from t_roll > 0 on."""
    r = laws.law_run(EX1, "coulomb", 0.3, 155.0, "rolling")
    assert r.outcome == "not inverted" and r.t_roll == 0.0 and r.rolling_time() == pytest.approx(12.0, abs=1e-9)
    p = laws.law_run(EX1, "coulomb", 0.3, 155.0, "in place")
    assert p.phases[0][2] == "gliding" and 0.0 < p.t_roll < 0.1
    nx, ny = laws.start_velocity(EX1, 0.1, 155.0, "in place")
    assert nx == 0.0 and ny == pytest.approx(EX1.R * 155.0 * math.sin(0.1), rel=1e-12)


def test_small_mu_coulomb_glides_and_inverts():
    """Below the friction rolling needs at the start (about 0.024 g_n) the top glides and inverts."""
    r = laws.law_run(EX1, "coulomb", 0.01, 155.0, "rolling", t_end=60.0)
    assert r.outcome == "inverted" and math.isnan(r.t_roll) and 20.0 < r.t_inverted < 60.0


@pytest.mark.parametrize(("kw", "name"), [({"friction": "tanh"}, "friction"), ({"start": "sliding"}, "start"),
                                          ({"mu": -0.1}, "mu"), ({"omega3_0": 0.0}, "omega3_0"),
                                          ({"controller": "adaptive"}, "controller")])
def test_law_run_refuses_bad_input(kw, name):
    args = {"friction": "coulomb", "mu": 0.3, "omega3_0": 155.0, "start": "rolling", "controller": "standard", **kw}
    with pytest.raises(ValueError, match=name):
        laws.law_run(EX1, args["friction"], args["mu"], args["omega3_0"], args["start"], controller=args["controller"])


def test_scan_matches_single_runs():
    """Each cell of law_scan is the law_run of its (mu, omega3(0)): outcome and located inversion time."""
    s = laws.law_scan(EX1, "coulomb", [0.01, 0.3], [155.0], "rolling", t_max=40.0)
    for i, mu in enumerate(s.mu):
        r = laws.law_run(EX1, "coulomb", float(mu), 155.0, "rolling", t_end=40.0, dt_out=0.05)
        assert laws.OUTCOMES[s.outcome[i, 0]] == r.outcome
        assert (math.isnan(r.t_inverted) and math.isnan(s.t_inverted[i, 0])) or s.t_inverted[i, 0] == r.t_inverted
    assert s.count("inverted") == 1 and s.count("not inverted") == 1


def test_scan_cache_is_read_back_and_keyed(tmp_path, monkeypatch):
    """load_or_compute_scans saves the scans and reads them back without computing; another spec recomputes."""
    spec = {**laws.SCAN_SPEC, "mu": [0.3], "omega3_0": [155.0], "t_max": 2.0}
    monkeypatch.setattr(laws, "SCAN_SPEC", spec)
    path = tmp_path / "scans.npz"
    first = laws.load_or_compute_scans(path=path)
    assert path.exists()

    def boom(*_a, **_k):
        raise AssertionError("recomputed although the cache matches")

    monkeypatch.setattr(laws, "law_scan", boom)
    again = laws.load_or_compute_scans(path=path)
    for st in laws.STARTS:
        np.testing.assert_array_equal(first[st].outcome, again[st].outcome)
        np.testing.assert_array_equal(first[st].t_roll, again[st].t_roll)
    monkeypatch.setattr(laws, "SCAN_SPEC", {**spec, "t_max": 3.0})
    with pytest.raises(AssertionError, match="recomputed"):
        laws.load_or_compute_scans(path=path)
    with pytest.raises(ValueError, match="Example 1"):
        laws.load_or_compute_scans(tt.TippeTop.cohen(), path=path)


# --------------------------------------------------------------------------- figures
def test_figures_are_not_empty():
    vis = tt.figure3_runs()[0]
    cou = tt.simulate(EX1, 0.3, 0.1, 155.0, 12.0, friction="coulomb")
    fig = bp.figure_three_models([("a", vis, cou, None)])
    assert data_summary(fig) == "axes=1 empty=0"
    s = laws.law_scan(EX1, "coulomb", [0.01, 0.3], [120.0, 155.0], "rolling", t_max=5.0)
    assert data_summary(bp.figure_coulomb_map([s, s])) == "axes=2 empty=0"


# --------------------------------------------------------------------------- explorer
@pytest.mark.parametrize(("kw", "name"), [({"mu": 0.6}, "mu"), ({"mu": 0.001}, "mu"), ({"omega3_0": 79.0}, "omega3_0"),
                                          ({"omega3_0": 251.0}, "omega3_0"), ({"t_end": 5.0}, "t_end"),
                                          ({"t_end": 201.0}, "t_end"), ({"friction": "tanh"}, "friction"),
                                          ({"start": "sliding"}, "start")])
def test_constructor_refuses_what_update_refuses(explorer, kw, name):
    """The constructor and update() refuse the same out-of-range value with the same message."""
    with pytest.raises(ValueError, match=name) as from_init:
        FrictionLawExplorer(**kw)
    with pytest.raises(ValueError, match=name) as from_update:
        explorer.update(**kw)
    assert str(from_init.value) == str(from_update.value)


def test_ranges_are_the_sliders():
    e = FrictionLawExplorer(mu=RANGES["mu"][0], omega3_0=RANGES["omega3_0"][1], t_end=RANGES["t_end"][0])
    for name, rng in RANGES.items():
        assert e.slider_range(name) == rng


@pytest.mark.parametrize("friction, mu, omega3_0, start, t_end, d_theta, d_t", [
    ("viscous", 0.3, 155.0, "rolling", 12.0, 1e-4, 1e-4),       # the largest theta difference of an early measurement
    ("coulomb", 0.0021, 155.0, "rolling", 200.0, 1e-4, 1e-4),   # glides, then inverts near the end
    ("coulomb", 0.3, 155.0, "in place", 200.0, 1e-4, 1e-4),     # glides, then rolls to the end
    ("coulomb", 0.0182, 80.0, "in place", 200.0, 1.6e-3, 0.0),  # 26 stick-slip phases: the docstring's largest theta
    ("viscous", 0.0182, 250.0, "rolling", 200.0, 1.6e-3, 3.1e-3),  # inverts at 119 s, 3.0e-3 s off
])
def test_the_explorer_runs_are_as_close_to_a_precise_run_as_its_docstring_says(explorer, friction, mu, omega3_0,
                                                                               start, t_end, d_theta, d_t):
    """The explorer's run (PI rule, rtol 3e-6, atol 3e-9) against the same run at rtol 1e-11 with SciPy's
    rule: the same outcome and the same number of gliding and rolling phases, theta within ``d_theta`` rad
    at every sample and the inversion time within ``d_t`` s (the docstring's bounds, 1.6e-3 rad and
    3.1e-3 s, on the settings that reach them; 1e-4 on three that stay closer)."""
    r = explorer.run(friction, mu, omega3_0, start, t_end)
    ref = laws.law_run(explorer.top, friction, mu, omega3_0, start, t_end=t_end, dt_out=0.02, rtol=1e-11, atol=1e-13)
    assert r.traj.info["controller"] == "pi" and (r.traj.info["rtol"], r.traj.info["atol"]) == (3e-6, 3e-9)
    assert r.outcome == ref.outcome
    assert len(r.traj.info["phases"]) == len(ref.traj.info["phases"])
    t, i, j = np.intersect1d(r.traj.t, ref.traj.t, return_indices=True)  # the output grid (not a stop's time)
    assert t.size >= ref.traj.t.size - 1
    assert np.max(np.abs(r.traj.theta[i] - ref.traj.theta[j])) < d_theta
    if ref.outcome == "inverted":
        assert abs(r.t_inverted - ref.t_inverted) < d_t


def test_every_run_on_a_grid_over_the_explorer_range_finishes_with_its_dense_output(explorer):
    """Each law and start with mu, omega3(0) and t_end at the ends and the middle of their sliders (the
    benchmark's range grid), and mu = 0.0182 at 80 rad/s, where a gliding speed below atol used to wander:
    every run finishes (no integrator failure) and keeps its dense output (at most DENSE_MAX_STEPS
    steps), from which the inversions are located."""
    import itertools

    from tippetop.dynamics import DENSE_MAX_STEPS

    lo, hi = RANGES["mu"]
    grid = itertools.product(("viscous", "coulomb"), ("rolling", "in place"), (lo, math.sqrt(lo * hi), hi, 0.0182),
                             (80.0, 165.0, 250.0), (12.0, 200.0))
    for friction, start, mu, omega3_0, t_end in grid:
        r = explorer.run(friction, mu, omega3_0, start, t_end)
        assert r.traj.dense is not None and r.traj.info["nsteps"] <= DENSE_MAX_STEPS, (friction, start, mu, omega3_0)


def test_a_move_redraws(explorer):
    """Changing the law redraws another picture; moving back redraws the first one."""
    explorer.update(friction="coulomb", mu=0.3, start="rolling")
    before = explorer.png()
    assert data_summary(explorer.figure) == "axes=1 empty=0"
    explorer.update(friction="viscous")
    assert explorer.last.outcome == "inverted"
    assert explorer.png() != before
    explorer.update(friction="coulomb")
    assert explorer.last.outcome == "not inverted"
    assert explorer.png() == before


def test_a_run_the_integrator_cannot_finish_is_shown_not_raised_past_the_picture(monkeypatch):
    """A slider move whose run fails (here a law_run made to fail as the step limit does) leaves the
    last picture, says why under it and raises no RuntimeError out of the slider's callback."""
    from tippetop import cache, widgets
    from tippetop.dynamics import SimulationError

    e = FrictionLawExplorer(t_end=12.0)
    before = e.png()

    def failing(*_a, **_k):
        raise SimulationError("integrator failure: the step limit was reached", 98.1)

    monkeypatch.setattr(widgets.beyond, "law_run", failing)
    monkeypatch.setattr(cache.RUNS, "get", lambda key, make: make())  # no cached run stands in for the failing one
    with pytest.raises(ValueError, match="could not finish this run") as info:
        e.update(omega3_0=80.0)
    assert isinstance(info.value.__cause__, SimulationError)
    assert "step limit" in e.refused and e.values()["omega3_0"] == 155.0 and e.png() == before
    e.controls["omega3_0"].value = 80.0  # the slider's own callback: refused, nothing raised
    assert "step limit" in e.refused and e.values()["omega3_0"] == 155.0


def test_clicking_a_toggle_redraws_and_the_widget_shows_the_toggles():
    e = FrictionLawExplorer()
    e.choices["friction"].value = "viscous"  # as a click does
    assert e.last.friction == "viscous" and e.last.outcome == "inverted"
    e.choices["start"].value = "in place"
    assert e.last.start == "in place"
    assert list(e.widget.children[0].children) == list(e.choices.values())
    with pytest.raises(ValueError, match=r"unknown control\(s\) \['nope'\]"):
        e.update(nope=1.0, friction="viscous")


def test_sampled_phases_follow_the_state_and_agree_with_the_located_switches():
    """sampled_phases reads rolling from v_A = 0 on the samples: for the top spun in place at mu = 0.3 it
    glides until the located switch (to one output step) and rolls after; for a run that rolls first and
    glides later (mu = 0.025, 120 rad/s) the recorded switch to gliding is the sampled one (to one output
    step) and phases_consistent holds (it failed before the cone event used the uncapped rolling force)."""
    p = laws.law_run(EX1, "coulomb", 0.3, 155.0, "in place", dt_out=0.01)
    ph = laws.sampled_phases(p.traj)
    assert [m for *_, m in ph] == ["gliding", "rolling"]
    assert abs(ph[0][1] - p.t_roll) <= 0.01 and ph[-1][1] == p.traj.t[-1]
    assert p.phases_consistent() and p.glide_after_roll() == 0.0
    late = laws.law_run(EX1, "coulomb", 0.025, 120.0, "rolling", t_end=20.0)
    assert late.phases_consistent() and late.glide_after_roll() > 0.1
    sampled, recorded = laws.sampled_phases(late.traj), late.phases
    assert [m for *_, m in sampled[:2]] == [m for *_, m in recorded[:2]] == ["rolling", "gliding"]
    assert abs(sampled[0][1] - recorded[0][1]) <= late.traj.t[1] - late.traj.t[0]


# ------------------------------------------------- passing pi/2 and rolling short of inversion
LG = tt.TippeTop.leine_glocker()
LG_START = tt.Start.spun_in_place(LG, 0.1, 180.0 * math.cos(0.1), 0.0, 180.0)


@pytest.fixture(scope="module")
def lg_coulomb() -> laws.LawRun:
    return laws.start_run(LG, "coulomb", 0.3, LG_START, t_end=3.0, dt_out=0.01)


def test_published_top_passes_half_and_rolls_at_an_intermediate_angle(lg_coulomb):
    """Leine and Glocker's top spun in place at 180 rad/s, Coulomb mu = 0.3: theta passes pi/2 (located on
    the dense output: theta there is pi/2 to 1e-9), the top then rolls to the end, and the band of the
    rolling theta is that of its located extrema, which the samples lie inside and nearly fill."""
    r = lg_coulomb
    assert r.outcome == "rolls past pi/2"
    assert 0.7 < r.t_half < r.t_roll < 1.2
    assert abs(r.traj.at(r.t_half)[0] - math.pi / 2) < 1e-9
    assert r.phases[-1][2] == "rolling" and r.glide_after_roll() == 0.0
    lo, hi = r.roll_band
    last = r.traj.t >= r.phases[-1][0]
    samples = r.traj.theta[last]
    assert math.pi / 2 < lo <= samples.min() and samples.max() <= hi < math.pi - laws.MARGIN
    assert samples.min() - lo < 1e-3 and hi - samples.max() < 1e-3


def test_the_category_needs_the_rolling_end_and_the_pass():
    """A run that rolls below pi/2 (Fig. 3's rolling start, mu = 0.3) and one that inverts are not in it."""
    assert laws.law_run(EX1, "coulomb", 0.3, 155.0, "rolling", t_end=2.0).outcome == "not inverted"
    r = laws.start_run(LG, "viscous", 0.3, LG_START, t_end=3.0)
    assert r.outcome == "not inverted" and math.isnan(r.roll_band[0])  # gliding throughout: no rolling band


def test_without_dense_output_a_run_past_half_is_refused_not_mislabelled(monkeypatch):
    """Example 1, Coulomb, mu = 0.0182, 80 rad/s from the rolling start rolls above pi/2 from about
    10 s. With its dense output dropped (DENSE_MAX_STEPS lowered below its step count) "rolls past pi/2"
    cannot be located, and law_run says so instead of calling it "not inverted"; a run that stays
    below pi/2 keeps its label without the dense output."""
    from tippetop import dynamics

    assert laws.law_run(EX1, "coulomb", 0.0182, 80.0, "rolling", t_end=15.0).outcome == "rolls past pi/2"
    monkeypatch.setattr(dynamics, "DENSE_MAX_STEPS", 100)
    with pytest.raises(ValueError, match="DENSE_MAX_STEPS"):
        laws.law_run(EX1, "coulomb", 0.0182, 80.0, "rolling", t_end=15.0)
    low = laws.law_run(EX1, "coulomb", 0.3, 155.0, "rolling", t_end=2.0)
    assert low.traj.dense is None and low.outcome == "not inverted"


def test_start_run_refuses_a_start_that_is_not_a_start():
    with pytest.raises(ArgumentError, match="^start "):
        laws.start_run(LG, "coulomb", 0.3, (0.1, 180.0))


def test_chapter_figures_have_no_text_below_9_points():
    """At 8 in and 100 dpi, 9 pt is 12.5 px; on a 1280 px page the figure is shown at least 600 px wide,
    so no text is below 9 px."""
    from matplotlib.text import Text

    scans = laws.load_or_compute_scans()
    run = laws.law_run(EX1, "coulomb", 0.3, 155.0, "rolling", t_end=1.0)
    vis = laws.law_run(EX1, "viscous", 0.3, 155.0, "rolling", t_end=1.0)
    for fig in (bp.figure_coulomb_map(scans.values()), bp.figure_three_models([("t", vis.traj, run.traj, None)])):
        fig.canvas.draw()
        sizes = [t.get_fontsize() for t in fig.findobj(Text) if t.get_text()]
        assert sizes and min(sizes) >= 9
        assert fig.get_size_inches()[0] == pytest.approx(8.0)
