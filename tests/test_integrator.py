"""The Dormand-Prince 8(5,3) tableau of tippetop.integrator, tested as SciPy tests its tableaux
(scipy/integrate/_ivp/tests: consistent nodes, weights summing to one) and further: every order
condition of Butcher's rooted trees up to order 8 for the weights, up to order 3 and 5 for the two
embedded formulas behind the error estimators, and equality with SciPy's own arrays where importable."""

from __future__ import annotations

import dataclasses
import importlib
import os
from fractions import Fraction
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from tippetop.integrator import DOP853, RungeKuttaTableau

T = DOP853
S = T.n_stages
# The data are 30-digit decimals rounded to doubles; a sum over 16 terms of size up to 44 (A[8, 7]) then
# carries rounding of order 16 * 44 * 2.2e-16 = 1.6e-13. The order conditions sum products of such terms.
ROUNDING = 2e-13


# ------------------------------------------------------------------ Butcher's rooted trees
# A tree is a sorted tuple of its children (each a tree); () is the single node.
@cache
def trees(order: int) -> tuple[tuple, ...]:
    """All rooted trees with `order` nodes (1, 1, 2, 4, 9, 20, 48, 115 for orders 1-8)."""
    if order == 1:
        return ((),)
    return tuple(sorted(set(_forests(order - 1, order - 1))))


def _forests(nodes: int, max_child: int) -> list[tuple]:
    """Multisets of trees with `nodes` nodes in all, children no larger than `max_child`, as sorted tuples."""
    if nodes == 0:
        return [()]
    out = []
    for size in range(min(nodes, max_child), 0, -1):
        for child in trees(size):
            for rest in _forests(nodes - size, size):
                if all(_size(c) < size or c <= child for c in rest if _size(c) == size) or not rest:
                    out.append(tuple(sorted((child, *rest))))
    return out


def _size(tree: tuple) -> int:
    return 1 + sum(_size(c) for c in tree)


def density(tree: tuple) -> int:
    """gamma(t): the order condition is b . Phi(t) = 1 / gamma(t)."""
    g = _size(tree)
    for c in tree:
        g *= density(c)
    return g


def stage_weights(tree: tuple, A: np.ndarray) -> np.ndarray:
    """Phi_i(t) per stage: product over the children of (A Phi(child))_i."""
    out = np.ones(A.shape[0])
    for c in tree:
        out = out * (A @ stage_weights(c, A))
    return out


def order_defects(b: np.ndarray, A: np.ndarray, max_order: int) -> dict[int, float]:
    """The largest |b . Phi(t) - 1/gamma(t)| over the trees of each order."""
    return {q: max(abs(b @ stage_weights(t, A) - 1.0 / density(t)) for t in trees(q)) for q in range(1, max_order + 1)}


def test_tree_counts():
    """The generator finds the known numbers of rooted trees (OEIS A000081), so no condition is missed."""
    assert [len(trees(q)) for q in range(1, 9)] == [1, 1, 2, 4, 9, 20, 48, 115]


def test_tree_densities_of_small_trees():
    assert sorted(density(t) for t in trees(3)) == [3, 6]  # b.c^2 = 1/3, b.A c = 1/6
    assert sorted(density(t) for t in trees(4)) == [4, 8, 12, 24]


# ------------------------------------------------------------------ the tableau, as SciPy tests it
def test_shapes_and_metadata():
    assert (T.order, T.error_estimator_order, T.n_stages, T.n_stages_extended, T.interpolator_power) == (8, 7, 12, 16, 7)
    assert T.A.shape == (16, 16) and T.B.shape == (12,) and T.C.shape == (16,)
    assert T.E3.shape == T.E5.shape == (13,) and T.D.shape == (4, 16)
    assert "Hairer" in T.source


def test_A_strictly_lower_triangular():
    assert np.all(np.triu(T.A) == 0.0)


def test_row_sums_of_A_are_the_nodes():
    """c_i = sum_j a_ij for every stage, the dense-output stages 13-15 included."""
    assert np.max(np.abs(T.A.sum(axis=1) - T.C)) < ROUNDING


