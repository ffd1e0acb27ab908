"""Coulomb stick-slip friction, ``simulate(..., friction="coulomb")`` (issue 17, point 1, and the
agreement with MuJoCo of point 3).

Each property is checked against something the Coulomb code does not compute itself: Jellett's
lambda and the energy from :mod:`tippetop.integrals`, the rolling top in vector form
(:mod:`tippetop.rolling`, no Euler angles), SciPy's event location, and MuJoCo's own contact solver."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import tippetop as tt
from tippetop import motion
from tippetop.dynamics import SLIP_STOP, _params

MU = 0.3
SPIN = 155.0


@pytest.fixture(scope="module")
def spun_in_place(ex1):
    """Example 1 spun in place (centre of mass at rest): it glides, then rolls."""
    nx, ny = tt.nu_at_rest(ex1, 0.1, SPIN)
    return tt.simulate(ex1, MU, 0.1, SPIN, 3.0, nu_x0=nx, nu_y0=ny, friction="coulomb")


@pytest.fixture(scope="module")
def stick_slip(ex1):
    """A run that switches both ways many times: mu = 0.01, omega3(0) = 40 rad/s from the rolling
    start (found by a scan): it glides, the gliding stops at 0.85 s, and it rolls and glides in turn."""
    return tt.simulate(ex1, 0.01, 0.1, 40.0, 3.0, friction="coulomb")


def test_at_mu_zero_the_two_laws_are_the_same_run(ex1):
    for kw in ({}, {"nu_y0": 0.3}):
        a = tt.simulate(ex1, 0.0, 0.1, SPIN, 2.0, friction="coulomb", **kw)
        b = tt.simulate(ex1, 0.0, 0.1, SPIN, 2.0, **kw)
        np.testing.assert_array_equal(a.state, b.state)
        assert a.info["phases"] == ((0.0, 2.0, "gliding"),)


def test_the_run_records_when_it_glides_and_when_it_rolls(spun_in_place):
    phases = spun_in_place.info["phases"]
    assert [m for _, _, m in phases] == ["gliding", "rolling"]
    assert phases[0][0] == 0.0 and phases[-1][1] == 3.0
    assert phases[0][1] == phases[1][0]  # consecutive
    t_roll = phases[1][0]
    rolling = spun_in_place.t > t_roll
    assert np.all(spun_in_place.nu_x[rolling] == 0.0) and np.all(spun_in_place.nu_y[rolling] == 0.0)
    gliding = spun_in_place.t < t_roll
    assert np.all(np.hypot(spun_in_place.nu_x[gliding], spun_in_place.nu_y[gliding]) > SLIP_STOP)


def test_the_gliding_stops_where_scipy_locates_it(ex1, spun_in_place):
    """The stop of the gliding phase against SciPy's DOP853 with its own event location on the same
    gliding equations (the Coulomb right-hand side's plain-Python form)."""
    p = _params(ex1, MU)
    y0 = spun_in_place.state[:, 0].copy()

    def f(_t, y):
        out = np.empty(7)
        motion.rhs_nb.py_func(motion.COULOMB, p, y, out)
        return out

    def slip(_t, y):
        return math.hypot(y[5], y[6]) - SLIP_STOP

    slip.terminal, slip.direction = True, -1
    sol = solve_ivp(f, (0.0, 1.0), y0, method="DOP853", rtol=1e-11, atol=1e-13, events=slip)
    t_scipy = float(sol.t_events[0][0])
    t_ours = spun_in_place.info["phases"][0][1]
    assert abs(t_ours - t_scipy) < 1e-7, (t_ours, t_scipy)


def test_jellett_is_conserved_through_the_switches(spun_in_place, stick_slip):
    for run in (spun_in_place, stick_slip):
        lam = run.jellett
        assert np.max(np.abs(lam - lam[0])) <= 1e-9 * abs(lam[0])


def test_energy_never_increases_and_is_constant_while_rolling(ex1, spun_in_place, stick_slip):
    """E(t) is non-increasing up to the integrator's error, and constant while the top rolls.

    The one place where E rises between samples is the onset of gliding after a rolling phase, where
    the right-hand side has a kink (v_A = 0, the friction's direction is then the rolling force's):
    about 1e-8 of E at rtol 1e-10 in the stick-slip run. It is the integrator's error, not a gain: it
    falls about a hundredfold at rtol 1e-12 (a real gain of energy would not shrink with the tolerance)."""
    for run, limit in ((spun_in_place, 1e-11), (stick_slip, 3e-8)):
        E = run.energy
        scale = abs(E[0])
        assert np.max(np.diff(E)) <= limit * scale
        for t0, t1, mode in run.info["phases"]:
            inside = (run.t > t0) & (run.t < t1)
            if mode == "rolling" and inside.sum() > 10:
                assert np.ptp(E[inside]) <= 1e-9 * scale
            if mode == "gliding" and inside.sum() > 10:
                assert E[inside][-1] < E[inside][0]  # friction does work while it glides
    tight = tt.simulate(ex1, 0.01, 0.1, 40.0, 3.0, friction="coulomb", rtol=1e-12, atol=1e-14)
    rise, rise_tight = np.max(np.diff(stick_slip.energy)), np.max(np.diff(tight.energy))
    assert rise_tight <= rise / 30, (rise, rise_tight)


def test_stick_slip_switches_both_ways_at_the_cone(ex1, stick_slip):
    """At each switch from rolling to gliding the rolling force is at the cone (margin mu g_n - |F| = 0
    to the event's accuracy); while rolling it is inside; at each stop of the gliding, |v_A| is SLIP_STOP."""
    phases = stick_slip.info["phases"]
    modes = "".join(m[0] for _, _, m in phases)
    assert modes.startswith("grgr") and len(phases) >= 10, modes
    mu = 0.01
    p = _params(ex1, mu)
    for (t0, t1, mode), nxt in itertools.pairwise(phases):
        y = stick_slip.at(t1)
        if mode == "rolling":
            assert nxt[2] == "gliding"
            gn, fx, fy, _ = motion.rolling_force(p, y)
            assert abs(mu * gn - math.hypot(fx, fy)) <= 1e-9 * gn
            ts = stick_slip.t[(stick_slip.t > t0) & (stick_slip.t < t1)]
            for yi in stick_slip.at(ts).T:
                gn, fx, fy, inside = motion.rolling_force(p, yi)
                assert inside and math.hypot(fx, fy) <= mu * gn * (1 + 1e-12)
        else:
            y_end = stick_slip.at(t1 - 1e-13)  # the interpolant just before v_A is set to 0
            assert math.hypot(y_end[5], y_end[6]) == pytest.approx(SLIP_STOP, rel=1e-2)


def test_at_a_loose_atol_the_gliding_stops_instead_of_wandering(ex1, monkeypatch):
    """Example 1 at mu = 0.0182, 80 rad/s from the rolling start, at rtol 3e-6, atol 3e-8 (the
    explorer's): the last gliding phase ends near 10.73 s, where |v_A| falls below atol. With the stop
    level at 1e-9 m/s, which that atol does not resolve, |v_A| wanders above it for hundreds of thousands
    of steps; at slip_stop(atol) = 3e-7 m/s the run takes a few thousand, and its switches are a tight
    run's (rtol 1e-11, atol 1e-13, where the level is 1e-9 m/s)."""
    def run(rtol, atol):
        return tt.simulate(ex1, 0.0182, 0.1, 80.0, 12.0, friction="coulomb", rtol=rtol, atol=atol,
                           controller="pi" if rtol > 1e-10 else "standard")

    assert tt.slip_stop(3e-8) == pytest.approx(3e-7, rel=1e-15) and tt.slip_stop(1e-10) == SLIP_STOP
    loose, tight = run(3e-6, 3e-8), run(1e-11, 1e-13)
    assert loose.info["nsteps"] < 5000, loose.info["nsteps"]
    assert [m for _, _, m in loose.info["phases"]] == [m for _, _, m in tight.info["phases"]]
    assert abs(loose.info["phases"][-1][0] - tight.info["phases"][-1][0]) < 2e-3  # 0.97 ms measured
    monkeypatch.setattr(tt.dynamics, "SLIP_STOP_ATOL", 0.0)  # the level 1e-9 m/s at every atol
    assert run(3e-6, 3e-8).info["nsteps"] > 100_000


def test_the_rolling_force_keeps_the_contact_point_at_rest(ex1):
    """At random states with v_A = 0, the force of rolling_force put into the general equations gives
    d nu/dt = 0 (to round-off), and its g_n is the rolling top's of the vector model."""
    rng = np.random.default_rng(7)
    p = _params(ex1, 1e6)  # a cone wide enough for every state drawn with contact
    out = np.empty(7)
    tried = 0
    while tried < 50:
        th, thd, phd, w3 = rng.uniform(0.2, 2.9), rng.normal(0, 5), rng.normal(0, 20), rng.normal(0, 150)
        y = np.array([th, 0.0, thd, phd, w3, 0.0, 0.0])
        gn, fx, fy, inside = motion.rolling_force.py_func(p, y)
        if gn <= 0.01 * ex1.m * ex1.g:  # (nearly) no contact: the top would jump
            continue
        tried += 1
        assert inside
        motion.equations.py_func(p, y, gn, 1.0, -fx, -fy, out)
        scale = abs(fx) + abs(fy) + abs(gn) + 1.0
        assert abs(out[5]) <= 1e-12 * scale * 1e3 and abs(out[6]) <= 1e-12 * scale * 1e3
        # the vector model of the rolling top, from the same Euler-angle state
        vec = tt.vector_state_from_euler(ex1, th, 0.0, thd, phd, w3, 0.0, 0.0)
        _, gn_vec = tt.rolling_rhs(ex1, vec[:6])
        assert abs(gn - float(gn_vec)) <= 1e-10 * abs(gn), (gn, gn_vec)


def test_a_rolling_coulomb_run_is_the_rolling_top(ex1):
    """Fig. 3's rolling start at mu = 0.3 rolls all the way; theta(t) is the vector-form rolling top's."""
    run = tt.simulate(ex1, MU, 0.1, SPIN, 2.0, friction="coulomb")
    assert run.info["phases"] == ((0.0, 2.0, "rolling"),)
    roll = tt.simulate_rolling(ex1, 0.1, SPIN, 2.0)
    assert np.max(np.abs(run.theta - roll.theta)) < 1e-8


def test_simulate_stops_at_stop_theta(ex1, fig3_runs):
    run = tt.simulate(ex1, MU, 0.1, SPIN, 12.0, stop_theta=math.pi / 2)
    full = fig3_runs[0]
    t_cross = full.locate("theta", math.pi / 2, 1)[0]
    assert run.t[-1] == pytest.approx(t_cross, abs=1e-9)
    assert run.theta[-1] == pytest.approx(math.pi / 2, abs=1e-12)
    assert run.theta[-1] >= math.pi / 2  # the stop is past the level (the bisection's own point), never 1 ulp short
    assert "stop_theta" in run.info["stopped"]
    with pytest.raises(ValueError, match="stop_theta must lie in"):
        tt.simulate(ex1, MU, 0.1, SPIN, 1.0, stop_theta=0.05)


@pytest.mark.parametrize(("start", "limit"), [("rolling", 5e-4), ("in place", 2e-3)])
def test_mujoco_agrees_with_the_coulomb_model(ex1, start, limit):
    """Issue 17, point 3: with mu = 0.3, the library's Coulomb model and MuJoCo agree on theta(t) over
    2 s within 2e-3 rad, from Fig. 3's rolling start (measured 1.9e-4) and from the top spun in place
    (gliding at 0.31 m/s, then rolling; measured 1.4e-3). MuJoCo at timestep 2.5e-5 s: the difference
    shrinks with its timestep (3.9e-3 at 5e-5 s), the soft contact's time constant (2 timesteps) is
    what limits the agreement."""
    from tippetop.engine import simulate_mujoco

    kw = {} if start == "rolling" else dict(zip(("nu_x0", "nu_y0"), tt.nu_at_rest(ex1, 0.1, SPIN), strict=True))
    ours = tt.simulate(ex1, MU, 0.1, SPIN, 2.0, friction="coulomb", **kw)
    theirs = simulate_mujoco(ex1, MU, 0.1, SPIN, 2.0, timestep=2.5e-5, **kw)
    assert np.array_equal(ours.t, theirs.t)
    assert np.max(np.abs(ours.theta - theirs.theta)) < limit
