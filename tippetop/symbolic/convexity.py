"""SymPy derivations of Proposition 1 (rational_convex): the second derivative of (az + b)^2/(1 - z^2),
the cubic q(z), its Sturm sequence, the values q_i(+-1) the paper prints, the sign-change count, the
cases a = +-b and ab = 0; and, beyond the paper, the limit of the curvature of the algebraic
potential at the upright pole for D = D0.
"""

from __future__ import annotations

import itertools

import sympy as sp

from . import SYM
from .mett import d_expr

__all__ = [
    "PRINTED_VALUES",
    "q_expr",
    "second_derivative_residual",
    "sign_changes",
    "special_cases",
    "sturm_sequence",
    "sturm_sequence_as_printed",
    "sturm_values",
    "upright_curvature_at_D0",
    "upright_curvature_limit_generic",
]

S = SYM
a, b, z = S.a, S.b, S.z


def q_expr() -> sp.Expr:
    """q(z) = 2ab z^3 + 3(a^2 + b^2) z^2 + 6ab z + a^2 + b^2, as printed.

    Returns
    -------
    sympy.core.expr.Expr
        q(z) in the symbols a, b, z.
    """
    return 2 * a * b * z**3 + 3 * (a**2 + b**2) * z**2 + 6 * a * b * z + a**2 + b**2


def second_derivative_residual() -> sp.Expr:
    """d^2/dz^2 (az + b)^2/(1 - z^2) - 2 q(z)/(1 - z^2)^3, simplified (zero: the printed formula holds).

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the printed formula holds.
    """
    u = (a * z + b) ** 2 / (1 - z**2)
    return sp.simplify(sp.diff(u, z, 2) - 2 * q_expr() / (1 - z**2) ** 3)


def sturm_sequence() -> list[sp.Expr]:
    """The Sturm sequence q0 = q, q1 = q', q_i = -rem(q_{i-2}, q_{i-1}) (the standard recursion),
    computed in Q(a, b)[z]; each entry simplified.

    Returns
    -------
    list of sympy.core.expr.Expr
        q0, q1, ..., the last a constant.
    """
    seq = [q_expr(), sp.diff(q_expr(), z)]
    while sp.degree(seq[-1], z) > 0:
        r = sp.rem(seq[-2], seq[-1], z)
        seq.append(sp.factor(sp.simplify(-r)))
    return seq


def sturm_sequence_as_printed(steps: int = 4) -> list[sp.Expr]:
    """The recursion as the paper writes it, q_i = -rem(q_{i-1}, q_{i-2}) (remainder of q_{i-1}
    divided by q_{i-2}), for ``steps`` entries: it never reaches a constant.

    Parameters
    ----------
    steps : int, optional
        Number of entries, >= 2.

    Returns
    -------
    list of sympy.core.expr.Expr
        The first ``steps`` entries.
    """
    seq = [q_expr(), sp.diff(q_expr(), z)]
    while len(seq) < steps:
        seq.append(sp.factor(-sp.rem(seq[-1], seq[-2], z)))
    return seq


#: the values the paper prints for q_i(-1) and q_i(1), i = 0..3.
PRINTED_VALUES: dict[str, tuple[sp.Expr, sp.Expr]] = {
    "q0": (4 * (a - b) ** 2, 4 * (a + b) ** 2),
    "q1": (-6 * (a - b) ** 2, 6 * (a + b) ** 2),
    "q2": (-((a**2 - b**2) ** 2) / (a * b), (a**2 - b**2) ** 2 / (a * b)),
    "q3": (-6 * a * b, -6 * a * b),
}


def sturm_values() -> dict[str, tuple[sp.Expr, sp.Expr]]:
    """q_i(-1), q_i(1) of :func:`sturm_sequence`, factored.

    Returns
    -------
    dict
        name -> (q_i(-1), q_i(1)).
    """
    return {f"q{i}": (sp.factor(qi.subs(z, -1)), sp.factor(qi.subs(z, 1))) for i, qi in enumerate(sturm_sequence())}


