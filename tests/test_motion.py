"""The equations of motion written once (tippetop.motion), the friction law chosen at the run API,
the stop reason as an enum, and the split integrator (tippetop.integrator) keeping the runs."""

from __future__ import annotations

import numpy as np
import pytest

import tippetop as tt
from tippetop.dynamics import StopReason
from tippetop.motion import FRICTION_LAWS, check_friction

# theta at t = 0, 1, ..., 12 s of the two Fig. 3 runs, printed by the code before issue 18 (commit
# fb99cf7, the monolithic compiled _integrate): the split integrator must reproduce them to 1e-13 rad
BEFORE = {
    "ex1": [0.1, 0.09020545202890162, 0.06960569588595172, 0.021083583203261244, 0.20391959757615433,
            0.5974333427398829, 1.793214487335546, 3.0552683376192404, 3.133823263417104, 3.1378886287326946,
            3.1388791071829525, 3.1395647300481, 3.1400767843317863],
    "coh": [0.1, 0.08820780475848643, 0.0774891812667753, 0.11583868449752674, 0.13480121062045092,
            0.2641667780468657, 0.9385483987863437, 2.018240494803393, 2.729349950023922, 3.0063322077457646,
            3.0879970289826515, 3.108574999701565, 3.1133198741657253],
}


def test_fig3_runs_unchanged_by_the_split_integrator(fig3_runs):
    for run, key in zip(fig3_runs, ("ex1", "coh"), strict=True):
        theta = run.theta[::1000]
        assert theta.shape == (13,)
        assert np.max(np.abs(theta - np.array(BEFORE[key]))) <= 1e-13, key


def test_friction_law_is_chosen_by_name(ex1):
    assert check_friction("viscous") == FRICTION_LAWS["viscous"]
    top = ex1
    a = tt.simulate(top, 0.3, 0.1, 155.0, 0.2)
    b = tt.simulate(top, 0.3, 0.1, 155.0, 0.2, friction="viscous")
    np.testing.assert_array_equal(a.theta, b.theta)
    for fn in (tt.simulate, tt.simulate_reference):
        with pytest.raises(ValueError, match=r"friction must be one of \['coulomb', 'viscous'\]; got friction='dry'"):
            fn(top, 0.3, 0.1, 155.0, 0.2, friction="dry")
    with pytest.raises(ValueError, match="simulate_reference integrates the paper's viscous law only"):
        tt.simulate_reference(top, 0.3, 0.1, 155.0, 0.2, friction="coulomb")


@pytest.mark.parametrize("fn", [tt.simulate, tt.simulate_reference])
@pytest.mark.parametrize(("args", "kw", "reason"), [
    ((1.0, 0.1, 155.0, 3.0), {}, StopReason.CONTACT),  # mu = 1 at the Fig. 3 spin: the top jumps at 1.6 s
    ((0.3, 0.1, 0.0, 1.0), {"theta_dot0": -5.0}, StopReason.POLE),
    ((0.3, 2.5, 0.0, 1.0), {"theta_dot0": 100.0}, StopReason.NO_CONTACT),
])
def test_stop_reason_is_an_enum(fn, args, kw, reason, ex1):
    with pytest.raises(tt.SimulationError) as exc:
        fn(ex1, *args, **kw)
    assert exc.value.reason is reason
    assert str(exc.value).endswith(exc.value.message)


def test_stop_reason_must_be_a_stop_reason():
    with pytest.raises(ValueError, match="reason must be a StopReason"):
        tt.SimulationError("x", 0.0, reason="loss of contact")


def test_g_n_of_many_states_under_the_viscous_law_compiles_no_coulomb_code(tmp_path):
    """The viscous law's entry of normal_force_many, in a process with an empty numba cache, compiles
    none of the Coulomb law's or the polar chart's functions: the law is a constant there, and numba
    drops the other branches before typing (a law argument to numba.literally compiled them all)."""
    import os
    import subprocess
    import sys

    from cpu_limit import cpu_limited

    code = ("import numpy as np, tippetop as tt, tippetop.motion as M; from tippetop.dynamics import _params; "
            "M.normal_force_many(M.VISCOUS, _params(tt.TippeTop.example1(), 0.3), np.zeros((7, 2)) + 0.5, np.empty(2)); "
            "print(*(len(f.signatures) for f in (M._normal_force_many_viscous, M._gn_coulomb, M.rolling_force, M._pole_gn)))")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env,
                         preexec_fn=cpu_limited(120)).stdout.split()
    assert out == ["1", "0", "0", "0"]


