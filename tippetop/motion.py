"""The equations of motion (ddth3)-(nu_y3) with the normal force (equ_for_g_n), written once, as
numba-compiled functions of the parameters ``p = (m, R, alpha, I1, I3, g, mu, theta level, slip
level)`` and the state ``y = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y)``.

:func:`equations` is the one copy of (ddth3)-(nu_y3), for any tangential friction force at the
contact point; a friction law is one function that gives it that force and g_n, chosen by an integer
code (:data:`FRICTION_LAWS`): inside the one compiled right-hand side :func:`rhs_nb`, and in the
integrator's per-law kernels by a branch on that code to the law's own entry (:func:`viscous_rhs`), so
the integrator never receives a function as an argument (numba 0.68 does not cache a function that
takes a jitted function as an argument). Two laws exist:

- ``"viscous"``, the paper's F = -mu g_n v_A (friction), for which :func:`equations` are the printed
  equations and g_n is (equ_for_g_n);
- ``"coulomb"``, |F| = mu g_n against v_A while the top glides (the viscous equations with mu / |v_A|),
  and, while v_A = 0, the force that keeps the top rolling (:func:`rolling_force`) as long as it lies
  in the friction cone |F| <= mu g_n. Its switches are events: the gliding speed falling to
  ``p[P_SLIP_EPS]`` (:data:`EVENT_SLIP_STOP`) and the rolling force reaching the cone
  (:data:`EVENT_STICK_LIMIT`); :func:`tippetop.simulate` restarts the run at each.

A new law is one function here (with a branch-free entry, as :func:`viscous_rhs`), one branch in
:func:`rhs_nb` and :func:`normal_force_nb` and in the integrator's per-law kernels
(:mod:`tippetop.integrator`, ``_stages_for`` and ``_once``), its name in :data:`FRICTION_LAWS`, and,
where it switches, an event code in :func:`event_nb`.

The plain-Python forms of the same functions (``.py_func``) are the reference path that
:func:`tippetop.simulate_reference` integrates with SciPy; the independent checks of the algebra
are the SymPy derivation (:mod:`tippetop.symbolic.eom`), the vector model
(:mod:`tippetop.vector_model`) and, for the rolling force, the purely rolling top
(:mod:`tippetop.rolling`).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["COULOMB", "EVENT_CAP", "EVENT_CONTACT", "EVENT_POLE", "EVENT_SLIP_STOP", "EVENT_STICK_LIMIT",
           "EVENT_THETA", "FRICTION_LAWS", "N_PARAMS", "POLE", "POLE_CAP_IN", "POLE_CAP_OUT", "P_PHI_REF",
           "P_SLIP_EPS", "P_THETA_STOP", "VISCOUS", "check_friction", "coulomb_rhs", "equations", "euler_from_pole",
           "euler_from_pole_many", "event_nb", "normal_force_many", "normal_force_nb", "pole_from_euler",
           "pole_rhs", "required_force", "rhs_nb", "rolling_force", "state_event_nb", "vector_form",
           "viscous_rhs"]

#: the paper's viscous friction law F = -mu g_n v_A, (friction)
VISCOUS = 0
#: Coulomb's law: |F| = mu g_n against v_A while the top glides; while v_A = 0, the force that keeps
#: it rolling, as long as that force lies in the cone |F| <= mu g_n (beyond the paper)
COULOMB = 1
#: the friction laws by name, as ``simulate(..., friction=name)`` accepts them
FRICTION_LAWS = {"viscous": VISCOUS, "coulomb": COULOMB}

#: event codes: g_n (the top stays in contact while it is > 0), sin(theta) (Euler angles singular at
#: 0), theta minus the level ``p[P_THETA_STOP]``, the gliding speed |v_A| minus ``p[P_SLIP_EPS]``
#: (Coulomb: the gliding stops) and the margin mu g_n - |F| of the rolling force inside the friction
#: cone (Coulomb: rolling needs more friction than the cone allows)
EVENT_CONTACT, EVENT_POLE, EVENT_THETA, EVENT_SLIP_STOP, EVENT_STICK_LIMIT = 0, 1, 2, 3, 4
#: the parameter vector p = (m, R, alpha, I1, I3, g, mu, theta level, slip speed level, phi of the
#: polar chart)
P_THETA_STOP, P_SLIP_EPS, P_PHI_REF, N_PARAMS = 7, 8, 9, 10

#: the integrator's code for the paper's viscous law written in the polar chart (:func:`pole_rhs`), the
#: state ``c = (3-hat_X, 3-hat_Y, omega_X, omega_Y, omega_Z, r_dot_X, r_dot_Y)``, which has no singularity
#: at theta = pi; not a friction law of its own
POLE = 2
#: the polar cap of a viscous run: it changes to the polar chart where pi - theta falls to POLE_CAP_IN and
#: back to the Euler angles where pi - theta rises to POLE_CAP_OUT (rad)
POLE_CAP_IN, POLE_CAP_OUT = 1e-5, 1e-4
#: event code of the cap: min(theta, pi - theta - POLE_CAP_IN) in the Euler angles (it watches the pole
#: theta = 0 too), sin(theta) - sin(POLE_CAP_OUT) in the polar chart
EVENT_CAP = 5

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}
# The paper's law is inlined into the right-hand side and it into the integrator's kernels (numba IR
# level): a compiled call per evaluation costs about 25 ns, 16 per step, +25 % run time. So is Coulomb's
# gliding law, _coulomb, now that each law's loop types only its own law (one more second of the first
# Coulomb compile, runs about a sixth faster). Its rolling force is inlined too, sharing sin/cos(theta)
# with the equations (_rolling_force, _equations): a rolling evaluation fell from about 115 to 72 ns,
# the Coulomb explorer's 200 s move by 13 %, for one to four more seconds of the first Coulomb compile
# (with every law's code typed in every loop, inlining them all once took 122 s instead of 10 s).
_INLINE = _JIT | {"inline": "always"}


def check_friction(friction: str) -> int:
    """The integer code of the friction law named ``friction``.

    Parameters
    ----------
    friction : str
        A name of :data:`FRICTION_LAWS`: ``"viscous"`` (the paper's law (friction)) or ``"coulomb"``.

    Returns
    -------
    int
        Its code, :data:`VISCOUS` or :data:`COULOMB`.

    Raises
    ------
    ValueError
        ``friction`` is not one of the names; the message lists them.
    """
    if not isinstance(friction, str) or friction not in FRICTION_LAWS:
        raise ValueError(f"friction must be one of {sorted(FRICTION_LAWS)}; got friction={friction!r}")
    return FRICTION_LAWS[friction]


@numba.njit(**_INLINE)
def _contact_terms(p, y, s, c):  # pragma: no cover - compiled
    """(N0, Dg, kappa) of the vertical contact condition g_n Dg = N0 - kappa F_x, where F_x is the
    friction force along 2-hat x z-hat; with the paper's F_x = -mu g_n nu_x it is (equ_for_g_n).
    ``s, c`` are sin(theta), cos(theta), computed once by the caller (as in :func:`_equations`)."""
    m, R, a, I1, I3, g = p[0], p[1], p[2], p[3], p[4], p[5]
    thd, phd, w3 = y[2], y[3], y[4]
    n0 = m * g * I1 + m * R * a * (c * (I1 * phd * phd * s * s + I1 * thd * thd) - I3 * phd * w3 * s * s)
    return n0, I1 + m * R * R * a * a * s * s, m * R * R * a * s * (1 - a * c)


@numba.njit(**_INLINE)
def _gn_viscous(p, mu, y):  # pragma: no cover - compiled
    """g_n of (equ_for_g_n) for the viscous law with coefficient ``mu`` (the printed formula)."""
    m, R, a, I1, I3, g = p[0], p[1], p[2], p[3], p[4], p[5]
    th, thd, phd, w3, nx = y[0], y[2], y[3], y[4], y[5]
    s, c = math.sin(th), math.cos(th)
    return (m * g * I1 + m * R * a * (c * (I1 * phd * phd * s * s + I1 * thd * thd) - I3 * phd * w3 * s * s)) / (
        I1 + m * R * R * a * a * s * s - m * R * R * a * s * (1 - a * c) * mu * nx
    )


@numba.njit(**_INLINE)
def equations(p, y, gn, k, ex, ey, out):  # pragma: no cover - compiled
    """Write dy/dt of (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3) into ``out`` for the normal force
    ``gn`` and a tangential friction force F = -k (ex (2-hat x z-hat) + ey 2-hat) at the contact point.

    The paper's law is k = mu g_n, (ex, ey) = (nu_x, nu_y): then these are the printed equations,
    term by term in the printed order (so a run is bit-identical to one of the printed form); any
    other force is k = 1, (ex, ey) = -(F_x, F_y)."""
    _equations(p, y, math.sin(y[0]), math.cos(y[0]), gn, k, ex, ey, out)


@numba.njit(**_INLINE)
def _equations(p, y, s, c, gn, k, ex, ey, out):  # pragma: no cover - compiled
    """:func:`equations` with ``s, c`` = sin(theta), cos(theta) given: the rolling force and the
    equations share them (computed in each, a rolling right-hand side took about 1.6 times as long)."""
    m, R, a, I1, I3 = p[0], p[1], p[2], p[3], p[4]
    thd, phd, w3, nx, ny = y[2], y[3], y[4], y[5], y[6]
    out[0] = thd
    out[1] = phd
    out[2] = s / I1 * (I1 * phd * phd * c - I3 * w3 * phd - R * a * gn) + R * k * ex / I1 * (1 - a * c)
    out[3] = (I3 * thd * w3 - 2 * I1 * thd * phd * c - k * ey * R * (a - c)) / (I1 * s)
    out[4] = -k * ey * R * s / I3
    out[5] = (
        R * s / I1 * (phd * w3 * (I3 * (1 - a * c) - I1) + gn * R * a * (1 - a * c) - I1 * a * (thd * thd + phd * phd * s * s))
        - k * ex / (m * I1) * (I1 + m * R * R * (1 - a * c) ** 2)
        + phd * ny
    )
    out[6] = (
        -k * ey / (m * I1 * I3) * (I1 * I3 + m * R * R * I3 * (a - c) ** 2 + m * R * R * I1 * s * s)
        + w3 * thd * R / I1 * (I3 * (a - c) + I1 * c)
        - phd * nx
    )


@numba.njit(**_INLINE)
def required_force(p, y):  # pragma: no cover - compiled
    """(g_n, F_x, F_y) at a state with v_A = 0: the friction force that keeps v_A = 0
    (d nu_x/dt = d nu_y/dt = 0 in (nu_x3), (nu_y3)) and g_n from the contact condition with it,
    whether or not the cone allows it."""
    return _required_force(p, y, math.sin(y[0]), math.cos(y[0]))


@numba.njit(**_INLINE)
def _required_force(p, y, s, c):  # pragma: no cover - compiled
    """:func:`required_force` with ``s, c`` = sin(theta), cos(theta) given."""
    m, R, a, I1, I3 = p[0], p[1], p[2], p[3], p[4]
    thd, phd, w3 = y[2], y[3], y[4]
    n0, dg, kappa = _contact_terms(p, y, s, c)
    # nu_x3 at nu = 0: A_x + Q_x g_n + c_xx F_x = 0 with g_n = (N0 - kappa F_x) / Dg
    ax = R * s / I1 * (phd * w3 * (I3 * (1 - a * c) - I1) - I1 * a * (thd * thd + phd * phd * s * s))
    qx = R * s / I1 * R * a * (1 - a * c)
    cxx = (I1 + m * R * R * (1 - a * c) ** 2) / (m * I1)
    fx = -(ax + qx * n0 / dg) / (cxx - qx * kappa / dg)
    # nu_y3 at nu = 0: B_y + c_yy F_y = 0
    by = w3 * thd * R / I1 * (I3 * (a - c) + I1 * c)
    cyy = (I1 * I3 + m * R * R * I3 * (a - c) ** 2 + m * R * R * I1 * s * s) / (m * I1 * I3)
    fy = -by / cyy
    return (n0 - kappa * fx) / dg, fx, fy


@numba.njit(**_JIT)
def rolling_force(p, y):  # pragma: no cover - compiled
    """(g_n, F_x, F_y, inside) at a state with v_A = 0: the force of :func:`required_force` and
    whether it lies in the cone |F| <= mu g_n. Outside, the force is the cone's edge in its direction
    (the Coulomb force at the onset of gliding, continuous with the rolling force at the cone)."""
    return _rolling_force(p, y, math.sin(y[0]), math.cos(y[0]))


@numba.njit(**_INLINE)
def _rolling_force(p, y, s, c):  # pragma: no cover - compiled
    """:func:`rolling_force` with ``s, c`` = sin(theta), cos(theta) given, inlined into the Coulomb
    law's right-hand side (one exit: with an early return for the inside of the cone the inlined copy
    ran as slowly as a compiled call)."""
    mu = p[6]
    gn, fx, fy = _required_force(p, y, s, c)
    f = math.hypot(fx, fy)
    inside = f <= mu * gn
    if not inside:
        n0, dg, kappa = _contact_terms(p, y, s, c)
        ux, uy = fx / f, fy / f
        gn = n0 / (dg + kappa * mu * ux)
        fx, fy = mu * gn * ux, mu * gn * uy
    return gn, fx, fy, inside


@numba.njit(**_INLINE)
def _viscous(p, mu, y, out):  # pragma: no cover - compiled
    """The paper's law F = -mu g_n v_A with coefficient ``mu``: (ddth3)-(nu_y3) with (equ_for_g_n)."""
    gn = _gn_viscous(p, mu, y)
    equations(p, y, gn, mu * gn, y[5], y[6], out)
    return gn


