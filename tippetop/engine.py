"""The same tippe top in an independent engine, MuJoCo, to cross-check :func:`tippetop.dynamics.simulate`.

:func:`mjcf` writes the MJCF model of any :class:`~tippetop.model.TippeTop` on a plane with Coulomb
friction; :func:`simulate_mujoco` runs it from the state that ``simulate`` starts from, with the same
arguments, and returns a :class:`MujocoRun` in the paper's variables::

    from tippetop import TippeTop, simulate
    from tippetop.engine import simulate_mujoco

    top = TippeTop.example1()
    run = simulate_mujoco(top, 0.3, 0.1, 155.0, 2.0)        # mu, theta0, omega3(0), t_end
    ref = simulate(top, 0.3, 0.1, 155.0, 2.0, friction="coulomb")
    abs(run.theta - ref.theta).max()                        # the same sample times

:data:`CONVERGED` holds the timestep and contact softness that a convergence study chose.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .dynamics import T_END_MAX, RunSettings, SimulationError, Start, check_mu, output_times
from .model import TippeTop, check_positive, check_top
from .validate import ArgumentError, choice, integer, real, reals

__all__ = ["CONVERGED", "MAX_STEPS", "MAX_TURN_PER_STEP", "MujocoRun", "initial_state", "mjcf", "paper_state", "simulate_mujoco"]

FloatArray = NDArray[np.float64]

CONES = ("elliptic", "pyramidal")
SOLVERS = ("Newton", "CG", "PGS")
INTEGRATORS = ("RK4", "Euler", "implicit", "implicitfast")

#: the settings chosen from ``benchmarks/converge_engine.py``: timestep 5e-5 s and the contact time
#: constant tau = solref[0] = 1e-4 s (the default solref is (max(tau, 2 timestep), 1)), solimp d = 0.9999
CONVERGED = {"timestep": 5e-5, "tau": 1e-4}
_DEFAULT_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
_ZHAT = np.array([0.0, 0.0, 1.0])
#: the most MuJoCo steps one run may take (t_end / timestep), checked before any work: about
#: 20 us each (RK4 solves the contact four times a step), so the budget is ~100 s of CPU
MAX_STEPS = 5_000_000
#: the largest rotation per step, |rate| timestep in rad, accepted for each of omega3_0, theta_dot0
#: and phi_dot0: beyond it RK4 no longer resolves the spin and MuJoCo's step goes unstable
MAX_TURN_PER_STEP = 0.1
TIMESTEP_MAX = 1e-3


def _import_mujoco():
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - mujoco is a dependency
        raise ImportError("tippetop.engine needs the mujoco package (pip install mujoco)") from exc
    return mujoco


def _numbers(name: str, value: object, n: int, what: str) -> tuple[float, ...]:
    """``value`` as a tuple of ``n`` finite floats, or an ArgumentError in the library's form."""
    try:
        out = tuple(real(f"{name}[{k}]", v) for k, v in enumerate(value))
    except (TypeError, ArgumentError):
        raise ArgumentError(name, f"{n} finite numbers {what}", value) from None
    if len(out) != n:
        raise ArgumentError(name, f"{n} finite numbers {what}", value)
    return out


def _check_solref(name: str, solref, timestep: float) -> tuple[float, float]:
    tau, zeta = _numbers(name, solref, 2, "(timeconst, dampratio)")
    if not tau >= 2.0 * timestep * (1 - 1e-12):
        raise ArgumentError(name, f"(timeconst, dampratio) with timeconst >= 2 timestep = {2 * timestep!r} s", solref,
                            hint="below it MuJoCo silently raises the time constant to 2 timestep")
    if not zeta > 0:
        raise ArgumentError(name, "(timeconst, dampratio) with dampratio > 0", solref)
    return tau, zeta


