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

A run's start and settings can be given as objects too, ``simulate_mujoco(top, 0.3, start=Start(0.1, 155.0),
settings=RunSettings(2.0), contact=ContactSettings(timestep=2.5e-5))``; :class:`ContactSettings` holds
the contact and solver settings with their defaults, and :data:`CONVERGED` the timestep and contact
softness that a convergence study chose.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import NDArray

from .dynamics import T_END_MAX, RunSettings, SimulationError, Start, check_mu, output_times
from .model import TippeTop, check_positive, check_top
from .runs import RunIntegrals
from .validate import ArgumentError, choice, integer, object_or_fields, real, reals

__all__ = ["CONVERGED", "MAX_STEPS", "MAX_TURN_PER_STEP", "ContactSettings", "MujocoRun", "initial_state", "mjcf", "paper_state", "simulate_mujoco"]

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


def _check_solimp(solimp) -> tuple[float, ...]:
    imp = _numbers("solimp", solimp, 5, "(dmin, dmax, width, mid, power)")
    dmin, dmax, width, mid, power = imp
    if not (1e-4 <= dmin <= 0.9999 and 1e-4 <= dmax <= 0.9999):
        raise ArgumentError("solimp", "(dmin, dmax, width, mid, power) with dmin, dmax in [0.0001, 0.9999]", solimp,
                            hint="MuJoCo clamps outside")
    if not (width > 0 and 0 < mid < 1 and power >= 1):
        raise ArgumentError("solimp", "(dmin, dmax, width, mid, power) with width > 0, 0 < mid < 1, power >= 1",
                            solimp)
    return imp


@dataclass(frozen=True)
class ContactSettings:
    """The contact and solver settings of the MuJoCo model, checked: the engine's defaults unless given.

    Each field is checked when the object is made; a bad value is an
    :class:`~tippetop.validate.ArgumentError` (a ``ValueError``) naming the field, the value and the
    valid range. ``solref`` and ``solreffriction`` given as None are resolved here, so the object
    holds the values written into the MJCF.

    Parameters
    ----------
    timestep : float
        MuJoCo's step in s, in (0, 1e-3]; default ``CONVERGED["timestep"]`` = 5e-5 s.
    solref : tuple of 2 floats or None
        (timeconst in s, dampratio) of the contact's reference dynamics, timeconst >= 2 timestep and
        dampratio > 0. None: (max(``CONVERGED["tau"]`` = 1e-4 s, 2 timestep), 1), critical damping.
    solreffriction : tuple of 2 floats or None
        The same for the friction rows; None: ``solref``.
    solimp : tuple of 5 floats
        The impedance (dmin, dmax, width in m, mid, power), dmin and dmax in [1e-4, 0.9999],
        width > 0, 0 < mid < 1, power >= 1; default d = 0.9999 throughout.
    cone : {"elliptic", "pyramidal"}
        The friction cone.
    solver : {"Newton", "CG", "PGS"}
        The constraint solver.
    integrator : {"RK4", "Euler", "implicit", "implicitfast"}
        MuJoCo's integrator.
    impratio : float
        The ratio of frictional to normal impedance, > 0.
    noslip_iterations : int
        Iterations of the no-slip solver, in [0, 10000].
    tolerance : float
        The solver's tolerance, > 0.
    iterations : int
        The solver's iterations, in [1, 10000].
    """

    timestep: float = CONVERGED["timestep"]
    solref: tuple[float, float] | None = None
    solreffriction: tuple[float, float] | None = None
    solimp: tuple[float, ...] = _DEFAULT_SOLIMP
    cone: str = "elliptic"
    solver: str = "Newton"
    integrator: str = "RK4"
    impratio: float = 1.0
    noslip_iterations: int = 0
    tolerance: float = 1e-12
    iterations: int = 100

    def __post_init__(self) -> None:
        timestep = real("timestep", self.timestep, 0.0, TIMESTEP_MAX, lo_open=True, hint="the top spins at ~100 rad/s")
        solref = (max(CONVERGED["tau"], 2.0 * timestep), 1.0) if self.solref is None else self.solref
        solref = _check_solref("solref", solref, timestep)
        solreffriction = (solref if self.solreffriction is None
                          else _check_solref("solreffriction", self.solreffriction, timestep))
        checked = {
            "timestep": timestep,
            "solref": solref,
            "solreffriction": solreffriction,
            "solimp": _check_solimp(self.solimp),
            "cone": choice("cone", self.cone, CONES),
            "solver": choice("solver", self.solver, SOLVERS),
            "integrator": choice("integrator", self.integrator, INTEGRATORS),
            "impratio": check_positive("impratio", self.impratio),
            "noslip_iterations": integer("noslip_iterations", self.noslip_iterations, 0, 10_000),
            "tolerance": check_positive("tolerance", self.tolerance),
            "iterations": integer("iterations", self.iterations, 1, 10_000),
        }
        for name, value in checked.items():
            object.__setattr__(self, name, value)


