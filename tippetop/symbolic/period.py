"""SymPy derivations of Section 5.1: (equz1z2z3), (z2z3_equ), (period_integral), (complete_elliptic),
(k2_3), (k2_est3), (sqrtz2z3), h1's critical points, T(eps) to leading order, T_max and
(epsilon_estimate). Each function returns expressions whose difference the chapter asserts is 0."""

from __future__ import annotations

import sympy as sp

from . import SYM

__all__ = [
    "T_max_identity",
    "complete_elliptic_series",
    "epsilon_estimate",
    "factorisation",
    "h1_critical_points",
    "k2_closed_form",
    "k2_expansion",
    "leading_period",
    "normalised",
    "pq_normalisation",
    "smooth_plane_reduction",
    "sqrtz2z3_expansion",
    "substitution",
]

z, z1, a, b, beta, eps = SYM.z, sp.Symbol("z_1", real=True), SYM.a, SYM.b, SYM.beta, SYM.eps
w = sp.Symbol("w", real=True)
K_ = sp.Symbol("K", positive=True)  # 2 I3 R^2 gamma^2 (gamma + alpha^2 - 1), so that beta = m g R alpha K


def _V(zz):
    """V(z) of Section 5.1 in a, b up to its constant: m g R (1 - alpha z) + (a z + b)^2 / (K (1 - z^2))."""
    mgRa = beta / K_
    return -mgRa * zz + (a * zz + b) ** 2 / (K_ * (1 - zz**2))


def _pq():
    """Coefficients of (z2z3_equ): z^2 + p z + q = 0."""
    p = (a**2 + b**2 + 2 * a * b * z1) / (beta * (1 - z1**2))
    q = -1 + ((a**2 + b**2) * z1 + 2 * a * b) / (beta * (1 - z1**2))
    return p, q


def factorisation() -> tuple[sp.Expr, sp.Expr]:
    """(1 - z^2)(E~ - V(z)) with E~ = V(z1), and the r.h.s. of (equz1z2z3):
    beta (z1 - z)/K (z^2 + p z + q).

    Returns
    -------
    left : sympy.core.expr.Expr
        (1 - z^2)(E~ - V(z)).
    right : sympy.core.expr.Expr
        The printed factorisation.
    """
    p, q = _pq()
    lhs = (1 - z**2) * (_V(z1) - _V(z))
    rhs = beta * (z1 - z) / K_ * (z**2 + p * z + q)
    return lhs, rhs


def substitution() -> tuple[sp.Expr, sp.Expr]:
    """Under z = z2 + (z1 - z2) s^2, the squares of dz / sqrt((z1 - z)(z2 - z)(z3 - z)) per ds and of
    2 / (sqrt(z2 - z3) sqrt((1 - s^2)(1 - k^2 s^2))), k^2 = (z2 - z1)/(z2 - z3) (period_integral), for
    z3 < z1 < z < z2 (both sides squared, signs checked separately).

    Returns
    -------
    left : sympy.core.expr.Expr
        The square of the integrand per ds.
    right : sympy.core.expr.Expr
        The square of the printed form.
    """
    s = sp.Symbol("s", positive=True)
    z2, z3 = sp.symbols("z_2 z_3", real=True)
    zz = z2 + (z1 - z2) * s**2
    dz = sp.diff(zz, s)
    k2 = (z2 - z1) / (z2 - z3)
    lhs = dz**2 / ((z1 - zz) * (z2 - zz) * (z3 - zz))
    rhs = 4 / ((z2 - z3) * (1 - s**2) * (1 - k2 * s**2))
    return lhs, rhs


def complete_elliptic_series(order: int = 6) -> tuple[sp.Expr, sp.Expr]:
    """The Maclaurin series of K(k^2) (SymPy's elliptic_k(m), m = k^2) and the printed sum
    pi/2 sum ((2n-1)!!/(2n)!!)^2 m^n of (complete_elliptic), both to O(m^order).

    Parameters
    ----------
    order : int, optional
        The order of the series, >= 1.

    Returns
    -------
    series : sympy.core.expr.Expr
        K(m) to O(m^order).
    printed : sympy.core.expr.Expr
        The printed sum to the same order.
    """
    m = sp.Symbol("m", positive=True)
    series = sp.series(sp.elliptic_k(m), m, 0, order).removeO()
    printed = sp.pi / 2 * sum((sp.factorial2(2 * n - 1) / sp.factorial2(2 * n)) ** 2 * m**n for n in range(order))
    return sp.expand(series), sp.expand(printed)


def _roots():
    p, q = _pq()
    r = sp.sqrt(p**2 / 4 - q)
    return -p / 2 + r, -p / 2 - r, p, q


