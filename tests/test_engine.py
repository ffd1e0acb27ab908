"""tippetop.engine, the tippe top in MuJoCo (issue 17): the MJCF against the compiled MjModel, the
initial state against the library's integrals, agreement with the paper's equations at mu = 0,
Jellett's integral under Coulomb friction, convergence on a published top (Leine and Glocker's) and
its agreement with the library's Coulomb law, the inversion time's resolution, and bad input.

Every number MuJoCo contributes here is read from MuJoCo's own data (MjModel, MjData and its
functions), not from the conversion code under test."""

import math

import mujoco
import numpy as np
import pytest

import tippetop
from tippetop import SimulationError, TippeTop
from tippetop.dynamics import RunSettings, Start
from tippetop.engine import CONVERGED, ContactSettings, initial_state, mjcf, paper_state, simulate_mujoco
from tippetop.integrals import energy, jellett
from tippetop.validate import ArgumentError

EX1 = TippeTop.example1()
COHEN = TippeTop.cohen()
ODD = TippeTop(m=0.05, R=0.03, alpha=0.45, I1=1.7e-5, I3=2.1e-5, g=9.7)  # no preset, g not 9.81


def _compiled(top, mu, **kw):
    model = mujoco.MjModel.from_xml_string(mjcf(top, mu, **kw))
    return model, mujoco.MjData(model)


# ------------------------------------------------------------------------------ the MJCF model
@pytest.mark.parametrize("top", [EX1, COHEN, ODD], ids=["example1", "cohen", "odd"])
def test_mjcf_round_trips_mass_inertia_and_centre_of_mass(top):
    model, data = _compiled(top, 0.3)
    body = model.body("top").id
    sphere = model.geom("sphere")
    assert mujoco.mj_getTotalmass(model) == pytest.approx(top.m, rel=1e-14)
    # principal moments in the inertial frame, whose z axis must be the body's symmetry axis
    assert sorted(model.body_inertia[body]) == pytest.approx(sorted([top.I1, top.I1, top.I3]), rel=1e-12)
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, model.body_iquat[body])
    rot = rot.reshape(3, 3)
    inertia_body = rot @ np.diag(model.body_inertia[body]) @ rot.T
    np.testing.assert_allclose(inertia_body, np.diag([top.I1, top.I1, top.I3]), rtol=0, atol=1e-12 * top.I3)
    assert sphere.size[0] == pytest.approx(top.R, rel=1e-15)
    np.testing.assert_allclose(model.opt.gravity, [0, 0, -top.g], rtol=1e-15)
    # placed by the converted initial state: O - CM = alpha R 3-hat and the lowest point on the plane
    theta = 0.7
    data.qpos[:], data.qvel[:] = initial_state(top, theta, 100.0)
    mujoco.mj_forward(model, data)
    e3 = np.array([math.sin(theta), 0.0, math.cos(theta)])
    np.testing.assert_allclose(data.geom_xpos[sphere.id] - data.xipos[body], top.alpha * top.R * e3, atol=1e-15)
    np.testing.assert_allclose(data.subtree_com[0], data.xipos[body], atol=1e-15)
    assert data.geom_xpos[sphere.id][2] - top.R == pytest.approx(0.0, abs=1e-15)
    assert data.ncon == 1
    assert model.pair_friction[0][:2] == pytest.approx([0.3, 0.3])
    assert model.pair_dim[0] == 3
    assert _compiled(top, 0.0)[0].pair_dim[0] == 1  # frictionless: normal force only


