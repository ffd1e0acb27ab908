"""simulate, the compiled integrator and its reference: bad input, the stop reasons, the integrals
along the Fig. 3 (quadplot) runs, and agreement of the compiled path with the plain-Python rhs.

No test times anything (benchmarks/bench_simulate.py does)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from independent import bisect

import tippetop.dynamics as dyn
from tippetop import TippeTop
from tippetop.dynamics import STATE_NAMES, SimulationError, Trajectory, normal_force, rhs, simulate, simulate_reference
from tippetop.vector_model import simulate_vector

EX1 = TippeTop.example1()
COHEN = TippeTop.cohen()
FIG3 = {"example1": (EX1, 155.0), "cohen": (COHEN, 100.0)}  # Fig. 3 a-b and c-d: mu = 0.3, theta(0) = 0.1


@pytest.fixture(scope="module")
def fig3_runs():
    return {name: simulate(top, 0.3, 0.1, w3, 12.0) for name, (top, w3) in FIG3.items()}


# ------------------------------------------------------------------------------------- bad input
GOOD = {"top": EX1, "mu": 0.3, "theta0": 0.1, "omega3_0": 155.0, "t_end": 0.1, "theta_dot0": 0.0, "phi_dot0": 0.0, "nu_x0": 0.0,
            "nu_y0": 0.0, "dt_out": 1e-3, "rtol": 1e-10, "atol": 1e-12}
BAD = [
    ("top", "not a top"),
    ("top", None),
    ("mu", -0.1),
    ("mu", math.nan),
    ("mu", math.inf),
    ("theta0", 0.0),
    ("theta0", math.pi),
    ("theta0", -0.5),
    ("theta0", 4.0),
    ("theta0", math.nan),
    ("omega3_0", math.nan),
    ("omega3_0", math.inf),
    ("t_end", 0.0),
    ("t_end", -1.0),
    ("t_end", math.inf),
    ("theta_dot0", math.nan),
    ("phi_dot0", -math.inf),
    ("nu_x0", math.nan),
    ("nu_y0", math.inf),
    ("dt_out", 0.0),
    ("dt_out", -1e-3),
    ("dt_out", math.nan),
    ("rtol", 0.0),
    ("rtol", 1e-300),
    ("rtol", 1.0),
    ("rtol", math.nan),
    ("atol", 0.0),
    ("atol", -1e-12),
    ("atol", math.inf),
]


@pytest.mark.parametrize("fn", [simulate, simulate_reference])
@pytest.mark.parametrize(("name", "value"), BAD)
def test_bad_input_is_a_value_error_naming_the_parameter(fn, name, value):
    kw = dict(GOOD, **{name: value})
    with pytest.raises(ValueError, match=rf"^{name} .*{name}="):
        fn(**kw)


# ------------------------------------------------------------------------------------- behaviour
def test_output_grid_and_fields():
    tr = simulate(EX1, 0.3, 0.1, 155.0, 0.1055, dt_out=0.01)
    assert isinstance(tr, Trajectory)
    np.testing.assert_allclose(tr.t, np.append(np.arange(11) * 0.01, 0.1055), rtol=0, atol=1e-15)
    assert tr.t[-1] == 0.1055
    for name in STATE_NAMES + ("normal_force", "jellett", "routh", "energy", "modified_energy"):
        assert getattr(tr, name).shape == tr.t.shape
    assert tr.state.shape == (7, tr.t.size)
    assert tr.theta[0] == 0.1 and tr.omega3[0] == 155.0 and tr.phi[0] == 0.0
    assert tr.info["method"] == "numba DOP853" and tr.info["nfev"] > 0
    np.testing.assert_allclose(np.linalg.norm(tr.axis(), axis=0), 1.0, rtol=1e-14)


def test_initial_loss_of_contact():
    with pytest.raises(SimulationError, match="g_n is <= 0 at the initial state") as exc:
        simulate(EX1, 0.3, 2.5, 0.0, 1.0, theta_dot0=100.0)
    assert exc.value.t == 0.0 and exc.value.trajectory is None


@pytest.mark.parametrize("fn", [simulate, simulate_reference])
def test_loss_of_contact_during_the_run(fn):
    # mu = 1 at the Fig. 3 spin: the top jumps before inverting
    with pytest.raises(SimulationError, match="loss of contact") as exc:
        fn(EX1, 1.0, 0.1, 155.0, 3.0)
    err = exc.value
    assert 1.5 < err.t < 1.7
    assert err.trajectory.t[-1] <= err.t < err.trajectory.t[-1] + 1e-3
    assert np.all(err.trajectory.normal_force > 0)


def test_contact_time_agrees_with_the_reference():
    times = []
    for fn in (simulate, simulate_reference):
        with pytest.raises(SimulationError) as exc:
            fn(EX1, 1.0, 0.1, 155.0, 3.0)
        times.append(exc.value.t)
    assert abs(times[0] - times[1]) < 1e-9


def test_theta_reaching_zero_stops_the_run():
    with pytest.raises(SimulationError, match="theta reached 0 or pi") as exc:
        simulate(EX1, 0.3, 0.1, 0.0, 1.0, theta_dot0=-5.0)
    err = exc.value
    assert 0 < err.t < 0.05
    # the stop is the crossing itself: theta is within 1 step of 0 there
    assert err.trajectory.theta[-1] < 5.0 * 2e-3


def test_a_viscous_run_swings_through_theta_pi_as_the_vector_model_does():
    """No spin, swinging through the vertical: the run crosses theta = pi in the polar chart (the axis
    passes the pole, phi turns by pi) and agrees with the vector model integrated by SciPy."""
    from tippetop import vector_model

    run = simulate(EX1, 0.3, math.pi - 0.1, 0.0, 0.1, theta_dot0=5.0, dt_out=1e-3)
    vec = vector_model.simulate_vector(EX1, 0.3, math.pi - 0.1, 0.0, 0.1, theta_dot0=5.0, dt_out=1e-3, rtol=1e-10,
                                       atol=1e-12)
    (t_in, t_out), = run.info["polar_chart"]
    assert 0 < t_in < t_out < 0.05 and run.theta.max() < math.pi
    assert abs(run.phi[-1] - run.phi[0]) == pytest.approx(math.pi, abs=1e-6)  # the axis is on the other side
    mine = vector_model.vector_state_from_euler(EX1, run.theta, run.phi, run.theta_dot, run.phi_dot, run.omega3,
                                                run.nu_x, run.nu_y)
    np.testing.assert_allclose(mine[:3], vec.y[:3], atol=1e-8)
    np.testing.assert_allclose(mine[3:6], vec.y[3:6], atol=1e-7)


def test_integrator_failure_is_reported(monkeypatch):
    monkeypatch.setattr(dyn, "_MAX_STEPS", 10)
    with pytest.raises(SimulationError, match="integrator failure") as exc:
        simulate(EX1, 0.3, 0.1, 155.0, 1.0)
    assert 0 < exc.value.t < 1.0
    assert exc.value.trajectory.t[-1] <= exc.value.t


# ------------------------------------------------------------------------- integrals on Fig. 3 runs
@pytest.mark.parametrize("name", FIG3)
def test_jellett_conserved(fig3_runs, name):
    lam = fig3_runs[name].jellett
    assert np.max(np.abs(lam / lam[0] - 1)) < 1e-10


@pytest.mark.parametrize("name", FIG3)
def test_energy_non_increasing(fig3_runs, name):
    E = fig3_runs[name].energy
    # dE/dt = F.v_A <= 0; allow rounding of E itself (1e-13 relative), nothing more
    assert np.max(np.diff(E)) <= 1e-13 * np.max(np.abs(E))
    assert E[-1] < E[0]


@pytest.mark.parametrize("name", FIG3)
def test_contact_kept_and_inversion_on_fig3_runs(fig3_runs, name):
    tr = fig3_runs[name]
    assert np.all(tr.normal_force > 0)
    assert tr.t[-1] == 12.0
    assert tr.theta[-1] > 3.0  # both Fig. 3 runs end inverted


# ------------------------------------------------------------- compiled path against the reference
finite = st.floats(allow_nan=False, allow_infinity=False)


@settings(derandomize=True, deadline=None, max_examples=200)
@given(
    theta=st.floats(0.01, math.pi - 0.01),
    phi=st.floats(-10, 10),
    theta_dot=st.floats(-20, 20),
    phi_dot=st.floats(-200, 200),
    omega3=st.floats(-300, 300),
    nu_x=st.floats(-2, 2),
    nu_y=st.floats(-2, 2),
    mu=st.floats(0, 2),
)
def test_compiled_rhs_equals_reference_rhs(theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y, mu):
    y = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y)
    for top in (EX1, COHEN):
        ref, gn_ref = rhs(top, mu, y)
        fast, gn = dyn._rhs_fast(top, mu, y)
        assert gn == pytest.approx(gn_ref, rel=1e-12, abs=1e-300)
        np.testing.assert_allclose(fast, ref, rtol=1e-11, atol=1e-11 * max(1.0, max(abs(v) for v in ref)))
        np.testing.assert_allclose(gn, normal_force(top, mu, theta, theta_dot, phi_dot, omega3, nu_x), rtol=1e-13)


@pytest.mark.parametrize("name", FIG3)
def test_compiled_integrator_agrees_with_scipy_dop853(name):
    # the same algorithm, so the runs agree far below the tolerances (roundoff only)
    top, w3 = FIG3[name]
    fast = simulate(top, 0.3, 0.1, w3, 3.0)
    ref = simulate_reference(top, 0.3, 0.1, w3, 3.0)
    np.testing.assert_array_equal(fast.t, ref.t)
    scale = np.max(np.abs(ref.state), axis=1, keepdims=True)
    assert np.max(np.abs(fast.state - ref.state) / scale) < 1e-9
    assert abs(fast.info["nfev"] - ref.info["nfev"]) < 0.2 * ref.info["nfev"]


def _scipy_dop853_with_the_pi_rule():
    """SciPy's DOP853 with Gustafsson's PI rule after an accepted step, h * min(10, 0.9 err^(-0.7/8)
    max(err_prev, 1e-4)^(0.4/8)) (Hairer and Wanner, Solving ODEs II, Section IV.2), SciPy's rule after
    a rejection: written here from SciPy's own step (``RungeKutta._step_impl``) and the formula, not from
    tippetop's loop, as the reference for ``simulate(controller="pi")``."""
    from scipy.integrate import DOP853 as ScipyDOP853
    from scipy.integrate._ivp.rk import rk_step

    class PIDOP853(ScipyDOP853):
        err_prev = 1e-4

        def _step_impl(self):
            t, y = self.t, self.y
            min_step = 10 * np.abs(np.nextafter(t, np.inf) - t)
            h_abs, rejected = max(self.h_abs, min_step), False
            while True:
                if h_abs < min_step:
                    return False, self.TOO_SMALL_STEP
                t_new = min(t + h_abs, self.t_bound)
                h = t_new - t
                h_abs = abs(h)
                y_new, f_new = rk_step(self.fun, t, y, self.f, h, self.A, self.B, self.C, self.K)
                err = self._estimate_error_norm(self.K, h, self.atol + np.maximum(np.abs(y), np.abs(y_new)) * self.rtol)
                if err < 1:
                    factor = 10.0 if err == 0 else min(10.0, 0.9 * err ** (-0.7 / 8) * max(self.err_prev, 1e-4) ** (0.4 / 8))
                    h_abs *= min(1.0, factor) if rejected else factor
                    self.err_prev = err
                    break
                h_abs *= max(0.2, 0.9 * err ** (-1 / 8))
                rejected = True
            self.h_previous, self.y_old, self.t, self.y, self.h_abs, self.f = h, y, t_new, y_new, h_abs, f_new
            return True, None

    return PIDOP853