@numba.njit(**_INLINE)
def _coulomb(p, y, out):  # pragma: no cover - compiled
    """Coulomb's law: gliding (v_A != 0), |F| = mu g_n against v_A, which is the viscous law with
    mu / |v_A|; at v_A = 0 the rolling force if the cone allows it (then d nu/dt = 0 exactly), else
    the cone's edge."""
    speed = math.hypot(y[5], y[6])
    if speed > 0.0:
        return _viscous(p, p[6] / speed, y, out)
    s, c = math.sin(y[0]), math.cos(y[0])
    gn, fx, fy, inside = _rolling_force(p, y, s, c)
    _equations(p, y, s, c, gn, 1.0, -fx, -fy, out)
    if inside:
        out[5] = 0.0
        out[6] = 0.0
    return gn


@numba.njit(**_JIT)
def _gn_coulomb(p, y):  # pragma: no cover - compiled
    """g_n under Coulomb's law: gliding, (equ_for_g_n) with mu / |v_A|; rolling, from the rolling force."""
    speed = math.hypot(y[5], y[6])
    if speed > 0.0:
        return _gn_viscous(p, p[6] / speed, y)
    return rolling_force(p, y)[0]


@numba.njit(**_INLINE)
def normal_force_nb(law, p, y):  # pragma: no cover - compiled
    """g_n of (equ_for_g_n) at the state ``y`` for friction law ``law`` (a code of
    :data:`FRICTION_LAWS`)."""
    if law == COULOMB:
        return _gn_coulomb(p, y)
    if law == POLE:
        return _pole_gn(p, y)
    return _gn_viscous(p, p[6], y)