def test_mjcf_writes_the_stated_settings():
    model, _ = _compiled(EX1, 0.3, timestep=2e-5, solref=(1e-4, 0.8), solreffriction=(3e-4, 1.2), cone="pyramidal",
                         solver="CG", integrator="Euler")
    assert model.opt.timestep == 2e-5
    np.testing.assert_allclose(model.pair_solref[0], [1e-4, 0.8])
    np.testing.assert_allclose(model.pair_solreffriction[0], [3e-4, 1.2])
    assert model.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
    assert model.opt.solver == mujoco.mjtSolver.mjSOL_CG
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    default, _ = _compiled(EX1, 0.3)
    np.testing.assert_allclose(default.pair_solref[0], [2 * CONVERGED["timestep"], 1.0])
    np.testing.assert_allclose(default.pair_solreffriction[0], [2 * CONVERGED["timestep"], 1.0])
    np.testing.assert_allclose(default.pair_solimp[0], [0.9999, 0.9999, 0.001, 0.5, 2.0])
    assert default.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert default.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4


# ------------------------------------------------------------------------- the initial state
STATES = [  # theta0, omega3_0, theta_dot0, phi_dot0, nu_x0, nu_y0
    (0.1, 155.0, 0.0, 0.0, 0.0, 0.0),
    (0.1, 155.0, 1.3, -4.0, 0.2, -0.1),
    (1.9, -60.0, -2.0, 7.0, -0.05, 0.3),
    (3.0, 20.0, 0.5, 30.0, 0.0, 0.4),
]


@pytest.mark.parametrize("top", [EX1, ODD], ids=["example1", "odd"])
@pytest.mark.parametrize("state", STATES)
def test_converted_state_has_the_librarys_lambda_energy_and_contact_velocity(top, state):
    """lambda = -L.a, E (kinetic + m g z_CM) and v_A from MuJoCo's own kinematics of (qpos, qvel)."""
    th, w3, thd, phd, nx, ny = state
    model, data = _compiled(top, 0.3)
    data.qpos[:], data.qvel[:] = initial_state(top, th, w3, thd, phd, nx, ny)
    mujoco.mj_forward(model, data)
    body, sphere = model.body("top").id, model.geom("sphere").id
    vel = np.empty(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, body, vel, 0)  # world frame, at CM
    omega = vel[:3]
    rot = data.ximat[body].reshape(3, 3)
    L = rot @ (model.body_inertia[body] * (rot.T @ omega))
    a = data.geom_xpos[sphere] - data.xipos[body] - np.array([0, 0, top.R])  # CM -> lowest point A
    lam_mj = -L @ a
    lam_lib = float(jellett(top, th, phd, w3))
    assert lam_mj == pytest.approx(lam_lib, rel=1e-12, abs=1e-15 * top.R * top.I3 * abs(w3))
    E_mj = data.energy[0] + data.energy[1]
    assert E_mj == pytest.approx(float(energy(top, th, thd, phd, w3, nx, ny)), rel=1e-12)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_GEOM, sphere, vel, 0)  # at O
    v_A = vel[3:] + np.cross(vel[:3], [0.0, 0.0, -top.R])
    np.testing.assert_allclose(v_A, [nx, ny, 0.0], rtol=0, atol=1e-13)
    # and the way back to the paper's variables (phi = 0 here, so x-hat, y-hat = X, Y)
    back = paper_state(top, data.qpos, data.qvel)
    for name, value in zip(("theta", "theta_dot", "phi_dot", "omega3", "nu_x", "nu_y"), (th, thd, phd, w3, nx, ny)):
        assert back[name][0] == pytest.approx(value, rel=1e-12, abs=1e-12), name


# ------------------------------------------------------------------------------ the dynamics
@pytest.fixture(scope="module")
def frictionless():
    return simulate_mujoco(EX1, 0.0, 0.1, 155.0, 2.0)