def test_the_pi_controller_takes_the_steps_of_scipys_dop853_with_the_pi_rule():
    """Same steps as the reference (their number exactly, their times to round-off), and not the steps
    of the standard rule: the controller is in effect and is the rule its docstring states."""
    from scipy.integrate import solve_ivp

    ref = solve_ivp(lambda _t, y: rhs(EX1, 0.3, y)[0], (0.0, 3.0), [0.1, 0.0, 0.0, 0.0, 155.0, 0.0, 0.0],
                    method=_scipy_dop853_with_the_pi_rule(), rtol=1e-10, atol=1e-12, dense_output=True)
    fast = simulate(EX1, 0.3, 0.1, 155.0, 3.0, controller="pi")
    standard = simulate(EX1, 0.3, 0.1, 155.0, 3.0)
    steps = ref.sol.ts[:-1]
    assert fast.info["controller"] == "pi" and fast.info["nsteps"] == steps.size == fast.dense.t0.size
    assert np.max(np.abs(fast.dense.t0 - steps)) < 1e-7  # 1.1e-8 s measured: the two right-hand sides' round-off
    assert abs(standard.info["nsteps"] - steps.size) > 0.1 * steps.size  # 2105 against 2584
    scale = np.max(np.abs(fast.state), axis=1)
    assert np.max(np.abs(fast.dense(3.0) - ref.y[:, -1]) / scale) < 1e-9