def _contact_settings(timestep, solref, solimp, cone, solver, integrator, impratio, noslip_iterations,
                      tolerance, iterations, solreffriction=None):
    """The checked contact and solver settings as a dict (the values written into the MJCF)."""
    timestep = real("timestep", timestep, 0.0, TIMESTEP_MAX, lo_open=True, hint="the top spins at ~100 rad/s")
    if solref is None:
        solref = (max(CONVERGED["tau"], 2.0 * timestep), 1.0)
    solref = _check_solref("solref", solref, timestep)
    solreffriction = solref if solreffriction is None else _check_solref("solreffriction", solreffriction, timestep)
    imp = _numbers("solimp", solimp, 5, "(dmin, dmax, width, mid, power)")
    dmin, dmax, width, mid, power = imp
    if not (1e-4 <= dmin <= 0.9999 and 1e-4 <= dmax <= 0.9999):
        raise ArgumentError("solimp", "(dmin, dmax, width, mid, power) with dmin, dmax in [0.0001, 0.9999]", solimp,
                            hint="MuJoCo clamps outside")
    if not (width > 0 and 0 < mid < 1 and power >= 1):
        raise ArgumentError("solimp", "(dmin, dmax, width, mid, power) with width > 0, 0 < mid < 1, power >= 1",
                            solimp)
    return {
        "timestep": timestep,
        "solref": solref,
        "solreffriction": solreffriction,
        "solimp": imp,
        "cone": choice("cone", cone, CONES),
        "solver": choice("solver", solver, SOLVERS),
        "integrator": choice("integrator", integrator, INTEGRATORS),
        "impratio": check_positive("impratio", impratio),
        "noslip_iterations": integer("noslip_iterations", noslip_iterations, 0, 10_000),
        "tolerance": check_positive("tolerance", tolerance),
        "iterations": integer("iterations", iterations, 1, 10_000),
    }


def mjcf(
    top: TippeTop,
    mu: float,
    *,
    timestep: float = CONVERGED["timestep"],
    solref: tuple[float, float] | None = None,
    solreffriction: tuple[float, float] | None = None,
    solimp: tuple[float, ...] = _DEFAULT_SOLIMP,
    cone: str = "elliptic",
    solver: str = "Newton",
    integrator: str = "RK4",
    impratio: float = 1.0,
    noslip_iterations: int = 0,
    tolerance: float = 1e-12,
    iterations: int = 100,
) -> str:
    """The MJCF (MuJoCo XML) model of ``top`` on a plane with Coulomb friction ``mu`` (Section 2's
    sphere, CM alpha R below the centre O along 3-hat, a = R (alpha 3-hat - z-hat)).

    One free body of mass m with principal moments (I1, I1, I3) about CM (``<inertial>``, no inertia
    from the geometry), a sphere of radius R, and the plane z = 0 with one explicit contact ``<pair>``:
    ``condim=3`` and friction (mu, mu), Coulomb's |F_t| <= mu g_n with no torsional or rolling friction
    (``condim=1`` for mu = 0). The body frame, and so the free joint's reference point, sits at O:
    MuJoCo's contact leaves out the term J' qvel of the contact point's acceleration, which for a sphere
    on a plane is zero for the reference point O but not for CM, where a rolling contact would slip.
    The contact is soft: ``solref`` defaults to (max(1e-4 s, 2 timestep), 1) and ``solreffriction``
    (the friction rows' own reference dynamics) to ``solref``, ``solimp`` to d = 0.9999, with the
    elliptic cone, the Newton solver and RK4. Raises :class:`~tippetop.validate.ArgumentError` for a
    bad top, mu or setting."""
    check_top(top)
    mu = check_mu(mu)
    return _write_mjcf(top, mu, _contact_settings(timestep, solref, solimp, cone, solver, integrator, impratio,
                                                  noslip_iterations, tolerance, iterations, solreffriction))


