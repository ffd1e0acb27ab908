"""SymPy derivations of Section 3: the separation equation (MErTT3) from the energy (Energy3), the
Routh integral D, the METT from the modified energy (modified_energy3), d/dt D from the equations
of motion, the boundary values D0, D1, E~0, E~1, and the rational form of Section 3.1
(rational_pot), (defn_of_fz), (a_def), (b_def), (beta_def).

Conventions: z = cos(theta), sin(theta)^2 = 1 - z^2 (the energy contains sin(theta) only squared);
sqrt(d(z)) is carried as a positive symbol ``sd`` and every identity is reduced modulo
sd^2 = d(z), so "residual == 0" is an exact polynomial certificate, not a numerical test.
The physical parameters are eliminated through sigma = m R^2 / I3 and gamma = I1 / I3.
"""

from __future__ import annotations

import sympy as sp

from . import SYM

__all__ = [
    "V_expr",
    "boundary_state",
    "dD_dt_residual",
    "d_expr",
    "elimination",
    "energy3",
    "energy3_residual",
    "energy3_vector",
    "fz_constant_residual",
    "g_expr",
    "g_rational_residual",
    "lambda_D_residuals",
    "modified_energy3",
    "modified_energy3_residual",
    "modified_energy3_vector",
    "rational_D0_D1_residuals",
    "rational_ab",
    "rational_potential_expr",
    "rational_potential_residual",
    "reduce_sqrt_d",
    "routh_printed_first",
    "routh_printed_second",
    "sd",
    "separation_residual",
    "square_residual",
    "total_energy_split_residual",
]

S = SYM
#: sqrt(d(z)) as a positive symbol; identities are reduced modulo sd**2 = d(z).
sd = sp.Symbol(r"\sqrt{d}", positive=True)


def _phys() -> dict:
    """m -> sigma I3 / R^2 and I1 -> gamma I3: the substitution to the paper's sigma, gamma."""
    return {S.m: S.sigma * S.I3 / S.R**2, S.I1: S.gamma * S.I3}


def d_expr(z: sp.Expr | None = None) -> sp.Expr:
    """d(z) = gamma + sigma (alpha - z)^2 + sigma gamma (1 - z^2) (Section 3).

    Parameters
    ----------
    z : sympy.core.expr.Expr, optional
        The variable (default the symbol z).

    Returns
    -------
    sympy.core.expr.Expr
        d(z).
    """
    z = S.z if z is None else z
    return S.gamma + S.sigma * (S.alpha - z) ** 2 + S.sigma * S.gamma * (1 - z**2)


def reduce_sqrt_d(expr: sp.Expr) -> sp.Expr:
    """Bring ``expr`` (rational in sd) to one fraction and reduce numerator and denominator modulo
    sd^2 = d(z); returns the reduced fraction (zero iff ``expr`` vanishes identically).

    Parameters
    ----------
    expr : sympy.core.expr.Expr
        An expression rational in sd.

    Returns
    -------
    sympy.core.expr.Expr
        The reduced fraction.
    """
    num, den = sp.fraction(sp.together(sp.expand(expr)))
    d = d_expr()

    def red(p):
        return sp.expand(sp.rem(sp.expand(p), sd**2 - d, sd))

    return sp.simplify(red(num) / red(den)) if red(num) != 0 else sp.Integer(0)


def _printed_energy(theta_dot=None, phi_dot=None, omega3=None, z=None) -> sp.Expr:
    """The right-hand side the paper prints for both (Energy3) and (modified_energy3), with
    cos(theta) = z and sin(theta)^2 = 1 - z^2 (typed from the paper; tested against the vector
    forms by :func:`energy3_residual` and :func:`modified_energy3_residual`)."""
    td = S.theta_dot if theta_dot is None else theta_dot
    pd = S.phi_dot if phi_dot is None else phi_dot
    w3 = S.omega3 if omega3 is None else omega3
    z = S.z if z is None else z
    s2 = 1 - z**2
    m, R, g, a, I1, I3 = S.m, S.R, S.g, S.alpha, S.I1, S.I3
    return (
        sp.Rational(1, 2) * (I1 * pd**2 * s2 + I1 * td**2 + I3 * w3**2)
        + m * g * R * (1 - a * z)
        + sp.Rational(1, 2) * m * R**2 * ((a - z) ** 2 * (td**2 + pd**2 * s2) + s2 * (td**2 + w3**2 + 2 * w3 * pd * (a - z)))
    )


