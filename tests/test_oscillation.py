"""Section 5: (dyn_sys_theta), (METTsection5), the nutational band, inversion times, Fig. 3."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from independent import bisect

import tippetop as tt
from tippetop import oscillation as O
from tippetop.plotting.oscillation import animate_sphere, figure3
from tippetop.validate import ArgumentError
from tippetop.widgets.oscillation import OscillationExplorer

EX1 = tt.TippeTop.example1()
LAM = EX1.lambda_thres * 2.0
BV = tt.boundary_values(EX1, LAM)
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def short_run():
    """Example 1, mu = 0.3, the first 2 s of Fig. 3's run."""
    return tt.simulate(EX1, 0.3, 0.1, 155.0, 2.0)


@pytest.fixture(scope="module")
def fig3():
    return tt.figure3_runs()


# ------------------------------------------------------------------ frozen D: (dyn_sys_theta)
def test_mett_symbolic_certificate():
    from tippetop.symbolic.oscillation import mett_symbolic

    dE_dt, thdd_mett, thdd_paper = mett_symbolic()
    assert sp.simplify(dE_dt) == 0
    assert sp.simplify(thdd_mett - thdd_paper) == 0
    # tippetop.mett_symbolic (the chapter's name) is the same derivation, imported on first call
    assert tt.mett_symbolic() == (dE_dt, thdd_mett, thdd_paper)


def test_g_dz_is_the_derivative_of_g():
    z = np.linspace(-0.9, 0.9, 7)
    h = 1e-6
    fd = (tt.g_of_z(EX1, z + h) - tt.g_of_z(EX1, z - h)) / (2 * h)
    assert np.allclose(fd, tt.g_dz(EX1), rtol=1e-8, atol=0)


@settings(derandomize=True, deadline=None, max_examples=60)
@given(theta=st.floats(0.05, math.pi - 0.05), y=st.floats(-20, 20), w=st.floats(0.05, 0.95))
def test_mett_energy_is_conserved_by_dyn_sys_theta(theta, y, w):
    """dE/dt = E_theta y + E_y y_dot = 0, with E_theta by central differences."""
    D = BV.D1 + w * (BV.D0 - BV.D1)
    thd, ydot = tt.dyn_sys_theta(EX1, theta, y, D, LAM)
    h = 1e-6
    E_th = (tt.mett_energy(EX1, theta + h, y, D, LAM) - tt.mett_energy(EX1, theta - h, y, D, LAM)) / (2 * h)
    E_y = 2 * tt.g_of_z(EX1, math.cos(theta)) * y
    scale = abs(E_th * thd) + abs(E_y * ydot) + 1e-12
    assert abs(E_th * thd + E_y * ydot) <= 1e-6 * scale


def test_closed_orbit_closes_and_conserves_energy():
    D = BV.D1 + 0.5 * (BV.D0 - BV.D1)
    zm = float(tt.z_min(EX1, D, LAM))
    E = float(tt.potential(EX1, zm, D, LAM)) * (1 + 1e-3)
    o = tt.closed_orbit(EX1, D, LAM, E)
    assert o.period > 0
    assert abs(o.theta[-1] - o.theta[0]) < 1e-9 and abs(o.y[-1]) < 1e-6
    assert o.theta.min() >= o.theta_minus - 1e-9 and o.theta.max() <= o.theta_plus + 1e-9
    assert o.theta.max() > o.theta_plus - 1e-6  # it reaches the other turning angle
    Es = tt.mett_energy(EX1, o.theta, o.y, D, LAM)
    assert np.max(np.abs(Es - E)) <= 1e-10 * E


def test_closed_orbit_below_minimum_raises():
    D = BV.D1 + 0.5 * (BV.D0 - BV.D1)
    vmin = float(tt.potential(EX1, tt.z_min(EX1, D, LAM), D, LAM))
    with pytest.raises(ValueError, match="E_tilde > V"):
        tt.closed_orbit(EX1, D, LAM, vmin * (1 - 1e-6))


