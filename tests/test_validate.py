"""The shared argument checks (tippetop.validate) and the concrete defects of issue 15, one plain test
each (the regression tests): wrong types named, sizes bounded before allocating, widget constructors
refusing what update() refuses, work validated before it starts, and runs with omega3(0) < 0 (Jellett's
lambda < 0) handled through the mirror symmetry, which is derived here in SymPy and checked on runs."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from independent import V_formula

import tippetop as tt
from tippetop import atlas, validate
from tippetop.validate import ArgumentError

EX1 = tt.TippeTop.example1()
COHEN = tt.TippeTop.cohen()
LAM = 2.0 * EX1.lambda_thres


# ----------------------------------------------------------------------------- the layer itself
def test_argument_error_is_both_type_and_value_error():
    assert issubclass(ArgumentError, TypeError) and issubclass(ArgumentError, ValueError)
    err = ArgumentError("x", "a finite real number", None)
    assert str(err) == "x must be a finite real number; got x=None" and err.name == "x"


@pytest.mark.parametrize("bad", [None, "1.0", b"1", 1 + 0j, [1.0], (1.0,), np.array([1.0, 2.0]), True, np.bool_(False),
                                 math.nan, math.inf, -math.inf, 10**400, object()])
def test_real_refuses_every_non_real_naming_the_argument(bad):
    with pytest.raises(ArgumentError, match=r"^omega must be a finite real number in \[0, 1\]; got omega="):
        validate.real("omega", bad, 0.0, 1.0)


def test_real_accepts_reals_and_returns_floats():
    for good, want in [(0, 0.0), (np.float32(0.5), 0.5), (np.array(0.25), 0.25), (np.array([1.0]), 1.0), (1, 1.0)]:
        out = validate.real("x", good, 0.0, 1.0)
        assert type(out) is float and out == want
    with pytest.raises(ArgumentError, match=r"in \(0, 1\); got x=0"):
        validate.real("x", 0, 0.0, 1.0, lo_open=True, hi_open=True)
    with pytest.raises(ArgumentError, match=r"; got x=2; use a smaller x$"):
        validate.real("x", 2, 0.0, 1.0, hint="use a smaller x")


def test_reals_names_the_first_bad_element_and_bounds_the_size():
    with pytest.raises(ArgumentError, match=r"^z must be finite real number\(s\) in \(-1, 1\); got z=1.5$"):
        validate.reals("z", [0.0, 1.5, 2.0], -1.0, 1.0, lo_open=True, hi_open=True)
    for bad in (["a"], [1 + 1j], [[1.0], [1.0, 2.0]], None, "0.5"):
        with pytest.raises(ArgumentError, match=r"^z must be finite real number\(s\)"):
            validate.reals("z", bad)
    with pytest.raises(ArgumentError, match=r"^z must be at most 3 values"):
        validate.reals("z", np.zeros(4), max_size=3)
    assert validate.reals("z", 0.5).shape == ()


def test_integer_choice_size():
    assert validate.integer("n", np.int64(5), 1, 9) == 5
    for bad in (5.0, True, "5", None, 0, 10):
        with pytest.raises(ArgumentError, match=r"^n must be an integer in \[1, 9\]; got n="):
            validate.integer("n", bad, 1, 9)
    assert validate.choice("m", "a", ("a", "b")) == "a"
    for bad in ("c", ["a"], np.array(["a", "b"]), None):
        with pytest.raises(ArgumentError, match=r"^m must be one of 'a', 'b'; got m="):
            validate.choice("m", bad, ("a", "b"))
    assert validate.size("n", 10.0, 10) == 10
    with pytest.raises(ArgumentError, match=r"^n asks for 11 values, more than the limit of 10; lower n$"):
        validate.size("n", 11, 10, "lower n")
    for bad in (math.inf, math.nan, -1, "3"):
        with pytest.raises(ArgumentError):
            validate.size("n", bad, 10)


def test_object_or_fields_takes_one_form_and_names_the_other():
    """One rule for an argument given as an object or as its fields spelled out (None: not given)."""
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Pair:
        a: float
        b: float = 2.0

    kind = f"{Pair.__module__}.{Pair.__qualname__}"
    given = Pair(1.0)
    assert validate.object_or_fields("pair", given, Pair, {"a": None, "b": None}, ("a",)) is given
    assert validate.object_or_fields("pair", None, Pair, {"a": 3.0, "b": None}, ("a",)) == Pair(3.0, 2.0)
    made = validate.object_or_fields("pair", None, Pair, {"a": 3.0, "b": None}, ("a",),
                                     lambda a, b=5.0: Pair(a, b))  # the caller's own defaults
    assert made == Pair(3.0, 5.0)
    with pytest.raises(ArgumentError, match=r"^give pair either as pair=Pair\(\.\.\.\) or spelled out \(a, b\), "
                                            r"not both; got pair=.*Pair\(a=1\.0, b=2\.0\) and b=4\.0$"):
        validate.object_or_fields("pair", given, Pair, {"a": None, "b": 4.0}, ("a",))
    with pytest.raises(ArgumentError, match=f"^pair must be a {re.escape(kind)} or None \\(its fields then "
                                            r"spelled out\); got pair=\(1\.0, 2\.0\)$"):
        validate.object_or_fields("pair", (1.0, 2.0), Pair, {"a": None, "b": None})
    with pytest.raises(ArgumentError, match=f"^a must be given, or instead pair={re.escape(kind)}\\(a, \\.\\.\\.\\); "
                                            "got a=None$") as err:
        validate.object_or_fields("pair", None, Pair, {"a": None, "b": 4.0}, ("a",))
    assert err.value.name == "a"
    with pytest.raises(ArgumentError, match=r"^b must be given \(a and b are needed\), or instead pair="):
        validate.object_or_fields("pair", None, Pair, {"a": 1.0, "b": None}, ("a", "b"))


def test_check_lam_states_its_interval_and_advice():
    """lambda in (0, 1e50] (or above ``lam_thres``), as an array or, with ``scalar``, one float; the message
    names lam, the value and the interval, then the advice: the mirror symmetry by default, the hypothesis of
    Proposition 2 with ``lam_thres``, or the caller's ``hint``."""
    assert validate.check_lam(2.0, scalar=True) == 2.0 and type(validate.check_lam(2.0, scalar=True)) is float
    arr = validate.check_lam([1e-9, 1e50])
    assert arr.dtype == np.float64 and arr.shape == (2,) and validate.check_lam(3.0).shape == ()
    with pytest.raises(ArgumentError, match=r"^lam must be a finite real number in \(0, 1e\+50\]; got lam=-2\.0; "
                                            + re.escape(validate.MIRROR_HINT) + "$"):
        validate.check_lam(-2.0, scalar=True)
    with pytest.raises(ArgumentError, match=r"^lam must be a finite real number in \(0, 1e\+50\]"):
        validate.check_lam([1.0, 2.0], scalar=True)  # one number, not a sequence
    with pytest.raises(ArgumentError, match=r"^lam must be finite real number\(s\) in \(0, 1e\+50\]; got lam=0\.0; for"):
        validate.check_lam([1.0, 0.0])
    with pytest.raises(ArgumentError, match=r"^lam must be finite real number\(s\) in \(0\.5, 1e\+50\]; got lam=0\.5; "
                                            r"Proposition 2 assumes lambda > lambda_thres = 0\.5; "):
        validate.check_lam(0.5, lam_thres=0.5)
    assert float(validate.check_lam(0.5000001, lam_thres=0.5)) == 0.5000001
    with pytest.raises(ArgumentError, match=r"^lam must be finite real number\(s\) in \(0, 1e\+50\]; got lam=1e\+51$"):
        validate.check_lam(1e51, hint="")