def energy3(theta_dot=None, phi_dot=None, omega3=None, z=None) -> sp.Expr:
    """The right-hand side of (Energy3) as printed, with cos(theta) = z and sin(theta)^2 = 1 - z^2.

    Parameters
    ----------
    theta_dot : sympy.core.expr.Expr, optional
        theta_dot (default its symbol).
    phi_dot : sympy.core.expr.Expr, optional
        phi_dot (default its symbol).
    omega3 : sympy.core.expr.Expr, optional
        omega3 (default its symbol).
    z : sympy.core.expr.Expr, optional
        cos(theta) (default the symbol z).

    Returns
    -------
    sympy.core.expr.Expr
        The printed right-hand side.
    """
    return _printed_energy(theta_dot, phi_dot, omega3, z)


def modified_energy3(theta_dot=None, phi_dot=None, omega3=None, z=None) -> sp.Expr:
    """The right-hand side of (modified_energy3) as printed: the paper prints the same expression
    as for (Energy3). That the two coincide is no evidence; each is tested against its own vector
    definition (:func:`energy3_residual`, :func:`modified_energy3_residual`).

    Parameters
    ----------
    theta_dot : sympy.core.expr.Expr, optional
        theta_dot (default its symbol).
    phi_dot : sympy.core.expr.Expr, optional
        phi_dot (default its symbol).
    omega3 : sympy.core.expr.Expr, optional
        omega3 (default its symbol).
    z : sympy.core.expr.Expr, optional
        cos(theta) (default the symbol z).

    Returns
    -------
    sympy.core.expr.Expr
        The printed right-hand side.
    """
    return _printed_energy(theta_dot, phi_dot, omega3, z)


def _to_z(expr_sc: sp.Expr) -> sp.Expr:
    """An expression in s = sin(theta), c = cos(theta) (the symbols of :mod:`.eom`) rewritten in
    z = cos(theta) with sin^2 = 1 - z^2; raises ``ValueError`` if an odd power of sin(theta)
    survives the reduction modulo s^2 + c^2 - 1 (then it is not a function of z alone)."""
    from . import eom

    r = sp.expand(sp.rem(sp.expand(expr_sc), eom.s**2 + eom.c**2 - 1, eom.s))
    if r.has(eom.s):
        raise ValueError("the expression contains an odd power of sin(theta): it is not a function of z = cos(theta)")
    return sp.expand(r.subs(eom.c, S.z))


def energy3_vector() -> sp.Expr:
    """E = 1/2 m s_dot^2 + 1/2 omega.L + m g s.z of the purely rolling sphere, built from the vectors
    of Section 2 (:func:`tippetop.symbolic.eom.frame`: omega, a = R(alpha 3 - z), L = I omega, the CM
    height s.z = -a.z from the contact condition) with the CM velocity s_dot = v_A - omega x a taken
    at v_A = 0 (the rolling constraint); in z = cos(theta).

    Returns
    -------
    sympy.core.expr.Expr
        E in z = cos(theta).
    """
    from . import eom

    f = eom.frame()
    s_dot = f.s_dot.subs({S.nu_x: 0, S.nu_y: 0})
    E = sp.Rational(1, 2) * S.m * (s_dot.T * s_dot)[0, 0] + sp.Rational(1, 2) * (f.omega.T * f.L)[0, 0] \
        + S.m * S.g * f.s_z
    return _to_z(E)


def modified_energy3_vector() -> sp.Expr:
    """E~ = 1/2 m (omega x a)^2 + 1/2 omega.L + m g s.z from the vectors of Section 2 (no constraint:
    v_A is free and E~ does not contain it); in z = cos(theta).

    Returns
    -------
    sympy.core.expr.Expr
        E~ in z = cos(theta).
    """
    from . import eom

    f = eom.frame()
    wxa = f.omega.cross(f.a)
    E = sp.Rational(1, 2) * S.m * (wxa.T * wxa)[0, 0] + sp.Rational(1, 2) * (f.omega.T * f.L)[0, 0] \
        + S.m * S.g * f.s_z
    return _to_z(E)