@pytest.mark.parametrize("theta", [0.0, math.pi, -0.1, 4.0, float("nan")])
def test_dyn_sys_theta_rejects_bad_theta(theta):
    with pytest.raises(ValueError, match=r"theta must be finite real number\(s\) in \(0, 3.14159\)"):
        tt.dyn_sys_theta(EX1, theta, 0.0, 0.0, LAM)


# ------------------------------------------------------------------ along a run
def test_mett_residual_is_round_off(short_run):
    r = tt.relative_mett_residual(short_run)
    assert np.all(np.abs(r) <= 64 * EPS / np.sin(short_run.theta) ** 2)


def test_theta_is_inside_its_band(short_run):
    th_m, th_p = tt.nutational_band(short_run)
    assert np.all(th_m <= th_p)
    assert tt.band_violation(short_run, (th_m, th_p)) < 1e-9


def test_band_of_a_perturbed_run_is_rejected(short_run):
    """A state below the bottom of the potential is not a METT state: a clear error, not NaN."""
    bad = tt.Trajectory.from_states(EX1, 0.3, short_run.t[:3], short_run.state[:, :3], friction="viscous")
    object.__setattr__(bad, "modified_energy", bad.modified_energy * 0.5)
    with pytest.raises(ValueError, match="not a state of the METT"):
        tt.nutational_band(bad)


def test_sign_changes_are_the_located_zeros_and_sampling_agrees_where_it_resolves(short_run):
    # located zeros of theta_dot; on the first 2 s, where consecutive zeros are > 10 samples apart,
    # the count of sign changes between samples (an independent reading) is the same
    z = tt.theta_dot_zeros(short_run)
    assert tt.theta_dot_sign_changes(short_run) == z.size > 50
    assert np.diff(z).min() > 10e-3
    sgn = np.sign(short_run.theta_dot[1:])  # theta_dot(0) = 0 exactly is not a change
    assert np.count_nonzero(sgn[1:] != sgn[:-1]) == z.size
    assert np.max(np.abs(short_run.at(z)[2])) < 1e-6  # theta_dot vanishes there



def _g_n_of_the_centre_of_mass(run, t, h=1e-5):
    """g_n from the vertical motion of the centre of mass alone, m z'' = g_n - m g with
    z = R (1 - alpha cos theta), theta'' a central difference of theta_dot on the dense output: the
    friction law does not enter."""
    top, y = run.top, run.at(t)
    thdd = (run.at(t + h)[2] - run.at(t - h)[2]) / (2 * h)
    return top.m * (top.g + top.R * top.alpha * (np.sin(y[0]) * thdd + np.cos(y[0]) * y[2] ** 2))


def test_states_at_keeps_the_runs_friction_law_and_dense_output():
    """On a Coulomb run that glides and rolls in turn, the located states have the run's law, so their
    g_n is the centre of mass's (to the differencing error); the viscous law's g_n at the same states
    is not. At sample times they are the run's own samples."""
    run = tt.simulate(EX1, 0.01, 0.1, 40.0, 1.5, friction="coulomb")
    assert {p[2] for p in run.info["phases"]} == {"gliding", "rolling"}
    t = np.linspace(0.013, 1.487, 25)
    at = tt.states_at(run, t)
    assert at.friction == "coulomb" and at.mu == run.mu and at.dense is run.dense and at.info == run.info
    ref = _g_n_of_the_centre_of_mass(run, t)
    assert np.max(np.abs(at.normal_force / ref - 1)) < 1e-6
    viscous = tt.normal_force(EX1, run.mu, at.theta, at.theta_dot, at.phi_dot, at.omega3, at.nu_x, at.nu_y)
    assert np.max(np.abs(viscous / ref - 1)) > 1e-4
    k = np.arange(10, run.t.size - 10, 97)
    on_samples = tt.states_at(run, run.t[k])
    assert np.allclose(on_samples.normal_force, run.normal_force[k], rtol=1e-12, atol=0)
    assert np.allclose(on_samples.at(run.t[k]), run.state[:, k], rtol=1e-12, atol=1e-15)