@pytest.mark.parametrize("run", [{"friction": "coulomb", "t_end": 12.0}, {"t_end": 30.0}], ids=["coulomb", "polar-cap"])
def test_the_pi_controller_runs_in_every_loop(run):
    """Coulomb's loop and the polar chart's (a viscous run past the inversion) take the PI rule too: other
    steps than the standard rule's, the same motion to far below the tolerance (1.3e-11 and 6.3e-9 rad
    measured), the polar stretch entered in both."""
    standard = simulate(EX1, 0.3, 0.1, 155.0, **run)
    pi = simulate(EX1, 0.3, 0.1, 155.0, controller="pi", **run)
    assert pi.info["nsteps"] > 1.1 * standard.info["nsteps"]  # 9094 against 7209, 9226 against 6948
    assert len(pi.info["polar_chart"]) == len(standard.info["polar_chart"]) == (0 if "friction" in run else 1)
    assert np.max(np.abs(pi.theta - standard.theta)) < 1e-7


@pytest.mark.parametrize("sim", [simulate, simulate_vector], ids=["simulate", "simulate_vector"])
def test_runs_end_at_t_end(sim):
    """Output times: 0.3 / 1e-5 steps of 1e-5 land on 0.30000000000000004: the last sample is t_end itself, not
    one sample short (simulate) or a SciPy error (simulate_vector), as it did before output_times clamped the last one."""
    r = sim(TippeTop.example1(), 0.3, 0.1, 155.0, 0.3, dt_out=1e-5)
    assert r.t.size == 30001 and r.t[-1] == 0.3