def test_frictionless_theta_agrees_with_the_papers_equations(frictionless):
    """mu = 0, Fig. 3's start (quadplot): MuJoCo against simulate's (ddth3)-(nu_y3), 2 s, 1e-7 rad
    (measured 2.1e-9 at the default timestep 5e-5 s, 9.5e-10 at half of it; with the body frame at
    the centre of mass it was 1.4e-7; benchmarks/converge_engine.py)."""
    ref = tippetop.simulate(EX1, 0.0, 0.1, 155.0, 2.0)
    np.testing.assert_array_equal(frictionless.t, ref.t)
    assert np.max(np.abs(frictionless.theta - ref.theta)) < 1e-7
    assert np.max(np.abs(frictionless.omega3 - ref.omega3)) < 1e-9 * 155.0  # mu = 0: omega3 is constant
    # the soft contact carries the paper's normal force (equ_for_g_n) once the first-step transient is over
    late = frictionless.t >= 0.01
    np.testing.assert_allclose(frictionless.normal_force[late], ref.normal_force[late], rtol=1e-3)
    assert np.max(frictionless.gliding_speed) > 0.1  # without friction the top glides


@pytest.fixture(scope="module")
def coulomb_fig3():
    return simulate_mujoco(EX1, 0.3, 0.1, 155.0, 12.0, dt_out=1e-2)


def test_jellett_is_conserved_under_coulomb_friction(coulomb_fig3):
    """mu = 0.3, Fig. 3's start, 12 s: max |lambda(t) - lambda(0)| / lambda(0) < 1e-6 (relative)."""
    lam = coulomb_fig3.jellett
    assert lam[0] == pytest.approx(float(jellett(EX1, 0.1, 0.0, 155.0)), rel=1e-12)
    assert np.max(np.abs(lam / lam[0] - 1)) < 1e-6
    # the top rolls the whole run, so no energy is lost (measured 3.5e-9 relative; MuJoCo's energy leaves
    # out what the soft contact stores); a slipping contact lost 4.9e-3 in 2.5 s (the Leine-Glocker top)
    E = coulomb_fig3.energy
    assert np.max(np.abs(E / E[0] - 1)) < 1e-7


def test_coulomb_from_a_rolling_start_keeps_rolling():
    """mu = 0.3 from Fig. 3's start (v_A = 0): the friction that rolling needs stays far below
    mu g_n, so MuJoCo's top rolls, and theta follows the library's purely rolling top
    (simulate_rolling, vector form) within 1e-6 rad over 2 s (measured 6.8e-8 over 12 s at timesteps
    5e-5 and 2.5e-5 s; with the body frame at the centre of mass the contact crept and it was 4.7e-4)."""
    run = simulate_mujoco(EX1, 0.3, 0.1, 155.0, 2.0)
    roll = tippetop.simulate_rolling(EX1, 0.1, 155.0, 2.0)
    assert np.max(np.abs(run.theta - roll.theta)) < 1e-6
    touching = run.normal_force > 0  # 0 where the sphere is momentarily <= 1e-11 m above the plane
    assert np.mean(touching) > 0.99
    assert np.max(run.friction_force[touching] / run.normal_force[touching]) < 0.3 / 5
    assert np.max(run.gliding_speed) < 1e-7  # measured 4.6e-9 m/s


def test_jellett_is_conserved_while_the_top_glides():
    """A start gliding at 0.3 m/s: Coulomb friction stops the gliding within 0.1 s, lambda stays."""
    run = simulate_mujoco(EX1, 0.3, 0.1, 155.0, 1.0, nu_y0=0.3)
    assert run.gliding_speed[0] == pytest.approx(0.3, rel=1e-12)
    assert np.max(run.gliding_speed[run.t >= 0.1]) < 1e-3
    assert np.max(np.abs(run.jellett / run.jellett[0] - 1)) < 1e-6