def test_weights_sum_to_one_and_are_the_last_row():
    assert abs(T.B.sum() - 1.0) < ROUNDING
    assert np.array_equal(T.B, T.A[S, :S]) and T.C[S] == 1.0  # first same as last


def test_error_estimators_vanish_on_constants():
    """Both embedded formulas are consistent: the estimators' weights sum to zero."""
    assert abs(T.E3.sum()) < ROUNDING and abs(T.E5.sum()) < ROUNDING


# ------------------------------------------------------------------ order conditions
def test_order_conditions_up_to_8():
    """All 200 conditions of orders 1-8 hold for the propagated weights B."""
    defects = order_defects(T.B, T.A[:S, :S], 8)
    assert max(defects.values()) < ROUNDING, defects


def test_order_9_fails():
    """The method is of order exactly 8: some order-9 condition is violated by far more than rounding."""
    defects = order_defects(T.B, T.A[:S, :S], 9)
    assert defects[9] > 1e-6, defects[9]


def test_embedded_third_order_formula():
    """b - E3 is the embedded formula of order 3 (the 'bhh' weights of dop853.f), not of order 4."""
    bhh = T.B - T.E3[:S]
    defects = order_defects(bhh, T.A[:S, :S], 4)
    assert max(defects[q] for q in (1, 2, 3)) < ROUNDING and defects[4] > 1e-6, defects


def test_embedded_fifth_order_formula():
    """b - E5 is a formula of order 5 (not 6); its difference to b gives dop853's 5th-order error estimate."""
    b5 = T.B - T.E5[:S]
    defects = order_defects(b5, T.A[:S, :S], 6)
    assert max(defects[q] for q in range(1, 6)) < 1e-12 and defects[6] > 1e-6, defects


def test_a_perturbed_coefficient_breaks_the_conditions():
    """The checks can fail: one entry of A changed in its 10th digit breaks an order condition of order <= 8."""
    A = T.A[:S, :S].copy()
    A[8, 7] *= 1 + 1e-10
    assert max(order_defects(T.B, A, 8).values()) > 10 * ROUNDING


def test_one_step_of_exponential_growth_has_error_of_order_9():
    """Independent of the tree calculus: one step of y' = y from y = 1 with step h has error ~ h^9,
    so halving h divides it by about 2^9 = 512."""

    def step(h: float) -> float:
        k = np.zeros(S)
        for i in range(S):
            k[i] = 1.0 + h * (T.A[i, :i] @ k[:i])
        return 1.0 + h * (T.B @ k)

    errors = [abs(step(h) - np.exp(h)) for h in (0.8, 0.4)]
    assert 300 < errors[0] / errors[1] < 900, errors


# ------------------------------------------------------------------ a frozen record
def test_record_is_frozen_and_read_only():
    with pytest.raises(dataclasses.FrozenInstanceError):
        T.order = 5  # type: ignore[misc]
    with pytest.raises(ValueError):
        T.A[1, 0] = 0.0


def test_record_rejects_bad_arrays():
    fields = {f.name: getattr(T, f.name) for f in dataclasses.fields(T)}
    with pytest.raises(ValueError, match="A must be a float64 array of shape"):
        RungeKuttaTableau(**{**fields, "A": np.zeros((3, 3))})
    writable = T.B.copy()
    with pytest.raises(ValueError, match="B must be read-only"):
        RungeKuttaTableau(**{**fields, "B": writable})


# ------------------------------------------------------------------ equal to SciPy's, where it has them
def _scipy_tableau():
    try:
        return importlib.import_module("scipy.integrate._ivp.dop853_coefficients")
    except ImportError:  # a private module: SciPy may move it in any release
        pytest.skip("scipy.integrate._ivp.dop853_coefficients is gone from this SciPy")


