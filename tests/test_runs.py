"""The run classes against the protocols of tippetop.runs: which of them each class satisfies, which
analysis functions each feeds (with the numbers of the Trajectory of the same start, computed by
another integrator), and the refusal, by parameter and by missing field, of a run that lacks one."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import tippetop as tt
from tippetop.atlas import max_T_upp_along
from tippetop.laws import LawRun, law_run, sampled_phases
from tippetop.runs import (
    DENSE_FIELDS,
    GLIDING_FIELDS,
    SAMPLED_FIELDS,
    DenseRun,
    GlidingRun,
    RunIntegrals,
    SampledRun,
    check_run,
    missing_fields,
)
from tippetop.validate import ArgumentError

EX1 = tt.TippeTop.example1()
#: Fig. 3's start (mu, theta(0), omega3(0)) for one second: about 25 nutations of 0.037 s
MU, THETA0, OMEGA3_0, T_END = 0.3, 0.1, 155.0, 1.0
KW = {"rtol": 1e-10, "atol": 1e-12}
#: how far two integrators of the same start, at rtol 1e-10, may put the same quantity within one second.
#: Measured: theta 4e-10 rad and the band 2e-10 rad apart, the periods 1e-10 s and the maxima of theta
#: 2e-9 s (the 30th, of the rolling top); the bounds leave a factor of about 50 and stay below the 1e-6 s
#: that tells a maximum interpolated between samples from a located one (so they would catch the
#: functions mixing up the two), and far below the band's width (0.1 rad) and a period (0.03 s)
BAND_TOL, PERIOD_TOL = 1e-8, 1e-7
#: a maximum of theta interpolated linearly between samples 1 ms apart against one located on the dense
#: output: the interpolation's error (measured 1e-6 s), not the integrators'
INTERP_TOL = 1e-5


@pytest.fixture(scope="module")
def dense():
    """The Trajectory of the start, with its dense output."""
    return tt.simulate(EX1, MU, THETA0, OMEGA3_0, T_END, **KW)


@pytest.fixture(scope="module")
def sampled():
    """The same run without dense output: its maxima of theta are interpolated between samples."""
    return tt.simulate(EX1, MU, THETA0, OMEGA3_0, T_END, dense=False, **KW)


@pytest.fixture(scope="module")
def vec():
    """The same start integrated in vector form (SciPy's DOP853 on another state, no Euler angles)."""
    return tt.simulate_vector(EX1, MU, THETA0, OMEGA3_0, T_END, **KW)


@pytest.fixture(scope="module")
def rolling():
    """The rolling top from Fig. 3's start (v_A = 0 at t = 0)."""
    return tt.simulate_rolling(EX1, THETA0, OMEGA3_0, T_END, **KW)


@pytest.fixture(scope="module")
def coulomb():
    """The Euler-angle run from the same rolling start under Coulomb's law with mu = 10: it rolls
    throughout, so it is the rolling top integrated by the other integrator."""
    run = tt.simulate(EX1, 10.0, THETA0, OMEGA3_0, T_END, friction="coulomb", dense=False, **KW)
    assert run.info["phases"] == ((0.0, T_END, "rolling"),)
    return run


@pytest.fixture(scope="module")
def mujoco_run():
    pytest.importorskip("mujoco")
    from tippetop.engine import simulate_mujoco

    return simulate_mujoco(EX1, MU, THETA0, OMEGA3_0, 0.5)


@pytest.fixture(scope="module")
def outcome():
    """A LawRun: a run's outcome, holding its run as ``traj``."""
    return law_run(EX1, "viscous", MU, OMEGA3_0, t_end=0.2)


# ----------------------------------------------------------------------------- (c) the protocols
def test_the_protocols_name_the_fields_of_their_tuples():
    """The protocol classes and the field tuples the functions check against list the same names."""
    assert set(SampledRun.__annotations__) == set(SAMPLED_FIELDS)
    assert set(SAMPLED_FIELDS) | set(GlidingRun.__annotations__) == set(GLIDING_FIELDS)
    assert set(SAMPLED_FIELDS) | set(DenseRun.__annotations__) | {"at", "locate", "extrema"} == set(DENSE_FIELDS)
    assert all(callable(getattr(DenseRun, m)) for m in ("at", "locate", "extrema"))
    with pytest.raises(TypeError, match="is a protocol"):
        SampledRun()


@pytest.mark.parametrize("run, expected", [
    ("dense", (True, True, True)),
    ("sampled", (True, True, True)),  # it has the methods; they refuse for want of the dense output
    ("vec", (True, True, False)),
    ("rolling", (True, False, False)),  # v_A = 0: no mu, nu_x, nu_y
    ("mujoco_run", (True, True, False)),
    ("outcome", (False, False, False)),  # a LawRun holds a run, it is not one
])
def test_each_run_class_satisfies_the_protocols_it_has_the_fields_of(run, expected, request):
    obj = request.getfixturevalue(run)
    got = tuple(isinstance(obj, p) for p in (SampledRun, GlidingRun, DenseRun))
    assert got == expected, type(obj).__name__
    assert tuple(not missing_fields(obj, f) for f in (SAMPLED_FIELDS, GLIDING_FIELDS, DENSE_FIELDS)) == expected


def test_check_run_computes_no_field_of_a_trajectory():
    """A Trajectory computes its integrals on first access: checking that it has them does not."""
    run = tt.simulate(EX1, MU, THETA0, OMEGA3_0, 0.01)
    assert check_run(run, DENSE_FIELDS) is run
    assert not {"routh", "jellett", "modified_energy"} & set(vars(run))
    assert run.routh.shape == run.t.shape and "routh" in vars(run)


def test_the_added_integrals_are_those_of_the_trajectory_of_the_same_start(dense, vec, mujoco_run):
    """routh and modified_energy of a vector-form run (RunIntegrals) against the Euler-angle run's:
    relative 1e-9 (the integrators' difference after one second, measured 1e-11 and 4e-11)."""
    assert isinstance(vec, RunIntegrals) and isinstance(mujoco_run, RunIntegrals)
    for name in ("routh", "modified_energy"):
        a, b = getattr(vec, name), getattr(dense, name)
        assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(b)), name
        assert getattr(vec, name) is a  # kept, not recomputed
    assert mujoco_run.routh.shape == mujoco_run.t.shape
    assert np.all(np.isfinite(mujoco_run.modified_energy))