def test_inversion_time_is_the_first_step_past_pi_over_2():
    """A slowly spinning top tipped over from theta = 1.4 rad at 20 rad/s: inversion_time is MuJoCo's
    first step with theta >= pi/2, the same whether every step is recorded or only every 1 ms."""
    kw = {"theta_dot0": 20.0, "timestep": 1e-4}
    coarse = simulate_mujoco(EX1, 0.0, 1.4, 5.0, 0.02, **kw)
    fine = simulate_mujoco(EX1, 0.0, 1.4, 5.0, 0.02, dt_out=1e-4, **kw)
    first = fine.t[np.argmax(fine.theta >= math.pi / 2)]
    assert fine.theta[0] < math.pi / 2 <= fine.theta[-1]
    assert coarse.inversion_time == fine.inversion_time == pytest.approx(first, abs=1e-12)
    np.testing.assert_array_equal(coarse.theta, fine.theta[::10])  # the replay does not change the run
    assert simulate_mujoco(EX1, 0.0, 0.1, 155.0, 0.01).inversion_time is None


def test_an_unstable_step_raises_instead_of_resetting():
    """MuJoCo flags a bad acceleration (mjWARN_BADQACC) and resets the state; the run must stop instead.
    Starts that would blow up are refused up front (test_too_fast_a_start_is_refused_up_front), so the
    flag is set by hand on MuJoCo's own data."""
    from tippetop.engine import _check_warnings

    _, data = _compiled(EX1, 0.3)
    _check_warnings(mujoco, data, 0.0)  # no warning: nothing raised
    data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number = 1
    with pytest.raises(SimulationError, match="mjWARN_BADQACC"):
        _check_warnings(mujoco, data, 0.5)


# ------------------------------------------------------- a published top that slides, then rolls
LG = TippeTop.leine_glocker()
LG_START = Start.spun_in_place(LG, 0.1, 180.0 * math.cos(0.1), 0.0, 180.0)  # omega = 180 z-hat, CM at rest


def test_leine_glocker_preset_is_the_published_top():
    assert (LG.m, LG.R, LG.alpha, LG.I1, LG.I3) == (0.006, 0.015, 0.2, 8e-7, 7e-7)
    assert LG.gamma == pytest.approx(8 / 7) and LG.can_invert and not LG.is_rational
    assert LG.I3 <= 2 * LG.I1  # a rigid body's principal moments


@pytest.fixture(scope="module")
def leine_glocker_runs():
    kw = {"t_end": 5.0, "dt_out": 1e-2, "solref": (CONVERGED["tau"], 1.0)}
    return {dt: simulate_mujoco(LG, 0.3, **LG_START.kwargs(), timestep=dt, **kw) for dt in (5e-5, 2.5e-5)}


def test_leine_glocker_top_converges_as_the_timestep_halves(leine_glocker_runs):
    """The top of Leine & Glocker at mu = 0.3, spun at 180 rad/s with CM at rest, 5 s: it glides, passes
    pi/2 near 0.75 s, stops gliding near 1.05 s and rolls near theta = 2.37 rad. theta(t) at timesteps
    5e-5 and 2.5e-5 s (contact time constant 1e-4 s in both) agrees within 1.5e-2 rad over 5 s and
    4e-3 rad once the top rolls (measured 8.2e-3 and 2.7e-3; halving again, to 1.25e-5 s, gives
    1.3e-3 and 4.8e-4, benchmarks/converge_engine.py). With the body frame at the centre of mass
    (the engine before this was found) the soft contact slipped while rolling, the top kept rising
    and the two timesteps differed by 0.09 rad at 5 s."""
    a, b = leine_glocker_runs[5e-5], leine_glocker_runs[2.5e-5]
    d = np.abs(a.theta - b.theta)
    assert np.max(d) < 1.5e-2
    assert np.max(d[a.t >= 1.5]) < 4e-3
    for run in (a, b):
        assert run.inversion_time == pytest.approx(0.75, abs=0.01)
        rolls = run.t >= 1.5
        assert np.max(run.gliding_speed[rolls]) < 1e-6  # measured 2e-7: rolling, no creep
        E = run.energy[rolls]
        assert np.max(np.abs(E / E[0] - 1)) < 1e-6  # rolling does no work (measured 1.4e-7 at 5e-5 s)


