"""One contract for every simulator of the gliding or rolling top (as SciPy's test_rk.py runs one
set of checks over its solvers): output shapes and times, t_end reached, Jellett's lambda
conserved, the same input errors, and the same run from spelled-out parameters and from a Start and
a RunSettings (one rule, tippetop.dynamics.resolve_run). The MuJoCo engine has its own tests (tests/test_engine.py)."""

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


# ----------------------------------------------------------------------------- runs as objects
def _object_call(name, top, **kw):
    """The simulator ``name`` with mu = 0.3 (none for the rolling top) and the keywords ``kw``."""
    fn = {"simulate_rolling": tt.simulate_rolling}.get(name)
    return fn(top, **kw) if fn else SIMULATORS[name](top, 0.3, **kw)


def _fields_equal(a, b) -> list[str]:
    """The names of the dataclass fields (arrays bit for bit, np.array_equal) where two runs differ."""
    import dataclasses

    differ = []
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            same = x.dtype == y.dtype and np.array_equal(x, y)
        elif dataclasses.is_dataclass(x) and f.name == "dense":
            same = all(np.array_equal(getattr(x, g.name), getattr(y, g.name)) for g in dataclasses.fields(x))
        else:
            same = x == y
        if not same:
            differ.append(f.name)
    return differ


#: a start and settings off the defaults in every value a simulator takes (rolling: no gliding velocity)
FULL_START = {"theta0": 0.2, "omega3_0": 150.0, "theta_dot0": 0.5, "phi_dot0": 2.0, "nu_x0": 0.01, "nu_y0": -0.02}
FULL_SETTINGS = {"t_end": 0.2, "dt_out": 5e-3, "rtol": 1e-9, "atol": 1e-11}


@pytest.mark.parametrize("name", sorted(SIMULATORS))
def test_a_start_and_run_settings_give_the_keyword_run_bit_for_bit(name, ex1):
    """Every simulator runs the same trajectory, every field bit for bit, from its spelled-out
    parameters and from a Start and a RunSettings (and from either object with the other group spelled out)."""
    start = FULL_START if name != "simulate_rolling" else {k: v for k, v in FULL_START.items() if k[:2] != "nu"}
    spelled = _object_call(name, ex1, **start, **FULL_SETTINGS)
    args = [start["theta0"], start["omega3_0"], FULL_SETTINGS["t_end"], 
            *(start[k] for k in ("theta_dot0", "phi_dot0", "nu_x0", "nu_y0") if k in start)]
    tolerances = {k: v for k, v in FULL_SETTINGS.items() if k != "t_end"}
    fn = SIMULATORS[name]
    positional = tt.simulate_rolling(ex1, *args, **tolerances) if fn is _rolling else fn(ex1, 0.3, *args, **tolerances)
    objects = _object_call(name, ex1, start=tt.Start(**start), settings=tt.RunSettings(**FULL_SETTINGS))
    mixed = _object_call(name, ex1, start=tt.Start(**start), **FULL_SETTINGS)
    assert spelled.t.size == round(0.2 / 5e-3) + 1
    for other in (positional, objects, mixed):
        assert _fields_equal(spelled, other) == [], name
        assert other.info.get("nfev") == spelled.info.get("nfev"), name
    # the spelled-out defaults are the simulator's own: a bare RunSettings has simulate's tolerances
    bare = _object_call(name, ex1, theta0=0.1, omega3_0=155.0, t_end=0.05)
    assert bare.info["rtol"] == (1e-11 if name == "simulate_rolling" else 1e-10), name
    assert _fields_equal(bare, _object_call(name, ex1, start=tt.Start(0.1, 155.0), settings=tt.RunSettings(
        0.05, rtol=bare.info["rtol"], atol=bare.info["atol"]))) == []


