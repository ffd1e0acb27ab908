"""Convergence of the MuJoCo tippe top (tippetop.engine), the study that chooses its settings
(tippetop.engine.CONVERGED). Prints markdown tables, each with what it measures:

1. where the body frame sits: the slip of a rolling contact with the frame at the centre of mass
   against the frame at the ball's centre (the engine's choice), and the slip predicted from the
   term J' qvel that MuJoCo's contact constraint leaves out;
2. Example 1, mu = 0, Fig. 3's start (theta(0) = 0.1 rad, omega3(0) = 155 rad/s), 2 s: the timestep
   halved at a fixed contact time constant, against tippetop.simulate (exact for mu = 0);
3. Example 1, mu = 0.3, the same rolling start, 12 s: halving, against the library's rolling top;
4. the top of Leine & Glocker (2003), mu = 0.3, spun at 180 rad/s about the vertical with its centre
   of mass at rest (the contact slides at first), 5 s: halving, against simulate(friction="coulomb");
5. the same top over its gliding phase (1.2 s) at one timestep for several contact time constants:
   what is left between MuJoCo and the rigid Coulomb law is MuJoCo's soft, convex contact model.

Run from the repository root (about 90 s of CPU):

    python benchmarks/converge_engine.py
"""

from __future__ import annotations

import datetime
import math
import platform

import mujoco
import numpy as np

import tippetop
from tippetop.dynamics import Start
from tippetop.engine import CONVERGED, initial_state, mjcf, simulate_mujoco

EX1 = tippetop.TippeTop.example1()
LG = tippetop.TippeTop.leine_glocker()
LG_START = Start.spun_in_place(LG, 0.1, 180.0 * math.cos(0.1), 0.0, 180.0)  # omega = 180 z-hat, CM at rest
TAU = CONVERGED["tau"]
HALVING = (5e-5, 2.5e-5, 1.25e-5)
_Z = np.array([0.0, 0.0, 1.0])


def _cm_frame_model(top, mu, **kw):
    """The engine's MJCF with the body frame moved to the centre of mass (the sphere offset instead)."""
    aR = top.alpha * top.R
    xml = mjcf(top, mu, **kw)
    moved = xml.replace(f'<inertial pos="0 0 {-aR!r}"', '<inertial pos="0 0 0"').replace(
        f'size="{top.R!r}" pos="0 0 0"', f'size="{top.R!r}" pos="0 0 {aR!r}"')
    assert moved.count(repr(aR)) == 1 and moved != xml
    return mujoco.MjModel.from_xml_string(moved)


def frame() -> None:
    """Slip |v| of the material point at MuJoCo's contact while the top rolls (2.0-2.5 s), against
    (tau/2) |J' qvel|: MuJoCo drives the contact's J qacc to -b J qvel (b = 2/tau) and leaves out
    J' qvel; with the frame at CM, J' qvel = omega x (omega x alpha R 3-hat), the slip settles at
    tau/2 of it and dissipates energy; with the frame at the ball's centre O it is 0 for a sphere on a
    plane (O - contact is -R z-hat, fixed in the world)."""
    print("| body frame | mean slip while rolling (m/s) | mean (tau/2) abs(J' qvel) (m/s) | max abs(slip - prediction) "
          "| energy change 2.5-5 s |")
    print("|---|---|---|---|---|")
    for where in ("centre of mass", "ball centre (engine)"):
        kw = {"timestep": 2.5e-5, "solref": (TAU, 1.0)}
        model = _cm_frame_model(LG, 0.3, **kw) if where == "centre of mass" else \
            mujoco.MjModel.from_xml_string(mjcf(LG, 0.3, **kw))
        data = mujoco.MjData(model)
        qpos, qvel = initial_state(LG, **LG_START.kwargs())
        if where == "centre of mass":  # the free joint's reference point moves to CM: qpos, qvel of CM
            e3 = np.array([math.sin(0.1), 0.0, math.cos(0.1)])
            rot = np.array([[math.cos(0.1), 0, math.sin(0.1)], [0, 1, 0], [-math.sin(0.1), 0, math.cos(0.1)]])
            qpos = qpos.copy()
            qvel = qvel.copy()
            qpos[:3] -= LG.alpha * LG.R * e3
            qvel[:3] -= np.cross(rot @ qvel[3:], LG.alpha * LG.R * e3)
        data.qpos[:], data.qvel[:] = qpos, qvel
        body, sphere = model.body("top").id, model.geom("sphere").id
        mujoco.mj_step(model, data, round(2.0 / kw["timestep"]))
        slip, pred = [], []
        for _ in range(200):
            mujoco.mj_step(model, data, 100)
            mujoco.mj_forward(model, data)
            w = data.xmat[body].reshape(3, 3) @ data.qvel[3:6]
            v = data.qvel[:3] + np.cross(w, data.contact[0].pos - data.xpos[body])
            r_dot = np.cross(w, data.geom_xpos[sphere] - data.xpos[body])  # d/dt (contact - origin)
            slip.append(v[:2])
            pred.append(TAU / 2 * np.cross(w, r_dot)[:2])
        E0 = data.energy.sum()
        mujoco.mj_step(model, data, round(2.5 / kw["timestep"]))
        mujoco.mj_forward(model, data)
        slip, pred = np.array(slip), np.array(pred)
        print(f"| {where} | {np.mean(np.linalg.norm(slip, axis=1)):.2e} | {np.mean(np.linalg.norm(pred, axis=1)):.2e} "
              f"| {np.max(np.linalg.norm(slip - pred, axis=1)):.1e} | {data.energy.sum() / E0 - 1:.1e} |", flush=True)