def test_leine_glocker_top_agrees_with_the_librarys_coulomb_law(leine_glocker_runs):
    """MuJoCo at timestep 2.5e-5 s against simulate(friction="coulomb") from the same start: within
    3e-2 rad over 5 s and 5e-3 rad once the top rolls (measured 2.2e-2 and 2.9e-3). What is left,
    2.0e-2 at timestep 1.25e-5 s, sits in the gliding phase: MuJoCo's convex soft contact lifts a
    sliding sphere (it touches the plane at only 1-3 % of the 10 ms samples before 1 s, up to 2e-5 m
    above it at tau = 1e-4 s), which the rigid law does not; it shrinks as the contact softens
    (benchmarks/converge_engine.py)."""
    ref = tippetop.simulate(LG, 0.3, **LG_START.kwargs(), t_end=5.0, dt_out=1e-2, friction="coulomb")
    run = leine_glocker_runs[2.5e-5]
    np.testing.assert_array_equal(run.t, ref.t)
    d = np.abs(run.theta - ref.theta)
    assert np.max(d) < 3e-2
    assert np.max(d[run.t >= 1.5]) < 5e-3
    assert np.max(ref.theta) > 2.3 and np.max(run.theta) < 2.45  # both pass pi/2 and roll short of pi


# ---------------------------------------------------------------- faults and odd input (issue 24)
def test_the_step_budget_is_checked_before_any_work(monkeypatch):
    """t_end beyond MAX_STEPS timesteps is an ArgumentError naming t_end, raised before MuJoCo is
    imported or a model compiled."""
    from tippetop import engine

    monkeypatch.setattr(engine, "_import_mujoco", lambda: pytest.fail("work started"))
    with pytest.raises(ArgumentError, match=r"^t_end must .*got t_end=1000000.0.*MAX_STEPS"):
        simulate_mujoco(EX1, 0.3, 0.1, 155.0, 1e6)
    with pytest.raises(ArgumentError, match=r"^t_end "):
        simulate_mujoco(EX1, 0.3, 0.1, 155.0, (engine.MAX_STEPS + 1) * CONVERGED["timestep"])


@pytest.mark.parametrize("name", ["omega3_0", "theta_dot0", "phi_dot0"])
def test_too_fast_a_start_is_refused_up_front(name, monkeypatch):
    """omega3_0 = 1e6 rad/s turns the top by 50 rad per step of 5e-5 s: refused, naming the argument."""
    from tippetop import engine

    monkeypatch.setattr(engine, "_import_mujoco", lambda: pytest.fail("work started"))
    kw = dict(GOOD)
    kw[name] = 1e6
    with pytest.raises(ArgumentError, match=rf"^{name} must .*{name}=1000000.0.*rad per MuJoCo step"):
        simulate_mujoco(**kw)


def test_paper_state_at_the_pole_is_refused_and_near_it_finite():
    """An upright quaternion has no phi or phi_dot: an ArgumentError, never NaN; theta0 = 1e-9 (the
    axis 1e-9 rad off the vertical) gives finite values, theta from atan2 to full precision."""
    with pytest.raises(ArgumentError, match=r"^qpos .*poles"):
        paper_state(EX1, [0, 0, EX1.R, 1, 0, 0, 0], [0, 0, 0, 0, 0, 155.0])
    qpos, qvel = initial_state(EX1, 1e-9, 155.0, 0.0, 3.0)
    st = paper_state(EX1, qpos, qvel)
    assert all(np.all(np.isfinite(v)) for v in st.values())
    assert st["theta"][0] == pytest.approx(1e-9, rel=1e-12)
    assert st["phi_dot"][0] == pytest.approx(3.0, rel=1e-6)
    run = simulate_mujoco(EX1, 0.3, 1e-9, 155.0, 0.01)
    assert all(np.all(np.isfinite(getattr(run, f))) for f in ("theta", "phi", "theta_dot", "phi_dot", "omega3"))