def k2_closed_form() -> tuple[sp.Expr, sp.Expr]:
    """(z2 - z1)/(z2 - z3) from the roots of (z2z3_equ), and the first line of (k2_3).

    Returns
    -------
    derived : sympy.core.expr.Expr
        (z2 - z1)/(z2 - z3) from the roots.
    printed : sympy.core.expr.Expr
        The first line of (k2_3).
    """
    z2, z3, _p, _q = _roots()
    direct = (z2 - z1) / (z2 - z3)
    printed = sp.Rational(1, 2) - sp.Rational(1, 2) * (
        z1 + (a**2 + b**2 + 2 * a * b * z1) / (2 * beta * (1 - z1**2))
    ) * ((a**2 + b**2 + 2 * a * b * z1) ** 2 / (4 * beta**2 * (1 - z1**2) ** 2) + 1
         - ((a**2 + b**2) * z1 + 2 * a * b) / (beta * (1 - z1**2))) ** sp.Rational(-1, 2)
    return direct, printed


def normalised(expr: sp.Expr) -> sp.Expr:
    """expr with a = w b and beta = eps b^2 / 2 (eps = 2 beta / b^2, w = a / b), b > 0.

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        An expression in a, b, beta.

    Returns
    -------
    sympy.core.expr.Expr
        ``expr`` in w, eps and b.
    """
    bp = sp.Symbol("b", positive=True)
    return sp.simplify(expr.subs(b, bp).subs({a: w * bp, beta: eps * bp**2 / 2}))


def h1_expr() -> sp.Expr:
    return -(1 + z1 * w) * (w + z1) * (1 - z1**2) / (1 + w**2 + 2 * w * z1) ** 2


def h2_expr() -> sp.Expr:
    return (1 - z1**2) * ((1 + w**2) * z1 + 2 * w) / (2 * (1 + w**2 + 2 * w * z1) ** 2)


_S, _U = sp.symbols("S U", positive=True)  # S = 1 + w^2 + 2 w z1 > 0, U = 1 - z1^2 > 0
_N = sp.Symbol("N", real=True)  # N = (1 + w^2) z1 + 2 w


def _pq_normalised():
    """p, q of (z2z3_equ) with a = w b, beta = eps b^2/2: p = 2 S/(eps U), q = -1 + 2 N/(eps U)."""
    return 2 * _S / (eps * _U), -1 + 2 * _N / (eps * _U)


def _back(expr: sp.Expr) -> sp.Expr:
    return expr.subs({_S: 1 + w**2 + 2 * w * z1, _U: 1 - z1**2, _N: (1 + w**2) * z1 + 2 * w})


def pq_normalisation() -> tuple[sp.Expr, sp.Expr]:
    """p - p_normalised and q - q_normalised (both 0): (z2z3_equ) in the variables eps, w.

    Returns
    -------
    p_residual : sympy.core.expr.Expr
        p - p_normalised.
    q_residual : sympy.core.expr.Expr
        q - q_normalised.
    """
    p, q = _pq()
    pn, qn = (_back(x) for x in _pq_normalised())
    return sp.simplify(normalised(p) - pn), sp.simplify(normalised(q) - qn)


def k2_expansion() -> tuple[sp.Expr, sp.Expr]:
    """The O(eps^0) coefficient of k^2 = (z2 - z1)/(z2 - z3) and its O(eps^1) coefficient minus h1,
    (k2_est3); both should be 0.

    Returns
    -------
    order0 : sympy.core.expr.Expr
        The O(eps^0) coefficient.
    order1 : sympy.core.expr.Expr
        The O(eps^1) coefficient minus h1.
    """
    p, q = _pq_normalised()
    k2 = sp.Rational(1, 2) - sp.Rational(1, 2) * (z1 + p / 2) / sp.sqrt(p**2 / 4 - q)
    ser = sp.series(k2, eps, 0, 2).removeO()
    return sp.simplify(_back(ser.coeff(eps, 0))), sp.simplify(_back(ser.coeff(eps, 1)) - h1_expr())


def sqrtz2z3_expansion() -> tuple[sp.Expr, sp.Expr]:
    """(1/sqrt(z2 - z3)) / (sqrt(eps/2) sqrt((1 - z1^2)/(1 + w^2 + 2 w z1))) - 1 - h2 eps to O(eps^2)
    (sqrtz2z3), and the exact identity 1/sqrt(z2 - z3) = sqrt(eps A / 2) h3 squared-to-the-fourth
    difference; both should be 0.

    Returns
    -------
    expansion : sympy.core.expr.Expr
        The expansion minus 1 - h2 eps.
    identity : sympy.core.expr.Expr
        The exact identity's residual.
    """
    p, q = _pq_normalised()
    inv = (p**2 / 4 - q) ** sp.Rational(-1, 4) / sp.sqrt(2)  # z2 - z3 = 2 sqrt(p^2/4 - q)
    lead = sp.sqrt(eps / 2) * sp.sqrt(_U / _S)
    ser = sp.series(inv / lead, eps, 0, 2).removeO()
    A, B = _U / _S, _U * _N / _S**2
    h3_4 = 1 / (1 + A**2 * eps**2 - 2 * B * eps)
    exact = sp.simplify((inv / lead) ** 4 - h3_4)
    return sp.simplify(_back(ser) - 1 - h2_expr() * eps), exact