def energy3_residual(printed: sp.Expr | None = None) -> sp.Expr:
    """(Energy3) as printed (or ``printed``) minus :func:`energy3_vector`, expanded (zero: the printed
    right-hand side is the energy of the rolling sphere).

    Parameters
    ----------
    printed : sympy.core.expr.Expr, optional
        The expression to test (default the printed one).

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    printed = energy3() if printed is None else printed
    return sp.expand(printed - energy3_vector())


def modified_energy3_residual(printed: sp.Expr | None = None) -> sp.Expr:
    """(modified_energy3) as printed (or ``printed``) minus :func:`modified_energy3_vector`, expanded.

    Parameters
    ----------
    printed : sympy.core.expr.Expr, optional
        The expression to test (default the printed one).

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    printed = modified_energy3() if printed is None else printed
    return sp.expand(printed - modified_energy3_vector())


def total_energy_split_residual() -> sp.Expr:
    """E - E~ - (1/2 m v_A^2 - m v_A.(omega x a)) for the gliding top, E = 1/2 m s_dot^2 + 1/2 omega.L
    + m g s.z with s_dot = v_A - omega x a: zero means E~ is E without its v_A terms ("the part of E
    that does not depend on v_A"); reduced modulo sin^2 + cos^2 = 1.

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when E~ is E without the gliding terms.
    """
    from . import eom

    f = eom.frame()
    wxa = f.omega.cross(f.a)
    rest = sp.Rational(1, 2) * (f.omega.T * f.L)[0, 0] + S.m * S.g * f.s_z
    E = sp.Rational(1, 2) * S.m * (f.s_dot.T * f.s_dot)[0, 0] + rest
    Et = sp.Rational(1, 2) * S.m * (wxa.T * wxa)[0, 0] + rest
    vA = f.v_A
    split = sp.Rational(1, 2) * S.m * (vA.T * vA)[0, 0] - S.m * (vA.T * wxa)[0, 0]
    return eom.reduce_circle(E - Et - split)


def routh_printed_first() -> sp.Expr:
    """D as first printed in Section 3: omega3 sqrt(I3 I1 + m R^2 (alpha - z)^2 + m R^2 I1 (1 - z^2)).

    Returns
    -------
    sympy.core.expr.Expr
        D.
    """
    z = S.z
    return S.omega3 * sp.sqrt(S.I3 * S.I1 + S.m * S.R**2 * (S.alpha - z) ** 2 + S.m * S.R**2 * S.I1 * (1 - z**2))


def routh_printed_second() -> sp.Expr:
    """D as printed second: I3 omega3 sqrt(d(z)).

    Returns
    -------
    sympy.core.expr.Expr
        D.
    """
    return S.I3 * S.omega3 * sp.sqrt(d_expr())


def elimination() -> dict:
    """omega3 and phi_dot in terms of D and lambda, as printed after the Routh integral:
    omega3 = D / (I3 sqrt d), phi_dot = (lam sqrt d + R D (alpha - z)) / (R I1 (1 - z^2) sqrt d).

    Returns
    -------
    dict
        omega3 and phi_dot in D and lambda.
    """
    z = S.z
    return {
        S.omega3: S.D / (S.I3 * sd),
        S.phi_dot: (S.lam * sd + S.R * S.D * (S.alpha - z)) / (S.R * S.I1 * (1 - z**2) * sd),
    }


def g_expr() -> sp.Expr:
    """g(z) = 1/2 I3 (sigma ((alpha - z)^2 + 1 - z^2) + gamma), as printed under (MErTT3).

    Returns
    -------
    sympy.core.expr.Expr
        g(z).
    """
    z = S.z
    return sp.Rational(1, 2) * S.I3 * (S.sigma * ((S.alpha - z) ** 2 + 1 - z**2) + S.gamma)