# ------------------------------------------------------------------------------- bad input
GOOD = {"top": EX1, "mu": 0.3, "theta0": 0.1, "omega3_0": 155.0, "t_end": 0.01}
BAD_RUN = [
    ("top", "not a top"),
    ("mu", -0.1),
    ("mu", math.nan),
    ("theta0", 0.0),
    ("theta0", math.pi),
    ("theta0", math.nan),
    ("omega3_0", math.inf),
    ("theta_dot0", math.nan),
    ("phi_dot0", math.inf),
    ("nu_x0", math.nan),
    ("nu_y0", -math.inf),
    ("t_end", 0.0),
    ("t_end", 0.012345),
    ("dt_out", -1e-3),
    ("dt_out", 1.5e-5),
    ("timestep", 0.0),
    ("timestep", 2e-3),
    ("timestep", math.nan),
]
BAD_SETTINGS = [
    ("solref", (1e-6, 1.0)),
    ("solref", (1e-3, 0.0)),
    ("solref", (1e-3,)),
    ("solreffriction", (1e-6, 1.0)),
    ("solreffriction", "stiff"),
    ("solimp", (0.9, 0.95)),
    ("solimp", (1.0, 1.0, 0.001, 0.5, 2)),
    ("solimp", (0.9, 0.95, 0.0, 0.5, 2)),
    ("cone", "circular"),
    ("solver", "newton"),
    ("integrator", "RK45"),
    ("impratio", 0.0),
    ("noslip_iterations", -1),
    ("noslip_iterations", 2.5),
    ("tolerance", 0.0),
    ("iterations", 0),
    ("cone", ["elliptic"]),
    ("integrator", np.array(["RK4", "RK4"])),
    ("solref", np.array([math.nan, 1.0])),
    ("iterations", True),
]


@pytest.mark.parametrize(("name", "value"), BAD_RUN + BAD_SETTINGS)
def test_bad_input_to_simulate_mujoco_is_an_argument_error_naming_it(name, value):
    with pytest.raises(ArgumentError, match=rf"^{name}\b.*\b{name}="):
        simulate_mujoco(**dict(GOOD, **{name: value}))


@pytest.mark.parametrize(("name", "value"), BAD_RUN[:3] + BAD_RUN[15:] + BAD_SETTINGS)
def test_bad_input_to_mjcf_is_an_argument_error_naming_it(name, value):
    kw = {"top": EX1, "mu": 0.3, name: value}
    with pytest.raises(ArgumentError, match=rf"^{name}\b.*\b{name}="):
        mjcf(**kw)


@pytest.mark.parametrize(("name", "value"), BAD_RUN[15:] + BAD_SETTINGS)
def test_bad_contact_settings_are_an_argument_error_naming_the_field(name, value):
    with pytest.raises(ValueError, match=rf"^{name}\b.*\b{name}="):
        ContactSettings(**{name: value})


# ------------------------------------------------------------- the run's inputs as objects
def test_contact_settings_resolve_the_engines_defaults():
    """solref defaults to (max(tau, 2 timestep), 1) with tau = CONVERGED["tau"], solreffriction to
    solref; the object holds what the MJCF is written with."""
    tau = CONVERGED["tau"]
    assert ContactSettings(timestep=tau / 5).solref == (tau, 1.0)  # 2 timestep below tau
    assert ContactSettings(timestep=tau).solref == (2 * tau, 1.0)  # 2 timestep above tau
    own = ContactSettings(timestep=tau, solref=(3 * tau, 0.8))
    assert own.solreffriction == own.solref == (3 * tau, 0.8)
    assert ContactSettings().timestep == CONVERGED["timestep"]
    kw = {"timestep": 2e-5, "solref": (1e-4, 0.8), "cone": "pyramidal", "iterations": 50}
    assert mjcf(EX1, 0.3, contact=ContactSettings(**kw)) == mjcf(EX1, 0.3, **kw)
    assert mjcf(EX1, 0.3, contact=ContactSettings()) == mjcf(EX1, 0.3)