def h1_critical_points() -> list[tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]]:
    """For (z1, w) = (+-1/sqrt(3), 0): the gradient of h1 (both components), h1 there, and the
    determinant of the Hessian (> 0: an extremum).

    Returns
    -------
    list
        (dh1/dz1, dh1/dw, h1, Hessian determinant) at each point.
    """
    h = h1_expr()
    out = []
    for pt in ((1 / sp.sqrt(3), 0), (-1 / sp.sqrt(3), 0)):
        sub = {z1: pt[0], w: pt[1]}
        gz, gw = (sp.simplify(sp.diff(h, v).subs(sub)) for v in (z1, w))
        H = sp.hessian(h, (z1, w)).subs(sub)
        out.append((gz, gw, sp.nsimplify(sp.simplify(h.subs(sub))), sp.simplify(H.det())))
    return out


def leading_period() -> tuple[sp.Expr, sp.Expr]:
    """4 sqrt(g*)/sqrt(mgR alpha) sqrt(eps/2) sqrt(A) (1 + h2 eps) pi/2 (1 + h1 eps / 4) to O(eps^(1/2))
    and the leading term 2 pi sqrt(g*) / sqrt(2 m g R alpha) sqrt(A) sqrt(eps) of Proposition 3.

    Returns
    -------
    expansion : sympy.core.expr.Expr
        The expansion to O(eps^(1/2)).
    leading : sympy.core.expr.Expr
        The leading term.
    """
    gs, mgRa, A = sp.symbols("g^* mgRalpha A", positive=True)
    T = 4 * sp.sqrt(gs) / sp.sqrt(mgRa) * sp.sqrt(eps / 2) * sp.sqrt(A) * (1 + h2_expr() * eps) * sp.pi / 2 * (
        1 + h1_expr() * eps / 4)
    lead = sp.limit(T / sp.sqrt(eps), eps, 0) * sp.sqrt(eps)
    return sp.simplify(lead), 2 * sp.pi * sp.sqrt(gs) / sp.sqrt(2 * mgRa) * sp.sqrt(A) * sp.sqrt(eps)


def _rational_top():
    """alpha, gamma, I3, R, m, g with sigma = (1 - gamma)/(gamma + alpha^2 - 1) (Section 3.1)."""
    al, ga, I3, R, m, g = SYM.alpha, SYM.gamma, SYM.I3, SYM.R, SYM.m, SYM.g
    kap = ga + al**2 - 1
    sig = (1 - ga) / kap
    return al, ga, I3, R, m, g, kap, sig


def T_max_identity() -> tuple[sp.Expr, sp.Expr]:
    """(2 pi sqrt(g(-1)) sqrt(eps) / sqrt(2 m g R alpha))^2 with g of (MErTT3) at the rational sigma,
    eps = 2 beta / b^2 and beta of (beta_def); and (2 pi R I3 gamma (alpha + 1 - gamma) / b)^2.

    Returns
    -------
    left : sympy.core.expr.Expr
        The first square.
    right : sympy.core.expr.Expr
        The second; equal to it when the paper is right.
    """
    al, ga, I3, R, m, g, kap, sig = _rational_top()
    bb = sp.Symbol("b", positive=True)
    gm1 = sp.Rational(1, 2) * I3 * (sig * ((al + 1) ** 2 + 1 - 1) + ga)
    beta_ = 2 * m * g * R**3 * al * I3 * ga**2 * kap
    e = 2 * beta_ / bb**2
    lhs = (2 * sp.pi) ** 2 * gm1 * e / (2 * m * g * R * al)
    rhs = (2 * sp.pi * R * I3 * ga * (al + 1 - ga) / bb) ** 2
    return sp.simplify(lhs), rhs