def V_expr(sqrt_d: sp.Expr = sd) -> sp.Expr:
    """V(z, D, lambda) as printed under (MErTT3), with sqrt(d(z)) given as ``sqrt_d``.

    Parameters
    ----------
    sqrt_d : sympy.core.expr.Expr, optional
        sqrt(d(z)) (default the symbol sqrt(d)).

    Returns
    -------
    sympy.core.expr.Expr
        V.
    """
    z, R, D, lam = S.z, S.R, S.D, S.lam
    return (
        S.m * S.g * R * (1 - S.alpha * z)
        + (lam * sqrt_d + R * D * (S.alpha - z)) ** 2 / (2 * S.I3 * R**2 * S.gamma**2 * (1 - z**2))
        + (R**2 * D**2 - S.sigma * lam**2) / (2 * R**2 * S.I1)
    )


def _check_lambda_D(elim: dict) -> tuple[sp.Expr, sp.Expr]:
    """lambda and D recomputed from the eliminated omega3, phi_dot, minus lambda and D (both 0)."""
    z = S.z
    lam = S.R * S.I1 * elim[S.phi_dot] * (1 - z**2) - S.R * S.I3 * elim[S.omega3] * (S.alpha - z)
    D = S.I3 * elim[S.omega3] * sd
    return reduce_sqrt_d(lam - S.lam), reduce_sqrt_d(D - S.D)


def lambda_D_residuals() -> tuple[sp.Expr, sp.Expr]:
    """lambda and D recomputed from the printed elimination (:func:`elimination`) of omega3 and phi_dot,
    minus lambda and D, reduced modulo sd^2 = d(z): (0, 0) when the elimination inverts Jellett's and
    Routh's integrals.

    Returns
    -------
    lambda_residual : sympy.core.expr.Expr
        The residual; zero when the paper is right.
    D_residual : sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    return _check_lambda_D(elimination())


def separation_residual(energy: sp.Expr | None = None) -> sp.Expr:
    """E - g(z) theta_dot^2 - V(z, D, lambda) after eliminating omega3 and phi_dot from ``energy``
    ((Energy3) by default), with m = sigma I3/R^2 and I1 = gamma I3, reduced modulo sd^2 = d(z).
    Zero means (MErTT3) with the printed g and V is an identity.

    Parameters
    ----------
    energy : sympy.core.expr.Expr, optional
        The energy (default (Energy3) as printed).

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    energy = energy3() if energy is None else energy
    e = energy.subs(elimination(), simultaneous=True)
    res = e - g_expr() * S.theta_dot**2 - V_expr()
    return reduce_sqrt_d(res.subs(_phys()))


def square_residual() -> sp.Expr:
    """d(z) - (alpha - (1 - gamma) z)^2 / (gamma + alpha^2 - 1) at sigma = (1 - gamma)/(gamma + alpha^2 - 1).

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    k = S.gamma + S.alpha**2 - 1
    return sp.simplify(d_expr().subs(S.sigma, (1 - S.gamma) / k) - (S.alpha - (1 - S.gamma) * S.z) ** 2 / k)


def rational_potential_expr() -> sp.Expr:
    """V(z, D, lambda) of (rational_pot), as printed.

    Returns
    -------
    sympy.core.expr.Expr
        V.
    """
    z, R, D, lam, g_, a = S.z, S.R, S.D, S.lam, S.gamma, S.alpha
    k = g_ + a**2 - 1
    return (
        S.m * S.g * R * (1 - a * z)
        + (lam * (a - (1 - g_) * z) + R * D * sp.sqrt(k) * (a - z)) ** 2 / (2 * S.I3 * R**2 * g_**2 * k * (1 - z**2))
        + (R**2 * D**2 * k - (1 - g_) * lam**2) / (2 * R**2 * S.I1 * k)
    )


def _rational_subs() -> dict:
    k = S.gamma + S.alpha**2 - 1
    return {S.sigma: (1 - S.gamma) / k, S.m: (1 - S.gamma) / k * S.I3 / S.R**2, S.I1: S.gamma * S.I3}


def rational_potential_residual() -> sp.Expr:
    """V of (MErTT3) with sqrt d = (alpha - (1 - gamma) z)/sqrt(gamma + alpha^2 - 1) minus (rational_pot),
    with sigma = (1 - gamma)/(gamma + alpha^2 - 1), m = sigma I3 / R^2, I1 = gamma I3; simplified.

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    k = S.gamma + S.alpha**2 - 1
    general = V_expr((S.alpha - (1 - S.gamma) * S.z) / sp.sqrt(k))
    diff = (general - rational_potential_expr()).subs(_rational_subs(), simultaneous=True)
    return sp.simplify(sp.expand(diff))


