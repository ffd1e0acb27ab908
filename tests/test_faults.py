"""Odd input that was accepted and then went wrong: each case is refused by name or gives a finite,
correct result (the fuzz of the public API found them)."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest
from cpu_limit import cpu_limited

import tippetop as tt
from tippetop import atlas
from tippetop.validate import ArgumentError

EX1 = tt.TippeTop.example1()
LAM = 2.0 * EX1.lambda_thres


# ----------------------------------------------------------------------------- physics
def test_a_body_against_the_triangle_inequality_is_named_and_not_simulated():
    top = tt.TippeTop(m=0.02, R=0.02, alpha=0.3, I1=1e-6, I3=3e-6)  # a mathematical case of the formulas
    assert not top.is_rigid_body and EX1.is_rigid_body and tt.TippeTop.cohen().is_rigid_body
    for run in (lambda: tt.simulate(top, 0.3, 0.1, 155.0, 0.01),
                lambda: tt.simulate_reference(top, 0.3, 0.1, 155.0, 0.01),
                lambda: tt.simulate_vector(top, 0.3, 0.1, 155.0, 0.01),
                lambda: tt.simulate_rolling(top, 0.1, 155.0, 0.01)):
        with pytest.raises(ArgumentError, match=r"I3 = .* > 2 I1 .*triangle inequality"):
            run()
    with pytest.raises(ArgumentError, match="no rigid body"):
        atlas.family_top(0.3, 0.3)


def test_a_top_with_mass_beyond_its_radius_says_so():
    big = tt.TippeTop(m=0.02, R=0.02, alpha=0.3, I1=1e3 * 0.02 * 0.02**2, I3=1e3 * 0.02 * 0.02**2)
    assert big.is_rigid_body and not big.rolls_on_its_sphere and EX1.rolls_on_its_sphere


@pytest.mark.parametrize("lam", [1e-300, 1e-200, 1e-30])
def test_potential_d2z_is_finite_for_small_lambda(lam):
    z = np.array([-0.9, 0.0, 0.3, 0.99])
    with np.errstate(over="raise", invalid="raise", divide="raise"):  # underflow to 0 is harmless
        v = tt.potential_d2z(EX1, z, 1e-5, lam)
    assert np.all(np.isfinite(v))
    # lambda -> 0 at fixed D: V'' tends to that of (R D (alpha - z))^2 / (2 I3 R^2 gamma^2 (1 - z^2))
    h = 1e-4
    f = [float(tt.potential_dz(EX1, zz, 1e-5, lam)) for zz in (0.3 - h, 0.3 + h)]
    assert v[2] == pytest.approx((f[1] - f[0]) / (2 * h), rel=1e-6)


def test_potential_d2z_matches_the_derivative_of_potential_dz():
    z = np.linspace(-0.95, 0.95, 21)
    D = 0.3 * LAM / EX1.R
    h = 1e-6
    fd = (tt.potential_dz(EX1, z + h, D, LAM) - tt.potential_dz(EX1, z - h, D, LAM)) / (2 * h)
    np.testing.assert_allclose(tt.potential_d2z(EX1, z, D, LAM), fd, rtol=1e-6)


@pytest.mark.parametrize("run", [
    lambda: tt.simulate_reference(EX1, 0.3, 0.1, 155.0, 0.01, atol=1e-300),
    lambda: tt.simulate_rolling(EX1, 0.1, 155.0, 0.01, atol=1e-300),
    lambda: tt.simulate_vector(EX1, 0.3, 0.1, 155.0, 0.01, atol=1e-300),
], ids=["reference", "rolling", "vector"])
def test_an_accepted_tiny_atol_is_an_integrator_failure_not_a_crash(run):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # SciPy's step-size estimate overflows, then it stops
        with pytest.raises(tt.SimulationError, match="integrator failure"):
            run()


def test_a_step_limit_at_the_pole_says_the_euler_angles_are_singular():
    """The note of a run that fails near a pole in the Euler angles (a Coulomb run near theta = pi, or
    any run near theta = 0; the viscous law goes through theta = pi in its polar chart)."""
    from tippetop.dynamics import _near_pole

    assert "Euler angles are singular at the pole" in _near_pole(math.pi - 4e-12)
    assert "pi - theta = 4e-12" in _near_pole(math.pi - 4e-12)
    assert _near_pole(3.0) == "" and _near_pole(None) == "" and _near_pole(math.nan) == ""


# ----------------------------------------------------------------------------- options and objects
@pytest.mark.parametrize("call", [
    lambda: tt.simulate(EX1, 0.3, 0.1, 155.0, 0.01, friction=np.array(["viscous", "coulomb"])),
    lambda: tt.simulate(EX1, 0.3, 0.1, 155.0, 0.01, friction=["viscous"]),
    lambda: tt.rhs(EX1, 0.3, [0.1, 0, 0, 0, 155.0, 0, 0], friction=np.array(["viscous"])),
], ids=["array", "list", "rhs"])
def test_an_array_for_friction_is_named(call):
    with pytest.raises(ValueError, match="friction must be one of"):
        call()


def test_dense_must_be_a_bool():
    with pytest.raises(ArgumentError, match="dense must be True or False; got dense='no'"):
        tt.simulate(EX1, 0.3, 0.1, 155.0, 0.01, dense="no")


def test_theta_dot_zeros_refuses_a_vector_run_by_name():
    """A vector-form run has the samples but no dense output to locate zeros on."""
    vec = tt.simulate_vector(EX1, 0.3, 0.1, 155.0, 0.05)
    with pytest.raises(ArgumentError, match="traj must be a run with the dense-output methods locate; .*VectorTrajectory has no locate"):
        tt.theta_dot_zeros(vec)


def test_band_at_refuses_no_times():
    traj = tt.simulate(EX1, 0.3, 0.1, 155.0, 0.5, dt_out=1e-2)
    band = tt.nutational_band(traj)
    with pytest.raises(ArgumentError, match="t must be"):
        tt.band_at(traj, band, [])


def test_spun_in_place_names_theta0():
    with pytest.raises(ArgumentError, match=r"^theta0 must be"):
        tt.Start.spun_in_place(EX1, -1.0, 155.0)


def test_a_tiny_margin_is_named_as_margin():
    with pytest.raises(ArgumentError, match=r"^margin must be"):
        tt.simulate_until_inverted(EX1, 0.3, 0.1, 155.0, margin=1e-300)


# ----------------------------------------------------------------------------- the atlas spec
def _spec(**changes):
    spec = json.loads(json.dumps(atlas.DEFAULT_SPEC))
    for k, v in changes.items():
        spec[k] = v
    return spec


def test_numpy_scalars_in_a_spec_are_plain_numbers():
    spec = _spec(theta0=np.float32(0.1), t_max=np.float64(60.0))
    spec["mu_omega"]["mu"] = [np.float32(0.05), 1.0, np.int64(20)]
    out = atlas.check_spec(spec)
    assert type(out["theta0"]) is float and out["mu_omega"]["mu"][2] == 20
    json.dumps(out)


@pytest.mark.parametrize(("family", "name"), [({"m": 1e-5, "R": 0.02, "I3_over_mR2": 0.4}, "spec['family']['m']"),
                                              ({"m": 0.02, "R": 0.02, "I3_over_mR2": 2.0}, "I3_over_mR2")])
def test_check_spec_refuses_a_family_that_family_top_refuses(family, name):
    with pytest.raises(ArgumentError, match=re_escape(name)):
        atlas.check_spec(_spec(family=family))


def test_check_spec_refuses_a_grid_beyond_the_triangle_inequality():
    spec = _spec()
    spec["alpha_gamma"]["alpha"] = [0.1, 0.6, 20]
    with pytest.raises(ArgumentError, match="I3 > 2 I1"):
        atlas.check_spec(spec)
    atlas.check_spec(atlas.DEFAULT_SPEC)


def re_escape(s):
    import re

    return re.escape(s)


# ----------------------------------------------------------------------------- caches
def test_run_keys_are_exact():
    from tippetop.cache import run_key

    kw = {"dt_out": 1e-3, "rtol": 1e-13, "atol": 1e-13}
    base = run_key("gliding", EX1, 0.3, 0.1, 155.0, 1.0, **kw)
    assert base != run_key("gliding", EX1, 0.3, 0.1, 155.0, 1.0, **{**kw, "rtol": 1e-14})
    assert base != run_key("gliding", EX1, 0.3, 0.1, 155.0, 1.0, **{**kw, "atol": 4e-13})
    assert base == run_key("gliding", EX1, np.float64(0.3), 0.1, 155.0, 1.0, **kw)


def test_cached_run_refuses_a_plain_dict():
    from tippetop.cache import cached_run

    with pytest.raises(ArgumentError, match="cache must be None"):
        cached_run("gliding", EX1, 0.3, 0.1, 155.0, 0.01, dt_out=1e-3, rtol=1e-8, atol=1e-10, cache={})


def test_the_run_cache_is_bounded_by_bytes():
    from tippetop.cache import RunCache, nbytes

    cache = RunCache(maxsize=64, maxbytes=2**20)
    for k in range(10):
        cache.get(k, lambda: np.zeros(40_000))  # 320 kB each
        assert cache.nbytes <= cache.maxbytes and len(cache) <= 3
    assert 9 in cache and 0 not in cache
    big = cache.get("big", lambda: np.zeros(200_000))  # alone larger than the bound: returned, not kept
    assert big.size == 200_000 and "big" not in cache
    cache.clear()
    assert cache.nbytes == 0 and len(cache) == 0
    traj = tt.simulate(EX1, 0.3, 0.1, 155.0, 0.5, dt_out=1e-2)
    flat = tt.simulate(EX1, 0.3, 0.1, 155.0, 0.5, dt_out=1e-2, dense=False)
    dense = traj.dense
    own = sum(getattr(dense, n).nbytes for n in ("t0", "h", "y0", "F") if hasattr(dense, n))
    assert nbytes(traj) >= nbytes(flat) + own > nbytes(flat)


def test_the_friction_law_explorer_keeps_its_runs_in_the_bounded_cache(monkeypatch):
    import tippetop.widgets.beyond as wb
    from tippetop.cache import RunCache, nbytes

    small = RunCache(maxsize=64, maxbytes=4 * 2**20)
    monkeypatch.setattr(wb, "RUNS", small)
    ex = wb.FrictionLawExplorer(friction="viscous", t_end=12.0)
    for mu in (0.1, 0.2, 0.3, 0.4):
        ex.update(mu=mu)
        assert small.nbytes <= small.maxbytes
    assert len(small) >= 2
    mine = {k: v for k, v in vars(ex).items() if k in ("_cache", "last")}
    assert nbytes(mine) <= nbytes(ex.last) + 64 * 4


# ----------------------------------------------------------------------------- explorers
def test_a_documented_end_of_a_log_slider_is_accepted():
    from tippetop.widgets.beyond import FrictionLawExplorer

    ex = FrictionLawExplorer(friction="viscous", mu=0.002)
    assert ex.values()["mu"] == pytest.approx(0.002, rel=1e-12)
    ex.update(mu=0.5)
    with pytest.raises(ArgumentError, match="slider's range"):
        ex.update(mu=0.0019)


def test_the_theta0_slider_ends_where_the_top_allows():
    from tippetop.widgets.oscillation import OscillationExplorer, theta0_max

    top = tt.TippeTop(m=0.02, R=0.02, alpha=0.5, I1=0.9 * 0.4 * 0.02**3, I3=0.4 * 0.02**3)
    assert theta0_max(top) < math.acos(0.5) and theta0_max(EX1) == 1.2
    ex = OscillationExplorer(top, t_end=0.5, dt_out=5e-3)
    with pytest.raises(ArgumentError, match="theta0"):
        ex.update(theta0=1.1)  # beyond arccos(alpha): refused before anything changes
    ex.update(theta0=theta0_max(top))
    ex.update(mu=0.35)  # not stuck
    assert ex.refused == "" and ex.values()["mu"] == 0.35


def test_a_refused_value_leaves_the_explorer_in_its_last_good_state():
    import ipywidgets

    from tippetop.widgets import Explorer

    class Picky(Explorer):
        def __init__(self):
            super().__init__({"x": ipywidgets.FloatSlider(value=0.2, min=0.0, max=1.0),
                              "y": ipywidgets.FloatSlider(value=0.0, min=0.0, max=1.0)})

        def draw(self, x, y):
            if x > 0.5:
                raise ArgumentError("x", "at most 0.5 here", x)
            self.drawn = (x, y)

    ex = Picky()
    with pytest.raises(ArgumentError, match="x must be at most 0.5"):
        ex.update(x=0.7)
    assert ex.values() == {"x": 0.2, "y": 0.0} and ex.drawn == (0.2, 0.0) and "x must be" in ex.refused
    ex.controls["x"].value = 0.9  # a slider move: refused, shown, and set back
    assert ex.values()["x"] == 0.2 and "x must be" in ex._status.value
    ex.update(y=0.5)
    assert ex.drawn == (0.2, 0.5) and ex.refused == ""


# ----------------------------------------------------------------------------- environments
def test_import_works_when_no_numba_cache_location_is_writable(tmp_path):
    """A copy of the package on a read-only mount (root ignores permission bits, not a read-only file
    system), with no writable user cache: ``import tippetop`` works and warns once."""
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    if shutil.which("unshare") is None:
        pytest.skip("needs unshare(1) for a private read-only mount")
    src = Path(tt.__file__).resolve().parent
    shutil.copytree(src, tmp_path / "tippetop", ignore=shutil.ignore_patterns("__pycache__"))
    code = ("import warnings, sys; warnings.simplefilter('always'); import tippetop; "
            "print(tippetop.TippeTop.example1().gamma)")
    script = (f"mount --bind {tmp_path} {tmp_path} && mount -o remount,ro,bind {tmp_path} || exit 77; "
              f"cd / && env -u NUMBA_CACHE_DIR XDG_CACHE_HOME=/proc/none HOME=/proc PYTHONPATH={tmp_path} "
              f"{sys.executable} -c \"{code}\"")
    out = subprocess.run(["unshare", "-m", "sh", "-c", script], check=False, capture_output=True, text=True,
                         preexec_fn=cpu_limited(600, grace=5))
    if out.returncode == 77 or "unshare failed" in out.stderr or "Operation not permitted" in out.stderr:
        pytest.skip(f"no private read-only mount here: {out.stderr[-200:]}")
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == repr(tt.TippeTop.example1().gamma)
    assert out.stderr.count("no writable numba cache location") == 1, out.stderr


_PEAK = """
import resource, sys
import tippetop as tt
from tippetop.dynamics import MAX_RUN_BYTES, MAX_RUN_OUTPUT
EX1 = tt.TippeTop.example1()
tt.simulate(EX1, 0.3, 0.1, 155.0, 0.01)
page = resource.getpagesize()
vm, rss = (int(x) * page for x in open("/proc/self/statm").read().split()[:2])
resource.setrlimit(resource.RLIMIT_AS, (vm + MAX_RUN_BYTES, vm + MAX_RUN_BYTES))
t_end = 10.0
traj = tt.simulate(EX1, 0.3, 0.1, 155.0, t_end, dt_out=t_end / (MAX_RUN_OUTPUT - 2) * (1 + 1e-12))
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(traj.t.size, peak - rss)
"""


def test_the_largest_accepted_run_stays_within_its_stated_bytes():
    """A run of MAX_RUN_OUTPUT samples, in a child whose address space may grow by MAX_RUN_BYTES only
    (RLIMIT_AS), completes, and its resident peak above the base is below MAX_RUN_BYTES; one sample
    more is refused by name before any work."""
    import subprocess
    import sys

    from tippetop.dynamics import MAX_RUN_BYTES, MAX_RUN_OUTPUT

    out = subprocess.run([sys.executable, "-c", _PEAK], check=False, capture_output=True, text=True,
                         preexec_fn=cpu_limited(1200, grace=5))
    assert out.returncode == 0, out.stderr[-2000:]
    n, peak = (int(x) for x in out.stdout.split())
    assert n >= MAX_RUN_OUTPUT - 2 and 0 < peak <= MAX_RUN_BYTES, (n, peak / 2**20)
    with pytest.raises(ArgumentError, match="dt_out"):
        tt.simulate(EX1, 0.3, 0.1, 155.0, 10.0, dt_out=10.0 / MAX_RUN_OUTPUT * 0.999)


@pytest.mark.parametrize(("call", "name"), [
    (lambda: tt.period_roots(EX1, 0.01, 1e-5, 1e-300), "D"),
    (lambda: tt.relative_mett_residual(tt.simulate(EX1, 0.3, 0.1, 155.0, 0.05), lam_per_sample=np.array([1, 0])),
     "lam_per_sample"),
], ids=["period_roots", "lam_per_sample"])
def test_the_fuzz_findings_are_named(call, name):
    with pytest.raises(ArgumentError, match=rf"^{name} must"):
        call()