def epsilon_estimate() -> dict[str, sp.Expr]:
    """Pieces of (epsilon_estimate): with lambda = C lambda_thres,
    ``ratio`` = 2 beta (1+alpha)^2/(lambda^2 alpha^2 gamma^2) - 4 rho / C^2 (should be 0);
    ``b_identity`` = b + alpha a - lambda gamma alpha with a, b of (a_def), (b_def) (should be 0);
    ``rho_at_gamma1`` = rho(alpha, 1) and ``quarter_gap`` = 1/4 - alpha/(1+alpha)^2 (a square);
    ``drho_dgamma`` (positive for gamma < 1, so rho < rho(alpha, 1) on (1 - alpha^2, 1)).

    Returns
    -------
    dict
        name -> expression.
    """
    al, ga, I3, R, m, g, kap, _sig = _rational_top()
    C, D, lam = sp.Symbol("C", positive=True), SYM.D, SYM.lam
    lam_thres = sp.sqrt(m * g * R**3 * I3 * al) * (1 + al) ** 2 / sp.sqrt(1 + al - ga)
    beta_ = 2 * m * g * R**3 * al * I3 * ga**2 * kap
    rho = kap * (1 + al - ga) / (al**2 * (1 + al) ** 2)
    ratio = 2 * beta_ * (1 + al) ** 2 / ((C * lam_thres) ** 2 * al**2 * ga**2) - 4 * rho / C**2
    a_ = -(1 - ga) * lam - R * D * sp.sqrt(kap)
    b_ = al * lam + al * R * D * sp.sqrt(kap)
    return {
        "ratio": sp.simplify(ratio),
        "b_identity": sp.simplify(b_ + al * a_ - lam * ga * al),
        "rho_at_gamma1": sp.simplify(rho.subs(ga, 1)),
        "quarter_gap": sp.factor(sp.Rational(1, 4) - al / (1 + al) ** 2),
        "drho_dgamma": sp.factor(sp.diff(rho, ga)),
    }


def smooth_plane_reduction(mu: sp.Expr | int = 0) -> dict[str, sp.Expr]:
    """The top on a smooth plane (mu = 0) and its 1-D reduction, certified along the printed
    (ddth3), (ddph3), (dot_om3) at mu = 0 with g_n from (equ_for_g_n) (s = sin theta, c = cos theta
    as independent symbols reduced modulo s^2 + c^2 - 1). Returns, each of which must vanish:

    * ``dE_s``: d/dt of E_s = 1/2 I1 (theta_dot^2 + phi_dot^2 s^2) + 1/2 m R^2 alpha^2 s^2 theta_dot^2
      + m g R (1 - alpha c);
    * ``dL_z``: d/dt of L_z = I1 phi_dot s^2 + I3 omega3 c;
    * ``dL_3``: d/dt of I3 omega3;
    * ``reduction``: E_s minus 1/2 M theta_dot^2 + (L_z - L_3 c)^2/(2 I1 s^2) + m g R (1 - alpha c),
      M = I1 + m R^2 alpha^2 s^2, with phi_dot eliminated through L_z (the 1-D equation whose
      quadrature is :func:`tippetop.smooth_plane_period`);
    * ``cubic``: s^2 (E_s - U), U the last two terms, minus the cubic
      P(c) = (1 - c^2)(E_s - m g R (1 - alpha c)) - (L_z - L_3 c)^2 / (2 I1) of :func:`tippetop.smooth_plane_roots`.

    ``mu`` other than 0 (e.g. the symbol mu) is the negative control: then the three rates do not vanish.

    Parameters
    ----------
    mu : sympy.core.expr.Expr or int, optional
        The friction coefficient of the system used (0: the smooth plane).

    Returns
    -------
    dict
        name -> expression.
    """
    from . import eom

    m, R, g, al, I1, I3 = SYM.m, SYM.R, SYM.g, SYM.alpha, SYM.I1, SYM.I3
    s, c, thd, phd, w3 = eom.s, eom.c, SYM.theta_dot, SYM.phi_dot, SYM.omega3
    system = {k: v.subs(SYM.mu, mu) for k, v in eom.printed_system().items()}
    gn = eom.printed_normal_force().subs(SYM.mu, mu)
    system = {k: v.subs(SYM.g_n, gn) for k, v in system.items()}
    E_s = (sp.Rational(1, 2) * I1 * (thd**2 + phd**2 * s**2) + sp.Rational(1, 2) * m * R**2 * al**2 * s**2 * thd**2
           + m * g * R * (1 - al * c))
    L_z = I1 * phd * s**2 + I3 * w3 * c
    L_3 = I3 * w3
    Lz, L3, Es = sp.symbols("L_z L_3 E_s", real=True)
    M = I1 + m * R**2 * al**2 * s**2
    U = (Lz - L3 * c) ** 2 / (2 * I1 * s**2) + m * g * R * (1 - al * c)
    reduced = sp.Rational(1, 2) * M * thd**2 + U
    P = (1 - c**2) * (Es - m * g * R * (1 - al * c)) - (Lz - L3 * c) ** 2 / (2 * I1)
    return {
        "dE_s": eom.reduce_circle(eom.ddt(E_s).subs(system)),
        "dL_z": eom.reduce_circle(eom.ddt(L_z).subs(system)),
        "dL_3": eom.reduce_circle(eom.ddt(L_3).subs(system)),
        "reduction": eom.reduce_circle(E_s - reduced.subs({Lz: L_z, L3: L_3})),
        "cubic": eom.reduce_circle(s**2 * (Es - U) - P),
    }
