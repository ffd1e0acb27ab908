"""tippetop.engine, the tippe top in MuJoCo (issue 17): the MJCF against the compiled MjModel, the
initial state against the library's integrals, agreement with the paper's equations at mu = 0,
Jellett's integral under Coulomb friction, the inversion time's resolution, and bad input.

Every number MuJoCo contributes here is read from MuJoCo's own data (MjModel, MjData and its
functions), not from the conversion code under test."""

import math

import mujoco
import numpy as np
import pytest

import tippetop
from tippetop import SimulationError, TippeTop
from tippetop.engine import CONVERGED, initial_state, mjcf, paper_state, simulate_mujoco
from tippetop.integrals import energy, jellett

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
    """mu = 0, Fig. 3's start (quadplot): MuJoCo against simulate's (ddth3)-(nu_y3), 2 s, 2e-4 rad.
    The measured difference (1.4e-7 rad at the default timestep 5e-5 s) shrinks as tau^2 with the
    contact time constant tau = solref[0] (benchmarks/converge_engine.py)."""
    ref = tippetop.simulate(EX1, 0.0, 0.1, 155.0, 2.0)
    np.testing.assert_array_equal(frictionless.t, ref.t)
    assert np.max(np.abs(frictionless.theta - ref.theta)) < 2e-4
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
    # friction dissipates; MuJoCo's energy (kinetic + gravity) leaves out what the soft contact stores,
    # so between samples it may rise, by at most 6e-8 E(0) in this run (g_n x penetration ~ 3e-9 J)
    E = coulomb_fig3.energy
    assert E[-1] < E[0]
    assert np.max(np.diff(E)) < 1e-7 * E[0]


def test_coulomb_from_a_rolling_start_keeps_rolling():
    """mu = 0.3 from Fig. 3's start (v_A = 0): the friction that rolling needs stays far below
    mu g_n, so MuJoCo's top rolls, and theta follows the library's purely rolling top
    (simulate_rolling, vector form) within 1e-3 rad over 2 s (measured 4.7e-4 at timestep 5e-5 s,
    1.5e-3 at 1e-4 s: the soft contact's creep, see the module docstring)."""
    run = simulate_mujoco(EX1, 0.3, 0.1, 155.0, 2.0)
    roll = tippetop.simulate_rolling(EX1, 0.1, 155.0, 2.0)
    assert np.max(np.abs(run.theta - roll.theta)) < 1e-3
    touching = run.normal_force > 0  # 0 where the sphere is momentarily <= 1e-11 m above the plane
    assert np.mean(touching) > 0.99
    assert np.max(run.friction_force[touching] / run.normal_force[touching]) < 0.3 / 5
    assert np.max(run.gliding_speed) < 1e-3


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
    """Euler at timestep 1e-3 s with omega3 = 1e4 rad/s blows up; MuJoCo would reset the state and go on."""
    with pytest.raises(SimulationError, match="mjWARN_BADQACC"):
        simulate_mujoco(EX1, 0.3, 0.1, 1e4, 1.0, timestep=1e-3, integrator="Euler")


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
]


@pytest.mark.parametrize(("name", "value"), BAD_RUN + BAD_SETTINGS)
def test_bad_input_to_simulate_mujoco_is_a_value_error_naming_it(name, value):
    with pytest.raises(ValueError, match=rf"^{name}\b.*\b{name}="):
        simulate_mujoco(**dict(GOOD, **{name: value}))


@pytest.mark.parametrize(("name", "value"), BAD_RUN[:3] + BAD_RUN[15:] + BAD_SETTINGS)
def test_bad_input_to_mjcf_is_a_value_error_naming_it(name, value):
    kw = {"top": EX1, "mu": 0.3, name: value}
    with pytest.raises(ValueError, match=rf"^{name}\b.*\b{name}="):
        mjcf(**kw)