def test_g_n_of_many_states_does_not_go_through_numbas_compiler_again():
    """normal_force_many, which Trajectory.normal_force and tippetop.normal_force call, reaches each
    law's compiled loop through its own entry: a call after the first enters numba's compiler no more
    (through numba.literally from Python it did, twice a call, about 70 ms each), and gives the floats
    of the plain-Python loop over normal_force_nb."""
    from numba.core import event

    from tippetop import motion as M
    from tippetop.dynamics import _params

    top = tt.TippeTop.example1()
    Y = np.array([[0.4, 2.0, 3.0], [0.1, 0.2, 0.3], [1.0, -2.0, 0.5], [2.0, 5.0, -1.0], [150.0, 90.0, 40.0],
                  [0.01, 0.0, -0.3], [-0.02, 0.0, 0.1]])
    for name, law in M.FRICTION_LAWS.items():
        p, out = _params(top, 0.3), np.empty(3)
        M.normal_force_many(law, p, Y, out)
        compiles = event.RecordingListener()
        with event.install_listener("numba:compile", compiles):
            M.normal_force_many(law, p, Y, out)
        assert compiles.buffer == [], name
        ref = [M.normal_force_nb(law, p, np.ascontiguousarray(Y[:, i])) for i in range(3)]
        assert np.array_equal(out, ref), name
        run = tt.simulate(top, 0.3, 0.1, 155.0, 0.05, friction=name)
        with event.install_listener("numba:compile", compiles):
            gn = run.normal_force
        assert compiles.buffer == [] and gn.shape == run.t.shape, name
    with pytest.raises(ValueError, match=r"law must be one of \[0, 1\] \(FRICTION_LAWS\); got law=2"):
        M.normal_force_many(M.POLE, _params(top, 0.3), Y, np.empty(3))


def test_each_laws_own_right_hand_side_is_that_law_of_rhs_nb():
    """The right-hand sides the integrator's per-law kernels call instead of rhs_nb (viscous_rhs,
    coulomb_rhs, pole_rhs, and the once-per-run compiled call of each law) give rhs_nb(law)'s floats
    (derivatives and g_n) at gliding and rolling states for each law, and at states of the polar chart."""
    import numba

    from tippetop import integrator as I
    from tippetop import motion as M
    from tippetop.dynamics import _params

    @numba.njit
    def both(law, f, p, y):
        a, b = np.empty(7), np.empty(7)
        return M.rhs_nb(law, p, y, a), a, f(p, y, b), b

    p = _params(tt.TippeTop.example1(), 0.3)
    states = [np.array([0.4, 2.0, 3.0, 2.0, 150.0, 0.01, -0.02]), np.array([1.2, 0.2, -2.0, 5.0, 90.0, 0.0, 0.0]),
              np.array([2.9, 0.3, 0.5, -1.0, 40.0, -0.3, 0.1])]
    polar = [np.array([0.01, -0.02, 1.0, 2.0, 150.0, 0.001, 0.002]), np.array([-0.1, 0.05, -3.0, 0.5, 80.0, 0.0, 0.01])]
    for law, ys, own, once in ((M.VISCOUS, states, M.viscous_rhs, I._rhs_viscous), (M.COULOMB, states, M.coulomb_rhs,
                                I._rhs_coulomb), (M.POLE, polar, M.pole_rhs, I._rhs_pole)):
        for y in ys:
            for f in (own, once):
                gn, dy, gn_own, dy_own = both(law, f, p, y)
                assert np.isfinite(gn) and np.all(np.isfinite(dy)), (law, y)
                assert gn == gn_own and np.array_equal(dy, dy_own), (law, y, f)
    _, dy_v, _, dy_c = both(M.VISCOUS, M.coulomb_rhs, p, states[0])
    assert not np.array_equal(dy_v, dy_c)  # the laws differ where the top glides: the check can fail


def test_a_second_process_loads_the_step_loop_from_the_cache(tmp_path):
    """A viscous simulate in a fresh process with an empty numba cache compiles the step loop and its
    once-per-run calls and saves them; a second fresh process with that cache compiles none of them (a
    closure over a compiled function, rather than over the law's code, was compiled again in every
    process: numba keys a closure's cache by its pickled variables)."""
    import ast
    import os
    import subprocess
    import sys

    from cpu_limit import cpu_limited

    code = ("import tippetop as tt; from numba.core import event; rec = event.RecordingListener()\n"
            "with event.install_listener('numba:compile', rec):\n"
            "    tt.simulate(tt.TippeTop.example1(), 0.3, 0.1, 155.0, 0.05)\n"
            "print(sorted({e.data['dispatcher'].py_func.__qualname__ for _, e in rec.buffer if e.is_start}))")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env,
                           preexec_fn=cpu_limited(300)).stdout.strip() for _ in range(2)]
    first, second = (ast.literal_eval(r.splitlines()[-1]) for r in runs)
    assert "_loop.<locals>.run_0" in first and "_once.<locals>.rhs_0" in first
    assert not [name for name in second if "_loop" in name or "_once" in name], second