def _halving(runs: dict, ref, late=None) -> None:
    for k, (dt, run) in enumerate(runs.items()):
        nxt = list(runs.values())[k + 1] if k + 1 < len(runs) else None
        d_next = "" if nxt is None else f"{np.max(np.abs(run.theta - nxt.theta)):.2e}"
        d_ref = np.abs(run.theta - ref.theta)
        extra = "" if late is None else f" | {np.max(d_ref[late]):.2e}"
        lam = np.max(np.abs(run.jellett / run.jellett[0] - 1))
        print(f"| {dt:.3g} | {TAU:.3g} | {d_next} | {np.max(d_ref):.2e}{extra} | {lam:.1e} "
              f"| {run.energy[-1] / run.energy[0] - 1:+.1e} | {run.info['nsteps']} |", flush=True)


def example1_frictionless() -> None:
    ref = tippetop.simulate(EX1, 0.0, 0.1, 155.0, 2.0)
    runs = {dt: simulate_mujoco(EX1, 0.0, 0.1, 155.0, 2.0, timestep=dt, solref=(TAU, 1.0)) for dt in HALVING}
    print("| timestep (s) | tau (s) | max abs dtheta vs half the timestep | vs simulate | lambda drift | energy change "
          "| steps |")
    print("|---|---|---|---|---|---|---|")
    _halving(runs, ref)


def example1_rolling() -> None:
    ref = tippetop.simulate_rolling(EX1, 0.1, 155.0, 12.0, dt_out=1e-2)
    runs = {dt: simulate_mujoco(EX1, 0.3, 0.1, 155.0, 12.0, dt_out=1e-2, timestep=dt, solref=(TAU, 1.0))
            for dt in HALVING[:2]}
    print("| timestep (s) | tau (s) | max abs dtheta vs half the timestep | vs simulate_rolling | lambda drift "
          "| energy change | steps |")
    print("|---|---|---|---|---|---|---|")
    _halving(runs, ref)
    for dt, run in runs.items():
        print(f"timestep {dt:.3g}: max gliding speed {run.gliding_speed.max():.1e} m/s, max theta {run.theta.max():.6f}, "
              f"inversion {run.inversion_time}")


def leine_glocker() -> None:
    ref = tippetop.simulate(LG, 0.3, **LG_START.kwargs(), t_end=5.0, dt_out=1e-2, friction="coulomb")
    runs = {dt: simulate_mujoco(LG, 0.3, **LG_START.kwargs(), t_end=5.0, dt_out=1e-2, timestep=dt, solref=(TAU, 1.0))
            for dt in HALVING}
    rolls = ref.t >= 1.5  # the library's top rolls from t = 1.05 s on
    print("| timestep (s) | tau (s) | max abs dtheta vs half the timestep | vs simulate (Coulomb), 5 s | from 1.5 s "
          "| lambda drift | energy change | steps |")
    print("|---|---|---|---|---|---|---|---|")
    _halving(runs, ref, rolls)
    for dt, run in runs.items():
        print(f"timestep {dt:.3g}: inversion (theta = pi/2) at {run.inversion_time} s, theta(5 s) = {run.theta[-1]:.4f}; "
              f"contact at {np.mean(run.normal_force[run.t < 1.0] > 0):.0%} of the samples before 1 s")
    print(f"library: theta(5 s) = {ref.theta[-1]:.4f}")


def leine_glocker_softness() -> None:
    ref = tippetop.simulate(LG, 0.3, **LG_START.kwargs(), t_end=1.2, dt_out=1e-2, friction="coulomb")
    print("| timestep (s) | tau (s) | max abs dtheta vs simulate (Coulomb), 1.2 s | max height of A above the plane (m) |")
    print("|---|---|---|---|")
    for tau in (5e-5, 1e-4, 2e-4, 8e-4):
        run = simulate_mujoco(LG, 0.3, **LG_START.kwargs(), t_end=1.2, dt_out=1e-2, timestep=2.5e-5, solref=(tau, 1.0))
        z_a = run.info["qpos"][:, 2] - LG.R  # the body frame is at O, so A is R below it
        print(f"| 2.5e-05 | {tau:.3g} | {np.max(np.abs(run.theta - ref.theta)):.2e} | {z_a.max():.1e} |", flush=True)


if __name__ == "__main__":
    print(f"MuJoCo {mujoco.__version__}, Python {platform.python_version()}, {platform.machine()}, "
          f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d}; tau = solref[0], solimp d = 0.9999, RK4, Newton, "
          f"elliptic cone\n")
    for table in (frame, example1_frictionless, example1_rolling, leine_glocker, leine_glocker_softness):
        print(f"## {table.__name__}\n")
        table()
        print()