def mjcf(
    top: TippeTop,
    mu: float,
    *,
    timestep: float | None = None,
    solref: tuple[float, float] | None = None,
    solreffriction: tuple[float, float] | None = None,
    solimp: tuple[float, ...] | None = None,
    cone: str | None = None,
    solver: str | None = None,
    integrator: str | None = None,
    impratio: float | None = None,
    noslip_iterations: int | None = None,
    tolerance: float | None = None,
    iterations: int | None = None,
    contact: ContactSettings | None = None,
) -> str:
    """The MJCF (MuJoCo XML) model of ``top`` on a plane with Coulomb friction ``mu``.

    Section 2's sphere, CM alpha R below the centre O along 3-hat, a = R (alpha 3-hat - z-hat):
    one free body of mass m with principal moments (I1, I1, I3) about CM (``<inertial>``, no inertia
    from the geometry), a sphere of radius R, and the plane z = 0 with one explicit contact ``<pair>``:
    ``condim=3`` and friction (mu, mu), Coulomb's |F_t| <= mu g_n with no torsional or rolling friction
    (``condim=1`` for mu = 0). The body frame, and so the free joint's reference point, sits at O:
    MuJoCo's contact leaves out the term J' qvel of the contact point's acceleration, which for a sphere
    on a plane is zero for the reference point O but not for CM, where a rolling contact would slip.

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        The Coulomb friction coefficient, in [0, 1e6].
    timestep, solref, solreffriction, solimp, cone, solver, integrator, impratio, noslip_iterations, tolerance, iterations
        The contact and solver settings, as the fields of :class:`ContactSettings` (None: its default).
    contact : ContactSettings or None
        The same settings as one object; not together with any of the keywords above.

    Returns
    -------
    str
        The MJCF text.

    Raises
    ------
    ~tippetop.validate.ArgumentError
        For a bad top, mu or setting.
    """
    check_top(top)
    mu = check_mu(mu)
    return _write_mjcf(top, mu, _contact(contact, timestep=timestep, solref=solref, solreffriction=solreffriction,
                                         solimp=solimp, cone=cone, solver=solver, integrator=integrator,
                                         impratio=impratio, noslip_iterations=noslip_iterations, tolerance=tolerance,
                                         iterations=iterations))


def _contact(contact: ContactSettings | None, **spelled) -> ContactSettings:
    """The run's contact settings: ``contact`` or the keywords of :func:`mjcf` (their defaults if neither)."""
    return object_or_fields("contact", contact, ContactSettings, spelled)


