"""The inversion atlas: one run's measures, the sweep, the cache, bad input. Runs are short."""

import json
import math

import numpy as np
import pytest
from matplotlib.collections import QuadMesh

from tippetop import TippeTop
from tippetop.atlas import (
    DEFAULT_SPEC,
    FIELDS,
    STATUS,
    Atlas,
    code_version,
    family_top,
    load_or_compute,
    plot_map,
    plot_rational_curve,
    run_point,
    sweep,
)
from tippetop.oscillation import inversion_times, simulate_until_inverted, theta_dot_zeros
from tippetop.period import T_upp
from tippetop.plotting import data_summary

EX1 = TippeTop.example1()
F = {n: i for i, n in enumerate(FIELDS)}


@pytest.fixture(scope="module")
def fig3_point():
    return run_point(EX1, 0.3, 155.0, 0.1)


def test_fig3_point_inverts_with_the_oscillation_measures(fig3_point):
    r = fig3_point
    assert r[F["status"]] == 0
    tr = simulate_until_inverted(EX1, 0.3, 0.1, 155.0, t_max=60.0, dt_out=2e-3)
    times = inversion_times(tr)
    assert r[F["T_inv"]] == pytest.approx(times.duration, abs=1e-12)
    z = theta_dot_zeros(tr)
    assert r[F["n_osc"]] == np.count_nonzero((z >= times.t_min) & (z <= times.t_inverted))
    assert r[F["lam_ratio"]] == pytest.approx(tr.jellett[0] / EX1.lambda_thres, rel=1e-12)
    assert abs(r[F["lam_ratio"]] - 2.0) < 0.05  # omega3(0) = 155 rad/s is lambda = 2.0 lambda_thres (Section 5)


