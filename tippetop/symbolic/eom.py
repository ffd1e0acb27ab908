"""SymPy derivation of the equations of motion of Section 2, from the Newton-Euler equations
(TT_equ), the contact condition z.(a + s) = 0 and the friction law F = g_n z - mu g_n v_A, to the
reduced equations (TT_equ_red), the Euler-angle system (ddth3), (ddph3), (dot_om3), (nu_x3),
(nu_y3) and the normal force (equ_for_g_n); the printed forms; the balance laws of lambda, E, D
and E~ along them (Sections 2-3); and the purely rolling sphere (rTT_equ).

Every vector is a 3x1 ``sympy.Matrix`` of components in the moving frame (1, 2, 3) of the paper,
which turns with angular velocity Omega = phi_dot z + theta_dot 2 (not with the body), so the
time derivative of a vector u is ``d/dt(u_i) + Omega x u`` (:func:`ddt_vec`).

sin(theta) and cos(theta) are the symbols ``s`` and ``c`` (:data:`s`, :data:`c`), with
ds/dt = c theta_dot and dc/dt = -s theta_dot, so every quantity is a rational function of the
state. An expression vanishes on the state space exactly when the numerator of its reduced
fraction is a multiple of s^2 + c^2 - 1; :func:`vanishes` tests this by polynomial division in
``s`` (remainder identically zero), which is the certificate every identity here uses.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from . import SYM

__all__ = [
    "ACCELERATIONS",
    "EulerSystem",
    "Frame",
    "RollingSystem",
    "c",
    "canonical",
    "contact_rate",
    "ddt",
    "ddt_vec",
    "difference",
    "display_lines",
    "energy_rate",
    "euler_system",
    "frame",
    "jellett_rate",
    "latex_rhs",
    "modified_energy_rate",
    "newton_euler_residuals",
    "printed_normal_force",
    "printed_system",
    "reduce_circle",
    "reduced_residuals",
    "rolling_system",
    "routh_rate",
    "s",
    "to_trig",
    "vanishes",
]

# ----------------------------------------------------------------------------- symbols
m, R, g, alpha, I1, I3 = SYM.m, SYM.R, SYM.g, SYM.alpha, SYM.I1, SYM.I3
mu, g_n = SYM.mu, SYM.g_n
theta, theta_dot, phi_dot, omega3 = SYM.theta, SYM.theta_dot, SYM.phi_dot, SYM.omega3
nu_x, nu_y = SYM.nu_x, SYM.nu_y
s, c = sp.symbols("s c", real=True)
"""sin(theta) and cos(theta) as independent symbols, tied by s^2 + c^2 = 1."""

theta_ddot, phi_ddot, omega3_dot, nu_x_dot, nu_y_dot = sp.symbols(
    r"\ddot{\theta} \ddot{\varphi} \dot{\omega}_3 \dot{\nu}_x \dot{\nu}_y", real=True
)
ACCELERATIONS = (theta_ddot, phi_ddot, omega3_dot, nu_x_dot, nu_y_dot)
"""The highest derivatives (theta_ddot, phi_ddot, omega3_dot, nu_x_dot, nu_y_dot)."""

_RATES = {
    s: c * theta_dot,
    c: -s * theta_dot,
    theta_dot: theta_ddot,
    phi_dot: phi_ddot,
    omega3: omega3_dot,
    nu_x: nu_x_dot,
    nu_y: nu_y_dot,
}
_CIRCLE = s**2 + c**2 - 1


def ddt(expr: sp.Expr) -> sp.Expr:
    """Total time derivative of a scalar function of the state (s, c, theta_dot, phi_dot, omega3,
    nu_x, nu_y), by the chain rule; the result contains the symbols of :data:`ACCELERATIONS`.

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        A scalar function of the state.

    Returns
    -------
    sympy.core.expr.Expr
        Its time derivative.
    """
    return sp.Add(*[sp.diff(expr, q) * qdot for q, qdot in _RATES.items()])


def reduce_circle(expr: sp.Expr) -> sp.Expr:
    """The numerator of ``expr`` (as one fraction) reduced modulo s^2 + c^2 - 1 (remainder of the
    division by it in ``s``): zero exactly when ``expr`` vanishes wherever s = sin, c = cos.

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        An expression in s and c.

    Returns
    -------
    sympy.core.expr.Expr
        The reduced numerator.
    """
    num, _den = sp.fraction(sp.together(expr))
    num = sp.expand(num)
    if num == 0:
        return sp.Integer(0)
    return sp.expand(sp.rem(num, _CIRCLE, s))


def vanishes(expr: sp.Expr) -> bool:
    """True when ``expr`` is identically zero for s = sin(theta), c = cos(theta) (certificate:
    :func:`reduce_circle` returns 0).

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        An expression in s and c.

    Returns
    -------
    bool
        Whether it vanishes identically.
    """
    return reduce_circle(expr) == 0


def difference(derived: sp.Expr, printed: sp.Expr) -> sp.Expr:
    """``derived - printed`` reduced by :func:`reduce_circle` (0 when the two forms agree).

    Parameters
    ----------
    derived : sympy.core.expr.Expr
        The derived form.
    printed : sympy.core.expr.Expr
        The printed form.

    Returns
    -------
    sympy.core.expr.Expr
        The reduced difference; zero when they agree.
    """
    return reduce_circle(derived - printed)


def to_trig(expr: sp.Expr) -> sp.Expr:
    """``expr`` with s -> sin(theta), c -> cos(theta), for display.

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        An expression in s and c.

    Returns
    -------
    sympy.core.expr.Expr
        ``expr`` in sin(theta) and cos(theta).
    """
    return expr.subs({s: sp.sin(theta), c: sp.cos(theta)})


def canonical(expr: sp.Expr) -> sp.Expr:
    """``expr`` with numerator and denominator reduced modulo s^2 + c^2 - 1 (at most linear in s)
    and factored: a canonical form for display, equal to ``expr`` where s = sin, c = cos.

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        An expression in s and c.

    Returns
    -------
    sympy.core.expr.Expr
        The canonical form.
    """
    num, den = sp.fraction(sp.together(expr))
    num_r = sp.rem(sp.expand(num), _CIRCLE, s) if num.has(s) else num
    den_r = sp.rem(sp.expand(den), _CIRCLE, s) if den.has(s) else den
    return sp.factor(num_r) / sp.factor(den_r)


def _width(tex: str) -> float:
    """A rough rendered width of LaTeX ``tex`` in character widths: a function name three, a binary
    operator with its spacing two and a half, a super- or subscript character a half, any other
    symbol one."""
    tex = re.sub(r"\\(left|right|big|Big)\b.?", "", tex)
    tex = re.sub(r"\\(sin|cos|tan)\b", "sss", tex)
    scripts = sum(len(re.sub(r"\\[a-zA-Z]+", "x", m)) for m in re.findall(r"[_^]\{([^{}]*)\}", tex))
    tex = re.sub(r"[_^]\{[^{}]*\}", "", tex)
    tex = re.sub(r"\\[a-zA-Z]+", "x", tex)
    ops = len(re.findall(r"[+\-=]", tex))
    tex = re.sub(r"[{}\s+\-=]", "", tex)
    return len(tex) + 2.5 * ops + 0.5 * scripts


def _tex(expr: sp.Expr) -> str:
    return sp.latex(to_trig(expr), fold_func_brackets=True)


def display_lines(expr: sp.Expr, width: int = 52) -> tuple[sp.Expr, list[sp.Expr]]:
    """``expr`` in the :func:`canonical` form split for display: ``(denominator, lines)`` with
    ``expr == sum(lines) / denominator`` where s = sin, c = cos; the terms of the expanded numerator
    are grouped, in order, into lines whose LaTeX is at most about ``width`` symbols wide.

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        The expression.
    width : int, optional
        Characters per line, about.

    Returns
    -------
    denominator : sympy.core.expr.Expr
        The common denominator.
    lines : list of sympy.core.expr.Expr
        The numerator's terms grouped into lines.
    """
    num, den = sp.fraction(canonical(expr))
    terms = sp.expand(num).as_ordered_terms()
    lines: list[list[sp.Expr]] = [[]]
    for t in terms:
        if lines[-1] and _width(_tex(sp.Add(*lines[-1], t, evaluate=False))) > width:
            lines.append([])
        lines[-1].append(t)
    return den, [sp.Add(*ln) for ln in lines]


def _part_tex(expr: sp.Expr, width: int, prefix: str) -> list[str]:
    """Display lines of one part of a right-hand side: the compact factored form when it fits
    (in parentheses after a non-empty ``prefix``), else 1/denominator times the numerator's terms
    over several lines; a denominator too wide for a line is written Delta (see :func:`latex_rhs`)."""
    compact = _tex(canonical(expr))
    if _width(compact) <= width + 8:
        return [prefix + (r"\left(" + compact + r"\right)" if prefix.strip(" +") else compact)]
    den, lines = display_lines(expr, width)
    den_tex = r"\Delta" if _width(_tex(den)) > width / 3 else _tex(den)
    first = prefix + (r"\frac{1}{" + den_tex + r"}" if den != 1 else "") + r"\Big("
    out = []
    for k, ln in enumerate(lines):
        body = _tex(ln)
        if k and not body.startswith("-"):
            body = "+ " + body
        out.append((first if k == 0 else r"\quad ") + body + (r"\Big)" if k == len(lines) - 1 else ""))
    return out


def latex_rhs(lhs: sp.Expr | str, expr: sp.Expr, width: int = 52) -> str:
    """LaTeX of ``lhs = expr`` for display, as an ``aligned`` block that fits a text column:
    ``expr`` is split into its part free of g_n and its g_n part, each in the :func:`canonical`
    form (in sin and cos); a part too wide for one line of about ``width`` symbols is written as
    1/denominator times its numerator's terms over several lines (:func:`display_lines`), and a
    denominator wider than a third of a line is written Delta and given on lines of its own.

    Parameters
    ----------
    lhs : sympy.core.expr.Expr or str
        The left-hand side (an expression or LaTeX).
    expr : sympy.core.expr.Expr
        The right-hand side.
    width : int, optional
        Characters per line, about.

    Returns
    -------
    str
        The LaTeX.
    """
    left = lhs if isinstance(lhs, str) else sp.latex(lhs)
    parts = sp.collect(sp.expand(expr), g_n, evaluate=False)
    if set(parts) - {sp.Integer(1), g_n}:
        parts = {sp.Integer(1): expr}
    rest, coeff = parts.get(sp.Integer(1), sp.Integer(0)), parts.get(g_n, sp.Integer(0))
    lines: list[str] = []
    extra: list[str] = []
    for part, prefix in ((rest, ""), (coeff, sp.latex(g_n))):
        if part == 0:
            continue
        sign = "+ " if lines else ""
        if prefix and canonical(part).could_extract_minus_sign():
            part, sign = -part, "- "
        if prefix and part == 1:
            lines.append(sign + prefix)
            continue
        lines += _part_tex(part, width, sign + prefix)
        den, _ = display_lines(part, width)
        if _width(_tex(den)) > width / 3 and _width(_tex(canonical(part))) > width + 8:
            _one, dlines = display_lines(den, width)
            extra.append(r"\Delta &= " + r" \\ &\quad ".join(
                (_tex(d) if k == 0 or _tex(d).startswith("-") else "+ " + _tex(d)) for k, d in enumerate(dlines)))
    body = r" \\ &\quad ".join(lines) if lines else "0"
    rows = [rf"{left} &= {body}"] + extra
    return r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"


# ----------------------------------------------------------------------------- kinematics
def _cross(u: sp.Matrix, v: sp.Matrix) -> sp.Matrix:
    return u.cross(v)


def _dot(u: sp.Matrix, v: sp.Matrix) -> sp.Expr:
    return (u.T * v)[0, 0]


@dataclass(frozen=True)
class Frame:
    """The vectors of Section 2 in (1, 2, 3) components.

    ``z``, ``x``, ``y`` are z-hat, x-hat, y-hat; ``e3`` is 3-hat; ``Omega`` the frame's angular
    velocity; ``omega`` the body's; ``a`` the vector CM -> A; ``L`` = I omega; ``v_A`` = nu_x x-hat +
    nu_y y-hat the gliding velocity; ``s_dot`` = v_A - omega x a the CM velocity; ``s_z`` = z.s the
    CM height from the contact condition; ``F`` the contact force of the friction law.

    Parameters
    ----------
    z : sympy.matrices.dense.MutableDenseMatrix
        z-hat.
    x : sympy.matrices.dense.MutableDenseMatrix
        x-hat.
    y : sympy.matrices.dense.MutableDenseMatrix
        y-hat.
    e3 : sympy.matrices.dense.MutableDenseMatrix
        3-hat.
    Omega : sympy.matrices.dense.MutableDenseMatrix
        The frame's angular velocity.
    omega : sympy.matrices.dense.MutableDenseMatrix
        The body's angular velocity.
    a : sympy.matrices.dense.MutableDenseMatrix
        The vector a from the centre of mass to the contact point A.
    L : sympy.matrices.dense.MutableDenseMatrix
        The angular momentum about the centre of mass.
    v_A : sympy.matrices.dense.MutableDenseMatrix
        The velocity of the contact point.
    s_dot : sympy.matrices.dense.MutableDenseMatrix
        The velocity of the centre of mass.
    s_z : sympy.core.expr.Expr
        The height of the centre of mass.
    F : sympy.matrices.dense.MutableDenseMatrix
        The friction force.
    """

    z: sp.Matrix
    x: sp.Matrix
    y: sp.Matrix
    e3: sp.Matrix
    Omega: sp.Matrix
    omega: sp.Matrix
    a: sp.Matrix
    L: sp.Matrix
    v_A: sp.Matrix
    s_dot: sp.Matrix
    s_z: sp.Expr
    F: sp.Matrix


def ddt_vec(u: sp.Matrix) -> sp.Matrix:
    """Time derivative of a vector given by its (1, 2, 3) components: d/dt(u_i) + Omega x u.

    Parameters
    ----------
    u : sympy.matrices.dense.MutableDenseMatrix
        A vector in (1, 2, 3) components.

    Returns
    -------
    sympy.matrices.dense.MutableDenseMatrix
        Its time derivative in (1, 2, 3) components.
    """
    return u.applyfunc(ddt) + _cross(frame().Omega, u)


@lru_cache(maxsize=1)
def frame() -> Frame:
    """The vectors of Section 2 in the (1, 2, 3) frame (see :class:`Frame`)."""
    z = sp.Matrix([-s, 0, c])
    x = sp.Matrix([c, 0, s])
    y = sp.Matrix([0, 1, 0])
    e3 = sp.Matrix([0, 0, 1])
    Omega = phi_dot * z + theta_dot * y
    omega = sp.Matrix([-phi_dot * s, theta_dot, omega3])
    a = R * (alpha * e3 - z)
    L = sp.diag(I1, I1, I3) * omega
    v_A = nu_x * x + nu_y * y
    s_dot = v_A - _cross(omega, a)
    s_z = -_dot(a, z)  # the contact condition z.(a + s) = 0
    F = g_n * z - mu * g_n * v_A
    return Frame(z=z, x=x, y=y, e3=e3, Omega=Omega, omega=omega, a=a, L=L, v_A=v_A, s_dot=s_dot, s_z=s_z, F=F)


def contact_rate() -> dict[str, sp.Expr]:
    """Kinematic identities behind the contact condition, each of which must vanish:

    ``e3_dot``: d/dt 3-hat - omega x 3-hat (the third equation of (TT_equ) holds identically in
    Euler angles); ``a_dot``: d/dt a - R alpha omega x 3-hat; ``z_dot``: d/dt z-hat;
    ``contact``: d/dt[z.(a + s)] - z.v_A with s_dot = v_A - omega x a (so the contact is kept iff
    v_A is horizontal); ``v_A_z``: z.v_A for v_A = nu_x x-hat + nu_y y-hat; ``s_z_dot``: d/dt s_z -
    z.s_dot (the CM height of the contact condition moves with the CM velocity).

    Returns
    -------
    dict
        name -> an expression that must vanish.
    """
    f = frame()
    e3_dot = ddt_vec(f.e3) - _cross(f.omega, f.e3)
    a_dot = ddt_vec(f.a) - R * alpha * _cross(f.omega, f.e3)
    z_dot = ddt_vec(f.z)
    # d/dt [z.(a + s)] = z.(a_dot + s_dot) with a_dot = R alpha omega x 3 and s_dot = v_A - omega x a
    contact = _dot(f.z, R * alpha * _cross(f.omega, f.e3) + f.s_dot) - _dot(f.z, f.v_A)
    return {
        "e3_dot": sum((reduce_circle(e) ** 2 for e in e3_dot), sp.Integer(0)),
        "a_dot": sum((reduce_circle(e) ** 2 for e in a_dot), sp.Integer(0)),
        "z_dot": sum((reduce_circle(e) ** 2 for e in z_dot), sp.Integer(0)),
        "contact": reduce_circle(contact),
        "v_A_z": reduce_circle(_dot(f.z, f.v_A)),
        "s_z_dot": reduce_circle(ddt(f.s_z) - _dot(f.z, f.s_dot)),
    }


# ----------------------------------------------------------------------------- (TT_equ)
@lru_cache(maxsize=1)
def newton_euler_residuals() -> tuple[sp.Matrix, sp.Matrix]:
    """(TT_equ) with the friction law, as residuals (angular, linear):
    ``d/dt(I omega) - a x F`` and ``m d/dt(s_dot) - F + m g z`` (both must vanish), in (1, 2, 3)
    components; linear in the accelerations and in g_n."""
    f = frame()
    angular = ddt_vec(f.L) - _cross(f.a, f.F)
    linear = m * ddt_vec(f.s_dot) - f.F + m * g * f.z
    return angular.applyfunc(sp.expand), linear.applyfunc(sp.expand)


@lru_cache(maxsize=1)
def reduced_residuals() -> dict[str, object]:
    """(TT_equ_red) as residuals: ``angular`` = d/dt(I omega) - a x (g_n z - mu g_n v_A) (3 rows),
    ``horizontal`` = (m r_ddot + mu g_n v_A).(x-hat, y-hat) with r = s - s_z z (2 rows), and
    ``vertical`` = m d^2 s_z/dt^2 - g_n + m g, the row that fixes g_n.

    ``check`` holds the differences to the projections of the full residuals of
    :func:`newton_euler_residuals` (all must vanish): (TT_equ) with the contact condition and the
    friction law is (TT_equ_red) plus the vertical row."""
    f = frame()
    angular, linear = newton_euler_residuals()
    # r_dot = s_dot - (z.s_dot) z is horizontal; z is constant, so r_ddot = d/dt(r_dot)
    r_dot = f.s_dot - _dot(f.z, f.s_dot) * f.z
    r_ddot = ddt_vec(r_dot)
    horizontal = [sp.expand(_dot(m * r_ddot + mu * g_n * f.v_A, e)) for e in (f.x, f.y)]
    vertical = sp.expand(m * ddt(ddt(f.s_z)) - g_n + m * g)
    check = [
        reduce_circle(_dot(linear, f.x) - horizontal[0]),
        reduce_circle(_dot(linear, f.y) - horizontal[1]),
        reduce_circle(_dot(linear, f.z) - vertical),
    ]
    return {"angular": angular, "horizontal": horizontal, "vertical": vertical, "check": check}


# ----------------------------------------------------------------------------- Euler form
@dataclass(frozen=True)
class EulerSystem:
    """The derived Euler-angle system: ``rhs`` maps each symbol of :data:`ACCELERATIONS` to its
    right-hand side in terms of the state and g_n (solution of the five rows of (TT_equ_red) other
    than the vertical one); ``g_n`` is the normal force solved from the vertical row;
    ``determinant`` is the determinant of the 5x5 linear system (nonzero for 0 < theta < pi).

    Parameters
    ----------
    rhs : dict
        accelerations -> right-hand sides in the state and g_n.
    g_n : sympy.core.expr.Expr
        The normal force from the contact condition.
    determinant : sympy.core.expr.Expr
        The determinant of the linear system solved.
    """

    rhs: dict
    g_n: sp.Expr
    determinant: sp.Expr

    def along(self, expr: sp.Expr, normal_force: bool = True) -> sp.Expr:
        """``expr`` with the accelerations replaced by the system (and g_n by its value if
        ``normal_force``).

        Parameters
        ----------
        expr : sympy.core.expr.Expr
            An expression in the state and the accelerations.
        normal_force : bool, optional
            Replace g_n by its value too.

        Returns
        -------
        sympy.core.expr.Expr
            ``expr`` along the system.
        """
        out = expr.subs(self.rhs)
        return out.subs(g_n, self.g_n) if normal_force else out


@lru_cache(maxsize=1)
def euler_system() -> EulerSystem:
    """Solve (TT_equ_red) for (theta_ddot, phi_ddot, omega3_dot, nu_x_dot, nu_y_dot) and g_n
    (eqs. (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3), (equ_for_g_n) as derived here)."""
    red = reduced_residuals()
    rows = list(red["angular"]) + list(red["horizontal"])
    A, b = sp.linear_eq_to_matrix(rows, ACCELERATIONS)
    det = sp.factor(reduce_circle(A.det()))
    sol = A.LUsolve(b)
    rhs = {q: sp.factor(sp.cancel(e)) for q, e in zip(ACCELERATIONS, sol)}
    vertical = red["vertical"].subs(rhs)
    gn = sp.solve(vertical, g_n)
    if len(gn) != 1:
        raise RuntimeError(f"the vertical row should be linear in g_n; got solutions {gn!r}")
    return EulerSystem(rhs=rhs, g_n=sp.factor(sp.cancel(gn[0])), determinant=det)


def printed_system() -> dict:
    """The right-hand sides of (ddth3), (ddph3), (dot_om3), (nu_x3), (nu_y3) as printed, keyed by
    the symbols of :data:`ACCELERATIONS` (in s, c and the symbol g_n).

    Returns
    -------
    dict
        accelerations -> printed right-hand sides.
    """
    return {
        theta_ddot: s / I1 * (I1 * phi_dot**2 * c - I3 * omega3 * phi_dot - R * alpha * g_n)
        + R * mu * g_n * nu_x / I1 * (1 - alpha * c),
        phi_ddot: (I3 * theta_dot * omega3 - 2 * I1 * theta_dot * phi_dot * c - mu * g_n * nu_y * R * (alpha - c))
        / (I1 * s),
        omega3_dot: -mu * g_n * nu_y * R * s / I3,
        nu_x_dot: R * s / I1
        * (
            phi_dot * omega3 * (I3 * (1 - alpha * c) - I1)
            + g_n * R * alpha * (1 - alpha * c)
            - I1 * alpha * (theta_dot**2 + phi_dot**2 * s**2)
        )
        - mu * g_n * nu_x / (m * I1) * (I1 + m * R**2 * (1 - alpha * c) ** 2)
        + phi_dot * nu_y,
        nu_y_dot: -mu * g_n * nu_y / (m * I1 * I3) * (I1 * I3 + m * R**2 * I3 * (alpha - c) ** 2 + m * R**2 * I1 * s**2)
        + omega3 * theta_dot * R / I1 * (I3 * (alpha - c) + I1 * c)
        - phi_dot * nu_x,
    }


def printed_normal_force() -> sp.Expr:
    """The normal force g_n as printed in (equ_for_g_n), in s and c.

    Returns
    -------
    sympy.core.expr.Expr
        g_n in s and c.
    """
    num = m * g * I1 + m * R * alpha * (
        c * (I1 * phi_dot**2 * s**2 + I1 * theta_dot**2) - I3 * phi_dot * omega3 * s**2
    )
    den = I1 + m * R**2 * alpha**2 * s**2 - m * R**2 * alpha * s * (1 - alpha * c) * mu * nu_x
    return num / den


# ----------------------------------------------------------------------------- balance laws
def _d_of_c() -> sp.Expr:
    gamma, sigma = I1 / I3, m * R**2 / I3
    return gamma + sigma * (alpha - c) ** 2 + sigma * gamma * (1 - c**2)


def jellett_rate(system: dict | None = None) -> dict[str, sp.Expr]:
    """Jellett's lambda and its rate along the Euler-angle system ``system`` (default: the printed
    (ddth3)-(dot_om3)), with g_n left free. Returns ``lambda_vector`` = -L.a, ``lambda_printed``
    (Section 2), ``difference`` (their difference, reduced) and ``rate`` (d lambda/dt, reduced);
    the last two must vanish.

    Parameters
    ----------
    system : dict, optional
        right-hand sides keyed by the symbols of ``ACCELERATIONS`` (default: the printed system).

    Returns
    -------
    dict
        name -> expression.
    """
    f = frame()
    system = printed_system() if system is None else system
    lam_vec = -_dot(f.L, f.a)
    lam_printed = R * I1 * phi_dot * s**2 - R * I3 * omega3 * (alpha - c)
    return {
        "lambda_vector": lam_vec,
        "lambda_printed": lam_printed,
        "difference": reduce_circle(lam_vec - lam_printed),
        "rate": reduce_circle(ddt(lam_printed).subs(system)),
    }


def energy_rate(system: dict | None = None, normal_force: sp.Expr | None = None) -> dict[str, sp.Expr]:
    """The energy E = 1/2 m s_dot^2 + 1/2 omega.L + m g s.z and its balance along the system
    (default: the printed one, with g_n from (equ_for_g_n)). Returns ``E``, ``F_dot_vA`` = F.v_A,
    ``friction_power`` = -mu g_n (nu_x^2 + nu_y^2), and the reduced ``rate_minus_power``
    (dE/dt - F.v_A) and ``power_difference`` (F.v_A - friction_power); the last two must vanish.

    Parameters
    ----------
    system : dict, optional
        right-hand sides keyed by the symbols of ``ACCELERATIONS`` (default: the printed system).
    normal_force : sympy.core.expr.Expr, optional
        g_n (default: the printed (equ_for_g_n)).

    Returns
    -------
    dict
        name -> expression.
    """
    f = frame()
    system = printed_system() if system is None else system
    gn = printed_normal_force() if normal_force is None else normal_force
    E = sp.Rational(1, 2) * m * _dot(f.s_dot, f.s_dot) + sp.Rational(1, 2) * _dot(f.omega, f.L) + m * g * f.s_z
    power = _dot(f.F, f.v_A)
    friction_power = -mu * g_n * (nu_x**2 + nu_y**2)
    rate = ddt(sp.expand(E)).subs(system) - power
    return {
        "E": E,
        "F_dot_vA": power,
        "friction_power": friction_power,
        "rate_minus_power": reduce_circle(rate.subs(g_n, gn)),
        "power_difference": reduce_circle(power - friction_power),
    }


def routh_rate(system: dict | None = None) -> dict[str, sp.Expr]:
    """D = I3 omega3 sqrt(d(cos theta)) and the two printed forms of dD/dt along the system (default:
    the printed one, g_n free): ``first`` = gamma m R sin/sqrt(d) (phi_dot nu_x + nu_y_dot) and
    ``second`` = gamma m/(alpha sqrt(d(z.3))) (z x a).v_A_dot. Returns ``D`` and the reduced
    differences ``rate_minus_first``, ``rate_minus_second`` (both must vanish).

    Parameters
    ----------
    system : dict, optional
        right-hand sides keyed by the symbols of ``ACCELERATIONS`` (default: the printed system).

    Returns
    -------
    dict
        name -> expression.
    """
    f = frame()
    system = printed_system() if system is None else system
    d = _d_of_c()
    D = I3 * omega3 * sp.sqrt(d)
    gamma = I1 / I3
    v_A_dot = ddt_vec(f.v_A)
    first = gamma * m * R * s / sp.sqrt(d) * (phi_dot * nu_x + nu_y_dot)
    second = gamma * m / (alpha * sp.sqrt(d)) * _dot(_cross(f.z, f.a), v_A_dot)  # z.3-hat = cos theta = c
    rate = ddt(D)
    # multiply by sqrt(d): every term then is a polynomial in the state over powers of s
    return {
        "D": D,
        "rate_minus_first": reduce_circle(sp.expand((rate - first).subs(system) * sp.sqrt(d))),
        "rate_minus_second": reduce_circle(sp.expand((rate - second).subs(system) * sp.sqrt(d))),
    }


def modified_energy_rate(system: dict | None = None, normal_force: sp.Expr | None = None) -> dict[str, sp.Expr]:
    """E~ = 1/2 m (omega x a)^2 + 1/2 omega.L + m g s.z, its printed form (modified_energy3), and the
    printed rate m (omega x a).v_A_dot along the system (default: printed, g_n from (equ_for_g_n)).
    Returns ``E_tilde``, ``E_tilde_printed`` and the reduced ``form_difference`` and
    ``rate_minus_printed`` (both must vanish).

    Parameters
    ----------
    system : dict, optional
        right-hand sides keyed by the symbols of ``ACCELERATIONS`` (default: the printed system).
    normal_force : sympy.core.expr.Expr, optional
        g_n (default: the printed (equ_for_g_n)).

    Returns
    -------
    dict
        name -> expression.
    """
    f = frame()
    system = printed_system() if system is None else system
    gn = printed_normal_force() if normal_force is None else normal_force
    wxa = _cross(f.omega, f.a)
    Et = sp.Rational(1, 2) * m * _dot(wxa, wxa) + sp.Rational(1, 2) * _dot(f.omega, f.L) + m * g * f.s_z
    ax = alpha - c
    Et_printed = (
        sp.Rational(1, 2) * (I1 * phi_dot**2 * s**2 + I1 * theta_dot**2 + I3 * omega3**2)
        + m * g * R * (1 - alpha * c)
        + sp.Rational(1, 2) * m * R**2
        * (ax**2 * (theta_dot**2 + phi_dot**2 * s**2) + s**2 * (theta_dot**2 + omega3**2 + 2 * omega3 * phi_dot * ax))
    )
    claimed = m * _dot(wxa, ddt_vec(f.v_A))
    rate = (ddt(sp.expand(Et)) - claimed).subs(system).subs(g_n, gn)
    return {
        "E_tilde": Et,
        "E_tilde_printed": Et_printed,
        "form_difference": reduce_circle(Et - Et_printed),
        "rate_minus_printed": reduce_circle(rate),
    }


# ----------------------------------------------------------------------------- (rTT_equ)
@dataclass(frozen=True)
class RollingSystem:
    """The purely rolling sphere, v_A = 0: ``rhs`` maps theta_ddot, phi_ddot, omega3_dot to their
    right-hand sides (a 4th-order system for theta, theta_dot, phi_dot, omega3); ``F`` is the
    reaction force m g z - m d/dt(omega x a) of (rTT_equ); ``form_check`` holds the reduced
    differences between (TT_equ) with v_A = 0 and the printed (rTT_equ) (all must vanish);
    ``rates`` holds the reduced dE/dt, d lambda/dt and dD/dt along the system (all must vanish).

    Parameters
    ----------
    rhs : dict
        theta_ddot, phi_ddot, omega3_dot -> right-hand sides.
    F : sympy.matrices.dense.MutableDenseMatrix
        The contact force F (1, 2, 3 components).
    form_check : list
        Expressions that vanish when the printed form holds.
    rates : dict
        name -> rate of an integral along the system.
    """

    rhs: dict
    F: sp.Matrix
    form_check: list
    rates: dict


@lru_cache(maxsize=1)
def rolling_system() -> RollingSystem:
    """Derive (rTT_equ) from (TT_equ) with v_A = 0, solve it for the accelerations and prove that
    E (Energy3), lambda and D are conserved along it (see :class:`RollingSystem`)."""
    f = frame()
    nov = {nu_x: 0, nu_y: 0, nu_x_dot: 0, nu_y_dot: 0}
    wxa = _cross(f.omega, f.a)
    s_dot = -wxa  # v_A = s_dot + omega x a = 0
    F = (m * ddt_vec(s_dot) + m * g * f.z).applyfunc(sp.expand)  # from m s_ddot = F - m g z
    F_printed = m * g * f.z - m * ddt_vec(wxa)
    angular = (ddt_vec(f.L) - _cross(f.a, F)).applyfunc(sp.expand)
    printed = ddt_vec(f.L) - m * _cross(f.a, g * f.z - ddt_vec(wxa))
    form_check = [reduce_circle(e) for e in list(F - F_printed) + list(angular - printed)]
    acc = (theta_ddot, phi_ddot, omega3_dot)
    A, b = sp.linear_eq_to_matrix(list(angular.subs(nov)), acc)
    sol = A.LUsolve(b)
    rhs = {q: sp.factor(sp.cancel(e)) for q, e in zip(acc, sol)}
    E = (sp.Rational(1, 2) * m * _dot(wxa, wxa) + sp.Rational(1, 2) * _dot(f.omega, f.L) + m * g * f.s_z)
    lam = -_dot(f.L, f.a)
    d = _d_of_c()
    D = I3 * omega3 * sp.sqrt(d)
    rates = {
        "E": reduce_circle(ddt(sp.expand(E)).subs(rhs)),
        "lambda": reduce_circle(ddt(sp.expand(lam)).subs(rhs)),
        "D": reduce_circle(sp.expand(ddt(D).subs(rhs) * sp.sqrt(d))),
    }
    return RollingSystem(rhs=rhs, F=F, form_check=form_check, rates=rates)