# ----------------------------------------------------------------------------- (a) what each run feeds
def test_a_vector_run_gives_the_band_of_the_trajectory(dense, vec):
    """nutational_band, band_violation, relative_mett_residual, mett_residual and run_lambda take a
    VectorTrajectory and give the Trajectory's numbers to the integrators' difference (BAND_TOL)."""
    for a, b in zip(tt.nutational_band(vec), tt.nutational_band(dense), strict=True):
        assert np.max(np.abs(a - b)) < BAND_TOL
    assert tt.band_violation(vec) < 1e-9 and tt.band_violation(dense) < 1e-9
    assert tt.band_violation(vec, tt.nutational_band(vec)) == tt.band_violation(vec)
    # the METT is an algebraic identity in the state: round-off for any run whose fields are consistent
    assert np.max(np.abs(tt.relative_mett_residual(vec))) < 1e-13
    assert np.max(np.abs(tt.mett_residual(vec))) < 1e-13 * np.max(np.abs(vec.modified_energy))
    assert tt.run_lambda(vec) == pytest.approx(tt.run_lambda(dense), rel=1e-9)


def test_a_vector_run_gives_the_periods_of_the_trajectory(dense, sampled, vec):
    """run_periods of a VectorTrajectory (maxima interpolated between samples) against the Trajectory
    without dense output (the same interpolation: PERIOD_TOL) and with it (located maxima: INTERP_TOL)."""
    rv, rs, rd = tt.run_periods(vec), tt.run_periods(sampled), tt.run_periods(dense)
    assert not rv.located and not rs.located and rd.located
    assert rv.measured.size == rs.measured.size == rd.measured.size >= 20
    for name in ("t_start", "measured", "frozen", "smooth"):
        assert np.max(np.abs(getattr(rv, name) - getattr(rs, name))) < PERIOD_TOL, name
    assert np.max(np.abs(rv.t_start - rd.t_start)) < INTERP_TOL
    assert np.max(np.abs(rv.measured - rd.measured)) < INTERP_TOL
    assert rv.lam == pytest.approx(rd.lam, rel=1e-9)
    # the sampled maxima of theta against the Trajectory's located ones (theta_dot_zeros needs a dense output)
    t_max = tt.theta_maxima(vec.t, vec.theta_dot)
    assert np.max(np.abs(t_max - dense.extrema("max")[0])) < INTERP_TOL
    maxima = tt.theta_dot_zeros(dense)[1::2]  # theta falls from theta(0): the zeros alternate minimum, maximum
    assert maxima.size == t_max.size and np.max(np.abs(t_max - maxima)) < INTERP_TOL