@numba.njit(**_INLINE)
def rhs_nb(law, p, y, out):  # pragma: no cover - compiled
    """Write dy/dt of (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3) into ``out`` and return g_n
    (equ_for_g_n), for friction law ``law`` (a code of :data:`FRICTION_LAWS`): one function per
    law, each giving the friction force to :func:`equations`."""
    if law == COULOMB:
        return _coulomb(p, y, out)
    if law == POLE:
        return pole_rhs(p, y, out)
    return _viscous(p, p[6], y, out)


@numba.njit(**_INLINE)
def viscous_rhs(p, y, out):  # pragma: no cover - compiled
    """:func:`rhs_nb` under the paper's law, without the branch on the law.

    The integrator's kernels are compiled once per law, with the law a constant of their closure, and
    call the law's own function under a branch on it, which numba folds before it inlines the callee;
    inlining :func:`rhs_nb` itself copied every law's code into the caller before the branch inside it
    was folded (0.7 s of a viscous run's first compile went to inlining Coulomb's law, never typed)."""
    return _viscous(p, p[6], y, out)


@numba.njit(**_INLINE)
def coulomb_rhs(p, y, out):  # pragma: no cover - compiled
    """:func:`rhs_nb` under Coulomb's law, without the branch on the law (as :func:`viscous_rhs`)."""
    return _coulomb(p, y, out)