@pytest.mark.parametrize("name", ["A", "B", "C", "E3", "E5", "D"])
def test_bit_identical_to_scipy(name):
    """Same published decimals, so the same doubles: simulate integrates exactly as SciPy's DOP853."""
    ours, theirs = getattr(T, name), np.asarray(getattr(_scipy_tableau(), name), dtype=np.float64)
    assert ours.shape == theirs.shape and ours.tobytes() == theirs.tobytes()


def test_scipy_public_solver_agrees():
    """The public scipy.integrate.DOP853 class carries the same tableau and the same orders."""
    from scipy.integrate import DOP853 as ScipyDOP853

    assert (ScipyDOP853.order, ScipyDOP853.error_estimator_order, ScipyDOP853.n_stages) == (T.order,
            T.error_estimator_order, T.n_stages)
    ours = {"A": T.A[:S, :S], "B": T.B, "C": T.C[:S], "E3": T.E3, "E5": T.E5}  # the solver keeps the step's stages
    for name, value in ours.items():
        assert np.array_equal(np.asarray(getattr(ScipyDOP853, name)), value), name


def test_exact_fractions_where_the_source_gives_them():
    """Nodes the source prints as short decimals or repeating fractions round to the double of that fraction."""
    for i, frac in [(5, Fraction(1, 3)), (6, Fraction(1, 4)), (7, Fraction(4, 13)), (9, Fraction(3, 5)),
                    (10, Fraction(6, 7)), (13, Fraction(1, 10)), (14, Fraction(1, 5)), (15, Fraction(7, 9))]:
        assert T.C[i] == float(frac), (i, T.C[i], frac)


def test_a_changed_motion_module_drops_the_integrators_numba_cache(tmp_path):
    """numba keys a cached function by its own file; the integrator inlines tippetop.motion, so its
    cache files are deleted when motion.py's hash differs from the stamp written beside them."""
    import subprocess
    import sys

    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    code = "import tippetop.integrator as I; print(I._ENTRIES[0]._cache._cache_path)"
    where = Path(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                check=True).stdout.strip())
    stamp = where / "integrator.motion.sha256"
    assert stamp.is_file()
    fake = where / "integrator.integrate-1.py311.nbi"
    fake.write_text("stale")
    subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True)
    assert fake.exists()  # same motion.py: kept
    stamp.write_text("another motion.py")
    subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True)
    assert not fake.exists()
    assert stamp.read_text() != "another motion.py"


def test_the_dense_store_grows_past_its_first_room_and_keeps_every_step():
    """A run of more steps than the store's first room (16384) keeps the dense output of every step,
    contiguous in time, and reproduces its own samples. (At 29.25 s it enters the polar cap: the step
    there ends at the event, where the chart's first step starts.)"""
    import tippetop as tt

    tr = tt.simulate(tt.TippeTop.example1(), 0.3, 0.1, 155.0, 30.0, rtol=1e-13, dt_out=0.01)
    d = tr.dense
    assert tr.info["nsteps"] > 16384 and d.t0.size == tr.info["nsteps"]
    euler = int(np.isnan(d.phi_ref).sum())
    assert euler > 16384 and np.all(np.isnan(d.phi_ref[:euler]))  # the Euler-angle phase alone outgrew the room
    gaps = np.flatnonzero(d.t0[1:] != d.t0[:-1] + d.h[:-1])  # each step starts where the last one ended ...
    assert list(gaps) == [euler - 1] and d.t0[euler] == tr.info["polar_chart"][0][0]  # ... but at the event
    np.testing.assert_allclose(tr.at(tr.t), tr.state, rtol=1e-9, atol=1e-9)