def _message(call) -> str:
    with pytest.raises(ArgumentError) as err:
        call()
    return str(err.value)


@pytest.mark.parametrize("bad", [-1.0, 0.0, math.nan, 1e51, "x"])
def test_every_lambda_is_refused_by_the_one_check_lam(bad):
    """The METT, Proposition 2 and the period functions refuse a bad lambda with check_lam's own message
    (array or scalar as each takes it, above lambda_thres for Proposition 2)."""
    bv = tt.boundary_values(EX1, LAM)
    D = 0.5 * (bv.D0 + bv.D1)
    array, scalar = _message(lambda: validate.check_lam(bad)), _message(lambda: validate.check_lam(bad, scalar=True))
    prop2 = _message(lambda: validate.check_lam(bad, lam_thres=EX1.lambda_thres))
    assert _message(lambda: tt.potential(EX1, 0.3, D, bad)) == array
    assert _message(lambda: tt.rational_potential(EX1, 0.3, D, bad)) == array
    assert _message(lambda: tt.z_min(EX1, D, bad)) == scalar
    assert _message(lambda: tt.a_param(EX1, D, bad)) == scalar
    assert _message(lambda: tt.nutation_period(EX1, bv.E0, D, bad)) == scalar
    assert _message(lambda: tt.T_max(EX1, D, bad)) == scalar
    assert _message(lambda: tt.delta_one(EX1, bad)) == prop2
    assert _message(lambda: tt.delta_minus(EX1, 0.1, bad)) == prop2