# ------------------------------------------------------------------------- dense output and location
def test_dense_output_reproduces_the_samples_and_rejects_bad_times():
    r = simulate(EX1, 0.3, 0.1, 155.0, 1.0)
    assert r.info["dense"] == "kept"
    np.testing.assert_array_equal(r.at(r.t), r.state)  # the samples are the same interpolant
    assert r.at(0.5).shape == (7,) and r.at([0.1, 0.2]).shape == (7, 2)
    for bad in (-1e-3, 1.0 + 1e-6, math.nan):
        with pytest.raises(ValueError, match="t must lie in the run's interval"):
            r.at(bad)
    with pytest.raises(ValueError, match="quantity must be one of"):
        r.locate("psi")
    with pytest.raises(ValueError, match="direction must be"):
        r.locate("theta", 0.1, 2)
    with pytest.raises(ValueError, match="kind must be"):
        r.extrema("lowest")
    plain = simulate(EX1, 0.3, 0.1, 155.0, 0.1, dense=False)
    assert plain.dense is None and plain.info["dense"] == "not requested"
    with pytest.raises(ValueError, match="no dense output"):
        plain.locate("theta_dot")


def test_dense_output_between_samples_is_what_the_integrator_writes_at_finer_output():
    # Trajectory.at (searchsorted + _dense_many, after the run) against the output the integrator writes while
    # stepping at 10 us (the step sequence does not depend on dt_out); a wrong step lookup or fraction would show
    r = simulate(EX1, 0.3, 0.1, 155.0, 0.5)
    fine = simulate(EX1, 0.3, 0.1, 155.0, 0.5, dt_out=1e-5)
    scale = np.max(np.abs(fine.state), axis=1, keepdims=True)
    assert np.max(np.abs(r.at(fine.t) - fine.state) / scale) < 1e-12