def test_a_start_and_settings_as_objects_give_the_spelled_out_run():
    start = Start(0.1, 155.0, 1.0, -2.0, 0.0, 0.2)
    objects = simulate_mujoco(EX1, 0.3, start=start, settings=RunSettings(0.05, 2e-3),
                              contact=ContactSettings(timestep=1e-4, solref=(3e-4, 1.0)))
    spelled = simulate_mujoco(EX1, 0.3, 0.1, 155.0, 0.05, 1.0, -2.0, 0.0, 0.2, dt_out=2e-3, timestep=1e-4,
                              solref=(3e-4, 1.0))
    assert objects.t.size == 26
    for name in ("t", "theta", "phi", "omega3", "nu_x", "nu_y", "normal_force", "energy"):
        np.testing.assert_array_equal(getattr(objects, name), getattr(spelled, name), err_msg=name)
    assert objects.info["xml"] == spelled.info["xml"]


CONFLICTS = [
    ({"start": Start(0.1, 155.0), "theta0": 0.1, "t_end": 0.01}, r"^give start .* not both; got start=Start\(.*\) and theta0=0\.1$"),
    ({"start": Start(0.1, 155.0), "nu_y0": 0.0, "t_end": 0.01}, r"got start=Start\(.*\) and nu_y0=0\.0$"),
    ({"theta0": 0.1, "omega3_0": 155.0, "settings": RunSettings(0.01), "dt_out": 1e-3},
     r"^give settings .* not both; got settings=RunSettings\(.*\) and dt_out=0\.001$"),
    ({"start": Start(0.1, 155.0), "t_end": 0.01, "contact": ContactSettings(), "timestep": 1e-4, "cone": "elliptic"},
     r"^give contact .* not both; got contact=ContactSettings\(.*\) and timestep=0\.0001, cone='elliptic'$"),
    ({"t_end": 0.01}, r"^theta0 must be given \(theta0 and omega3_0 are needed\), or instead start=tippetop\.dynamics\.Start\(.*; got theta0=None$"),
    ({"theta0": 0.1, "theta_dot0": 1.0, "t_end": 0.01}, r"^omega3_0 must be given .*; got omega3_0=None$"),
    ({"start": Start(0.1, 155.0)}, r"^t_end must be given, or instead settings=tippetop\.dynamics\.RunSettings\(t_end, \.\.\.\); got t_end=None$"),
    ({"start": (0.1, 155.0), "t_end": 0.01}, r"^start must be a tippetop.dynamics.Start or None .*; got start=\(0.1, 155.0\)"),
    ({"start": Start(0.1, 155.0), "settings": 0.01}, r"^settings must be a tippetop.dynamics.RunSettings or None"),
    ({"start": Start(0.1, 155.0), "t_end": 0.01, "contact": {"timestep": 1e-4}}, r"^contact must be a tippetop.engine.ContactSettings or None"),
    ({"start": Start(0.1, 155.0), "settings": RunSettings(300.0, 1.0)}, r"^t_end must .*got t_end=300.0.*MAX_STEPS"),
]


@pytest.mark.parametrize(("kw", "message"), CONFLICTS)
def test_an_object_and_its_spelled_out_values_or_neither_are_refused_naming_them(kw, message, monkeypatch):
    from tippetop import engine

    monkeypatch.setattr(engine, "_import_mujoco", lambda: pytest.fail("work started"))
    with pytest.raises(ValueError, match=message):
        simulate_mujoco(EX1, 0.3, **kw)


def test_mjcf_refuses_contact_settings_given_twice():
    with pytest.raises(ValueError, match=r"got contact=ContactSettings\(.*\) and solver='CG'$"):
        mjcf(EX1, 0.3, contact=ContactSettings(), solver="CG")
