"""Convergence of the MuJoCo tippe top (tippetop.engine) as the timestep and the contact softness
shrink (issue 17). Prints two markdown tables:

1. mu = 0, Fig. 3's start of Example 1 (theta(0) = 0.1 rad, omega3(0) = 155 rad/s), 2 s:
   max |theta_MuJoCo - theta_simulate| against tippetop.simulate (the paper's equations, which are
   exact for mu = 0 up to rtol 1e-10), and the relative drift of Jellett's lambda;
2. mu = 0.3, the same start, 12 s: the relative drift of lambda, the relative change of MuJoCo's
   energy, the largest gliding speed, the inversion time (first step with theta >= pi/2), and
   max |delta theta| over 2 s and 12 s against the finest run of the table.

The contact time constant tau is solref[0], d is solimp's d_min = d_max; everything else is the
engine's default (Newton, elliptic cone, RK4).

3. mu = 0.3 from a gliding start (nu_y(0) = 0.3 m/s), 2 s: max |delta theta| against the finest
   timestep, elliptic and pyramidal cones, when the gliding stops, lambda's drift;
4. which softness sets the creep: normal and friction time constants (solref, solreffriction)
   swapped at timestep 5e-5 s, mu = 0.3, 12 s, inversion time;
5. the budget of lambda's drift in a soft run that inverts (timestep 2e-4 s, tau = 4e-4 s, mu = 0.3,
   12 s): the drift against the integral of -(a' x F).a, the torque about CM of MuJoCo's contact
   force F applied at MuJoCo's contact point (the middle of the penetration, CM + a') rather than at
   the paper's A = CM + a. If they agree, that offset is what breaks lambda.

Run from the repository root:

    python benchmarks/converge_engine.py
"""

from __future__ import annotations

import math
import time

import mujoco
import numpy as np

import tippetop
from tippetop.engine import initial_state, mjcf, paper_state, simulate_mujoco

TOP = tippetop.TippeTop.example1()
START = {"theta0": 0.1, "omega3_0": 155.0}


def _settings(dt, tau_steps, d):
    return {"timestep": dt, "solref": (tau_steps * dt, 1.0), "solimp": (d, d, 0.001, 0.5, 2.0)}


ROWS = [  # (timestep, tau in timesteps, d)
    (2e-4, 2, 0.9999),
    (1e-4, 2, 0.9999),
    (5e-5, 2, 0.9999),
    (2.5e-5, 2, 0.9999),
    (5e-5, 8, 0.9999),
    (5e-5, 32, 0.9999),
    (5e-5, 2, 0.99),
    (5e-5, 2, 0.9),
]


def frictionless() -> None:
    ref = tippetop.simulate(TOP, 0.0, START["theta0"], START["omega3_0"], 2.0)
    print("| timestep (s) | tau (s) | d | max abs dtheta, 2 s (rad) | max rel lambda drift | max penetration (m) | wall (s) |")
    print("|---|---|---|---|---|---|---|")
    for dt, k, d in ROWS:
        t0 = time.perf_counter()
        run = simulate_mujoco(TOP, 0.0, START["theta0"], START["omega3_0"], 2.0, **_settings(dt, k, d))
        wall = time.perf_counter() - t0
        dth = np.max(np.abs(run.theta - ref.theta))
        lam = np.max(np.abs(run.jellett / run.jellett[0] - 1))
        print(f"| {dt:.3g} | {k * dt:.3g} | {d} | {dth:.2e} | {lam:.2e} | {run.penetration.max():.2e} | {wall:.1f} |",
              flush=True)