def test_inversion_times_of_figure3a(fig3):
    ex1, _ = fig3
    it = tt.inversion_times(ex1)
    assert 0 < it.t_min < it.t_D0 < it.t_half < it.t_inverted
    # the crossings are where theta (and D) take their values, on the dense output
    assert ex1.at(it.t_inverted)[0] == pytest.approx(math.pi - 0.1, abs=1e-12)
    assert ex1.at(it.t_half)[0] == pytest.approx(math.pi / 2, abs=1e-12)
    y = ex1.at(it.t_D0)
    assert float(tt.routh(EX1, y[0], y[4])) == pytest.approx(tt.boundary_values(EX1, ex1.jellett[0]).D0, rel=1e-13)
    i = np.searchsorted(ex1.t, it.t_inverted)
    assert ex1.theta[i - 1] < math.pi - 0.1 <= ex1.theta[i]
    assert np.all(ex1.theta[ex1.t < it.t_inverted - 1e-3] < math.pi - 0.1)
    # the located lowest theta before the rise is not above any sampled theta there
    before = ex1.t <= it.t_half
    assert it.theta_min <= ex1.theta[before].min()
    # it is a minimum of the interpolant: an independent bisection of theta_dot finds the same time
    t_b = bisect(lambda t: ex1.at(t)[2], it.t_min - 2e-4, it.t_min + 2e-4)
    assert abs(t_b - it.t_min) < 1e-9
    assert ex1.at(it.t_min - 1e-5)[0] > it.theta_min < ex1.at(it.t_min + 1e-5)[0]
    assert ex1.routh[0] > tt.boundary_values(EX1, ex1.jellett[0]).D0  # D starts above D0


def test_inversion_times_agree_with_a_tight_scipy_run_with_events():
    # independent code path: SciPy's solve_ivp (DOP853, rtol 1e-12) with the plain-Python rhs and its own events
    from scipy.integrate import solve_ivp

    tr = tt.simulate(EX1, 0.3, 0.1, 155.0, 7.0)
    it = tt.inversion_times(tr)

    def f(_t, y):
        return tt.rhs(EX1, 0.3, y)[0]

    def lows(_t, y):
        return y[2]

    def half(_t, y):
        return y[0] - math.pi / 2

    def inv(_t, y):
        return y[0] - (math.pi - 0.1)

    lows.direction, half.direction, inv.direction = 1, 1, 1
    sol = solve_ivp(f, (0, 7.0), [0.1, 0, 0, 0, 155.0, 0, 0], method="DOP853", rtol=1e-12, atol=1e-14,
                    events=(lows, half, inv))
    assert abs(sol.t_events[1][0] - it.t_half) < 1e-6
    assert abs(sol.t_events[2][0] - it.t_inverted) < 1e-6
    t_lows, y_lows = sol.t_events[0], sol.y_events[0]
    keep = t_lows < sol.t_events[1][0]
    j = int(np.argmin(y_lows[keep, 0]))
    assert abs(t_lows[keep][j] - it.t_min) < 1e-6
    assert abs(y_lows[keep][j, 0] - it.theta_min) < 1e-6 * 1e-1
    # and the located minima before the rise are SciPy's, one for one
    lo = tr.extrema("min", (0.0, it.t_half))[0]
    assert lo.size == np.count_nonzero(keep)
    assert np.max(np.abs(lo - t_lows[keep])) < 1e-6


def test_inversion_times_rejects_a_run_that_has_not_inverted(short_run):
    with pytest.raises(ValueError, match="the run does not invert"):
        tt.inversion_times(short_run)