def _write_mjcf(top: TippeTop, mu: float, s: ContactSettings) -> str:
    """The MJCF text of checked inputs (see :func:`mjcf`)."""
    R, a = top.R, top.alpha
    condim = 1 if mu == 0 else 3
    solref_s = " ".join(repr(v) for v in s.solref)
    solreffriction_s = " ".join(repr(v) for v in s.solreffriction)
    solimp_s = " ".join(repr(v) for v in s.solimp)
    return f"""<mujoco model="tippetop">
  <compiler inertiafromgeom="false" angle="radian"/>
  <option timestep="{s.timestep!r}" gravity="0 0 {-top.g!r}" integrator="{s.integrator}" cone="{s.cone}"
          solver="{s.solver}" impratio="{s.impratio!r}" noslip_iterations="{s.noslip_iterations}"
          tolerance="{s.tolerance!r}" iterations="{s.iterations}">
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
    (-phi_dot sin theta, theta_dot, omega3).

    Parameters
    ----------
    top : TippeTop
        The top.
    theta0 : float
        Initial inclination in (0, pi), rad.
    omega3_0 : float
        Initial spin in [-1e6, 1e6], rad/s.
    theta_dot0, phi_dot0 : float
        Initial rates in [-1e6, 1e6], rad/s (default 0).
    nu_x0, nu_y0 : float
        Initial gliding velocity of the contact point in [-1e3, 1e3], m/s (default 0).

    Returns
    -------
    tuple of numpy.ndarray
        ``(qpos, qvel)``: the free joint's position (x, y, z in m, then the unit quaternion (w, x, y,
        z)), shape (7,), and velocity (v_O in m/s, then the body angular velocity in rad/s), shape (6,).
    """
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
    Jellett's lambda = -L.a, computed from the vectors (no Euler angles).

    Parameters
    ----------
    top : TippeTop
        The top.
    qpos : numpy.ndarray
        Free-joint positions, shape (n, 7) (or (7,) for one state), entries in [-1e6, 1e6], with
        nonzero quaternions and the symmetry axis off the vertical.
    qvel : numpy.ndarray
        Free-joint velocities, shape (n, 6) (or (6,)), entries in [-1e6, 1e6].

    Returns
    -------
    dict
        ``"theta"``, ``"phi"`` (rad), ``"theta_dot"``, ``"phi_dot"``, ``"omega3"`` (rad/s), ``"nu_x"``,
        ``"nu_y"``, ``"gliding_speed"`` (m/s) and ``"jellett"`` (kg m^3/s), each an array of shape (n,).

    Raises
    ------
    ValueError
        Arrays of the wrong shape, a zero quaternion, or an orientation at a pole.
    """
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
class MujocoRun(RunIntegrals):
    """A MuJoCo run sampled at ``t``: the paper's variables (see :func:`paper_state`), the normal
    force g_n, the size |F_t| of the friction force and the penetration depth of the contact (0 when
    there is none), and MuJoCo's own energy
    (kinetic + m g z_CM, from ``mjData.energy``); Routh's ``routh`` and the modified energy
    ``modified_energy`` from the paper's variables on first access (:class:`~tippetop.runs.RunIntegrals`),
    so the functions that read samples (:class:`tippetop.runs.SampledRun`) take a MuJoCo run.

    ``inversion_time`` is the time of the first MuJoCo step at which theta >= pi/2 (None if theta
    stays below), found at the resolution of one timestep from MuJoCo's own states;
    ``info`` records the settings, the model XML and the number of steps.

    Parameters
    ----------
    top : TippeTop
        The top of the run.
    mu : float
        The Coulomb friction coefficient.
    t : numpy.ndarray
        Sample times, s, shape (n,).
    theta, phi : numpy.ndarray
        Inclination and precession angle, rad.
    theta_dot, phi_dot, omega3 : numpy.ndarray
        Their rates and the spin, rad/s.
    nu_x, nu_y : numpy.ndarray
        Gliding velocity of the contact point, m/s.
    gliding_speed : numpy.ndarray
        |v_A|, m/s.
    normal_force : numpy.ndarray
        g_n, N.
    friction_force : numpy.ndarray
        |F_t|, N.
    penetration : numpy.ndarray
        Penetration depth of the contact, m (0 without contact).
    jellett : numpy.ndarray
        Jellett's lambda = -L.a, kg m^3/s.
    energy : numpy.ndarray
        MuJoCo's energy, kinetic + m g z_CM, J.
    inversion_time : float, optional
        The first step's time with theta >= pi/2, s (None if theta stays below).
    info : dict
        Settings, model XML and number of steps.
    """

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
    """(qpos, qvel, g_n, |F_t|, penetration, energy) of the current state; recomputes the forward dynamics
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
    theta0: float | None = None,
    omega3_0: float | None = None,
    t_end: float | None = None,
    theta_dot0: float | None = None,
    phi_dot0: float | None = None,
    nu_x0: float | None = None,
    nu_y0: float | None = None,
    *,
    start: Start | None = None,
    settings: RunSettings | None = None,
    dt_out: float | None = None,
    contact: ContactSettings | None = None,
    timestep: float | None = None,
    solref: tuple[float, float] | None = None,
    solreffriction: tuple[float, float] | None = None,
    solimp: tuple[float, ...] | None = None,
    cone: str | None = None,
    solver: str | None = None,
    integrator: str | None = None,
    impratio: float | None = None,
    noslip_iterations: int | None = None,
    tolerance: float | None = None,
    iterations: int | None = None,
) -> MujocoRun:
    """Run the MJCF model of ``top`` (:func:`mjcf`) from the initial state of
    :func:`tippetop.dynamics.simulate` (the same arguments) and sample it at the same times.

    The samples are every ``dt_out`` (a whole multiple of the timestep; ``t_end`` too) and at
    ``t_end``. ``inversion_time`` is located at one-step resolution by replaying, from MuJoCo's
    saved state, the sampling interval in which theta passes pi/2. Unlike ``simulate``, a run goes
    on through a lift-off: the normal force is then 0.

    Parameters
    ----------
    top : TippeTop
        The top.
    mu : float
        The Coulomb friction coefficient, in [0, 1e6].
    theta0, omega3_0 : float or None
        The start spelled out, as the fields of :class:`~tippetop.dynamics.Start` (both required
        unless ``start`` is given); not together with ``start``.
    t_end : float or None
        The end of the run in s, at most :data:`MAX_STEPS` timesteps; not together with ``settings``.
    theta_dot0, phi_dot0, nu_x0, nu_y0 : float or None
        The rest of the start spelled out, as the fields of :class:`~tippetop.dynamics.Start`
        (0 when None); not together with ``start``.
    start : ~tippetop.dynamics.Start or None
        The start as one object.
    settings : ~tippetop.dynamics.RunSettings or None
        ``t_end`` and ``dt_out`` as one object (its rtol and atol do not apply: MuJoCo steps at a
        fixed timestep).
    dt_out : float or None
        The sampling interval in s (None: 1e-3 s); not together with ``settings``.
    contact : ContactSettings or None
        The contact and solver settings as one object; not together with the keywords below.
    timestep, solref, solreffriction, solimp, cone, solver, integrator, impratio, noslip_iterations, tolerance, iterations
        The contact and solver settings spelled out, as the fields of :class:`ContactSettings`
        (None: its default).

    Returns
    -------
    MujocoRun
        The run in the paper's variables, at the times of ``tippetop.dynamics.output_times(t_end, dt_out)``.

    Raises
    ------
    ~tippetop.validate.ArgumentError
        For bad input, before any work: each start rate is bounded by :data:`MAX_TURN_PER_STEP` /
        timestep; a start, run settings or contact settings given both as an object and spelled
        out, or a start or t_end given in neither form.
    ~tippetop.dynamics.SimulationError
        If MuJoCo meets a bad acceleration or state (it would otherwise reset the run silently), or
        theta lands exactly on a pole.
    """
    check_top(top)
    mu = check_mu(mu)
    contact = _contact(contact, timestep=timestep, solref=solref, solreffriction=solreffriction, solimp=solimp,
                       cone=cone, solver=solver, integrator=integrator, impratio=impratio,
                       noslip_iterations=noslip_iterations, tolerance=tolerance, iterations=iterations)
    run = _run_settings(settings, t_end, dt_out, contact.timestep)
    per, n_steps = _steps(run, contact.timestep)
    start = object_or_fields("start", start, Start, {"theta0": theta0, "omega3_0": omega3_0, "theta_dot0": theta_dot0,
                                                     "phi_dot0": phi_dot0, "nu_x0": nu_x0, "nu_y0": nu_y0},
                             ("theta0", "omega3_0"))
    _check_turn(start, contact.timestep)
    mujoco = _import_mujoco()
    xml, model, data = _build(mujoco, top, mu, contact, start)
    marks = list(range(0, n_steps, per)) + [n_steps]
    rows, inversion_step = _step(mujoco, model, data, marks, contact.timestep, start.theta0 < math.pi / 2)
    info = {"engine": f"MuJoCo {mujoco.__version__}", "settings": asdict(contact), "nsteps": n_steps, "xml": xml}
    return _assemble(top, mu, run, rows, inversion_step, contact.timestep, info)