def test_a_run_does_not_depend_on_the_room_of_the_dense_store(monkeypatch):
    """The store's first room comes from the last run (``dynamics._DENSE_ROOM``); with the least room
    (256 steps, doubled at each growth) and with the most (16384), a run is the same floats, and the
    dense output it keeps holds at most twice the rows it uses."""
    import tippetop as tt
    from tippetop import dynamics

    runs = []
    for room in (256, 16384, None):  # None: the room the run before left
        if room is not None:
            monkeypatch.setitem(dynamics._DENSE_ROOM, 0, room)
        tr = tt.simulate(tt.TippeTop.example1(), 0.3, 0.1, 155.0, 3.0)
        d = tr.dense
        for a in (d.t0, d.h, d.y0, d.F):
            held = a if a.base is None else a.base
            assert held.shape[0] <= 2 * a.shape[0], (room, held.shape, a.shape)
        runs.append((tr.state, d.t0, d.h, d.y0, d.F))
    assert dynamics._DENSE_ROOM[0] == runs[-1][1].size  # the next run starts from this one's steps
    for other in runs[1:]:
        for x, y in zip(runs[0], other, strict=True):
            assert np.array_equal(x, y)


def test_a_start_without_contact_is_reported_by_the_integrator():
    """g_n <= 0 at the start: the integrator takes no step and says NO_CONTACT (simulate raises it)."""
    import tippetop as tt
    from tippetop import dynamics
    from tippetop import integrator as I

    top = tt.TippeTop.example1()
    y0 = np.array([2.5, 0.0, 100.0, 0.0, 0.0, 0.0, 0.0])
    p = dynamics._params(top, 0.3)
    out = I.integrate(0, p, y0, 0.0, np.array([0.0, 1.0]), 1.0, rtol=1e-10, atol=1e-12, max_steps=100,
                      codes=np.array([0], dtype=np.int64), directions=np.array([-1], dtype=np.int64), dense_max=10)
    assert tt.normal_force(top, 0.3, 2.5, 100.0, 0.0, 0.0, 0.0) < 0
    assert (out.status, out.n_out, out.nsteps) == (I.NO_CONTACT, 0, 0)


def test_a_viscous_run_compiles_no_coulomb_loop(tmp_path):
    """The loop is compiled per friction law on first use, and the law is a constant of its loop: a
    process that runs the paper's law only, with an empty numba cache, and locates g_n crossings on
    its dense output, has compiled no Coulomb loop or g_n scan and none of the Coulomb law's or the
    polar chart's functions (a branch on the law that numba typed instead of folding would compile
    them, as the loop of one generic law did, and the g_n scan with the law as an argument)."""
    import subprocess
    import sys

    from cpu_limit import cpu_limited

    code = ("import tippetop as tt, tippetop.integrator as I, tippetop.motion as M; "
            "tt.simulate(tt.TippeTop.example1(), 0.3, 0.1, 155.0, 0.01).locate('normal_force', 1.0); "
            "print(*(len(f.signatures) for f in (I._ENTRIES[M.VISCOUS], I._ROOTS[M.VISCOUS], I._ENTRIES[M.COULOMB], "
            "I._ENTRIES[M.POLE], I._ROOTS[M.COULOMB], I._ROOTS[M.POLE], I._quantity_coulomb, I._quantity_pole, "
            "I._rhs_coulomb, I._event_coulomb, I._rhs_pole, I._event_pole, "
            "M._coulomb, M._gn_coulomb, M.rolling_force, M._switch_event, M.pole_rhs, M._pole_gn, M._pole_event)))")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env,
                         preexec_fn=cpu_limited(300)).stdout.split()
    assert out == ["1", "1"] + ["0"] * 17


def test_each_laws_loop_has_a_qualified_name_of_its_own():
    """numba names a compiled function's symbols by its qualified name, its argument types and a counter
    of the process that compiled it (1 for the first function compiled there). The laws' loops have
    one signature, so with one qualified name a viscous loop and a Coulomb loop, each compiled first in
    a process of its own and both loaded from the cache into a third, shared their symbols there (seen:
    the Coulomb run raised SystemError, 'descr' is NULL). Distinct names, distinct cache files."""
    from tippetop import integrator as I

    closures = [*I._ENTRIES.values(), I._rhs_viscous, I._rhs_coulomb, I._rhs_pole, I._event_viscous,
                I._event_coulomb, I._event_pole, *I._ROOTS.values(), I._quantity_viscous, I._quantity_coulomb,
                I._quantity_pole]
    names = [f.py_func.__qualname__ for f in closures]
    assert len(set(names)) == len(names) == 16, names
    assert len({f._cache._cache_file._index_name for f in closures}) == 16