@pytest.mark.parametrize("margin", [0.0, -0.1, math.pi / 2, float("nan")])
def test_bad_margin(short_run, margin):
    with pytest.raises(ValueError, match="margin must be a finite real number"):
        tt.inversion_times(short_run, margin)


def test_simulate_until_inverted_matches_one_long_run(fig3):
    """The crossing of pi - margin is a terminal event; the run returned is one integration from 0 to
    the end of the next whole chunk after it, so it is the 12 s Fig. 3 run itself up to there."""
    ex1, _ = fig3
    tr = tt.simulate_until_inverted(EX1, 0.3, 0.1, 155.0, chunk=2.0)
    t_cross = ex1.locate("theta", math.pi - 0.1, 1)[0]
    assert tr.t[-1] == (math.ceil(t_cross / 2.0) + 1) * 2.0
    n = tr.t.size - 1  # the last sample ends a step that the 12 s run did not end there
    np.testing.assert_array_equal(tr.t[:n], ex1.t[:n])
    assert np.max(np.abs(tr.state[:, :n] - ex1.state[:, :n])) <= 1e-12
    assert tt.inversion_times(tr).t_inverted == pytest.approx(tt.inversion_times(ex1).t_inverted, abs=1e-9)
    assert tr.dense is not None and tr.dense.t_end == tr.t[-1]
    assert tt.inversion_times(tr).t_min == pytest.approx(tt.inversion_times(ex1).t_min, abs=1e-9)


def test_simulate_until_inverted_raises_when_not_inverted():
    with pytest.raises(ValueError, match="does not invert by t_max"):
        tt.simulate_until_inverted(EX1, 0.3, 0.1, 155.0, t_max=1.0, chunk=0.5)


def test_loss_of_contact_is_recorded_in_a_scan():
    rows = tt.inversion_scan(EX1, [0.3, 0.6], 155.0)
    assert rows[0].times is not None and rows[0].lost_contact_at is None
    assert rows[1].times is None and rows[1].lost_contact_at > 0
    assert rows[0].lam_ratio == pytest.approx(rows[1].lam_ratio)


def test_loss_of_contact_time_and_theta_agree_with_the_vector_form():
    """The scan's (t, theta) at a loss of contact are one located state: both agree with SciPy's event
    location on the independent vector form (no Euler angles), far closer than the last 2 ms output
    sample's theta, which the scan once paired with the located time."""
    from scipy.integrate import solve_ivp

    from tippetop import vector_model as vm

    mu = 0.5
    row = tt.inversion_scan(EX1, mu, 155.0)[0]
    assert row.times is None and row.outcome == "loss of contact"

    def f(_t, y):
        return vm.vector_rhs(EX1, mu, y)[0]

    def gn(_t, y):
        return vm.vector_rhs(EX1, mu, y)[1]

    gn.terminal, gn.direction = True, -1
    y0 = vm.vector_state_from_euler(EX1, 0.1, 0.0, 0.0, 0.0, 155.0, 0.0, 0.0)
    sol = solve_ivp(f, (0.0, 10.0), y0, method="DOP853", rtol=1e-10, atol=1e-12, events=(gn,))
    t_ref, e3 = float(sol.t_events[0][0]), sol.y_events[0][0][:3]
    theta_ref = math.atan2(math.hypot(e3[0], e3[1]), e3[2])
    assert row.lost_contact_at == pytest.approx(t_ref, abs=1e-7)
    assert row.theta_at_loss == pytest.approx(theta_ref, abs=1e-6)
    # the pairing this replaces: theta of the last output sample before the loss is off by more than 1e-3 rad
    try:
        tt.simulate(EX1, mu, 0.1, 155.0, 10.0, rtol=1e-8, atol=1e-10, dt_out=2e-3, dense=False)
    except tt.SimulationError as exc:
        assert abs(float(exc.trajectory.theta[-1]) - theta_ref) > 1e-3
    else:
        pytest.fail("the mu = 0.5 run should lose contact")