def test_fig3_point_T_upp_is_the_largest_along_the_inversion(fig3_point):
    r = fig3_point
    tr = simulate_until_inverted(EX1, 0.3, 0.1, 155.0, t_max=60.0, dt_out=2e-3)
    times = inversion_times(tr)
    lam = float(tr.jellett[0])
    D = tr.routh[(tr.t >= times.t_min) & (tr.t <= times.t_inverted)]
    assert 0 < r[F["upp_coverage"]] <= 1
    assert r[F["T_upp"]] >= float(np.max(T_upp(EX1, np.sort(D)[len(D) // 2], lam)))  # max >= a middle value
    # T_upp decreases with D, so the largest is at the smallest admissible D: bounded by the D -> D1 limit
    bound = 21.95 * EX1.R * EX1.I3 * EX1.gamma * (EX1.alpha + 1 - EX1.gamma) * (1 + EX1.alpha) / (
        EX1.alpha * EX1.gamma * lam)
    assert r[F["T_upp"]] <= bound * (1 + 1e-12)


def test_below_threshold_does_not_invert():
    r = run_point(EX1, 0.3, 40.0, 0.1, t_max=10.0)
    assert r[F["status"]] == 1 and r[F["lam_ratio"]] < 1
    assert math.isnan(r[F["T_inv"]]) and r[F["t_stop"]] == 10.0


def test_loss_of_contact_is_an_outcome():
    r = run_point(EX1, 1.0, 155.0, 0.1, t_max=10.0)
    assert r[F["status"]] == 2
    assert 1.5 < r[F["t_stop"]] < 1.7 and r[F["theta_stop"]] < math.pi - 0.1


def test_non_rational_top_has_no_T_upp():
    r = run_point(TippeTop.cohen(), 0.3, 100.0, 0.1)
    assert r[F["status"]] == 0
    assert math.isnan(r[F["T_upp"]]) and r[F["upp_coverage"]] == 0


def test_sweep_matches_run_point_and_shapes():
    mus = np.array([0.3, 0.6])[:, None]
    ws = np.array([40.0, 155.0])[None, :]
    res = sweep(EX1, mus, ws, 0.1, n_jobs=1, progress=False, t_max=8.0)
    assert res.shape == (2, 2, len(FIELDS))
    one = run_point(EX1, 0.6, 155.0, 0.1, t_max=8.0)
    np.testing.assert_array_equal(res[1, 1], one)


def test_family_top_rational_curve():
    a = 0.3
    top = family_top(a, 1 - 5 * a * a / 7)
    assert top.is_rational
    assert top.gamma == pytest.approx(EX1.gamma, rel=1e-14) and top.I3 == pytest.approx(EX1.I3, rel=1e-14)
    assert not family_top(0.3, 1.1).is_rational


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: run_point("top", 0.3, 155.0), "top must be a TippeTop"),
        (lambda: run_point(EX1, 0.3, math.nan), "omega3_0 must be a finite (real )?number"),
        (lambda: run_point(EX1, 0.3, 155.0, t_max=0.0), r"t_max must be a finite real number in \(0, 10000\]"),
        (lambda: run_point(EX1, -1.0, 155.0), r"mu must be a finite real number in \[0, 1e\+06\]"),
        (lambda: run_point(EX1, 0.3, 155.0, 3.5), r"theta0 must be a finite real number in \(0, 3.14159\)"),
        (lambda: run_point(EX1, 0.3, 155.0, margin=2.0), r"margin must be a finite real number in \[1e-09, 1.5708\)"),
        (lambda: family_top(1.2, 1.0), "alpha must be a finite real number in"),
        (lambda: family_top(0.3, -1.0), r"gamma must be a finite real number in \[0.5, 2\]"),
        (lambda: family_top(0.6, 0.45), "I3 > 2 I1, which no rigid body has"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def _small_spec():
    spec = json.loads(json.dumps(DEFAULT_SPEC))
    spec.update(t_max=8.0)
    spec["mu_omega"] = {"mu": [0.3, 0.6, 2], "omega3_0": [60.0, 155.0, 2]}
    spec["alpha_gamma"].update(alpha=[0.2, 0.3, 2], s=[-0.5, 0.5, 2])
    spec["rational"].update(alpha=[0.2, 0.3, 2])
    return spec


def test_cache_is_written_reused_and_refreshed(tmp_path):
    path = tmp_path / "atlas.npz"
    spec = _small_spec()
    a = load_or_compute(path, spec, n_jobs=1, progress=False)
    assert a.source == "computed" and path.exists() and a.n_runs == 4 + 4 + 2
    assert a.version == code_version()
    b = load_or_compute(path, spec, n_jobs=1, progress=False)
    assert b.source.startswith("cached")
    np.testing.assert_array_equal(a.mu_omega, b.mu_omega)
    np.testing.assert_array_equal(a.alpha_gamma, b.alpha_gamma)
    spec2 = _small_spec()
    spec2["theta0"] = 0.12
    c = load_or_compute(path, spec2, n_jobs=1, progress=False)  # other parameters: recomputed
    assert c.source == "computed" and c.spec["theta0"] == 0.12
    assert load_or_compute(path, spec2, n_jobs=1, progress=False, force=True).source == "computed"


def test_atlas_accessors_reject_bad_names(tmp_path):
    a = load_or_compute(tmp_path / "a.npz", _small_spec(), n_jobs=1, progress=False)
    assert isinstance(a, Atlas)
    with pytest.raises(ValueError, match="grid must be one of"):
        a.get("nope", "T_inv")
    with pytest.raises(ValueError, match="name must be one of"):
        a.get("mu_omega", "nope")
    with pytest.raises(ValueError, match="grid must be 'mu_omega' or 'alpha_gamma'"):
        plot_map(a, "rational")
    crit = a.criterion("mu_omega")
    assert np.all(np.isnan(crit) | (crit == 0) | (crit == 1))


@pytest.fixture(scope="module")
def small_atlas(tmp_path_factory):
    return load_or_compute(tmp_path_factory.mktemp("atlas") / "a.npz", _small_spec(), n_jobs=1, progress=False)


def test_plot_map_draws_the_atlas_fields(small_atlas):
    """The maps show the atlas's own numbers: the arrays drawn by each panel, read back from the
    artists, are the fields of the atlas (status, T_inv, n_osc, and T_inv/T_upp or theta_max), and
    the + markers sit exactly at the runs with T_inv > 10 T_upp; no panel is empty."""
    a = small_atlas
    for grid, fourth in (("mu_omega", a.get("mu_omega", "T_inv") / a.get("mu_omega", "T_upp")),
                         ("alpha_gamma", a.get("alpha_gamma", "theta_max"))):
        fig = plot_map(a, grid)
        assert data_summary(fig).endswith("empty=0")
        panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
        assert len(panels) == 4
        expected = [a.get(grid, "status"), a.get(grid, "T_inv"), a.get(grid, "n_osc"), fourth]
        for ax, want in zip(panels, expected, strict=True):
            (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
            got = np.ma.filled(np.ma.asarray(mesh.get_array(), dtype=float), np.nan).reshape(want.shape)
            np.testing.assert_array_equal(got, want)
        if grid == "mu_omega":
            crit = a.criterion(grid)
            marks = [c for c in panels[3].collections if not isinstance(c, QuadMesh)]
            drawn = np.vstack([m.get_offsets() for m in marks]) if marks else np.empty((0, 2))
            X, _ = np.meshgrid(a.omega3_0, a.mu)
            np.testing.assert_array_equal(np.sort(drawn[:, 0]), np.sort(X[crit == 1]))


def test_plot_rational_curve_draws_the_runs_that_invert(small_atlas):
    a = small_atlas
    fig = plot_rational_curve(a)
    assert data_summary(fig) == "axes=2 empty=0"
    ax1, ax2 = fig.axes
    ok = np.isfinite(a.get("rational", "T_inv"))
    x, y = ax1.lines[0].get_data()
    np.testing.assert_array_equal(x, a.rational_alpha[ok])
    np.testing.assert_array_equal(y, a.get("rational", "T_inv")[ok])
    np.testing.assert_array_equal(ax2.lines[0].get_data()[1], a.get("rational", "n_osc")[ok])


def test_summary_counts_every_run_once(small_atlas):
    """The outcome table: per grid, the run count is the grid's size and the outcome columns add up to it."""
    table = small_atlas.summary()
    names = {v.replace("t_max", "$t_{\\max}$") for v in STATUS.values()}  # typeset in the header
    assert table.columns[:2] == ["grid", "runs"] and set(table.columns[2:]) <= names
    sizes = [small_atlas.mu_omega.shape[0] * small_atlas.mu_omega.shape[1], small_atlas.alpha_gamma.shape[0]
             * small_atlas.alpha_gamma.shape[1], small_atlas.rational.shape[0]]
    assert [int(r[1]) for r in table.rows] == sizes == [4, 4, 2]
    assert all(sum(int(c) for c in r[2:]) == int(r[1]) for r in table.rows)
    assert "| grid | runs |" in table._repr_markdown_()


def test_plot_functions_are_reexported_from_the_atlas_module():
    import tippetop.atlas
    import tippetop.plotting.atlas

    assert tippetop.atlas.plot_map is tippetop.plotting.atlas.plot_map
    assert tippetop.atlas.plot_rational_curve is tippetop.plotting.atlas.plot_rational_curve
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        tippetop.atlas.nope  # noqa: B018