def test_located_extrema_agree_with_an_independent_bisection_and_with_scipy_events():
    from scipy.integrate import solve_ivp

    r = simulate(EX1, 0.3, 0.1, 155.0, 2.0)
    tmax, thmax = r.extrema("max")
    tmin, thmin = r.extrema("min")
    assert tmax.size > 40 and abs(tmax.size - tmin.size) <= 1
    for t in np.concatenate([tmax[::7], tmin[::7]]):  # an independent bisection of theta_dot on the dense output
        assert abs(bisect(lambda s: r.at(s)[2], t - 1e-4, t + 1e-4) - t) < 1e-9
    # a maximum is above, a minimum below every sample within 2 ms of it
    for t, th in zip(tmax, thmax, strict=True):
        near = np.abs(r.t - t) < 2e-3
        assert th >= r.theta[near].max()
    for t, th in zip(tmin, thmin, strict=True):
        near = np.abs(r.t - t) < 2e-3
        assert th <= r.theta[near].min()

    def up(_t, y):
        return y[2]

    up.direction = 1
    sol = solve_ivp(lambda _t, y: rhs(EX1, 0.3, y)[0], (0, 2.0), [0.1, 0, 0, 0, 155.0, 0, 0], method="DOP853",
                    rtol=1e-12, atol=1e-14, events=up)
    assert sol.t_events[0].size == tmin.size
    assert np.max(np.abs(sol.t_events[0] - tmin)) < 1e-7
    assert np.max(np.abs(sol.y_events[0][:, 0] - thmin)) < 1e-9


def test_contact_loss_time_is_the_located_zero_of_g_n():
    with pytest.raises(SimulationError) as exc:
        simulate(EX1, 1.0, 0.1, 155.0, 3.0)
    tr = exc.value.trajectory
    assert tr.dense is not None and tr.dense.t_end == exc.value.t
    assert abs(normal_force(EX1, 1.0, *tr.at(exc.value.t)[[0, 2, 3, 4, 5]])) < 1e-9
    t_gn = tr.locate("normal_force", 0.0, -1)
    assert t_gn.size == 1 and abs(t_gn[0] - exc.value.t) < 1e-12


def test_integrals_are_computed_from_the_states_on_first_access_and_kept():
    """A run's g_n and integrals are computed when first read (not during simulate), equal the
    functions of tippetop.integrals at the samples, and are kept; values given to the constructor
    are kept as given."""
    import tippetop as tt

    tr = simulate(EX1, 0.3, 0.1, 155.0, 0.2, dt_out=0.01)
    names = ("normal_force", "jellett", "routh", "energy", "modified_energy")
    assert not any(n in tr.__dict__ for n in names)
    assert np.array_equal(tr.jellett, tt.jellett(EX1, tr.theta, tr.phi_dot, tr.omega3))
    assert np.array_equal(tr.routh, tt.routh(EX1, tr.theta, tr.omega3))
    assert np.array_equal(tr.energy, tt.energy(EX1, tr.theta, tr.theta_dot, tr.phi_dot, tr.omega3, tr.nu_x, tr.nu_y))
    assert np.array_equal(tr.modified_energy, tt.modified_energy(EX1, tr.theta, tr.theta_dot, tr.phi_dot, tr.omega3))
    assert np.array_equal(tr.normal_force, normal_force(EX1, 0.3, tr.theta, tr.theta_dot, tr.phi_dot, tr.omega3,
                                                        tr.nu_x, tr.nu_y))
    assert tr.jellett is tr.jellett and all(n in tr.__dict__ for n in names)
    given = np.zeros_like(tr.t)
    other = Trajectory(EX1, 0.3, tr.t, tr.theta, tr.phi, tr.theta_dot, tr.phi_dot, tr.omega3, tr.nu_x, tr.nu_y,
                       jellett=given)
    assert other.jellett is given and np.array_equal(other.routh, tr.routh)


def test_a_trajectory_from_states_is_told_its_friction_law():
    """g_n and the integrals of a trajectory built from states are computed later under its law: the
    law has no default (a Coulomb run taken for a viscous one had g_n off by 5e-4), and a name that is
    no law is refused."""
    top = TippeTop.example1()
    run = simulate(top, 0.3, 0.1, 155.0, 0.05, friction="coulomb")
    with pytest.raises(TypeError, match="friction"):
        Trajectory.from_states(top, 0.3, run.t, run.state)
    with pytest.raises(ValueError, match="friction must be one of"):
        Trajectory.from_states(top, 0.3, run.t, run.state, friction="dry")
    again = Trajectory.from_states(top, 0.3, run.t, run.state, friction="coulomb")
    assert np.array_equal(again.normal_force, run.normal_force)
    viscous = Trajectory.from_states(top, 0.3, run.t, run.state, friction="viscous")
    assert not np.array_equal(viscous.normal_force, run.normal_force)