def test_omega3_for_lambda_round_trip():
    w = tt.omega3_for_lambda(EX1, LAM, 0.1)
    assert float(tt.jellett(EX1, 0.1, 0.0, w)) == pytest.approx(LAM, rel=1e-14)
    with pytest.raises(ValueError, match=r"cos\(theta0\) > alpha"):
        tt.omega3_for_lambda(EX1, LAM, 1.3)
    # a negative lambda is a top spun the other way: omega3(0) < 0, the same Jellett integral's sign
    w_neg = tt.omega3_for_lambda(EX1, -LAM, 0.1)
    assert w_neg < 0 and float(tt.jellett(EX1, 0.1, 0.0, w_neg)) == pytest.approx(-LAM, rel=1e-14)
    with pytest.raises(ValueError, match="lam must be a finite real number"):
        tt.omega3_for_lambda(EX1, float("nan"), 0.1)


# ------------------------------------------------------------------ synthetic runs, g(z) of Section 5
# Duck-typed runs (the arrays a Trajectory carries) with a lambda that drifts from sample to sample, so that
# the homogeneity shortcut of _potential_per_sample is exercised, against tippetop.potential called sample by
# sample with each sample's own lambda; and the symbolic g(z) of Section 5 against (MErTT3) with the
# rational sigma.
def _run(n=9, drift=1e-3):
    lam0 = 2.0 * EX1.lambda_thres
    bv = tt.boundary_values(EX1, lam0)
    theta = np.linspace(0.3, 2.8, n)
    lam = lam0 * (1 + drift * np.linspace(-1, 1, n) ** 2)  # lam[0] = lam0 (1 + drift)
    D = bv.D1 + np.linspace(0.2, 0.8, n) * (bv.D0 - bv.D1)
    theta_dot = np.linspace(-3.0, 4.0, n)
    z = np.cos(theta)
    E = np.array([float(tt.g_of_z(EX1, zi) * td**2 + tt.potential(EX1, zi, Di, li))
                  for zi, td, Di, li in zip(z, theta_dot, D, lam)])
    return SimpleNamespace(top=EX1, t=np.linspace(0, 1, n), theta=theta, theta_dot=theta_dot, routh=D,
                           jellett=lam, modified_energy=E)


def test_potential_per_sample_is_V_with_each_samples_lambda():
    run = _run()
    z = np.cos(run.theta)
    ref = [float(tt.potential(EX1, zi, Di, li)) for zi, Di, li in zip(z, run.routh, run.jellett)]
    assert np.allclose(O._potential_per_sample(EX1, z, run), ref, rtol=1e-13, atol=0)


def test_relative_mett_residual_with_and_without_the_samples_lambda():
    """E~ built from each sample's lambda: the default residual is round-off; with lambda frozen at
    its t = 0 value it is the drift's effect, V(lam0) - V(lam_i), computed here sample by sample."""
    run = _run()
    assert np.max(np.abs(tt.relative_mett_residual(run))) < 1e-13
    z = np.cos(run.theta)
    lam0 = run.jellett[0]
    expected = [(float(tt.potential(EX1, zi, Di, lam0)) - float(tt.potential(EX1, zi, Di, li))) / Ei
                for zi, Di, li, Ei in zip(z, run.routh, run.jellett, run.modified_energy)]
    got = tt.relative_mett_residual(run, lam_per_sample=False)
    assert np.allclose(got, expected, rtol=1e-6, atol=1e-15)
    assert np.max(np.abs(got)) > 1e-6  # the drift is visible, so the two modes differ


def test_run_lambda_is_lambda_over_the_threshold():
    run = SimpleNamespace(top=EX1, jellett=np.array([3.0, 3.1]) * EX1.lambda_thres)
    assert tt.run_lambda(run) == pytest.approx(3.0, rel=1e-15)