def _write_mjcf(top: TippeTop, mu: float, s: dict) -> str:
    """The MJCF text of checked inputs (see :func:`mjcf`)."""
    R, a = top.R, top.alpha
    condim = 1 if mu == 0 else 3
    solref_s = " ".join(repr(v) for v in s["solref"])
    solreffriction_s = " ".join(repr(v) for v in s["solreffriction"])
    solimp_s = " ".join(repr(v) for v in s["solimp"])
    return f"""<mujoco model="tippetop">
  <compiler inertiafromgeom="false" angle="radian"/>
  <option timestep="{s['timestep']!r}" gravity="0 0 {-top.g!r}" integrator="{s['integrator']}" cone="{s['cone']}"
          solver="{s['solver']}" impratio="{s['impratio']!r}" noslip_iterations="{s['noslip_iterations']}"
          tolerance="{s['tolerance']!r}" iterations="{s['iterations']}">
    <flag energy="enable"/>
  </option>
  <worldbody>
    <geom name="table" type="plane" size="0 0 1" contype="0" conaffinity="0"/>
    <body name="top">
      <freejoint name="free"/>
      <inertial pos="0 0 {-a * R!r}" mass="{top.m!r}" diaginertia="{top.I1!r} {top.I1!r} {top.I3!r}"/>
      <geom name="sphere" type="sphere" size="{R!r}" pos="0 0 0" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <contact>
    <pair geom1="table" geom2="sphere" condim="{condim}" friction="{mu!r} {mu!r} 0 0 0"
          solref="{solref_s}" solreffriction="{solreffriction_s}" solimp="{solimp_s}" margin="0" gap="0"/>
  </contact>
</mujoco>
"""


def initial_state(
    top: TippeTop,
    theta0: float,
    omega3_0: float,
    theta_dot0: float = 0.0,
    phi_dot0: float = 0.0,
    nu_x0: float = 0.0,
    nu_y0: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """MuJoCo's free-joint ``(qpos, qvel)`` of the library's initial state, in Section 2's Euler angles
    (body frame Rz(phi) Ry(theta) Rz(psi) of the world): phi = psi = 0, so the quaternion is
    (cos theta/2, 0, sin theta/2, 0), A on the plane (O at height R); qvel is the velocity of O in the
    world frame, v_A + omega x R z-hat with v_A = (nu_x, nu_y, 0), and the body angular velocity
    (-phi_dot sin theta, theta_dot, omega3)."""
    check_top(top)
    start = Start(theta0, omega3_0, theta_dot0, phi_dot0, nu_x0, nu_y0)  # the simulators' one set of checks
    theta0, w3, thd, phd, nx, ny = (start.theta0, start.omega3_0, start.theta_dot0, start.phi_dot0, start.nu_x0,
                                    start.nu_y0)
    s, c = math.sin(theta0), math.cos(theta0)
    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])  # Ry(theta): columns 1-hat, 2-hat, 3-hat
    w_body = np.array([-phd * s, thd, w3])
    v_centre = np.array([nx, ny, 0.0]) + np.cross(rot @ w_body, top.R * _ZHAT)  # v_O = v_A + omega x (O - A)
    qpos = np.array([0.0, 0.0, top.R, math.cos(theta0 / 2), 0.0, math.sin(theta0 / 2), 0.0])
    qvel = np.concatenate([v_centre, w_body])
    return qpos, qvel