@pytest.mark.parametrize("name", sorted(SIMULATORS))
@pytest.mark.parametrize(("kw", "match"), [
    ({"start": tt.Start(0.1, 155.0), "theta0": 0.1, "t_end": 0.1},
     (r"^give start either as start=Start\(\.\.\.\) or spelled out \(theta0, .*not both; got start=Start\(.*"
     r"and theta0=0\.1$")),
    ({"start": tt.Start(0.1, 155.0), "phi_dot0": 1.0, "t_end": 0.1}, r"not both; got start=Start\(.*and phi_dot0=1\.0$"),
    ({"theta0": 0.1, "omega3_0": 155.0, "settings": tt.RunSettings(0.1), "dt_out": 1e-2, "atol": 1e-9},
     (r"^give settings either as settings=RunSettings\(\.\.\.\) or spelled out \(t_end, dt_out, rtol, atol\), "
     r"not both; got settings=RunSettings\(.*\) and dt_out=0\.01, atol=1e-09$")),
    ({"t_end": 0.1}, (r"^theta0 must be given \(theta0 and omega3_0 are needed\), or instead "
     r"start=tippetop\.dynamics\.Start\(theta0, omega3_0, \.\.\.\); got theta0=None$")),
    ({"theta0": 0.1, "t_end": 0.1}, r"^omega3_0 must be given .*; got omega3_0=None$"),
    ({"start": tt.Start(0.1, 155.0)}, r"^t_end must be given, or instead settings=tippetop\.dynamics\.RunSettings\(t_end, \.\.\.\); got t_end=None$"),
    ({"start": (0.1, 155.0), "t_end": 0.1}, r"^start must be a tippetop\.dynamics\.Start or None .*; got start=\(0\.1, 155\.0\)$"),
    ({"start": tt.Start(0.1, 155.0), "settings": 0.1}, (r"^settings must be a tippetop\.dynamics\.RunSettings or None .*; "
     r"got settings=0\.1$")),
])
def test_a_start_or_settings_with_spelled_out_values_or_neither_is_refused_by_rule(name, kw, match, ex1):
    with pytest.raises(ValueError, match=match):
        _object_call(name, ex1, **kw)


@pytest.mark.parametrize("name", sorted(SIMULATORS))
def test_bad_values_inside_a_start_or_run_settings_are_named(name, ex1):
    """A bad value is named where the object is made; a RunSettings valid for simulate but beyond a
    vector-form simulator's bounds is named when that simulator checks it again."""
    with pytest.raises(ValueError, match=r"^theta0 must be a finite real number in \(0, 3\.14159\); got theta0=4\.0$"):
        _object_call(name, ex1, start=tt.Start(4.0, 155.0), t_end=0.1)
    with pytest.raises(ValueError, match=r"^rtol must be a finite real number in \[2\.22045e-14, 0\.001\]; got rtol=0\.5$"):
        _object_call(name, ex1, theta0=0.1, omega3_0=155.0, settings=tt.RunSettings(0.1, rtol=0.5))
    long_run = tt.RunSettings(2e4, dt_out=1.0)  # valid for simulate (t_end <= 1e6 s)
    many = tt.RunSettings(10.0, dt_out=5e-6)  # 2e6 samples: under MAX_RUN_OUTPUT, over MAX_RUN_SAMPLES
    if name in ("simulate_vector", "simulate_rolling"):
        with pytest.raises(ValueError, match=r"^t_end must be a finite real number in \(0, 10000\]; got t_end=20000\.0$"):
            _object_call(name, ex1, start=tt.Start(0.1, 155.0), settings=long_run)
        with pytest.raises(ValueError, match=r"^dt_out asks for 2e\+06 values, more than the limit of 1000000"):
            _object_call(name, ex1, start=tt.Start(0.1, 155.0), settings=many)


def test_the_rolling_simulator_refuses_a_gliding_start(ex1):
    spun = tt.Start.spun_in_place(ex1, 0.1, 155.0)  # the centre of mass at rest: the contact point glides
    assert spun.nu_y0 != 0.0
    with pytest.raises(ValueError, match=r"^start must be a Start with nu_x0 = nu_y0 = 0 \(the rolling top's contact "
                                         r"point does not glide; .*got start=Start\(theta0=0\.1"):
        tt.simulate_rolling(ex1, start=spun, t_end=0.1)


def test_resolve_run_keeps_the_start_and_checks_the_settings_again():
    """The one rule of every simulator: a given Start comes back itself; the spelled-out values take
    Start's and the simulator's defaults; a given RunSettings is checked again under tighter bounds only."""
    from tippetop.dynamics import MAX_RUN_OUTPUT, resolve_run

    start, run = tt.Start(0.1, 155.0), tt.RunSettings(1.0)
    got_start, got_run = resolve_run(start, run)
    assert got_start is start and got_run is run
    s, r = resolve_run(theta0=0.1, omega3_0=155.0, t_end=2.0, default_rtol=1e-11, default_atol=1e-13)
    assert s == tt.Start(0.1, 155.0, 0.0, 0.0, 0.0, 0.0)
    assert (r.t_end, r.dt_out, r.rtol, r.atol, r.max_samples) == (2.0, 1e-3, 1e-11, 1e-13, MAX_RUN_OUTPUT)
    _, tight = resolve_run(start, run, max_samples=5000, max_t_end=10.0)
    assert (tight.max_samples, tight.max_t_end) == (5000, 10.0) and tight.t_end == 1.0
    with pytest.raises(ValueError, match=r"^max_samples must be an integer in \[1, "):
        resolve_run(start, run, max_samples=0)