def test_g_rational_symbolic_agrees_with_the_general_g():
    """Section 5's g(z) is (MErTT3)'s g(z) with sigma = (1 - gamma)/(gamma + alpha^2 - 1), and g' = -I3 sigma alpha."""
    g_general, g_paper, dg_gap = O.g_rational_symbolic()
    assert sp.simplify(g_general - g_paper) == 0
    assert sp.simplify(dg_gap) == 0
    # and the general g is the library's numerical g_of_z (another code path) at a rational top
    (z,) = [s for s in g_general.free_symbols if s.name == "z"]
    syms = {s.name: s for s in g_general.free_symbols}
    val = g_general.subs({syms["I_3"]: EX1.I3, syms["alpha"]: EX1.alpha, syms["gamma"]: EX1.gamma, z: 0.37})
    assert float(val) == pytest.approx(float(tt.g_of_z(EX1, 0.37)), rel=1e-12)


def test_g_dz_is_the_slope_of_g():
    z = np.array([-0.5, 0.5])
    g = tt.g_of_z(EX1, z)
    assert tt.g_dz(EX1) == pytest.approx(float(g[1] - g[0]), rel=1e-12)


# ------------------------------------------------------------------ figures and widget
def test_figure3_has_four_labelled_panels(fig3):
    fig = figure3(fig3)
    axes = fig.get_axes()
    assert len(axes) == 4
    assert [ax.get_title(loc="left")[0] for ax in axes] == list("abcd")
    assert axes[0].get_xlabel() == "t (s)" and axes[1].get_ylabel().startswith(r"$\dot\theta$")
    assert tt.figure3 is figure3


#: what figure3 draws from each run: t, theta, theta_dot, and mu, omega3[0] in the panel titles
FIGURE3_READS = ("t", "theta", "theta_dot", "omega3", "mu")


def _only(run, fields):
    """A stand-in for ``run`` with only ``fields`` (a run of some other class, as far as figure3 can tell)."""
    return SimpleNamespace(**{k: getattr(run, k) for k in fields})


def test_figure3_takes_any_runs_with_the_fields_it_reads(short_run):
    fig = figure3([_only(short_run, FIGURE3_READS), short_run])
    assert [ax.get_title(loc="left")[0] for ax in fig.get_axes()] == list("abcd")


@pytest.mark.parametrize("runs", [None, 5, "ab", (1,), "run", ()], ids=repr)
def test_figure3_refuses_what_is_not_a_pair(runs):
    with pytest.raises(ArgumentError, match=r"^runs must be a pair of runs \(Example 1's, Cohen's\)") as info:
        figure3(runs)
    assert f"; got runs={runs!r}" in str(info.value) and isinstance(info.value, ValueError)


def test_figure3_refuses_a_pair_of_non_runs_by_the_element():
    with pytest.raises(ArgumentError, match=r"^runs\[0\] must be a run with the fields t, theta, theta_dot, omega3, "
                                            r"mu; got runs\[0\]=1; int has no t, theta, theta_dot, omega3, mu$"):
        figure3((1, 2))


@pytest.mark.parametrize("missing", FIGURE3_READS)
def test_figure3_refuses_a_run_lacking_a_field_it_reads(short_run, missing):
    lacking = _only(short_run, [k for k in FIGURE3_READS if k != missing])
    with pytest.raises(ArgumentError, match=rf"^runs\[1\] must be a run with the fields .*; got runs\[1\]=namespace\(.*"
                                            rf"; SimpleNamespace has no {missing}$") as info:
        figure3((short_run, lacking))
    assert info.value.name == "runs[1]"


def test_animation_is_self_contained_html(short_run):
    band = tt.nutational_band(short_run)
    html = animate_sphere(short_run, band, frames=3, dpi=30, size=2.0)
    assert html.count("data:image/jpeg;base64") == 3
    assert "http" not in html and "fa fa-" not in html  # no network request, not even for icons
    assert html.count("<img alt=") == 1
    with pytest.raises(ValueError, match="frames must be an integer"):
        animate_sphere(short_run, band, frames=1)