def coulomb() -> None:
    runs = {}
    for dt, k, d in ROWS:
        t0 = time.perf_counter()
        runs[(dt, k, d)] = (simulate_mujoco(TOP, 0.3, START["theta0"], START["omega3_0"], 12.0, **_settings(dt, k, d)),
                            time.perf_counter() - t0)
    finest = runs[(2.5e-5, 2, 0.9999)][0]
    two = finest.t <= 2.0
    print("| timestep (s) | tau (s) | d | max rel lambda drift, 12 s | rel energy change | max gliding speed (m/s) "
          "| inversion time (s) | max abs dtheta vs finest, 2 s | 12 s | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (dt, k, d), (run, wall) in runs.items():
        lam = np.max(np.abs(run.jellett / run.jellett[0] - 1))
        dE = run.energy[-1] / run.energy[0] - 1
        inv = "none by 12 s" if run.inversion_time is None else f"{run.inversion_time:.5f}"
        d2 = np.max(np.abs(run.theta[two] - finest.theta[two]))
        d12 = np.max(np.abs(run.theta - finest.theta))
        print(f"| {dt:.3g} | {k * dt:.3g} | {d} | {lam:.2e} | {dE:.2e} | {run.gliding_speed.max():.2e} | {inv} "
              f"| {d2:.2e} | {d12:.2e} | {wall:.1f} |", flush=True)


def gliding_start() -> None:
    cases = [(1e-4, "elliptic"), (5e-5, "elliptic"), (2.5e-5, "elliptic"), (5e-5, "pyramidal")]
    runs = {c: simulate_mujoco(TOP, 0.3, START["theta0"], START["omega3_0"], 2.0, nu_y0=0.3, timestep=c[0], cone=c[1])
            for c in cases}
    finest = runs[(2.5e-5, "elliptic")]
    print("| timestep (s) | cone | max abs dtheta vs 2.5e-5 elliptic, 2 s | gliding < 1 mm/s from (s) "
          "| max rel lambda drift |")
    print("|---|---|---|---|---|")
    for (dt, cone), run in runs.items():
        stop = run.t[np.argmax(run.gliding_speed < 1e-3)]
        print(f"| {dt:.3g} | {cone} | {np.max(np.abs(run.theta - finest.theta)):.2e} | {stop:.3f} "
              f"| {np.max(np.abs(run.jellett / run.jellett[0] - 1)):.1e} |", flush=True)


def friction_softness() -> None:
    print("| timestep (s) | normal tau (s) | friction tau (s) | max gliding speed, 2 s (m/s) | inversion time (s) |")
    print("|---|---|---|---|---|")
    for tn, tf in [(4e-4, 1e-4), (1e-4, 4e-4)]:
        run = simulate_mujoco(TOP, 0.3, START["theta0"], START["omega3_0"], 12.0, timestep=5e-5, solref=(tn, 1.0),
                              solreffriction=(tf, 1.0))
        inv = "none by 12 s" if run.inversion_time is None else f"{run.inversion_time:.5f}"
        print(f"| 5e-05 | {tn:.3g} | {tf:.3g} | {np.max(run.gliding_speed[run.t <= 2]):.2e} | {inv} |", flush=True)


def jellett_budget(dt: float = 2e-4, tau: float = 4e-4, t_end: float = 12.0) -> None:
    model = mujoco.MjModel.from_xml_string(mjcf(TOP, 0.3, timestep=dt, solref=(tau, 1.0)))
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = initial_state(TOP, START["theta0"], START["omega3_0"])
    body = model.body("top").id
    f6 = np.zeros(6)
    n = round(t_end / dt)
    lam = np.empty(n + 1)
    rate = np.zeros(n + 1)
    for k in range(n + 1):
        mujoco.mj_forward(model, data)
        lam[k] = paper_state(TOP, data.qpos, data.qvel)["jellett"][0]
        e3 = data.xmat[body].reshape(3, 3)[:, 2]
        a = TOP.R * (TOP.alpha * e3 - np.array([0.0, 0.0, 1.0]))
        for i in range(data.ncon):
            c = data.contact[i]
            mujoco.mj_contactForce(model, data, i, f6)
            F = c.frame.reshape(3, 3).T @ f6[:3]  # contact frame (rows) -> world
            rate[k] += -np.cross(c.pos - data.xipos[body], F) @ a
        if k < n:
            mujoco.mj_step(model, data)
    predicted = np.concatenate([[0.0], np.cumsum(rate[:-1]) * dt])
    drift = lam - lam[0]
    print(f"lambda budget (timestep {dt:.3g} s, tau {tau:.3g} s, mu = 0.3, {t_end:g} s): "
          f"max |drift| / lambda0 = {np.max(np.abs(drift)) / lam[0]:.3e}, max |predicted| / lambda0 = "
          f"{np.max(np.abs(predicted)) / lam[0]:.3e}, max |drift - predicted| / lambda0 = "
          f"{np.max(np.abs(drift - predicted)) / lam[0]:.3e}")


if __name__ == "__main__":
    print(f"MuJoCo {__import__('mujoco').__version__}; Example 1, theta(0) = {START['theta0']}, "
          f"omega3(0) = {START['omega3_0']} rad/s, pi/2 = {math.pi / 2:.6f}\n")
    frictionless()
    print()
    coulomb()
    print()
    gliding_start()
    print()
    friction_softness()
    print()
    jellett_budget()