def _run_settings(settings: RunSettings | None, t_end, dt_out, timestep: float) -> RunSettings:
    """The run's t_end and dt_out, ``settings`` or spelled out, with t_end bounded by the step budget
    (checked first: t_end = 1e6 s is refused for the budget, not for its number of samples)."""
    budget = min(T_END_MAX, MAX_STEPS * timestep)
    hint = f"the step budget is tippetop.engine.MAX_STEPS = {MAX_STEPS} steps of timestep={timestep!r} s"
    if settings is None and t_end is not None:
        t_end = real("t_end", t_end, 0.0, budget, lo_open=True, hint=hint)
    run = object_or_fields("settings", settings, RunSettings, {"t_end": t_end, "dt_out": dt_out}, ("t_end",))
    real("t_end", run.t_end, 0.0, budget, lo_open=True, hint=hint)
    return run


def _steps(run: RunSettings, timestep: float) -> tuple[int, int]:
    """(MuJoCo steps per sample, steps in all): dt_out and t_end must be whole multiples of timestep."""
    per = round(run.dt_out / timestep)
    if per < 1 or abs(per * timestep - run.dt_out) > 1e-9 * run.dt_out:
        raise ArgumentError("dt_out", f"a whole multiple of timestep = {timestep!r} s", run.dt_out)
    n_steps = round(run.t_end / timestep)
    if abs(n_steps * timestep - run.t_end) > 1e-9 * run.t_end or n_steps < 1:
        raise ArgumentError("t_end", f"a whole multiple of timestep = {timestep!r} s", run.t_end)
    return per, n_steps