@numba.njit(**_INLINE)
def _normal_force_many(law, p, Y, out):  # pragma: no cover - compiled
    """g_n at the states ``Y`` (7, n) into ``out`` (n,) for the law ``law``; inlined into each law's entry
    below, where the law is a constant, so numba drops the other law's branch before typing it (the
    viscous entry compiles no Coulomb code)."""
    y = np.empty(7)
    for i in range(Y.shape[1]):
        for j in range(7):
            y[j] = Y[j, i]
        out[i] = normal_force_nb(law, p, y)


# One compiled entry per law, as the integrator's (a call from Python with the law as an argument to
# numba.literally went through numba's compiler each time to find the literal's version: 68 ms a call,
# measured on 2401 states, against 0.07 ms through the entry).
@numba.njit(**_JIT)
def _normal_force_many_viscous(p, Y, out):  # pragma: no cover - compiled
    _normal_force_many(VISCOUS, p, Y, out)


@numba.njit(**_JIT)
def _normal_force_many_coulomb(p, Y, out):  # pragma: no cover - compiled
    _normal_force_many(COULOMB, p, Y, out)


_NORMAL_FORCE_MANY = {VISCOUS: _normal_force_many_viscous, COULOMB: _normal_force_many_coulomb}


def normal_force_many(law: int, p: np.ndarray, Y: np.ndarray, out: np.ndarray) -> None:
    """g_n of (equ_for_g_n) at the states ``Y`` into ``out``, under the friction law ``law``.

    Each law has its own compiled loop, compiled (or loaded from numba's cache) on its first use.

    Parameters
    ----------
    law : int
        A code of :data:`FRICTION_LAWS`.
    p : numpy.ndarray
        The parameter vector, shape (:data:`N_PARAMS`,).
    Y : numpy.ndarray
        States, shape (7, n), rows theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y.
    out : numpy.ndarray
        Where g_n goes, shape (n,).

    Raises
    ------
    ValueError
        ``law`` is not a code of :data:`FRICTION_LAWS`.
    """
    if law not in _NORMAL_FORCE_MANY:
        raise ValueError(f"law must be one of {sorted(_NORMAL_FORCE_MANY)} (FRICTION_LAWS); got law={law!r}")
    _NORMAL_FORCE_MANY[law](p, Y, out)