def g_rational_residual() -> tuple[sp.Expr, sp.Expr]:
    """The two printed rational forms of g(z) (Section 3.1) minus g(z), at the rational sigma.

    Returns
    -------
    first : sympy.core.expr.Expr
        The residual; zero when the paper is right.
    second : sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    k = S.gamma + S.alpha**2 - 1
    z = S.z
    g_sig = g_expr().subs(S.sigma, (1 - S.gamma) / k)
    first = S.I3 / 2 * (S.sigma * (1 + S.alpha**2 - 2 * S.alpha * z) + S.gamma)
    second = S.I3 / 2 / k * (S.alpha**2 + (1 - S.gamma) ** 2 - 2 * S.alpha * (1 - S.gamma) * z)
    return (sp.simplify(g_expr() - first), sp.simplify(g_sig - second))


def rational_ab() -> dict:
    """a, b, beta of (a_def), (b_def), (beta_def).

    Returns
    -------
    dict
        "a", "b", "beta" -> expression.
    """
    k = S.gamma + S.alpha**2 - 1
    return {
        "a": -(1 - S.gamma) * S.lam - S.R * S.D * sp.sqrt(k),
        "b": S.alpha * S.lam + S.alpha * S.R * S.D * sp.sqrt(k),
        "beta": 2 * S.m * S.g * S.R**3 * S.alpha * S.I3 * S.gamma**2 * k,
    }


def fz_constant_residual() -> sp.Expr:
    """V - [m g R + (R^2 D^2 k - (1 - gamma) lam^2)/(2 R^2 I1 k)] - f(z)/(2 I3 R^2 gamma^2 k), with
    f(z) = -beta z + (a z + b)^2/(1 - z^2) of (defn_of_fz) and k = gamma + alpha^2 - 1 (zero: the
    printed constant and a, b, beta are right).

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    k = S.gamma + S.alpha**2 - 1
    p = rational_ab()
    f = -p["beta"] * S.z + (p["a"] * S.z + p["b"]) ** 2 / (1 - S.z**2)
    const = S.m * S.g * S.R + (S.R**2 * S.D**2 * k - (1 - S.gamma) * S.lam**2) / (2 * S.R**2 * S.I1 * k)
    return sp.simplify(sp.expand(rational_potential_expr() - const - f / (2 * S.I3 * S.R**2 * S.gamma**2 * k)))


def rational_D0_D1_residuals() -> dict:
    """Residuals (all zero when the paper is right) of: b + alpha a = lambda gamma alpha; a + b = 0 at
    the printed rational D0; a - b = 0 at the printed rational D1; and the squares of the printed
    rational D0, D1 minus those of the general lam sqrt(d(+-1))/(R(1 -+ alpha)) at the rational sigma
    (the signs agree because alpha - 1 + gamma > 0 and alpha + 1 - gamma > 0 in the rational range).

    Returns
    -------
    dict
        name -> residual; all zero when the paper is right.
    """
    k = S.gamma + S.alpha**2 - 1
    p = rational_ab()
    a, b = p["a"], p["b"]
    D0r = S.lam / (S.R * (1 - S.alpha)) * (S.alpha - 1 + S.gamma) / sp.sqrt(k)
    D1r = -S.lam / (S.R * (1 + S.alpha)) * (S.alpha + 1 - S.gamma) / sp.sqrt(k)
    sig = (1 - S.gamma) / k
    D0g_sq = S.lam**2 * d_expr(sp.Integer(1)).subs(S.sigma, sig) / (S.R * (1 - S.alpha)) ** 2
    D1g_sq = S.lam**2 * d_expr(sp.Integer(-1)).subs(S.sigma, sig) / (S.R * (1 + S.alpha)) ** 2
    return {
        "b + alpha a - lambda gamma alpha": sp.simplify(sp.expand(b + S.alpha * a - S.lam * S.gamma * S.alpha)),
        "a + b at D0": sp.simplify((a + b).subs(S.D, D0r)),
        "a - b at D1": sp.simplify((a - b).subs(S.D, D1r)),
        "D0 printed^2 - D0 general^2": sp.simplify(D0r**2 - D0g_sq),
        "D1 printed^2 - D1 general^2": sp.simplify(D1r**2 - D1g_sq),
    }


