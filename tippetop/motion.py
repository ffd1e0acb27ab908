"""The equations of motion (ddth3)-(nu_y3) with the normal force (equ_for_g_n), written once, as
numba-compiled functions of the parameters ``p = (m, R, alpha, I1, I3, g, mu, theta level, slip
level)`` and the state ``y = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y)``.

:func:`equations` is the one copy of (ddth3)-(nu_y3), for any tangential friction force at the
contact point; a friction law is one function that gives it that force and g_n, chosen by an integer
code (:data:`FRICTION_LAWS`) inside the one compiled right-hand side :func:`rhs_nb`, so the integrator
never receives a function as an argument (numba 0.68 does not cache a function that takes a jitted
function as an argument). Two laws exist:

- ``"viscous"``, the paper's F = -mu g_n v_A (friction), for which :func:`equations` are the printed
  equations and g_n is (equ_for_g_n);
- ``"coulomb"``, |F| = mu g_n against v_A while the top glides (the viscous equations with mu / |v_A|),
  and, while v_A = 0, the force that keeps the top rolling (:func:`rolling_force`) as long as it lies
  in the friction cone |F| <= mu g_n. Its switches are events: the gliding speed falling to
  ``p[P_SLIP_EPS]`` (:data:`EVENT_SLIP_STOP`) and the rolling force reaching the cone
  (:data:`EVENT_STICK_LIMIT`); :func:`tippetop.simulate` restarts the run at each.

A new law is one function here, one branch in :func:`rhs_nb` and :func:`normal_force_nb`, its name in
:data:`FRICTION_LAWS`, and, where it switches, an event code in :func:`event_nb`.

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

__all__ = ["COULOMB", "EVENT_CONTACT", "EVENT_POLE", "EVENT_SLIP_STOP", "EVENT_STICK_LIMIT", "EVENT_THETA",
           "FRICTION_LAWS", "N_PARAMS", "P_SLIP_EPS", "P_THETA_STOP", "VISCOUS", "check_friction", "equations",
           "event_nb", "normal_force_many", "normal_force_nb", "required_force", "rhs_nb", "rolling_force"]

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
#: the parameter vector p = (m, R, alpha, I1, I3, g, mu, theta level, slip speed level)
P_THETA_STOP, P_SLIP_EPS, N_PARAMS = 7, 8, 9

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}
# The paper's law is inlined into the right-hand side and it into the integrator's kernels (numba IR
# level): a compiled call per evaluation costs about 25 ns, 16 per step, +25 % run time. The Coulomb
# law's functions are ordinary compiled calls: inlined, they are type-inferred again at every call
# site and the first compilation took 122 s instead of 10 s.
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
def _contact_terms(p, y):  # pragma: no cover - compiled
    """(N0, Dg, kappa) of the vertical contact condition g_n Dg = N0 - kappa F_x, where F_x is the
    friction force along 2-hat x z-hat; with the paper's F_x = -mu g_n nu_x it is (equ_for_g_n)."""
    m, R, a, I1, I3, g = p[0], p[1], p[2], p[3], p[4], p[5]
    th, thd, phd, w3 = y[0], y[2], y[3], y[4]
    s, c = math.sin(th), math.cos(th)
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
    m, R, a, I1, I3 = p[0], p[1], p[2], p[3], p[4]
    th, thd, phd, w3, nx, ny = y[0], y[2], y[3], y[4], y[5], y[6]
    s, c = math.sin(th), math.cos(th)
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
    m, R, a, I1, I3 = p[0], p[1], p[2], p[3], p[4]
    th, thd, phd, w3 = y[0], y[2], y[3], y[4]
    s, c = math.sin(th), math.cos(th)
    n0, dg, kappa = _contact_terms(p, y)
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
    mu = p[6]
    gn, fx, fy = required_force(p, y)
    f = math.hypot(fx, fy)
    if f <= mu * gn:
        return gn, fx, fy, True
    n0, dg, kappa = _contact_terms(p, y)
    ux, uy = fx / f, fy / f
    gn = n0 / (dg + kappa * mu * ux)
    return gn, mu * gn * ux, mu * gn * uy, False


@numba.njit(**_INLINE)
def _viscous(p, mu, y, out):  # pragma: no cover - compiled
    """The paper's law F = -mu g_n v_A with coefficient ``mu``: (ddth3)-(nu_y3) with (equ_for_g_n)."""
    gn = _gn_viscous(p, mu, y)
    equations(p, y, gn, mu * gn, y[5], y[6], out)
    return gn


@numba.njit(**_JIT)
def _coulomb(p, y, out):  # pragma: no cover - compiled
    """Coulomb's law: gliding (v_A != 0), |F| = mu g_n against v_A, which is the viscous law with
    mu / |v_A|; at v_A = 0 the rolling force if the cone allows it (then d nu/dt = 0 exactly), else
    the cone's edge."""
    speed = math.hypot(y[5], y[6])
    if speed > 0.0:
        return _viscous(p, p[6] / speed, y, out)
    gn, fx, fy, inside = rolling_force(p, y)
    equations(p, y, gn, 1.0, -fx, -fy, out)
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
    return _gn_viscous(p, p[6], y)


@numba.njit(**_INLINE)
def rhs_nb(law, p, y, out):  # pragma: no cover - compiled
    """Write dy/dt of (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3) into ``out`` and return g_n
    (equ_for_g_n), for friction law ``law`` (a code of :data:`FRICTION_LAWS`): one function per
    law, each giving the friction force to :func:`equations`."""
    if law == COULOMB:
        return _coulomb(p, y, out)
    return _viscous(p, p[6], y, out)


@numba.njit(**_JIT)
def normal_force_many(law, p, Y, out):  # pragma: no cover - compiled
    """g_n at the states ``Y`` (7, n) into ``out`` (n,). Compiled once per friction law (``law`` is a
    compile-time constant), so that the viscous law's compiles no Coulomb code."""
    numba.literally(law)
    y = np.empty(7)
    for i in range(Y.shape[1]):
        for j in range(7):
            y[j] = Y[j, i]
        out[i] = normal_force_nb(law, p, y)


@numba.njit(**_INLINE)
def event_nb(code, law, p, y):  # pragma: no cover - compiled
    """The value of event ``code`` at the state ``y`` (see :data:`EVENT_CONTACT` and the others)."""
    if code == EVENT_CONTACT:
        return normal_force_nb(law, p, y)
    if code == EVENT_POLE:
        return math.sin(y[0])
    if code == EVENT_THETA:
        return y[0] - p[P_THETA_STOP]
    return _switch_event(code, p, y)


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