def test_explorer_reruns_and_validates(short_run):
    e = OscillationExplorer(mu=0.3, omega3_0=155.0, theta0=0.1, t_end=1.0)
    assert e.last is not None and e.last.t[-1] == pytest.approx(1.0)
    e.update(mu=0.5)
    assert e.last.mu == 0.5
    with pytest.raises(ValueError, match=r"theta0 must be a finite real number in \(0, 1.2661\); got theta0=1.3; theta0 < arccos\(alpha\)"):
        e.draw(mu=0.3, omega3_0=155.0, theta0=1.3)
    with pytest.raises(ValueError, match=r"mu must be a finite real number in \[0, 1e\+06\]"):
        e.draw(mu=-0.1, omega3_0=155.0, theta0=0.1)
    with pytest.raises(ValueError, match="unknown control"):
        e.update(lam=1.0)


def test_explorer_stores_its_run_without_computing_its_normal_force():
    """A slider move stores the new run in the run cache, which measures the run's bytes: measuring
    leaves the fields computed on first access (g_n, the energy) uncomputed, and counts one once it is
    read."""
    from tippetop.cache import nbytes

    e = OscillationExplorer(mu=0.3, omega3_0=155.0, theta0=0.1, t_end=1.0)
    e.update(mu=0.45)
    run = e.last
    assert "normal_force" not in vars(run) and "energy" not in vars(run)
    before = nbytes(run)
    assert nbytes(run) == before and "normal_force" not in vars(run)
    gn = run.normal_force
    assert gn.shape == run.t.shape and nbytes(run) == before + gn.nbytes + 64


def test_explorer_uses_its_seed_without_simulating(short_run):
    e = OscillationExplorer(mu=0.3, omega3_0=155.0, theta0=0.1, seed=short_run)
    assert e.last is short_run


def test_explorer_refuses_a_seed_that_is_not_a_run_by_the_fields_it_lacks(short_run):
    """The seed is checked for what the explorer reads (start values, band, inversion times); a stand-in
    with all of it but the dense-output methods is refused by the name seed, with those methods."""
    with pytest.raises(ArgumentError, match=r"^seed must be None or a run with the fields top, mu, t, theta, "
                       r"omega3, jellett, routh, modified_energy and the dense-output methods at, locate, extrema "
                       r"\(a Trajectory of tippetop.simulate\); "
                       r"got seed='run'; str has no top, mu, t, theta, omega3, jellett, routh, modified_energy, "
                       r"at, locate, extrema$") as info:
        OscillationExplorer(seed="run")
    assert info.value.name == "seed"
    fields = ("top", "mu", "t", "theta", "omega3", "jellett", "routh", "modified_energy")
    stand_in = SimpleNamespace(**{k: getattr(short_run, k) for k in fields})
    with pytest.raises(ArgumentError, match=r"; got seed=namespace\(.*; SimpleNamespace has no at, locate, extrema$"):
        OscillationExplorer(seed=stand_in)
    with pytest.raises(ValueError, match="^seed must be a run of the explorer's top$"):
        OscillationExplorer(tt.TippeTop.cohen(), seed=short_run)


def test_band_crossing_fraction_and_bad_edges(fig3):
    ex1, _ = fig3
    band = tt.nutational_band(ex1)
    rows = tt.band_crossing(ex1, band, [1.0, 2.0, 100.0, 200.0])
    assert 1.0 < rows[0][0] < 1.5 and rows[0][3] > 10
    assert rows[2] == (None, None, None, 0)  # no half-nutation after the run's end
    with pytest.raises(ValueError, match="edges must be an increasing"):
        tt.band_crossing(ex1, band, [2.0, 1.0])
