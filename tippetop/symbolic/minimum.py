"""SymPy derivations of Proposition 2 (local_min) and its proof: p(z), its values and expansions
at the poles, (a -+ b)^2 and ab at D = D1 +- delta/(R(1+alpha)k) and D = D0 -+ delta/(R(1-alpha)k)
for both signs, the equivalence of p(-1+eps) > 0 with (delta-1) and of p(1-eps) < 0 with
(delta+1), the identity (gamma_alpha_estimate) and the bound rho(alpha, gamma) < 1/4.

Every function returns SymPy expressions; the chapter and tests assert the identities. ``sign`` is
+1 for the paper's upper sign (D1 + ..., D0 - ...) and -1 for the lower one.
"""

from __future__ import annotations

import sympy as sp

from . import SYM

__all__ = [
    "D0_expr",
    "D1_expr",
    "ab_D0_formula",
    "ab_D1_formula",
    "ab_near_D0",
    "ab_near_D1",
    "ab_symbols",
    "aligned",
    "beta_expr",
    "delta_minus_condition",
    "delta_plus_condition",
    "f_expr",
    "gamma_alpha_estimate",
    "kappa_sqrt",
    "lambda_thres_expr",
    "p_at_D1_pole_crossing",
    "p_expr",
    "p_minus_eps_delta_printed",
    "p_minus_eps_printed",
    "p_plus_eps_delta_printed",
    "p_plus_eps_printed",
    "rho_expr",
    "rho_quarter_certificate",
]

S = SYM
z, a, b, beta, eps, delta = S.z, S.a, S.b, S.beta, S.eps, S.delta
alpha, gamma, lam, R, D = S.alpha, S.gamma, S.lam, S.R, S.D


def kappa_sqrt() -> sp.Expr:
    """k = sqrt(gamma + alpha^2 - 1), real on the rational range 1 - alpha^2 < gamma < 1.

    Returns
    -------
    sympy.core.expr.Expr
        k.
    """
    return sp.sqrt(gamma + alpha**2 - 1)