@numba.njit(**_INLINE)
def event_nb(code, law, p, y):  # pragma: no cover - compiled
    """The value of event ``code`` at the state ``y`` (see :data:`EVENT_CONTACT` and the others)."""
    if code == EVENT_CONTACT:
        return normal_force_nb(law, p, y)
    return state_event_nb(code, law, p, y)


@numba.njit(**_INLINE)
def state_event_nb(code, law, p, y):  # pragma: no cover - compiled
    """:func:`event_nb` for every event but the contact (``code`` is not :data:`EVENT_CONTACT`): what the
    integration loop inlines, which has g_n from the right-hand side (a copy of the g_n formula there
    would only lengthen its compile)."""
    if law == POLE:
        return _pole_event(code, p, y)
    if code == EVENT_POLE:
        return math.sin(y[0])
    if code == EVENT_THETA:
        return y[0] - p[P_THETA_STOP]
    if code == EVENT_CAP:  # also the pole theta = 0, where theta is the smaller one (the sign of sin(theta))
        return min(y[0], (math.pi - y[0]) - POLE_CAP_IN)
    if law == COULOMB:
        return _switch_event(code, p, y)
    return 1.0  # the switches are the Coulomb law's: under the viscous law a constant, which never crosses


@numba.njit(**_JIT)
def _switch_event(code, p, y):  # pragma: no cover - compiled
    """The Coulomb law's switches: |v_A| - p[P_SLIP_EPS] (:data:`EVENT_SLIP_STOP`, watched while
    the top glides), and the margin mu g_n - |F| of the rolling force in the cone
    (:data:`EVENT_STICK_LIMIT`, watched while it rolls; it depends on theta, theta_dot, phi_dot and
    omega3 only, so it is continuous where a step starts to glide)."""
    if code == EVENT_SLIP_STOP:
        return math.hypot(y[5], y[6]) - p[P_SLIP_EPS]
    gn, fx, fy = required_force(p, y)  # the force rolling needs, not the cone-capped one: the margin turns negative
    return p[6] * gn - math.hypot(fx, fy)