def test_the_bound_along_a_run_reads_only_its_routh(dense, vec):
    """max_T_upp_along takes a vector run, and any object with top, t, routh."""
    assert max_T_upp_along(vec, float(vec.jellett[0])) == pytest.approx(
        max_T_upp_along(dense, float(dense.jellett[0])), nan_ok=True)
    bv = tt.boundary_values(EX1, float(dense.jellett[0]))
    stand_in = SimpleNamespace(top=EX1, t=np.linspace(0.0, 1.0, 51), routh=np.linspace(bv.D0, bv.D1, 51))
    bound, coverage = max_T_upp_along(stand_in, float(dense.jellett[0]))
    assert 0.0 < coverage < 1.0 and bound > 0.0


def test_a_rolling_run_gives_the_band_and_periods_of_the_rolling_trajectory(rolling, coulomb):
    """A RollingTrajectory against the Euler-angle run that rolls from the same start: the band to
    BAND_TOL, the periods (both interpolated between samples) to PERIOD_TOL; and, for the rolling top,
    the frozen period is its period (Section 5's limiting case), to the interpolation's INTERP_TOL."""
    for a, b in zip(tt.nutational_band(rolling), tt.nutational_band(coulomb), strict=True):
        assert np.max(np.abs(a - b)) < BAND_TOL
    assert tt.band_violation(rolling) < 1e-9
    rr, rc = tt.run_periods(rolling), tt.run_periods(coulomb)
    assert rr.measured.size == rc.measured.size >= 20
    for name in ("t_start", "measured", "frozen"):
        assert np.max(np.abs(getattr(rr, name) - getattr(rc, name))) < PERIOD_TOL, name
    assert np.max(np.abs(rr.measured - rr.frozen)) < INTERP_TOL
    assert np.max(np.abs(tt.relative_mett_residual(rolling))) < 1e-13


def test_a_mujoco_run_feeds_the_sampled_functions(mujoco_run):
    """MuJoCo's run: its Jellett integral is MuJoCo's -L.a, its D and E~ are computed from the paper's
    variables, and the METT identity holds among them to round-off; the band is defined along it."""
    assert np.max(np.abs(tt.relative_mett_residual(mujoco_run))) < 1e-12
    lo, hi = tt.nutational_band(mujoco_run)
    assert np.all(lo <= hi) and np.all(np.isfinite(lo))
    assert np.isfinite(tt.band_violation(mujoco_run))


def test_a_law_runs_run_is_its_traj(outcome):
    assert isinstance(outcome, LawRun) and isinstance(outcome.traj, DenseRun)
    phases = sampled_phases(outcome.traj)  # v_A = 0 at the first sample only: the viscous law glides
    assert phases[0][0] == 0.0 and phases[-1] == (phases[-1][0], float(outcome.traj.t[-1]), "gliding")
    assert tt.nutational_band(outcome.traj)[0].shape == outcome.traj.t.shape


#: the analysis functions that take a run, called with valid other arguments
ANALYSES = {
    "nutational_band": tt.nutational_band,
    "band_violation": tt.band_violation,
    "relative_mett_residual": tt.relative_mett_residual,
    "mett_residual": tt.mett_residual,
    "run_lambda": tt.run_lambda,
    "run_periods": lambda r: tt.run_periods(r, swing=False),
    "max_T_upp_along": lambda r: max_T_upp_along(r, float(getattr(r, "jellett", [1e-5])[0])),
    "sampled_phases": sampled_phases,
    "theta_dot_zeros": tt.theta_dot_zeros,
    "theta_dot_sign_changes": tt.theta_dot_sign_changes,
    "states_at": lambda r: tt.states_at(r, 0.1),
    "band_at": lambda r: tt.band_at(r, None, 0.1),
    "band_crossing": lambda r: tt.band_crossing(r, None, [0.0, 0.2]),
    "inversion_times": tt.inversion_times,
    "smooth_plane_offset": lambda r: tt.smooth_plane_offset(r, 0.1, [0.0]),
    "printed_rates": tt.printed_rates,
    "rate_check": tt.rate_check,
}
#: what reads samples only: every run class with the fields feeds it
SAMPLED_ONLY = {"nutational_band", "band_violation", "relative_mett_residual", "mett_residual", "run_lambda",
                "run_periods", "max_T_upp_along"}