def test_weights_are_the_first_same_as_last_row():
    """The integrator takes a step's new state from its first-same-as-last stage, which is the state
    of the weights only if B is row 12 of A (SciPy's B, which test_bit_identical_to_scipy compares
    with, is that row too)."""
    from scipy.integrate._ivp import dop853_coefficients as sc

    assert np.array_equal(T.B, T.A[T.n_stages, :T.n_stages])
    assert np.array_equal(sc.B, sc.A[T.n_stages, :T.n_stages])


def test_a_state_variables_crossings_from_its_component_are_the_full_states():
    """roots scans an Euler-angle state variable on its own component of the interpolant; the scan of
    the whole state (dense_eval, then the variable) finds the same times, float for float, for every
    state variable and direction on a Coulomb run (a glide and a roll)."""
    import tippetop as tt
    from tippetop import integrator as I

    run = tt.simulate(tt.TippeTop.example1(), 0.3, 0.1, 155.0, 8.0, friction="coulomb")
    d = run.dense
    found = 0
    for kind in range(7):
        level = float(np.median(run.state[kind]))
        for direction in (-1, 0, 1):
            args = (kind, level, direction, d.params, d.t0, d.h, d.y0, d.F, d.t_end, 16)
            (one, one_up), (whole, whole_up) = I._ROOTS[None](*args), I._ROOTS[d.law](*args)
            assert np.array_equal(one, whole) and np.array_equal(one_up, whole_up), (kind, direction)
            if direction:
                assert np.all(one_up == (direction > 0)), (kind, direction)
            found += one.size
    assert found > 100


def test_a_step_is_passed_over_only_where_its_component_cannot_reach_the_level():
    """The component scan passes over a step when cannot_cross says its interpolant stays on one side
    of the level. Every value the interpolant takes in a step (at eight points, the ends included) must
    be one it can reach, for every step and state variable of a Coulomb run (a glide and a roll;
    without the bounds of rows 0 or 1, or with the rounding allowance as the only reach, this fails).
    And the test is not vacuous: a level beyond the whole run's range is unreachable from most steps."""
    import tippetop as tt
    from tippetop import integrator as I

    run = tt.simulate(tt.TippeTop.example1(), 0.3, 0.1, 155.0, 8.0, friction="coulomb")
    d = run.dense
    passed = 0
    for k in range(d.t0.size):
        for j in range(7):
            for x in np.linspace(0.0, 1.0, 8):
                value = I.dense_component(d.F, k, d.y0[k], x, j)
                assert not I.cannot_cross(d.F, k, d.y0[k], j, value), (k, j, x)
            span = float(np.ptp(run.state[j])) + 1.0
            passed += I.cannot_cross(d.F, k, d.y0[k], j, float(run.state[j].max()) + span)
    assert passed > 0.9 * 7 * d.t0.size


@pytest.mark.parametrize("row", range(7))
def test_each_rows_bound_is_the_largest_value_of_its_factor(row):
    """An interpolant with one row of coefficients, c, reaches c x^a (1 - x)^b at most, at x = a / (a + b)
    (a = ceil((row + 1) / 2), b = floor((row + 1) / 2), the factors of dense_eval's Horner scheme):
    cannot_cross must let the scan look at a level it reaches there (the value from dense_component, not
    from the bound) and must pass over a level 1e-9 beyond it (so no bound is loose by more)."""
    from tippetop import integrator as I

    a, b = (row + 2) // 2, (row + 1) // 2
    F = np.zeros((1, 7, 7))
    F[0, row, 2] = 3.0
    y_old = np.zeros(7)
    top = I.dense_component(F, 0, y_old, a / (a + b), 2)
    assert top > 0.0
    assert not I.cannot_cross(F, 0, y_old, 2, top)
    assert I.cannot_cross(F, 0, y_old, 2, top * (1 + 1e-9))