@numba.njit(**_INLINE)
def vector_form(m, R, al, I1, I3, g, mu, ex, ey, ez, wx, wy, wz, rdx, rdy):  # pragma: no cover - compiled
    """The vector form of (TT_equ) under the paper's law F = g_n (z - mu v_A), in the inertial frame:
    (d 3-hat/dt (3), d omega/dt (3), d^2 r/dt^2 (2), g_n) at the axis 3-hat = (ex, ey, ez), the angular
    velocity omega and the planar velocity r_dot of the centre of mass (:mod:`tippetop.vector_model`
    integrates it with SciPy; ``.py_func`` takes floats or NumPy arrays). Written from the vector
    equations alone, with no Euler angle: the independent check of (ddth3)-(nu_y3)."""
    k = 1.0 / I3 - 1.0 / I1
    # a = R (alpha 3 - z)
    ax, ay, az = R * al * ex, R * al * ey, R * (al * ez - 1.0)
    # d/dt 3 = omega x 3
    edx, edy, edz = wy * ez - wz * ey, wz * ex - wx * ez, wx * ey - wy * ex
    # v_A = s_dot + omega x a, horizontal part (its z part, -R alpha (omega x 3)_z + (omega x a)_z, is 0)
    vx = rdx + (wy * az - wz * ay)
    vy = rdy + (wz * ax - wx * az)
    # F / g_n = f = z - mu v_A;  p = I^-1 (a x f)
    fx, fy = -mu * vx, -mu * vy
    afx, afy, afz = ay - az * fy, az * fx - ax, ax * fy - ay * fx
    eu = ex * afx + ey * afy + ez * afz
    px, py, pz = afx / I1 + k * eu * ex, afy / I1 + k * eu * ey, afz / I1 + k * eu * ez
    # q = -I^-1 (I_dot omega), I_dot omega = (I3 - I1)(3.omega)(omega x 3)
    cw = (I3 - I1) * (ex * wx + ey * wy + ez * wz)
    ix, iy, iz = cw * edx, cw * edy, cw * edz
    ei = ex * ix + ey * iy + ez * iz
    qx, qy, qz = -(ix / I1 + k * ei * ex), -(iy / I1 + k * ei * ey), -(iz / I1 + k * ei * ez)
    # vertical row: m s_z_ddot = g_n - m g, s_z_ddot = -R alpha [omega_dot.(3 x z) + (omega x (omega x 3))_z]
    # with 3 x z = (e_Y, -e_X, 0) and omega_dot = g_n p + q
    wwe_z = wx * edy - wy * edx
    gn = (m * g - m * R * al * (qx * ey - qy * ex + wwe_z)) / (1.0 + m * R * al * (px * ey - py * ex))
    wdx, wdy, wdz = gn * px + qx, gn * py + qy, gn * pz + qz
    rddx, rddy = -mu * gn * vx / m, -mu * gn * vy / m
    return edx, edy, edz, wdx, wdy, wdz, rddx, rddy, gn


@numba.njit(**_INLINE)
def _pole_axis(y):  # pragma: no cover - compiled
    """The axis 3-hat of a polar-chart state: 3-hat_Z = -sqrt(1 - 3-hat_X^2 - 3-hat_Y^2) (theta > pi/2)."""
    ex, ey = y[0], y[1]
    return ex, ey, -math.sqrt((1.0 - ex * ex) - ey * ey)


@numba.njit(**_JIT)
def pole_rhs(p, y, out):  # pragma: no cover - compiled
    """dc/dt of the polar-chart state ``y`` = (3-hat_X, 3-hat_Y, omega_X, omega_Y, omega_Z, r_dot_X,
    r_dot_Y) into ``out``, and g_n: the vector form of (TT_equ) (:func:`vector_form`) with the paper's
    viscous law (mu = p[6]), for the axis below the horizontal (3-hat_Z < 0, theta > pi/2), where the
    Euler angles' pole theta = pi is an ordinary point. A compiled call in :func:`rhs_nb`, not inlined,
    so that the Euler angles' loop does not compile the chart's equations again (2 s of a first run)."""
    ex, ey, ez = _pole_axis(y)
    edx, edy, _edz, wdx, wdy, wdz, rddx, rddy, gn = vector_form(
        p[0], p[1], p[2], p[3], p[4], p[5], p[6], ex, ey, ez, y[2], y[3], y[4], y[5], y[6])
    out[0], out[1], out[2], out[3], out[4], out[5], out[6] = edx, edy, wdx, wdy, wdz, rddx, rddy
    return gn


@numba.njit(**_JIT)
def _pole_gn(p, y):  # pragma: no cover - compiled
    """g_n at the polar-chart state ``y``."""
    ex, ey, ez = _pole_axis(y)
    return vector_form(p[0], p[1], p[2], p[3], p[4], p[5], p[6], ex, ey, ez, y[2], y[3], y[4], y[5], y[6])[8]