#: the functions each run class feeds (the others refuse it by name); a Trajectory feeds all
FEEDS = {
    "dense": set(ANALYSES),
    "vec": SAMPLED_ONLY | {"sampled_phases"},
    "rolling": SAMPLED_ONLY,  # no nu_x, nu_y: a rolling top does not glide
    "mujoco_run": SAMPLED_ONLY | {"sampled_phases"},
    "outcome": set(),
}


def _refused(fn, run) -> bool:
    """True if ``fn`` refuses ``run`` for a field it lacks (any other outcome, such as "the run does not
    invert", means it took the run)."""
    try:
        fn(run)
    except ArgumentError as exc:
        if exc.name == "traj" and " has no " in str(exc):
            return True
        raise
    except ValueError:
        pass
    return False


@pytest.mark.parametrize("run", sorted(FEEDS))
def test_which_analysis_functions_each_run_class_feeds(run, request):
    obj = request.getfixturevalue(run)
    fed = {name for name, fn in ANALYSES.items() if not _refused(fn, obj)}
    assert fed == FEEDS[run], f"{type(obj).__name__}: fed {sorted(fed)}"


# ----------------------------------------------------------------------------- (b) refused by name
REFUSALS = [
    (tt.theta_dot_zeros, "vec", "VectorTrajectory has no locate"),
    (tt.inversion_times, "vec", "VectorTrajectory has no at, locate, extrema"),
    (lambda r: tt.states_at(r, 0.5), "rolling", "RollingTrajectory has no mu, at"),
    (tt.printed_rates, "rolling", "RollingTrajectory has no mu, nu_x, nu_y, state"),
    (tt.printed_rates, "vec", "VectorTrajectory has no state"),
    (tt.rate_check, "mujoco_run", "MujocoRun has no state"),
    (lambda r: tt.smooth_plane_offset(r, 0.1, 0.3), "vec", "VectorTrajectory has no at, extrema, dense"),
    (lambda r: tt.band_crossing(r, None, [0.0, 0.5]), "mujoco_run", "MujocoRun has no at, locate"),
    (tt.nutational_band, "outcome", ("LawRun has no top, t, theta, jellett, routh, modified_energy; "
                                     "its run is its .traj (Trajectory)")),
    (sampled_phases, "rolling", "RollingTrajectory has no nu_x, nu_y"),
]


@pytest.mark.parametrize("fn, run, lacks", REFUSALS, ids=[f"{r}-{i}" for i, (_, r, _) in enumerate(REFUSALS)])
def test_a_run_lacking_a_field_is_refused_by_name_with_the_fields_it_lacks(fn, run, lacks, request):
    obj = request.getfixturevalue(run)
    with pytest.raises(ArgumentError) as info:
        fn(obj)
    msg = str(info.value)
    assert msg.startswith("traj must be a run with the ") and f"; got traj={type(obj).__name__}" in msg
    assert msg.endswith(lacks), msg
    assert info.value.name == "traj" and isinstance(info.value, ValueError)


def test_check_run_names_the_parameter_it_is_given():
    with pytest.raises(ArgumentError, match=r"^a_run must be a run with the fields t, routh; got a_run=1\.5; "
                                            r"float has no t, routh$"):
        check_run(1.5, ("t", "routh"), name="a_run")
    with pytest.raises(ArgumentError, match=r"^traj must be a run on a dense output; got traj=.*; "
                                            r"SimpleNamespace has no at$"):
        check_run(SimpleNamespace(t=1.0), ("t", "at"), what="a run on a dense output")
    run = SimpleNamespace(t=np.zeros(3), routh=np.zeros(3))
    assert check_run(run, ("t", "routh")) is run
    with pytest.raises(ArgumentError, match=r"SimpleNamespace has no routh$"):
        max_T_upp_along(SimpleNamespace(top=EX1, t=np.zeros(3)), 1e-5)


def test_compare_runs_takes_two_gliding_runs_and_names_the_one_that_is_not(dense, vec, rolling):
    assert tt.compare_runs(dense, vec).max_dtheta < BAND_TOL
    with pytest.raises(ArgumentError, match=r"^b must be a run with the fields t, theta, omega3, nu_x, nu_y, jellett; "
                                            r"got b=RollingTrajectory.*; RollingTrajectory has no nu_x, nu_y$"):
        tt.compare_runs(dense, rolling)