def _sign(expr: sp.Expr, s: int) -> int:
    """The sign of a value q_i(+-1) for a != +-b, ab != 0 with sign(ab) = s: by homogeneity
    (each value is even or odd under (a, b) -> (-a, -b) with a fixed sign pattern) take a = 1 and
    b = s r with r > 0, r != 1; then the factored value is a constant times powers of r, (1 + r)
    and (1 - r), and its sign is read off the factors (even powers of 1 - r are positive)."""
    r = sp.Symbol("r", positive=True)
    e = sp.factor(sp.together(expr.subs({a: 1, b: s * r})))
    num, den = sp.fraction(e)
    sign = 1
    for part in (num, den):
        c, factors = sp.factor_list(part, r)
        sign *= 1 if c > 0 else -1
        for f, k in factors:
            if k % 2 == 0 or f.is_positive:  # even powers of (r - 1) are > 0 as r != 1
                continue
            if (-f).is_positive:
                sign = -sign
                continue
            raise ValueError(f"cannot decide the sign of the factor {f} of {e}")
    return sign


def sign_changes(values: dict[str, tuple[sp.Expr, sp.Expr]], s: int) -> tuple[int, int]:
    """S(-1), S(1): the number of sign changes of (q0, q1, q2, q3) at z = -1 and z = 1 when sign(ab) = s.

    Parameters
    ----------
    values : dict
        name -> (q_i(-1), q_i(1)), as :func:`sturm_values` returns.
    s : {1, -1}
        sign(ab), +1 or -1.

    Returns
    -------
    tuple of int
        (S(-1), S(1)).

    Raises
    ------
    ValueError
        If ``s`` is not +1 or -1.
    """
    if s not in (1, -1):
        raise ValueError(f"s is the sign of ab, +1 or -1; got s={s!r}")
    out = []
    for k in (0, 1):
        signs = [_sign(values[f"q{i}"][k], s) for i in range(len(values))]
        out.append(sum(1 for x, y in itertools.pairwise(signs) if x != y))
    return out[0], out[1]


def special_cases() -> dict[str, tuple[sp.Expr, sp.Expr]]:
    """For a = b, a = -b, a = 0, b = 0: (q(z), d^2/dz^2 (az + b)^2/(1 - z^2)), both factored.

    Returns
    -------
    dict
        case -> (q(z), the second derivative), factored.
    """
    u = (a * z + b) ** 2 / (1 - z**2)
    cases = {"a = b": {b: a}, "a = -b": {b: -a}, "a = 0": {a: 0}, "b = 0": {b: 0}}
    return {
        name: (sp.factor(q_expr().subs(sub)), sp.factor(sp.simplify(sp.diff(u.subs(sub), z, 2))))
        for name, sub in cases.items()
    }


def upright_curvature_at_D0() -> sp.Expr:
    """lim_{z -> 1} u''(z) for u(z) = N(z)^2/(1 - z^2), N = sqrt(d(z)) + t0 (alpha - z), at t0 = R D0/lambda
    = sqrt(d(1))/(1 - alpha) (so N(1) = 0): equal to N'(1) (N'(1)/2 - N''(1)). Returned as the
    expression N'(1)(N'(1)/2 - N''(1)) in alpha, gamma, sigma (for a rational top N'' = 0).

    Returns
    -------
    sympy.core.expr.Expr
        The limit, in alpha, gamma and sigma.
    """
    t0 = sp.sqrt(d_expr(sp.Integer(1))) / (1 - S.alpha)
    N = sp.sqrt(d_expr()) + t0 * (S.alpha - z)
    N1 = sp.diff(N, z).subs(z, 1)
    N2 = sp.diff(N, z, 2).subs(z, 1)
    return sp.simplify(N1 * (N1 / 2 - N2))


def upright_curvature_limit_generic() -> sp.Expr:
    """lim_{z -> 1} d^2/dz^2 N^2/(1 - z^2) for N = A (z - 1) + B (z - 1)^2 + C (z - 1)^3 (a zero at z = 1),
    minus A (A/2 - 2B); zero means the limit is N'(1)(N'(1)/2 - N''(1)).

    Returns
    -------
    sympy.core.expr.Expr
        The difference; zero when the limit is N'(1)(N'(1)/2 - N''(1)).
    """
    A, B, C = sp.symbols("A B C", real=True)
    N = A * (z - 1) + B * (z - 1) ** 2 + C * (z - 1) ** 3
    lim = sp.limit(sp.diff(N**2 / (1 - z**2), z, 2), z, 1)
    return sp.simplify(lim - A * (A / 2 - 2 * B))
