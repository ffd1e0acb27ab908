"""One contract for every simulator of the gliding or rolling top (as SciPy's test_rk.py runs one
set of checks over its solvers): output shapes and times, t_end reached, Jellett's lambda
conserved, and the same input errors. The MuJoCo engine has its own tests (tests/test_engine.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tippetop as tt


def _rolling(top, mu, theta0, omega3_0, t_end, **kw):
    return tt.simulate_rolling(top, theta0, omega3_0, t_end, **kw)  # rolling: no mu (no gliding)


SIMULATORS = {"simulate": tt.simulate, "simulate_reference": tt.simulate_reference,
              "simulate_vector": tt.simulate_vector, "simulate_rolling": _rolling}
T_END, DT = 0.3, 1e-2


@pytest.fixture(scope="module", params=sorted(SIMULATORS))
def run(request, ex1):
    return request.param, SIMULATORS[request.param](ex1, 0.3, 0.1, 155.0, T_END, dt_out=DT)


def test_output_times_and_shapes(run):
    name, tr = run
    n = round(T_END / DT) + 1
    assert tr.t.shape == (n,), name
    np.testing.assert_allclose(tr.t, np.arange(n) * DT, rtol=0, atol=1e-12)
    assert tr.t[0] == 0.0 and tr.t[-1] == T_END, name
    for q in ("theta", "theta_dot", "phi_dot", "omega3", "normal_force", "jellett"):
        assert getattr(tr, q).shape == (n,), (name, q)
    # the initial state comes back (the vector forms recover the Euler angles, so to rounding)
    assert abs(tr.theta[0] - 0.1) <= 1e-15 and abs(tr.omega3[0] - 155.0) <= 1e-12, name


def test_jellett_integral_is_conserved(run):
    name, tr = run
    drift = np.max(np.abs(tr.jellett / tr.jellett[0] - 1))
    assert drift < 1e-8, (name, drift)  # rtol 1e-10 (1e-11 rolling) over 0.3 s: drift ~1e-11 measured


def test_normal_force_positive_along_the_run(run):
    name, tr = run
    assert np.all(tr.normal_force > 0), name


@pytest.mark.parametrize("name", sorted(SIMULATORS))
@pytest.mark.parametrize(("kw", "match"), [
    ({"theta0": 0.0}, "theta0"), ({"theta0": math.pi}, "theta0"), ({"theta0": float("nan")}, "theta0"),
    ({"t_end": 0.0}, "t_end"), ({"t_end": -1.0}, "t_end"), ({"dt_out": 0.0}, "dt_out"), ({"rtol": 0.0}, "rtol"),
    ({"omega3_0": float("inf")}, "omega3_0"),
])
def test_bad_input_is_a_value_error_naming_the_parameter(name, kw, match, ex1):
    args = {"theta0": 0.1, "omega3_0": 155.0, "t_end": 0.1} | {k: v for k, v in kw.items() if k in ("theta0", "omega3_0", "t_end")}
    extra = {k: v for k, v in kw.items() if k not in args}
    with pytest.raises(ValueError, match=match):
        SIMULATORS[name](ex1, 0.3, args["theta0"], args["omega3_0"], args["t_end"], **extra)


@pytest.mark.parametrize("name", ["simulate", "simulate_reference", "simulate_vector"])
def test_negative_mu_is_a_value_error(name, ex1):
    with pytest.raises(ValueError, match="mu"):
        SIMULATORS[name](ex1, -0.1, 0.1, 155.0, 0.1)


def test_one_start_for_every_simulator(ex1):
    """A Start is the simulators' one set of checks and runs each of them from its state."""
    start = tt.Start.spun_in_place(ex1, 0.1, 155.0)
    from tippetop.engine import initial_state

    _, qvel = initial_state(ex1, **start.kwargs())  # qvel[:3] is the velocity of the ball's centre O
    c, s = math.cos(0.1), math.sin(0.1)
    e3, omega = np.array([s, 0.0, c]), np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]) @ qvel[3:]
    v_cm = qvel[:3] - np.cross(omega, ex1.alpha * ex1.R * e3)  # CM = O - alpha R 3-hat
    assert np.max(np.abs(v_cm[:2])) < 1e-15  # spun in place: no horizontal velocity of the centre of mass
    a = tt.simulate(ex1, 0.3, **start.kwargs(), t_end=0.05)
    np.testing.assert_array_equal(a.state[:, 0], start.state())
    b = tt.simulate_vector(ex1, 0.3, **start.kwargs(), t_end=0.05)
    assert np.max(np.abs(a.theta - b.theta)) < 1e-8
    for bad, match in (({"theta0": 0.0}, "theta0"), ({"omega3_0": 2e6}, "omega3_0"), ({"nu_y0": "x"}, "nu_y0")):
        with pytest.raises(ValueError, match=rf"^{match} must be"):
            tt.Start(**({"theta0": 0.1, "omega3_0": 155.0} | bad))
    with pytest.raises(ValueError, match=r"^dt_out asks for"):
        tt.RunSettings(10.0, dt_out=1e-7, max_samples=10**6)