def test_the_simulators_share_one_run_sample_limit():
    """The oscillation runs (and so the atlas) and the vector-form runs stop at the same MAX_RUN_SAMPLES
    output samples; an explorer's runs have their own, lower limit."""
    from tippetop.oscillation import check_run_settings
    from tippetop.vector_model import check_start
    from tippetop.widgets import MAX_WIDGET_RUN_SAMPLES

    n = validate.MAX_RUN_SAMPLES
    check_run_settings(1.0, 1.0 / (n - 10), 1e-10, 1e-12)
    check_start(EX1, 0.1, 1.0, 1.0 / (n - 10), 1e-10, 1e-12, omega3_0=155.0)
    limit = rf"^dt_out asks for .* values, more than the limit of {n};"
    with pytest.raises(ArgumentError, match=limit):
        check_run_settings(1.0, 1.0 / n, 1e-10, 1e-12)
    with pytest.raises(ArgumentError, match=limit):
        check_start(EX1, 0.1, 1.0, 1.0 / n, 1e-10, 1e-12, omega3_0=155.0)
    assert MAX_WIDGET_RUN_SAMPLES < n


def test_no_finite_input_in_range_overflows():
    """The claim behind MAX_MAGNITUDE and PARAMETER_RANGE: at every corner of the parameter box
    (m, g, R, I1, I3 each 1e-20 or 1e20), |D| and lambda at 1e-50 or 1e50 and z one float step from the
    poles, V, dV/dz, d^2V/dz^2 and u_t'' are finite (RuntimeWarnings are errors here)."""
    import itertools
    import warnings

    z = np.array([np.nextafter(-1.0, 0.0), 0.0, np.nextafter(1.0, 0.0)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for m, g, R, I1, I3 in itertools.product((1e-20, 1e20), repeat=5):
            top = tt.TippeTop(m=m, R=R, alpha=0.5, I1=I1, I3=I3, g=g)
            for D, lam in itertools.product((1e-50, 1e50, -1e50), (1e-50, 1e50)):
                for f in (tt.potential, tt.potential_dz, tt.potential_d2z):
                    assert np.all(np.isfinite(f(top, z, D, lam))), (f.__name__, m, g, R, I1, I3, D, lam)
                assert np.all(np.isfinite(tt.u_d2z_scaled(top, z, D)))


# ----------------------------------------------------------------------------- issue 15's defects
def test_wrong_top_is_named_not_an_attribute_error():
    for call in (lambda: tt.potential("top", 0.1, 1e-4, LAM), lambda: tt.jellett(None, 0.1, 0.0, 155.0),
                 lambda: tt.delta_minus(1.0, 0.1, LAM), lambda: tt.nutation_period([], 1.0, 1e-4, LAM),
                 lambda: tt.simulate_vector("x", 0.3, 0.1, 155.0, 0.1), lambda: atlas.run_point(2, 0.3, 155.0)):
        with pytest.raises(ArgumentError, match=r"^top must be a TippeTop"):
            call()


@pytest.mark.parametrize("bad", [None, "abc", 1 + 2j, [0.1, 0.2j]])
def test_non_numbers_name_the_argument_not_float_s_message(bad):
    with pytest.raises(ArgumentError, match=r"^D must be finite real number\(s\)"):
        tt.potential(EX1, 0.1, bad, LAM)
    with pytest.raises(ArgumentError, match=r"^m must be a finite real number in \[1e-20, 1e\+20\]"):
        tt.TippeTop(m=bad, R=0.02, alpha=0.3, I1=1e-6, I3=1e-6)


def test_finite_input_that_would_overflow_is_refused():
    """potential(D=1e200) returned inf and delta_minus(lam=1e300) NaN with only a RuntimeWarning; the
    magnitudes are bounded by MAX_MAGNITUDE = 1e50 (with the top's parameters in [1e-20, 1e20]) instead."""
    with pytest.raises(ArgumentError, match=r"^D must be finite real number\(s\) in \[-1e\+50, 1e\+50\]; got D=1e\+200"):
        tt.potential(EX1, 0.1, 1e200, LAM)
    with pytest.raises(ArgumentError, match=r"^lam must be finite real number\(s\) in \(.*, 1e\+50\]; got lam=1e\+300"):
        tt.delta_minus(EX1, 0.1, 1e300)
    with pytest.raises(ArgumentError, match=r"^eps must be finite real number\(s\) in \[1e-15, 1\)"):
        tt.delta_minus(EX1, 1e-300, LAM)
    # the largest accepted values give finite results
    top = tt.TippeTop(m=1e20, R=1e-20, alpha=0.5, I1=1e-20, I3=1e20, g=1e20)
    assert np.isfinite(tt.potential(top, 0.999, 1e50, 1e50))
    assert np.isfinite(tt.delta_minus(EX1, 1e-15, 1e50))


def test_sizes_are_bounded_before_allocating():
    with pytest.raises(ArgumentError, match=r"^nodes must be an integer in \[4, 100000\]; got nodes=1000000000"):
        tt.nutation_period(EX1, 1.0, 1e-4, LAM, nodes=10**9)
    with pytest.raises(ArgumentError, match=r"^nodes asks for .* values, more than the limit of 10000000; the quadrature"):
        tt.nutation_period(EX1, np.ones(1000), 1e-4, LAM, nodes=1000)
    with pytest.raises(ArgumentError, match=r"^n_D asks for .* more than the limit of 10000000; n_D \* n_z"):
        tt.convexity_scan(EX1, LAM, n_D=100_000, n_z=1000)
    # count_minima works in blocks of D instead (the oscillation chapter passes a whole run's D(t)):
    # 3000 D values x 1026 grid points are three blocks, and each value is counted as on its own
    bv = tt.boundary_values(EX1, LAM)
    D = np.linspace(bv.D1, bv.D0, 3002)[1:-1]
    blocks = tt.count_minima(EX1, D, LAM, n=1024)
    assert blocks.shape == D.shape and np.all(blocks == 1)  # Proposition 1: one minimum for a rational top
    assert [int(tt.count_minima(EX1, d, LAM, n=1024)) for d in D[::97]] == list(blocks[::97])
    from tippetop.widgets.oscillation import OscillationExplorer

    with pytest.raises(ArgumentError, match=r"^t_end must be a finite real number in \(0, 120\]; got t_end=10000000\.0"):
        OscillationExplorer(t_end=1e7)
    with pytest.raises(ArgumentError, match=r"^t_end asks for 1\.2e\+06 values, more than the limit of 100000; an explorer"):
        OscillationExplorer(t_end=12.0, dt_out=1e-5)


def _explorers():
    from tippetop.widgets.minimum import WindowExplorer
    from tippetop.widgets.model import TopExplorer
    from tippetop.widgets.oscillation import OscillationExplorer
    from tippetop.widgets.period import GlidingExplorer, PeriodExplorer
    from tippetop.widgets.potential import PotentialExplorer, QExplorer

    return {PotentialExplorer: {"s": 2.0, "lam_ratio": 0.5, "eps": 0.6}, QExplorer: {"a": 1.5, "b": -2.0},
            WindowExplorer: {"eps": 0.95, "C": 7.0}, TopExplorer: {"theta": 3.5},
            PeriodExplorer: {"eps": 0.0, "w": 1.0},
            OscillationExplorer: {"mu": -1.0, "omega3_0": 400.0, "theta0": 0.0},
            GlidingExplorer: {"mu": 1e4, "theta0": 2.0, "omega3_0": 10.0}}


@pytest.mark.parametrize("name", ["PotentialExplorer", "QExplorer", "WindowExplorer", "TopExplorer", "PeriodExplorer",
                                  "OscillationExplorer", "GlidingExplorer"])
def test_widget_constructors_refuse_exactly_as_update_does(name):
    """Every explorer: each out-of-range constructor value gives the error update() gives for it
    (PotentialExplorer(s=2.0) drew s = 1, OscillationExplorer(mu=-1.0) drew mu = 0.05, and ten more);
    NaN and a string too."""
    cls, bad = next((c, b) for c, b in _explorers().items() if c.__name__ == name)
    ex = cls()
    for arg, value in [*bad.items(), *((a, math.nan) for a in bad), *((a, "0.5") for a in bad)]:
        with pytest.raises(ArgumentError) as from_update:
            ex.update(**{arg: value})
        with pytest.raises(ArgumentError) as from_init:
            cls(**{arg: value})
        assert str(from_init.value) == str(from_update.value)
        assert str(from_init.value).startswith(f"{arg} must be a real number in the slider's range")


def test_load_or_compute_checks_the_path_before_any_work(monkeypatch, tmp_path):
    def no_work(*_a, **_k):  # pragma: no cover - reached only if the check is missing
        raise AssertionError("computed before checking the path")

    monkeypatch.setattr(atlas, "compute_atlas", no_work)
    for bad in ("/tmp", tmp_path, tmp_path / "atlas.txt", 3, b"atlas.npz", ""):
        with pytest.raises(ArgumentError, match=r"^path must be"):
            atlas.load_or_compute(bad)
    (tmp_path / "file").write_text("not a directory")
    with pytest.raises(ArgumentError, match=r"^path must be a \.npz file in a directory"):
        atlas.load_or_compute(Path(tmp_path / "file" / "atlas.npz"))


def test_compute_atlas_names_missing_keys_and_bad_entries(monkeypatch):
    monkeypatch.setattr(atlas, "sweep", lambda *a, **k: (_ for _ in ()).throw(AssertionError("ran a sweep")))
    with pytest.raises(ArgumentError, match=r"spec is missing the key\(s\) \['alpha_gamma', .*'t_max', 'theta0'\]"):
        atlas.compute_atlas({})
    spec = atlas.check_spec(atlas.DEFAULT_SPEC)
    spec["rational"]["lam_ratio"] = -2.0
    with pytest.raises(ArgumentError, match=r"^spec\['rational'\]\['lam_ratio'\] must be a finite real number in \(0, 100\]"):
        atlas.compute_atlas(spec)
    spec = atlas.check_spec(atlas.DEFAULT_SPEC)
    spec["mu_omega"]["mu"] = [0.05, 1.0, 10**6]
    with pytest.raises(ArgumentError, match=r"^spec\['mu_omega'\]\['mu'\]\[2\] must be an integer count in \[1, 200\]"):
        atlas.compute_atlas(spec)


def test_inversion_scan_records_a_run_that_does_not_invert_and_goes_on():
    """omega3(0) = 20 rad/s is below the threshold (lambda < lambda_thres): that run does not invert in
    2 s; the scan records it and measures the next (it stopped the whole scan before)."""
    rows = tt.inversion_scan(EX1, 0.3, [20.0, 155.0], t_max=8.0)
    assert [r.outcome for r in rows] == ["not inverted by t_max", "inverted"]
    assert rows[0].times is None and rows[1].times.t_inverted > 0
    with pytest.raises(ArgumentError, match=r"^omega3_0s must be finite real number\(s\)"):
        tt.inversion_scan(EX1, 0.3, [155.0, math.nan])
    with pytest.raises(ArgumentError, match=r"^mus must be at most 10000 values"):
        tt.inversion_scan(EX1, np.full(20_000, 0.3), 155.0)


# ----------------------------------------------------------------------------- lambda < 0: the mirror
def test_potential_is_even_in_D_and_lambda_jointly():
    """V(z, D, lambda) of (MErTT3) as printed (tests/independent.py: m g R (1 - alpha z) + (lambda sqrt(d)
    + R D (alpha - z))^2 / (2 I3 R^2 gamma^2 (1 - z^2)) + (R^2 D^2 - sigma lambda^2)/(2 R^2 I1)) in SymPy:
    V(z, -D, -lambda) - V(z, D, lambda) simplifies to 0. So a run with lambda < 0 is the mirror of one
    with (-D, -lambda): the library's refusal of lam <= 0 (with the hint to pass -D, -lam) loses nothing."""
    z, D, lam, m, g, R, al, I1, I3 = sp.symbols("z D lambda m g R alpha I_1 I_3", real=True)

    def V(D_, lam_):
        return V_formula(m, R, al, I1, I3, g, z, D_, lam_, sqrt=sp.sqrt)

    assert sp.simplify(V(-D, -lam) - V(D, lam)) == 0
    # and the library's V is the paper's at a point (an independent evaluation, not the same code path)
    vals = {m: EX1.m, g: EX1.g, R: EX1.R, al: EX1.alpha, I1: EX1.I1, I3: EX1.I3, z: 0.3, D: 1e-4, lam: LAM}
    assert float(tt.potential(EX1, 0.3, 1e-4, LAM)) == pytest.approx(float(V(D, lam).subs(vals)), rel=1e-13)
    with pytest.raises(ArgumentError, match=r"pass \(-D, -lam\): V\(z, -D, -lam\) = V\(z, D, lam\)"):
        tt.potential(EX1, 0.3, -1e-4, -LAM)


@pytest.fixture(scope="module")
def mirrored_runs():
    """Example 1 at omega3(0) = +155 and -155 rad/s (a top spun the other way), mu = 0.3, theta(0) = 0.1."""
    return (tt.simulate_until_inverted(EX1, 0.3, 0.1, 155.0), tt.simulate_until_inverted(EX1, 0.3, 0.1, -155.0))


def test_a_run_with_negative_lambda_is_the_mirror_image(mirrored_runs):
    a, b = mirrored_runs
    assert float(b.jellett[0]) < 0 < float(a.jellett[0])
    assert np.max(np.abs(a.theta - b.theta)) <= 1e-9
    assert np.max(np.abs(a.omega3 + b.omega3)) <= 1e-9 * np.max(np.abs(a.omega3))
    assert np.max(np.abs(a.routh + b.routh)) <= 1e-9 * np.max(np.abs(a.routh))


def test_every_tool_measures_both_signs_alike(mirrored_runs):
    """inversion_times, atlas.run_point, nutational_band, the METT residuals and run_periods refused the
    mirror run (lam must be > 0, about an argument never passed); now they give the mirror's values."""
    a, b = mirrored_runs
    ia, ib = tt.inversion_times(a), tt.inversion_times(b)
    for f in ("t_min", "t_D0", "t_half", "t_inverted"):
        assert abs(getattr(ia, f) - getattr(ib, f)) <= 1e-9, f
    ra, rb = atlas.run_point(EX1, 0.3, 155.0), atlas.run_point(EX1, 0.3, -155.0)
    lam_ratio = atlas.FIELDS.index("lam_ratio")
    assert rb[lam_ratio] == pytest.approx(-ra[lam_ratio], rel=1e-12) and ra[lam_ratio] > 1
    others = [i for i in range(len(atlas.FIELDS)) if i != lam_ratio]
    np.testing.assert_allclose(rb[others], ra[others], rtol=0, atol=1e-9)
    assert ra[atlas.FIELDS.index("status")] == 0  # the mirror inverted too (status 0 for both, compared above)
    for x, y in zip(tt.nutational_band(a), tt.nutational_band(b), strict=True):
        assert np.max(np.abs(x - y)) <= 1e-9
    assert np.max(np.abs(tt.relative_mett_residual(b))) < 1e-10
    assert np.max(np.abs(tt.relative_mett_residual(a) - tt.relative_mett_residual(b))) <= 1e-12
    assert np.max(np.abs(tt.mett_residual(a) - tt.mett_residual(b))) <= 1e-12 * float(np.max(a.modified_energy))
    pa, pb = tt.run_periods(a), tt.run_periods(b)
    np.testing.assert_allclose(pb.frozen, pa.frozen, rtol=1e-9, equal_nan=True)
    assert pb.lam == pytest.approx(-pa.lam, rel=1e-12)
    assert tt.run_lambda(b) == pytest.approx(-tt.run_lambda(a), rel=1e-12)


# ----------------------------------------------------------------------------- what each function accepts
ROOT = Path(__file__).resolve().parent.parent


def _documented() -> dict[str, set[str]]:
    """module -> the names given an auto* directive on its page of the API reference (book/api/)."""
    import re

    out: dict[str, set[str]] = {}
    for page in sorted((ROOT / "book" / "api").glob("*.md")):
        text = page.read_text(encoding="utf-8")
        module = re.search(r"^\.\. automodule:: (\S+)", text, re.MULTILINE)
        if module:
            out[module.group(1)] = set(re.findall(r"^\.\. auto(?:function|class|exception):: (\S+)", text, re.MULTILINE))
    return out


def test_the_api_reference_states_what_each_callable_accepts_as_the_code_refuses_it():
    """book/api/accepts.json, from which the API reference shows each callable's "Accepts" list, names
    every public callable and each of its arguments, and says what the callables refuse today: each is
    called with one argument bad and the message recorded (regenerate with
    ``python tests/accepts_table.py``)."""
    import accepts_table

    shown = accepts_table.current()
    assert shown, "book/api/accepts.json is missing: run python tests/accepts_table.py"
    for name, fn in accepts_table.tbi.CALLABLES.items():
        entry = shown["callables"].get(accepts_table.qualified(fn))
        assert entry is not None, f"{name} is missing from book/api/accepts.json"
        assert list(entry["arguments"]) == [p.name for p in accepts_table.tbi._params(fn)], name
    fresh = accepts_table.data()
    changed = sorted(k for k in fresh["callables"] if fresh["callables"][k] != shown["callables"].get(k))
    assert shown == fresh, f"the entries of {changed} differ from the checks: run python tests/accepts_table.py"


def test_each_callable_entry_in_the_api_reference_ends_with_what_it_accepts():
    """The Sphinx extension adds an "Accepts" list, one item per argument with what it must be, to the
    entry of every callable of the data file, and each such callable has its entry on its module's page."""
    import sys

    import accepts_table

    sys.path.insert(0, str(ROOT / "_ext"))
    from tippetop_api import accepts_lines

    documented = _documented()
    for name, fn in accepts_table.tbi.CALLABLES.items():
        assert name in documented.get(fn.__module__, set()), f"{name} has no entry on the page of {fn.__module__}"
        lines = accepts_lines(fn)
        assert ".. rubric:: Accepts" in lines, name
        items = [line for line in lines if line.startswith("- ``")]
        assert [line[4:].split("``")[0] for line in items] == [p.name for p in accepts_table.tbi._params(fn)], name
    lines = accepts_lines(tt.nutation_period)
    entry = accepts_table.current()["callables"]["tippetop.period.nutation_period"]["arguments"]
    assert f"- ``nodes``: {entry['nodes']}" in lines  # the entry as the check words it
    assert "- ``method``: one of ``'quadrature'``, ``'elliptic'``" in lines  # an option as a literal
    assert any(line.startswith("- size: nodes x 512") for line in lines)
    assert accepts_lines(tt.TippeTop.example1) == []  # no entry: no list
