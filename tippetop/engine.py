"""The same tippe top in an independent engine, MuJoCo (issue 17): :func:`mjcf` writes the MJCF
model of any :class:`~tippetop.model.TippeTop`, :func:`simulate_mujoco` runs it from the state
that :func:`tippetop.dynamics.simulate` starts from and returns a :class:`MujocoRun`.

The model (Section 2 of the paper)
----------------------------------
One free body whose frame sits at the centre of mass CM with its z axis along the symmetry axis
3-hat; mass m and principal moments (I1, I1, I3) about CM (``<inertial>``, so MuJoCo computes no
inertia from the geometry). The collision geometry is a sphere of radius R centred at the geometric
centre O = CM + alpha R 3-hat: the vector from CM to the lowest point A = O - R z-hat is then
a = R (alpha 3-hat - z-hat), the paper's (TT_diagram_3). The plane z = 0 is the table; gravity is
-g z-hat. The one contact is an explicit ``<pair>`` (the geoms themselves collide with nothing)
with ``condim=3`` and friction (mu, mu) in the two tangent directions: Coulomb's law
|F_t| <= mu g_n, no torsional and no rolling friction, as in the paper's model; with mu = 0 it has
``condim=1`` (normal force only).

Contact settings (the defaults of :func:`mjcf` and :func:`simulate_mujoco`; see CONVERGED)
------------------------------------------------------------------------------------------
MuJoCo's contacts are soft: the constraint force drives the penetration r towards
a_ref = -b r' - k r with k = 1/(d_max^2 tau^2 zeta^2), b = 2/(d_max tau), where
``solref = (tau, zeta)`` (time constant, damping ratio) and the impedance d of
``solimp = (d_min, d_max, width, mid, power)`` mixes that reference with the unconstrained motion
(d -> 1 is a hard contact; MuJoCo caps d at 0.9999). A resting top penetrates by about
(1 - d)/d g/k. The settings used here:

- ``solver="Newton"``, ``cone="elliptic"`` (the exact circular Coulomb cone; the pyramidal cone
  is a 4-sided polygon that makes the friction anisotropic), ``impratio=1``, no noslip iterations;
- ``solimp = (0.9999, 0.9999, 0.001, 0.5, 2)``: d = 0.9999 everywhere, the stiffest MuJoCo allows;
- ``solref = (tau, 1)`` with tau = 2 timestep (MuJoCo's own floor, ``refsafe``), critically damped,
  for the normal and (``solreffriction``, by default the same) the friction rows;
- ``integrator="RK4"``; solver ``tolerance=1e-12``, ``iterations=100``;
- ``timestep`` as in CONVERGED.

Convergence (``benchmarks/converge_engine.py``, MuJoCo 4.0.1, Example 1 from Fig. 3's start
theta(0) = 0.1 rad, omega3(0) = 155 rad/s; tau = solref[0], d = d_min = d_max)::

    =========  ========  ======  ====================  ===========  =======================  ==============
    timestep   tau       d       mu = 0, 2 s:          mu = 0.3, 12 s:
                                 max |dtheta| vs       lambda       max gliding speed,       inversion
                                 ``simulate`` (rad)    rel. drift   energy change            (theta = pi/2)
    =========  ========  ======  ====================  ===========  =======================  ==============
    2e-4       4e-4      0.9999  2.2e-6                5.3e-5       1.1 m/s, -62 %           4.025 s
    1e-4       2e-4      0.9999  5.6e-7                2.9e-5       1.0 m/s, -62 %           7.1205 s
    5e-5       1e-4      0.9999  1.4e-7                1.8e-9       4.8e-4 m/s, -0.056 %     none by 12 s
    2.5e-5     5e-5      0.9999  3.7e-8                1.8e-10      2.5e-5 m/s, -0.00089 %   none by 12 s
    5e-5       4e-4      0.9999  2.3e-6                2.5e-5       1.1 m/s, -62 %           4.0966 s
    5e-5       1.6e-3    0.9999  3.4e-5                1.2e-4       1.1 m/s, -62 %           1.7655 s
    5e-5       1e-4      0.99    1.4e-7                9.8e-10      4.5e-4 m/s, -0.049 %     none by 12 s
    5e-5       1e-4      0.9     1.5e-7                1.6e-9       2.3e-4 m/s, -0.028 %     none by 12 s
    =========  ========  ======  ====================  ===========  =======================  ==============

At mu = 0.3, theta(t) over 2 s differs from the finest row's by 2.8e-4 rad at timestep 5e-5 s
(1.3e-3 at 1e-4, 7.7e-3 at 2e-4). The chosen settings, :data:`CONVERGED`, are timestep 5e-5 s with
tau = 1e-4 s and d = 0.9999: the frictionless theta agrees with the paper's equations to 1.4e-7 rad
(the target is 2e-4), lambda drifts by 1.8e-9 (target 1e-6), and theta over 2 s at mu = 0.3 is
within 2.8e-4 rad of the run with half the timestep. A 12 s run costs about 240 000 steps
(~20 us each: RK4 solves the contact four times a step).

What limits the agreement (measured in the table):

- at mu = 0 the difference from the paper's rigid contact is the soft contact's lag: it scales as
  tau^2 (1.4e-7, 2.3e-6, 3.4e-5 rad for tau = 1e-4, 4e-4, 1.6e-3 s at one timestep; the same
  2.2e-6 rad for tau = 4e-4 s at timesteps 2e-4 and 5e-5 s), not with the timestep or the impedance
  d (0.9 to 0.9999 change it by < 5 %);
- at mu = 0.3 from Fig. 3's start (no gliding, v_A = 0) MuJoCo's Coulomb friction holds the top in
  rolling: it does not glide but creeps, |v_A| up to 2.5e-5 to 5e-4 m/s, at a speed set by the
  friction rows' time constant: at timestep 5e-5 s, normal tau 4e-4 s with friction tau 1e-4 s gives
  no inversion within 12 s and a creep below 1.2e-5 m/s over 2 s; normal tau 1e-4 s with friction
  tau 4e-4 s creeps at up to 3.3e-4 m/s and inverts at 4.06305 s, as both at 4e-4 s do (4.09655 s). In its sticking
  regime MuJoCo's soft Coulomb contact thus acts as a stiff viscous friction. The creep dissipates energy and so drives
  the paper's mechanism at a rate set by tau: the top inverts at 1.8 s (tau = 1.6e-3 s), 4.0-4.1 s
  (tau = 4e-4 s, either timestep) and 7.1 s (tau = 2e-4 s), and not within 12 s for tau <= 1e-4 s.
  MuJoCo's inversion time from a rolling start is therefore a property of its soft contact and
  does not converge; as the contact hardens the top keeps rolling: over 2 s theta follows the
  library's purely rolling top (:func:`tippetop.rolling.simulate_rolling`) within 1.5e-3 rad at
  timestep 1e-4 s and 4.7e-4 rad at 5e-5 s, and the friction used is at most 0.033 g_n.
  The soft contact also chatters: in 122 of the 40 000 steps of that 2 s run the sphere is up to
  1e-11 m above the plane and the normal force is 0 (none at mu = 0). The same holds for Cohen's top
  (omega3(0) = 100 rad/s): no inversion within 12 s at timesteps 5e-5 and 2.5e-5 s.
- from a gliding start (nu_y(0) = 0.3 m/s, mu = 0.3) the friction stops the gliding (|v_A| < 1 mm/s)
  at t = 0.038 s and the top rolls on near theta = 0.037; theta over 2 s differs from the run at
  timestep 2.5e-5 s by 7.6e-3 rad (1e-4 s) and 1.3e-3 rad (5e-5 s), and the pyramidal cone moves it
  by 6.4e-3 rad (at 5e-5 s): a comparison at the 2e-3 rad level from a gliding start needs the
  elliptic cone and timestep 2.5e-5 s; lambda drifts by < 5e-8 in these runs.
- lambda is conserved to 2e-9 while the top rolls or creeps; it drifts by 3e-5 to 1.2e-4 only in
  the softer runs that glide at ~1 m/s through the inversion. The drift is the torque of the
  friction applied at MuJoCo's contact point, the middle of the penetration, instead of at A:
  d lambda/dt = -(a' x F).a with CM + a' that point, which is (depth/2) (a' x F).z-hat, zero for a
  rigid contact. Integrated along the run with timestep 2e-4 s, tau = 4e-4 s it predicts a drift of
  5.49e-5 lambda(0) against the measured 5.27e-5 (difference 2.7e-6, the quadrature of the budget),
  so the offset accounts for the drift (``converge_engine.jellett_budget``).

State conversion
----------------
The library's state is (theta, theta_dot, phi_dot, omega3, nu_x, nu_y) with phi = 0 and the top
touching the plane. The Euler angles are those of Section 2: the body frame is
Rz(phi) Ry(theta) Rz(psi) of the world frame, so with phi = psi = 0 the body quaternion is
(cos theta/2, 0, sin theta/2, 0), the body axes are (1-hat, 2-hat, 3-hat) and the body angular
velocity is omega = (-phi_dot sin theta, theta_dot, omega3). The CM sits at height
R (1 - alpha cos theta) (A on the plane) and moves with s' = v_A - omega x a, where the gliding
velocity v_A = nu_x x-hat + nu_y y-hat is horizontal. MuJoCo's free joint takes qpos =
(CM position, quaternion) and qvel = (CM velocity in the world frame, angular velocity in the body
frame).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .dynamics import RunSettings, SimulationError, Start, check_mu, output_times
from .model import TippeTop, check_positive, check_top
from .validate import ArgumentError, reals

__all__ = ["CONVERGED", "MujocoRun", "initial_state", "mjcf", "paper_state", "simulate_mujoco"]

FloatArray = NDArray[np.float64]

CONES = ("elliptic", "pyramidal")
SOLVERS = ("Newton", "CG", "PGS")
INTEGRATORS = ("RK4", "Euler", "implicit", "implicitfast")

#: the settings chosen from the convergence table (see the module docstring); solref defaults to
#: (2 timestep, 1) = (1e-4 s, 1) and solimp to d = 0.9999
CONVERGED = {"timestep": 5e-5}
_DEFAULT_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
_ZHAT = np.array([0.0, 0.0, 1.0])


def _import_mujoco():
    try:
        import mujoco
    except ImportError as exc:  # pragma: no cover - mujoco is a dependency
        raise ImportError("tippetop.engine needs the mujoco package (pip install mujoco)") from exc
    return mujoco


def _check_choice(name: str, value: str, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise ValueError(f"{name} must be one of {choices!r}; got {name}={value!r}")
    return value


def _check_solref(name: str, solref, timestep: float) -> tuple[float, float]:
    try:
        tau, zeta = (float(v) for v in solref)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a pair (timeconst, dampratio); got {name}={solref!r}") from exc
    if not (math.isfinite(tau) and tau >= 2.0 * timestep * (1 - 1e-12)):
        raise ValueError(
            f"{name}[0] (the contact time constant) must be finite and >= 2 timestep = {2 * timestep!r} s "
            f"(below it MuJoCo silently raises it to 2 timestep); got {name}={solref!r}"
        )
    if not (math.isfinite(zeta) and zeta > 0):
        raise ValueError(f"{name}[1] (the damping ratio) must be finite and > 0; got {name}={solref!r}")
    return tau, zeta


def _contact_settings(timestep, solref, solimp, cone, solver, integrator, impratio, noslip_iterations,
                      tolerance, iterations, solreffriction=None):
    """The checked contact and solver settings as a dict (the values written into the MJCF)."""
    timestep = check_positive("timestep", timestep)
    if timestep > 1e-3:
        raise ValueError(f"timestep must lie in (0, 1e-3] s (the top spins at ~100 rad/s); got timestep={timestep!r}")
    if solref is None:
        solref = (2.0 * timestep, 1.0)
    solref = _check_solref("solref", solref, timestep)
    solreffriction = solref if solreffriction is None else _check_solref("solreffriction", solreffriction, timestep)
    try:
        imp = tuple(float(v) for v in solimp)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"solimp must be 5 numbers (dmin, dmax, width, mid, power); got solimp={solimp!r}") from exc
    if len(imp) != 5:
        raise ValueError(f"solimp must be 5 numbers (dmin, dmax, width, mid, power); got solimp={solimp!r}")
    dmin, dmax, width, mid, power = imp
    if not (1e-4 <= dmin <= 0.9999 and 1e-4 <= dmax <= 0.9999):
        raise ValueError(f"solimp dmin and dmax must lie in [0.0001, 0.9999] (MuJoCo clamps outside); got solimp={solimp!r}")
    if not (math.isfinite(width) and width > 0 and 0 < mid < 1 and math.isfinite(power) and power >= 1):
        raise ValueError(f"solimp needs width > 0, 0 < mid < 1 and power >= 1; got solimp={solimp!r}")
    impratio = check_positive("impratio", impratio)
    tolerance = check_positive("tolerance", tolerance)
    for name, v in (("noslip_iterations", noslip_iterations), ("iterations", iterations)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < (0 if name == "noslip_iterations" else 1):
            lo = 0 if name == "noslip_iterations" else 1
            raise ValueError(f"{name} must be an integer >= {lo}; got {name}={v!r}")
    return {
        "timestep": timestep,
        "solref": solref,
        "solreffriction": solreffriction,
        "solimp": imp,
        "cone": _check_choice("cone", cone, CONES),
        "solver": _check_choice("solver", solver, SOLVERS),
        "integrator": _check_choice("integrator", integrator, INTEGRATORS),
        "impratio": impratio,
        "noslip_iterations": int(noslip_iterations),
        "tolerance": tolerance,
        "iterations": int(iterations),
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

    ``solref`` defaults to (2 timestep, 1) and ``solreffriction`` (the friction rows' own reference
    dynamics) to ``solref``; the other settings are described in the module docstring. Raises ``ValueError`` for a bad top, mu or setting."""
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
      <inertial pos="0 0 0" mass="{top.m!r}" diaginertia="{top.I1!r} {top.I1!r} {top.I3!r}"/>
      <geom name="sphere" type="sphere" size="{R!r}" pos="0 0 {a * R!r}" contype="0" conaffinity="0"/>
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
    """MuJoCo's free-joint ``(qpos, qvel)`` of the library's initial state (see the module docstring):
    phi = psi = 0, A on the plane, body angular velocity (-phi_dot sin theta, theta_dot, omega3) and
    CM velocity v_A - omega x a with v_A = (nu_x, nu_y, 0)."""
    check_top(top)
    start = Start(theta0, omega3_0, theta_dot0, phi_dot0, nu_x0, nu_y0)  # the simulators' one set of checks
    theta0, w3, thd, phd, nx, ny = (start.theta0, start.omega3_0, start.theta_dot0, start.phi_dot0, start.nu_x0,
                                    start.nu_y0)
    s, c = math.sin(theta0), math.cos(theta0)
    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])  # Ry(theta): columns 1-hat, 2-hat, 3-hat
    w_body = np.array([-phd * s, thd, w3])
    a = top.R * (top.alpha * rot[:, 2] - _ZHAT)
    v_cm = np.array([nx, ny, 0.0]) - np.cross(rot @ w_body, a)
    qpos = np.array([0.0, 0.0, -a[2], math.cos(theta0 / 2), 0.0, math.sin(theta0 / 2), 0.0])
    qvel = np.concatenate([v_cm, w_body])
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
    theta = np.arccos(np.clip(e3[:, 2], -1.0, 1.0))
    phi = np.unwrap(np.arctan2(e3[:, 1], e3[:, 0]))
    w_body = qvel[:, 3:6]
    w = np.einsum("nij,nj->ni", M, w_body)
    L = np.einsum("nij,nj->ni", M, w_body * np.array([top.I1, top.I1, top.I3]))
    a = top.R * (top.alpha * e3 - _ZHAT)
    vA = qvel[:, 0:3] + np.cross(w, a)
    cp, sp = np.cos(phi), np.sin(phi)
    xhat = np.stack([cp, sp, np.zeros_like(cp)], axis=1)
    yhat = np.stack([-sp, cp, np.zeros_like(cp)], axis=1)
    one = np.cos(theta)[:, None] * xhat - np.sin(theta)[:, None] * _ZHAT
    with np.errstate(divide="ignore", invalid="ignore"):
        phi_dot = -np.einsum("ni,ni->n", w, one) / np.sin(theta)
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
    Raises ``ValueError`` for bad input and :class:`~tippetop.dynamics.SimulationError` if MuJoCo
    meets a bad acceleration or state (it would otherwise reset the run silently). Unlike
    ``simulate``, a run goes on through a lift-off: the normal force is then 0."""
    mujoco = _import_mujoco()
    check_top(top)
    mu = check_mu(mu)
    settings = _contact_settings(timestep, solref, solimp, cone, solver, integrator, impratio, noslip_iterations,
                                 tolerance, iterations, solreffriction)
    xml = _write_mjcf(top, mu, settings)
    qpos0, qvel0 = initial_state(top, theta0, omega3_0, theta_dot0, phi_dot0, nu_x0, nu_y0)
    run = RunSettings(t_end, dt_out)  # the simulators' bounds on t_end and the number of samples
    t_end, dt_out = run.t_end, run.dt_out
    per = round(dt_out / timestep)
    if per < 1 or abs(per * timestep - dt_out) > 1e-9 * dt_out:
        raise ValueError(
            f"dt_out must be a whole multiple of timestep = {timestep!r} s; got dt_out={dt_out!r}"
        )
    n_steps = round(t_end / timestep)
    if abs(n_steps * timestep - t_end) > 1e-9 * t_end or n_steps < 1:
        raise ValueError(f"t_end must be a whole multiple of timestep = {timestep!r} s; got t_end={t_end!r}")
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
    st = paper_state(top, qpos, qvel)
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
