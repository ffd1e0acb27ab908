"""SymPy derivations of Section 5: the METT with g(z), V(z) left arbitrary, (METTsection5) and its
dynamical system (dyn_sys_theta), and Section 5's g(z) for a rational top against g(z) of (MErTT3).

``tippetop.mett_symbolic`` and ``tippetop.g_rational_symbolic`` (in :mod:`tippetop.oscillation`) call
these on first use, so that ``import tippetop`` does not load SymPy.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["g_rational_symbolic", "mett_symbolic"]


def mett_symbolic():
    """SymPy certificate for (METTsection5) and (dyn_sys_theta) with g(z), V(z) left as arbitrary
    functions: returns ``(dE_dt, theta_ddot_from_mett, theta_ddot_paper)`` where ``dE_dt`` is the
    time derivative of g(cos theta) y^2 + V(cos theta) along (dyn_sys_theta) (it simplifies to 0),
    and the other two are theta_ddot obtained by differentiating (METTsection5) and the paper's."""
    t = sp.Symbol("t", real=True)
    z = sp.Symbol("z", real=True)
    th = sp.Function("theta", real=True)(t)
    g = sp.Function("g")
    V = sp.Function("V")
    y = sp.Symbol("y", real=True)
    thetas = sp.Symbol("theta", real=True)
    gz = sp.diff(g(z), z).subs(z, sp.cos(thetas))
    Vz = sp.diff(V(z), z).subs(z, sp.cos(thetas))
    ydot = sp.sin(thetas) / (2 * g(sp.cos(thetas))) * (gz * y**2 + Vz)
    # d/dt E along the flow theta' = y, y' = ydot: dE/dtheta * y + dE/dy * ydot
    E = g(sp.cos(thetas)) * y**2 + V(sp.cos(thetas))
    dE_dt = sp.diff(E, thetas) * y + sp.diff(E, y) * ydot
    # differentiate the METT along a solution theta(t) and solve for theta''
    Et = g(sp.cos(th)) * sp.diff(th, t) ** 2 + V(sp.cos(th))
    thdd = sp.Symbol("thdd")
    dEt = sp.diff(Et, t).subs(sp.diff(th, t, 2), thdd)
    sol = sp.solve(sp.Eq(dEt, 0), thdd)
    if len(sol) != 1:  # pragma: no cover - a certificate failure, not input
        raise RuntimeError(f"differentiating (METTsection5) gave {len(sol)} solutions for theta''")
    paper = ydot.subs(y, sp.Symbol("thd")).subs(thetas, th).subs(sp.Symbol("thd"), sp.diff(th, t))
    return dE_dt, sol[0], paper


def g_rational_symbolic():
    """SymPy pair ``(g_general, g_paper)``: g(z) = I3/2 (sigma((alpha - z)^2 + 1 - z^2) + gamma) of
    (MErTT3) with sigma = (1 - gamma)/(gamma + alpha^2 - 1) (rational top), and Section 5's
    g(z) = I3 (alpha^2 + (1 - gamma)^2 - 2 alpha (1 - gamma) z) / (2 (gamma + alpha^2 - 1)).
    Also returns their z-derivatives' difference from -I3 sigma alpha as a third item."""
    z = sp.Symbol("z", real=True)
    I3, alpha, gamma, sigma = sp.symbols("I_3 alpha gamma sigma", positive=True)
    g_gen = I3 / 2 * (sigma * ((alpha - z) ** 2 + 1 - z**2) + gamma)
    sig_r = (1 - gamma) / (gamma + alpha**2 - 1)
    g_paper = I3 * (alpha**2 + (1 - gamma) ** 2 - 2 * alpha * (1 - gamma) * z) / (2 * (gamma + alpha**2 - 1))
    return g_gen.subs(sigma, sig_r), g_paper, sp.diff(g_gen, z) + I3 * sigma * alpha