def ab_symbols(D_expr: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """a and b of (a_def), (b_def) as functions of D.

    Parameters
    ----------
    D_expr : sympy.core.expr.Expr
        D, an expression.

    Returns
    -------
    a : sympy.core.expr.Expr
        a.
    b : sympy.core.expr.Expr
        b.
    """
    k = kappa_sqrt()
    return -(1 - gamma) * lam - R * D_expr * k, alpha * lam + alpha * R * D_expr * k


def f_expr() -> sp.Expr:
    """f(z) = (a z + b)^2 / (1 - z^2) - beta z, eq. (defn_of_fz).

    Returns
    -------
    sympy.core.expr.Expr
        f(z).
    """
    return (a * z + b) ** 2 / (1 - z**2) - beta * z


def p_expr() -> sp.Expr:
    """p(z) = 2 (a z + b)(b z + a) - beta (1 - z^2)^2, the numerator of f'(z) = p(z)/(1 - z^2)^2.

    Returns
    -------
    sympy.core.expr.Expr
        p(z).
    """
    return 2 * (a * z + b) * (b * z + a) - beta * (1 - z**2) ** 2


def p_minus_eps_printed() -> sp.Expr:
    """The paper's expansion p(-1+eps) = p(-1) + 2(a-b)^2 eps + 2(ab - 2 beta) eps^2 + 4 beta eps^3 - beta eps^4.

    Returns
    -------
    sympy.core.expr.Expr
        The printed expansion.
    """
    return -2 * (a - b) ** 2 + 2 * (a - b) ** 2 * eps + 2 * (a * b - 2 * beta) * eps**2 + 4 * beta * eps**3 - beta * eps**4


def p_plus_eps_printed() -> sp.Expr:
    """The paper's expansion p(1-eps) = p(1) - 2(a+b)^2 eps + 2(ab - 2 beta) eps^2 + beta eps^3 (4 - eps).

    Returns
    -------
    sympy.core.expr.Expr
        The printed expansion.
    """
    return 2 * (a + b) ** 2 - 2 * (a + b) ** 2 * eps + 2 * (a * b - 2 * beta) * eps**2 + beta * eps**3 * (4 - eps)


def p_minus_eps_delta_printed() -> sp.Expr:
    """The paper's p(-1+eps) in terms of delta, for D = D1 + delta/(R(1+alpha)k):
    -2 delta^2 (1-eps) + 2 eps^2/(1+alpha)^2 (alpha^2 gamma^2 lambda^2 - alpha gamma (1-alpha) delta lambda
    - alpha delta^2) - beta eps^2 (2-eps)^2.

    Returns
    -------
    sympy.core.expr.Expr
        The printed p(-1 + eps).
    """
    return (
        -2 * delta**2 * (1 - eps)
        + 2 * eps**2 / (1 + alpha) ** 2
        * (alpha**2 * gamma**2 * lam**2 - alpha * gamma * (1 - alpha) * delta * lam - alpha * delta**2)
        - beta * eps**2 * (2 - eps) ** 2
    )


def p_plus_eps_delta_printed() -> sp.Expr:
    """The paper's p(1-eps) in terms of delta, for D = D0 - delta/(R(1-alpha)k):
    2 delta^2 (1-eps) - 2 eps^2/(1-alpha)^2 ((alpha gamma lambda - delta)(alpha gamma lambda - alpha delta)
    + 2 beta (1-alpha)^2) + beta eps^3 (4 - eps).

    Returns
    -------
    sympy.core.expr.Expr
        The printed p(1 - eps).
    """
    return (
        2 * delta**2 * (1 - eps)
        - 2 * eps**2 / (1 - alpha) ** 2
        * ((alpha * gamma * lam - delta) * (alpha * gamma * lam - alpha * delta) + 2 * beta * (1 - alpha) ** 2)
        + beta * eps**3 * (4 - eps)
    )


def D1_expr() -> sp.Expr:
    """D1 = -lambda (1 + alpha - gamma) / (R (1 + alpha) k) (Section 4).

    Returns
    -------
    sympy.core.expr.Expr
        D1.
    """
    return -lam * (alpha + 1 - gamma) / (R * (1 + alpha) * kappa_sqrt())


def D0_expr() -> sp.Expr:
    """D0 = lambda (alpha - 1 + gamma) / (R (1 - alpha) k) (Section 4).

    Returns
    -------
    sympy.core.expr.Expr
        D0.
    """
    return lam * (alpha - 1 + gamma) / (R * (1 - alpha) * kappa_sqrt())


def ab_near_D1(sign: int) -> tuple[sp.Expr, sp.Expr]:
    """(a, b) at D = D1 + sign delta / (R (1 + alpha) k).

    Parameters
    ----------
    sign : {1, -1}
        +1 for the paper's upper sign, -1 for the lower.

    Returns
    -------
    a : sympy.core.expr.Expr
        a.
    b : sympy.core.expr.Expr
        b.
    """
    return ab_symbols(D1_expr() + sign * delta / (R * (1 + alpha) * kappa_sqrt()))


def ab_near_D0(sign: int) -> tuple[sp.Expr, sp.Expr]:
    """(a, b) at D = D0 - sign delta / (R (1 - alpha) k).

    Parameters
    ----------
    sign : {1, -1}
        +1 for the paper's upper sign, -1 for the lower.

    Returns
    -------
    a : sympy.core.expr.Expr
        a.
    b : sympy.core.expr.Expr
        b.
    """
    return ab_symbols(D0_expr() - sign * delta / (R * (1 - alpha) * kappa_sqrt()))


def ab_D1_formula(sign: int = 1) -> sp.Expr:
    """ab near D1: (alpha gamma lambda - s delta)(alpha gamma lambda + s alpha delta)/(1 + alpha)^2 with
    s = sign; sign=+1 is what the paper prints.

    Parameters
    ----------
    sign : {1, -1}, optional
        +1 for the paper's upper sign, -1 for the lower.

    Returns
    -------
    sympy.core.expr.Expr
        ab.
    """
    return (alpha * gamma * lam - sign * delta) * (alpha * gamma * lam + sign * alpha * delta) / (1 + alpha) ** 2


def ab_D0_formula(sign: int = 1) -> sp.Expr:
    """ab near D0: -(alpha gamma lambda - s delta)(alpha gamma lambda - s alpha delta)/(1 - alpha)^2 with
    s = sign; sign=+1 is what the paper prints.

    Parameters
    ----------
    sign : {1, -1}, optional
        +1 for the paper's upper sign, -1 for the lower.

    Returns
    -------
    sympy.core.expr.Expr
        ab.
    """
    return -(alpha * gamma * lam - sign * delta) * (alpha * gamma * lam - sign * alpha * delta) / (1 - alpha) ** 2


def delta_minus_condition(sign: int) -> tuple[sp.Expr, sp.Expr]:
    """(lhs, rhs) of (delta-1) for the given sign: sign=+1 is the printed inequality lhs < rhs;
    sign=-1 has the linear term alpha(1-alpha) gamma lambda delta with the opposite sign.

    Parameters
    ----------
    sign : {1, -1}
        +1 for the paper's upper sign, -1 for the lower.

    Returns
    -------
    lhs : sympy.core.expr.Expr
        The left-hand side.
    rhs : sympy.core.expr.Expr
        The right-hand side.
    """
    lhs = sign * alpha * (1 - alpha) * gamma * lam * delta + alpha * delta**2 + delta**2 / eps**2 * (1 - eps) * (1 + alpha) ** 2
    rhs = alpha**2 * gamma**2 * lam**2 - beta / 2 * (2 - eps) ** 2 * (1 + alpha) ** 2
    return lhs, rhs


def delta_plus_condition(sign: int) -> tuple[sp.Expr, sp.Expr]:
    """(lhs, rhs) of (delta+1) for the given sign: sign=+1 is the printed inequality lhs < rhs;
    sign=-1 has the linear term alpha gamma lambda delta (1 + alpha) with the opposite sign.

    Parameters
    ----------
    sign : {1, -1}
        +1 for the paper's upper sign, -1 for the lower.

    Returns
    -------
    lhs : sympy.core.expr.Expr
        The left-hand side.
    rhs : sympy.core.expr.Expr
        The right-hand side.
    """
    lhs = delta**2 / eps**2 * (1 - eps) * (1 - alpha) ** 2 + sign * alpha * gamma * lam * delta * (1 + alpha) - alpha * delta**2
    rhs = alpha**2 * gamma**2 * lam**2 + beta / 2 * (2 - eps) ** 2 * (1 - alpha) ** 2
    return lhs, rhs


def lambda_thres_expr() -> sp.Expr:
    """lambda_thres = sqrt(m g R^3 I3 alpha) (1 + alpha)^2 / sqrt(1 + alpha - gamma).

    Returns
    -------
    sympy.core.expr.Expr
        lambda_thres.
    """
    return sp.sqrt(S.m * S.g * R**3 * S.I3 * alpha) * (1 + alpha) ** 2 / sp.sqrt(1 + alpha - gamma)


def beta_expr() -> sp.Expr:
    """beta = 2 m g R^3 alpha I3 gamma^2 (gamma + alpha^2 - 1), eq. (beta_def).

    Returns
    -------
    sympy.core.expr.Expr
        beta.
    """
    return 2 * S.m * S.g * R**3 * alpha * S.I3 * gamma**2 * (gamma + alpha**2 - 1)


def rho_expr() -> sp.Expr:
    """rho(alpha, gamma) = (gamma + alpha^2 - 1)(1 + alpha - gamma) / (alpha^2 (1 + alpha)^2).

    Returns
    -------
    sympy.core.expr.Expr
        rho.
    """
    return (gamma + alpha**2 - 1) * (1 + alpha - gamma) / (alpha**2 * (1 + alpha) ** 2)


def gamma_alpha_estimate() -> tuple[sp.Expr, sp.Expr, sp.Symbol]:
    """(lhs, rhs, C) of eq. (gamma_alpha_estimate) with lambda = C lambda_thres and beta of (beta_def):
    lhs = 2 beta/lambda^2 (1+alpha)^2/(alpha^2 gamma^2) (2-eps)^2/4, rhs = 4 rho / C^2 (2-eps)^2/4.

    Returns
    -------
    lhs : sympy.core.expr.Expr
        The left-hand side.
    rhs : sympy.core.expr.Expr
        The right-hand side.
    C : sympy.core.symbol.Symbol
        The symbol C = lambda / lambda_thres.
    """
    C = sp.Symbol("C", positive=True)
    lam_C = C * lambda_thres_expr()
    lhs = 2 * beta_expr() / lam_C**2 * (1 + alpha) ** 2 / (alpha**2 * gamma**2) * (2 - eps) ** 2 / 4
    rhs = 4 * rho_expr() / C**2 * (2 - eps) ** 2 / 4
    return lhs, rhs, C


def rho_quarter_certificate() -> tuple[sp.Expr, sp.Expr, sp.Symbol]:
    """(1/4 - rho with gamma = 1 - alpha^2 + t alpha^2, its claimed square form, t):
    1/4 - rho = (1 + alpha - 2 t alpha)^2 / (4 (1 + alpha)^2), t in (0, 1) on the rational range.

    Returns
    -------
    quarter_minus_rho : sympy.core.expr.Expr
        1/4 - rho in t.
    square : sympy.core.expr.Expr
        Its claimed square form.
    t : sympy.core.symbol.Symbol
        The symbol t.
    """
    t = sp.Symbol("t", positive=True)
    lhs = sp.Rational(1, 4) - rho_expr().subs(gamma, 1 - alpha**2 + t * alpha**2)
    square = (1 + alpha - 2 * t * alpha) ** 2 / (4 * (1 + alpha) ** 2)
    return lhs, square, t


def p_at_D1_pole_crossing() -> sp.Expr:
    """p(1 - eps) at D = D1, i.e. at delta = 2 alpha gamma lambda/(1 + alpha) on the upper side of D0.

    Returns
    -------
    sympy.core.expr.Expr
        p(1 - eps) there.
    """
    a_, b_ = ab_symbols(D1_expr())
    return p_expr().subs({a: a_, b: b_}).subs(z, 1 - eps)


def aligned(rows: list[tuple[str, sp.Expr | str]]) -> str:
    """LaTeX of ``lhs &= rhs`` rows in an ``aligned`` block, for ``IPython.display.Math``: each row
    is (the left-hand side as LaTeX, a SymPy expression or LaTeX string), so that a chapter shows
    several results typeset one under the other, each short enough for the text column.

    Parameters
    ----------
    rows : list of tuple
        (left-hand side as LaTeX, right-hand side as an expression or LaTeX) pairs.

    Returns
    -------
    str
        The LaTeX.
    """
    body = r" \\ ".join(f"{lhs} &= {rhs if isinstance(rhs, str) else sp.latex(rhs)}" for lhs, rhs in rows)
    return r"\begin{aligned}" + body + r"\end{aligned}"