def _quat_to_mat(q: FloatArray) -> FloatArray:
    """Rotation matrices (n, 3, 3) of unit quaternions (n, 4) in MuJoCo's (w, x, y, z) order."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
        ],
        axis=1,
    )


def paper_state(top: TippeTop, qpos: FloatArray, qvel: FloatArray) -> dict[str, FloatArray]:
    """The paper's variables of MuJoCo free-joint states ``qpos`` (n, 7), ``qvel`` (n, 6):
    theta, phi (unwrapped), theta_dot, phi_dot, omega3, nu_x, nu_y (v_A = s' + omega x a at the
    lowest point A = O - R z-hat, in the x-hat, y-hat frame), the gliding speed |v_A| and
    Jellett's lambda = -L.a, computed from the vectors (no Euler angles)."""
    check_top(top)
    qpos = np.atleast_2d(reals("qpos", qpos, -1e6, 1e6))
    qvel = np.atleast_2d(reals("qvel", qvel, -1e6, 1e6))
    if qpos.ndim != 2 or qpos.shape[1] != 7 or np.any(np.linalg.norm(qpos[:, 3:7], axis=1) < 1e-9):
        raise ArgumentError("qpos", "MuJoCo free-joint positions of shape (n, 7) with nonzero quaternions", qpos)
    if qvel.shape != (qpos.shape[0], 6):
        raise ArgumentError("qvel", f"free-joint velocities of shape ({qpos.shape[0]}, 6)", qvel)
    M = _quat_to_mat(qpos[:, 3:7])
    e3 = M[:, :, 2]
    sin_theta = np.hypot(e3[:, 0], e3[:, 1])  # accurate near the poles, unlike arccos(e3_z)
    if np.any(sin_theta == 0.0):
        k = int(np.argmax(sin_theta == 0.0))
        raise ArgumentError("qpos", "orientations off the poles theta = 0, pi (there phi and phi_dot are undefined)",
                            qpos[k], hint=f"row {k} has the symmetry axis exactly vertical")
    theta = np.arctan2(sin_theta, e3[:, 2])
    phi = np.unwrap(np.arctan2(e3[:, 1], e3[:, 0]))
    w_body = qvel[:, 3:6]
    w = np.einsum("nij,nj->ni", M, w_body)
    L = np.einsum("nij,nj->ni", M, w_body * np.array([top.I1, top.I1, top.I3]))
    a = top.R * (top.alpha * e3 - _ZHAT)
    vA = qvel[:, 0:3] - np.cross(w, top.R * _ZHAT)  # the body frame sits at O: v_A = v_O + omega x (A - O)
    cp, sp = np.cos(phi), np.sin(phi)
    xhat = np.stack([cp, sp, np.zeros_like(cp)], axis=1)
    yhat = np.stack([-sp, cp, np.zeros_like(cp)], axis=1)
    one = np.cos(theta)[:, None] * xhat - np.sin(theta)[:, None] * _ZHAT
    phi_dot = -np.einsum("ni,ni->n", w, one) / sin_theta
    return {
        "theta": theta,
        "phi": phi,
        "theta_dot": np.einsum("ni,ni->n", w, yhat),
        "phi_dot": phi_dot,
        "omega3": np.einsum("ni,ni->n", w, e3),
        "nu_x": np.einsum("ni,ni->n", vA, xhat),
        "nu_y": np.einsum("ni,ni->n", vA, yhat),
        "gliding_speed": np.linalg.norm(vA[:, :2], axis=1),
        "jellett": -np.einsum("ni,ni->n", L, a),
    }


@dataclass(frozen=True)
class MujocoRun:
    """A MuJoCo run sampled at ``t``: the paper's variables (see :func:`paper_state`), the normal
    force g_n, the size |F_t| of the friction force and the penetration depth of the contact (0 when
    there is none), and MuJoCo's own energy
    (kinetic + m g z_CM, from ``mjData.energy``).

    ``inversion_time`` is the time of the first MuJoCo step at which theta >= pi/2 (None if theta
    stays below), found at the resolution of one timestep from MuJoCo's own states;
    ``info`` records the settings, the model XML and the number of steps."""

    top: TippeTop
    mu: float
    t: FloatArray
    theta: FloatArray
    phi: FloatArray
    theta_dot: FloatArray
    phi_dot: FloatArray
    omega3: FloatArray
    nu_x: FloatArray
    nu_y: FloatArray
    gliding_speed: FloatArray = field(repr=False)
    normal_force: FloatArray = field(repr=False)
    friction_force: FloatArray = field(repr=False)
    penetration: FloatArray = field(repr=False)
    jellett: FloatArray = field(repr=False)
    energy: FloatArray = field(repr=False)
    inversion_time: float | None = None
    info: dict = field(default_factory=dict, repr=False, compare=False)