@numba.njit(**_JIT)
def _pole_event(code, p, y):  # pragma: no cover - compiled
    """The events of the polar chart: theta minus the stop level, the cap's edge sin(theta) -
    sin(POLE_CAP_OUT); sin(theta) >= 0 has no sign change here (the chart has no pole)."""
    if code == EVENT_THETA:
        ex, ey, ez = _pole_axis(y)
        return math.atan2(math.hypot(ex, ey), ez) - p[P_THETA_STOP]
    if code == EVENT_CAP:
        return math.hypot(y[0], y[1]) - math.sin(POLE_CAP_OUT)
    return 1.0


@numba.njit(**_JIT)
def pole_from_euler(p, y, out):  # pragma: no cover - compiled
    """The polar-chart state of the Euler-angle state ``y`` into ``out``: 3-hat = sin(theta) x-hat +
    cos(theta) z-hat with x-hat = (cos phi, sin phi, 0), omega = -phi_dot sin(theta) 1-hat + theta_dot
    y-hat + omega3 3-hat (1-hat = cos(theta) x-hat - sin(theta) z-hat), r_dot = v_A - omega x a with
    v_A = nu_x x-hat + nu_y y-hat and a = R (alpha 3-hat - z-hat)."""
    R, al = p[1], p[2]
    th, ph, thd, phd, w3, nx, ny = y[0], y[1], y[2], y[3], y[4], y[5], y[6]
    st, ct, sp, cp = math.sin(th), math.cos(th), math.sin(ph), math.cos(ph)
    ex, ey, ez = st * cp, st * sp, ct
    b = -phd * st  # omega along 1-hat
    wx = b * ct * cp - thd * sp + w3 * ex
    wy = b * ct * sp + thd * cp + w3 * ey
    wz = -b * st + w3 * ez
    ax, ay, az = R * al * ex, R * al * ey, R * (al * ez - 1.0)
    out[0], out[1], out[2], out[3], out[4] = ex, ey, wx, wy, wz
    out[5] = nx * cp - ny * sp - (wy * az - wz * ay)
    out[6] = nx * sp + ny * cp - (wz * ax - wx * az)


@numba.njit(**_INLINE)
def euler_from_pole(p, c, out):  # pragma: no cover - compiled
    """The Euler-angle state of the polar-chart state ``c`` into ``out`` (the inverse of
    :func:`pole_from_euler`). phi is the azimuth of the axis within pi of p[P_PHI_REF], the value of
    phi where the run entered the chart (so phi jumps by 2 pi where the azimuth wraps); on the pole
    itself (3-hat_X = 3-hat_Y = 0) phi is p[P_PHI_REF] and phi_dot is 0, the limits being arbitrary."""
    R, al, ref = p[1], p[2], p[P_PHI_REF]
    ex, ey, ez = _pole_axis(c)
    wx, wy, wz, rdx, rdy = c[2], c[3], c[4], c[5], c[6]
    st = math.hypot(ex, ey)
    if st > 0.0:
        cp, sp = ex / st, ey / st
        d = math.atan2(ey, ex) - ref
        ph = ref + (d - 2 * math.pi * math.floor(d / (2 * math.pi) + 0.5))
    else:
        cp, sp, ph = math.cos(ref), math.sin(ref), ref
    b = (wx * cp + wy * sp) * ez - wz * st  # omega . 1-hat = -phi_dot sin(theta)
    ax, ay, az = R * al * ex, R * al * ey, R * (al * ez - 1.0)
    vx = rdx + (wy * az - wz * ay)
    vy = rdy + (wz * ax - wx * az)
    out[0], out[1], out[2] = math.atan2(st, ez), ph, -wx * sp + wy * cp
    out[3] = -b / st if st > 0.0 else 0.0
    out[4] = wx * ex + wy * ey + wz * ez
    out[5] = vx * cp + vy * sp
    out[6] = -vx * sp + vy * cp


@numba.njit(**_JIT)
def euler_from_pole_many(p, C, out):  # pragma: no cover - compiled
    """:func:`euler_from_pole` of the polar-chart states ``C`` (7, n) into ``out`` (7, n)."""
    c, y = np.empty(7), np.empty(7)
    for i in range(C.shape[1]):
        for j in range(7):
            c[j] = C[j, i]
        euler_from_pole(p, c, y)
        for j in range(7):
            out[j, i] = y[j]