def _check_turn(start: Start, timestep: float) -> None:
    """Each start rate turns the top by at most :data:`MAX_TURN_PER_STEP` per step."""
    turn = MAX_TURN_PER_STEP / timestep
    for name in ("omega3_0", "theta_dot0", "phi_dot0"):
        real(name, getattr(start, name), -turn, turn,
             hint=f"at most {MAX_TURN_PER_STEP} rad per MuJoCo step of timestep={timestep!r} s; lower the timestep")


def _build(mujoco, top: TippeTop, mu: float, contact: ContactSettings, start: Start):
    """(xml, MjModel, MjData) of the model, the data at the initial state."""
    xml = _write_mjcf(top, mu, contact)
    qpos0, qvel0 = initial_state(top, **start.kwargs())
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    data.qvel[:] = qvel0
    return xml, model, data


def _step(mujoco, model, data, marks: list[int], timestep: float, watch: bool):
    """Step from each mark to the next, recording the state at each (:func:`_record`); while ``watch``,
    find the first step with theta >= pi/2 by replaying its interval. Returns (rows, that step or None)."""
    force6 = np.zeros(6)
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    saved = np.empty(mujoco.mj_stateSize(model, spec))
    rows = [_record(mujoco, model, data, force6)]
    inversion_step = None
    for k0, k1 in itertools.pairwise(marks):
        if watch:
            mujoco.mj_getState(model, data, saved, spec)
        mujoco.mj_step(model, data, k1 - k0)
        _check_warnings(mujoco, data, k1 * timestep)
        if watch and _inverted(data.qpos):
            mujoco.mj_setState(model, data, saved, spec)
            inversion_step = _replay(mujoco, model, data, k0, k1)
            watch = False
        rows.append(_record(mujoco, model, data, force6))
    return rows, inversion_step


def _replay(mujoco, model, data, k0: int, k1: int) -> int | None:
    """From the state at step ``k0``, step one at a time to the first step with theta >= pi/2, then on
    to ``k1`` (MuJoCo is deterministic: the same states as one call); that step, or None."""
    for j in range(k0, k1):
        mujoco.mj_step(model, data, 1)
        if _inverted(data.qpos):
            mujoco.mj_step(model, data, k1 - j - 1)
            return j + 1
    return None


def _assemble(top: TippeTop, mu: float, run: RunSettings, rows: list, inversion_step: int | None,
              timestep: float, info: dict) -> MujocoRun:
    """The :class:`MujocoRun` of the recorded rows (:func:`_record`) on the library's output grid."""
    qpos = np.array([r[0] for r in rows])
    qvel = np.array([r[1] for r in rows])
    t = output_times(run.t_end, run.dt_out)  # the library's grid: k dt_out (= MuJoCo's k per timestep up to rounding)
    if t.size != len(rows):  # pragma: no cover - guarded by the whole-multiple checks
        raise RuntimeError(f"output grid mismatch: {t.size} times, {len(rows)} samples")
    if not (np.all(np.isfinite(qpos)) and np.all(np.isfinite(qvel))):  # pragma: no cover - _check_warnings stops first
        raise SimulationError("MuJoCo's state became non-finite", float(t[np.argmax(~np.isfinite(qpos).all(1))]))
    try:
        st = paper_state(top, qpos, qvel)
    except ArgumentError as exc:  # theta reached 0 or pi exactly: the paper's phi_dot is undefined there
        raise SimulationError(f"theta reached 0 or pi, where the Euler angles are singular ({exc})",
                              run.t_end) from None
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
        info={**info, "qpos": qpos, "qvel": qvel},
    )