def _inverted(qpos: FloatArray) -> bool:
    """theta >= pi/2 for a free-joint qpos: 3-hat_z = 1 - 2 (x^2 + y^2) / |q|^2 <= 0."""
    q = qpos[3:7]
    return bool(2.0 * (q[1] * q[1] + q[2] * q[2]) >= q @ q)


def _check_warnings(mujoco, data, t: float) -> None:
    """Raise SimulationError if MuJoCo met a non-finite or huge acceleration: it then resets the
    state silently, and the run would go on from the initial state."""
    for w in (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL):
        if data.warning[w].number:
            raise SimulationError(f"MuJoCo reported {w.name} (unstable step; try a smaller timestep)", t)


def _record(mujoco, model, data, force6):
    """(qpos, qvel, g_n, penetration, energy) of the current state; recomputes the forward dynamics
    so that the contact force is that of this state."""
    mujoco.mj_forward(model, data)
    gn = 0.0
    ft = 0.0
    depth = 0.0
    for i in range(data.ncon):
        mujoco.mj_contactForce(model, data, i, force6)  # (normal, tangent 1, tangent 2, torques) in the contact frame
        gn += force6[0]
        ft += math.hypot(force6[1], force6[2])
        depth = max(depth, -data.contact[i].dist)
    return data.qpos.copy(), data.qvel.copy(), gn, ft, depth, data.energy[0] + data.energy[1]


