"""The equations of motion (ddth3)-(nu_y3) with the normal force (equ_for_g_n), written once, as
numba-compiled functions of the parameters ``p = (m, R, alpha, I1, I3, g, mu)`` and the state
``y = (theta, phi, theta_dot, phi_dot, omega3, nu_x, nu_y)``.

The friction law is chosen by an integer code (:data:`FRICTION_LAWS`) inside the one compiled
right-hand side :func:`rhs_nb`, so the integrator never receives a function as an argument (numba
0.68 does not cache a function that takes a jitted function as an argument) and a new law is one
function here plus one branch in :func:`rhs_nb` and :func:`normal_force_nb` and its name in
:data:`FRICTION_LAWS`. Only the paper's
viscous law F = -mu g_n v_A is implemented.

The plain-Python forms of the same functions (``.py_func``) are the reference path that
:func:`tippetop.simulate_reference` integrates with SciPy; the independent checks of the algebra
are the SymPy derivation (:mod:`tippetop.symbolic.eom`) and the vector model
(:mod:`tippetop.vector_model`).

Events of the integrator are codes too (:data:`EVENT_CONTACT`, :data:`EVENT_POLE`), evaluated by
:func:`event_nb`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["EVENT_CONTACT", "EVENT_POLE", "FRICTION_LAWS", "VISCOUS", "check_friction", "event_nb",
           "normal_force_many", "normal_force_nb", "rhs_nb"]

#: the paper's viscous friction law F = -mu g_n v_A, (friction)
VISCOUS = 0
#: the friction laws by name, as ``simulate(..., friction=name)`` accepts them
FRICTION_LAWS = {"viscous": VISCOUS}

#: event codes: g_n (the top stays in contact while it is > 0) and sin(theta) (Euler angles singular at 0)
EVENT_CONTACT, EVENT_POLE = 0, 1

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}


def check_friction(friction: str) -> int:
    """The integer code of the friction law named ``friction``; ``ValueError`` naming the valid laws."""
    if not isinstance(friction, str) or friction not in FRICTION_LAWS:
        raise ValueError(f"friction must be one of {sorted(FRICTION_LAWS)}; got friction={friction!r}")
    return FRICTION_LAWS[friction]


@numba.njit(**_JIT)
def normal_force_nb(law, p, y):  # pragma: no cover - compiled
    """g_n of (equ_for_g_n) at the state ``y`` for friction law ``law`` (only VISCOUS so far: the
    mu nu_x term of the denominator is the viscous law's)."""
    m, R, a, I1, I3, g, mu = p[0], p[1], p[2], p[3], p[4], p[5], p[6]
    th, thd, phd, w3, nx = y[0], y[2], y[3], y[4], y[5]
    s, c = math.sin(th), math.cos(th)
    return (m * g * I1 + m * R * a * (c * (I1 * phd * phd * s * s + I1 * thd * thd) - I3 * phd * w3 * s * s)) / (
        I1 + m * R * R * a * a * s * s - m * R * R * a * s * (1 - a * c) * mu * nx
    )


@numba.njit(**_JIT)
def rhs_nb(law, p, y, out):  # pragma: no cover - compiled
    """Write dy/dt of (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3) into ``out`` and return g_n
    (equ_for_g_n), for friction law ``law`` (a code of :data:`FRICTION_LAWS`).

    Only the viscous law F = -mu g_n v_A exists, so its algebra is this function's body (a wrapper
    around a per-law function would cost a compiled call per evaluation, 25 ns, +60 % run time); a
    second law is one function ``rhs_<law>(p, y, out)`` and one line here,
    ``if law == <LAW>: return rhs_<law>(p, y, out)``, and the same in :func:`normal_force_nb`."""
    m, R, a, I1, I3, mu = p[0], p[1], p[2], p[3], p[4], p[6]
    th, thd, phd, w3, nx, ny = y[0], y[2], y[3], y[4], y[5], y[6]
    s, c = math.sin(th), math.cos(th)
    gn = normal_force_nb(law, p, y)
    mg = mu * gn
    out[0] = thd
    out[1] = phd
    out[2] = s / I1 * (I1 * phd * phd * c - I3 * w3 * phd - R * a * gn) + R * mg * nx / I1 * (1 - a * c)
    out[3] = (I3 * thd * w3 - 2 * I1 * thd * phd * c - mg * ny * R * (a - c)) / (I1 * s)
    out[4] = -mg * ny * R * s / I3
    out[5] = (
        R * s / I1 * (phd * w3 * (I3 * (1 - a * c) - I1) + gn * R * a * (1 - a * c) - I1 * a * (thd * thd + phd * phd * s * s))
        - mg * nx / (m * I1) * (I1 + m * R * R * (1 - a * c) ** 2)
        + phd * ny
    )
    out[6] = (
        -mg * ny / (m * I1 * I3) * (I1 * I3 + m * R * R * I3 * (a - c) ** 2 + m * R * R * I1 * s * s)
        + w3 * thd * R / I1 * (I3 * (a - c) + I1 * c)
        - phd * nx
    )
    return gn


@numba.njit(**_JIT)
def normal_force_many(law, p, Y, out):  # pragma: no cover - compiled
    """g_n at the states ``Y`` (7, n) into ``out`` (n,)."""
    y = np.empty(7)
    for i in range(Y.shape[1]):
        for j in range(7):
            y[j] = Y[j, i]
        out[i] = normal_force_nb(law, p, y)


@numba.njit(inline="always", **_JIT)  # the law dispatch costs no call
def event_nb(code, law, p, y):  # pragma: no cover - compiled
    """The value of event ``code`` at the state ``y``: g_n (:data:`EVENT_CONTACT`) or sin(theta)
    (:data:`EVENT_POLE`)."""
    if code == EVENT_CONTACT:
        return normal_force_nb(law, p, y)
    return math.sin(y[0])