def boundary_state(pole: int) -> dict:
    """The asymptotic spinning state at theta = 0 (``pole=+1``) or theta = pi (``pole=-1``): z = pole,
    sin(theta) = 0, theta_dot = 0, phi_dot finite. Returns omega3 solved from Jellett's lambda and
    the values of D = I3 omega3 sqrt(d(z)) and of E~ there (built from its vector definition,
    :func:`modified_energy3_vector`).

    Parameters
    ----------
    pole : {1, -1}
        +1 for theta = 0, -1 for theta = pi.

    Returns
    -------
    dict
        name -> expression of the spinning state.

    Raises
    ------
    ValueError
        If ``pole`` is not +1 or -1.
    """
    if pole not in (1, -1):
        raise ValueError(f"pole must be +1 (theta = 0) or -1 (theta = pi); got pole={pole!r}")
    z = sp.Integer(pole)
    # lambda = R I1 phi_dot sin^2 - R I3 omega3 (alpha - z), with sin^2 = 0
    w3 = sp.solve(sp.Eq(S.lam, -S.R * S.I3 * S.omega3 * (S.alpha - z)), S.omega3)[0]
    D = S.I3 * w3 * sp.sqrt(d_expr(z))
    E = modified_energy3_vector().subs({S.theta_dot: 0, S.omega3: w3, S.z: z}, simultaneous=True)
    return {"omega3": sp.simplify(w3), "D": sp.simplify(D), "E_tilde": sp.simplify(sp.expand(E))}


def dD_dt_residual() -> sp.Expr:
    """d/dt [I3 omega3 sqrt(d(cos theta))] minus the printed gamma m R sin(theta)/sqrt(d) (phi_dot nu_x
    + nu_y'), with omega3' from (dot_om3) and nu_y' from (nu_y3), g_n and mu kept free; reduced
    modulo sd^2 = d. Zero: the printed d/dt D follows from the equations of motion.

    Returns
    -------
    sympy.core.expr.Expr
        The residual; zero when the paper is right.
    """
    z = S.z
    s = sp.Symbol("s", positive=True)  # sin(theta), reduced modulo s^2 = 1 - z^2 at the end
    m, R, a, I1, I3 = S.m, S.R, S.alpha, S.I1, S.I3
    mu, gn, nx, ny, w3, td, pd = S.mu, S.g_n, S.nu_x, S.nu_y, S.omega3, S.theta_dot, S.phi_dot
    w3_dot = -mu * gn * ny * R * s / I3
    ny_dot = (
        -mu * gn * ny / (m * I1 * I3) * (I1 * I3 + m * R**2 * I3 * (a - z) ** 2 + m * R**2 * I1 * s**2)
        + w3 * td * R / I1 * (I3 * (a - z) + I1 * z)
        - pd * nx
    )
    # d/dt sqrt(d(cos th)) = d'(z) dz/dt / (2 sqrt d) with dz/dt = -sin(th) th_dot
    d_prime = sp.diff(d_expr(z), z)
    lhs = I3 * w3_dot * sd + I3 * w3 * d_prime * (-s) * td / (2 * sd)
    rhs = (I1 / I3) * m * R * s / sd * (pd * nx + ny_dot)
    res = sp.expand((lhs - rhs) * sd).subs({S.sigma: m * R**2 / I3, S.gamma: I1 / I3})
    d_phys = sp.expand(d_expr(z).subs({S.sigma: m * R**2 / I3, S.gamma: I1 / I3}))
    res = sp.rem(sp.expand(res), sd**2 - d_phys, sd)
    res = sp.rem(sp.expand(res), s**2 - (1 - z**2), s)
    return sp.simplify(sp.expand(res))