def simulate_mujoco(
    top: TippeTop,
    mu: float,
    theta0: float,
    omega3_0: float,
    t_end: float,
    theta_dot0: float = 0.0,
    phi_dot0: float = 0.0,
    nu_x0: float = 0.0,
    nu_y0: float = 0.0,
    *,
    timestep: float = CONVERGED["timestep"],
    dt_out: float = 1e-3,
    solref: tuple[float, float] | None = None,
    solreffriction: tuple[float, float] | None = None,
    solimp: tuple[float, ...] = _DEFAULT_SOLIMP,
    cone: str = "elliptic",
    solver: str = "Newton",
    integrator: str = "RK4",
    impratio: float = 1.0,
    noslip_iterations: int = 0,
    tolerance: float = 1e-12,
    iterations: int = 100,
) -> MujocoRun:
    """Run the MJCF model of ``top`` (:func:`mjcf`, settings passed on) from the initial state of
    :func:`tippetop.dynamics.simulate` (same arguments) to ``t_end``, sampled every ``dt_out``
    (a whole multiple of ``timestep``; ``t_end`` too) and at ``t_end``: the same times as
    :func:`~tippetop.dynamics.simulate`. ``inversion_time`` is located at one-step resolution by
    replaying, from MuJoCo's saved state, the sampling interval in which theta passes pi/2.
    Raises :class:`~tippetop.validate.ArgumentError` for bad input (before any work: t_end is
    bounded by the step budget :data:`MAX_STEPS`, each start rate by :data:`MAX_TURN_PER_STEP` / timestep)
    and :class:`~tippetop.dynamics.SimulationError` if MuJoCo meets a bad acceleration or state (it
    would otherwise reset the run silently) or theta lands exactly on a pole. Unlike
    ``simulate``, a run goes on through a lift-off: the normal force is then 0."""
    check_top(top)
    mu = check_mu(mu)
    settings = _contact_settings(timestep, solref, solimp, cone, solver, integrator, impratio, noslip_iterations,
                                 tolerance, iterations, solreffriction)
    timestep = settings["timestep"]
    # the simulators' bounds on t_end and the samples, and the step budget, before any work
    real("t_end", t_end, 0.0, min(T_END_MAX, MAX_STEPS * timestep), lo_open=True,
         hint=f"the step budget is tippetop.engine.MAX_STEPS = {MAX_STEPS} steps of timestep={timestep!r} s")
    run = RunSettings(t_end, dt_out)
    t_end, dt_out = run.t_end, run.dt_out
    per = round(dt_out / timestep)
    if per < 1 or abs(per * timestep - dt_out) > 1e-9 * dt_out:
        raise ArgumentError("dt_out", f"a whole multiple of timestep = {timestep!r} s", dt_out)
    n_steps = round(t_end / timestep)
    if abs(n_steps * timestep - t_end) > 1e-9 * t_end or n_steps < 1:
        raise ArgumentError("t_end", f"a whole multiple of timestep = {timestep!r} s", t_end)
    start = Start(theta0, omega3_0, theta_dot0, phi_dot0, nu_x0, nu_y0)
    turn = MAX_TURN_PER_STEP / timestep
    for name in ("omega3_0", "theta_dot0", "phi_dot0"):
        real(name, getattr(start, name), -turn, turn,
             hint=f"at most {MAX_TURN_PER_STEP} rad per MuJoCo step of timestep={timestep!r} s; lower the timestep")
    mujoco = _import_mujoco()
    xml = _write_mjcf(top, mu, settings)
    qpos0, qvel0 = initial_state(top, **start.kwargs())
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    data.qvel[:] = qvel0
    force6 = np.zeros(6)
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    saved = np.empty(mujoco.mj_stateSize(model, spec))
    marks = list(range(0, n_steps, per)) + [n_steps]
    rows = [_record(mujoco, model, data, force6)]
    inversion_step = None
    watch = float(theta0) < math.pi / 2  # look for the first step with theta >= pi/2
    for k0, k1 in itertools.pairwise(marks):
        if watch:
            mujoco.mj_getState(model, data, saved, spec)
        mujoco.mj_step(model, data, k1 - k0)
        _check_warnings(mujoco, data, k1 * timestep)
        if watch and _inverted(data.qpos):
            # replay the chunk one step at a time from MuJoCo's saved state (deterministic)
            mujoco.mj_setState(model, data, saved, spec)
            for j in range(k0, k1):
                mujoco.mj_step(model, data, 1)
                if _inverted(data.qpos):
                    inversion_step = j + 1
                    mujoco.mj_step(model, data, k1 - j - 1)
                    break
            watch = False
        rows.append(_record(mujoco, model, data, force6))
    qpos = np.array([r[0] for r in rows])
    qvel = np.array([r[1] for r in rows])
    t = output_times(t_end, dt_out)  # the library's grid: k dt_out (= MuJoCo's k per timestep up to rounding)
    if t.size != len(marks):  # pragma: no cover - guarded by the whole-multiple checks above
        raise RuntimeError(f"output grid mismatch: {t.size} times, {len(marks)} samples")
    if not (np.all(np.isfinite(qpos)) and np.all(np.isfinite(qvel))):  # pragma: no cover - _check_warnings stops first
        raise SimulationError("MuJoCo's state became non-finite", float(t[np.argmax(~np.isfinite(qpos).all(1))]))
    try:
        st = paper_state(top, qpos, qvel)
    except ArgumentError as exc:  # theta reached 0 or pi exactly: the paper's phi_dot is undefined there
        raise SimulationError(f"theta reached 0 or pi, where the Euler angles are singular ({exc})", t_end) from None
    info = {
        "engine": f"MuJoCo {mujoco.__version__}",
        "settings": settings,
        "nsteps": n_steps,
        "xml": xml,
        "qpos": qpos,
        "qvel": qvel,
    }
    return MujocoRun(
        top=top,
        mu=mu,
        t=t,
        **st,
        normal_force=np.array([r[2] for r in rows]),
        friction_force=np.array([r[3] for r in rows]),
        penetration=np.array([r[4] for r in rows]),
        energy=np.array([r[5] for r in rows]),
        inversion_time=None if inversion_step is None else inversion_step * timestep,
        info=info,
    )
