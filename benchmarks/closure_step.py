"""Speed of the closed-chain simulator step (fivebar12) vs MuJoCo with loop equalities.

Both hold fivebar12 standing on four sphere feet under a joint PD on the 12 servos
(passive joints free) at physics_dt = 0.5 ms, single thread:

* ``sim``: ``Simulator.advance(n)`` with ``ClosedChainDynamics`` (Pinocchio
  ``constraintDynamics`` + Baumgarte + post-step projection), the fused contact
  evaluation (``sim.fused``) on the cut tree's foot kinematics;
* ``mujoco``: the same URDF (``benchmarks/sim_step.py``'s converter), the four loops closed
  by ``connect`` equalities between sites at the two copies of joint c, PD torques from
  Python into ``qfrc_applied``, ``mj_step``.

Also printed: the per-call cost of the closed-chain acceleration (Pinocchio) against the
dense KKT oracle (CRBA + RNEA + numpy), and ΣFz against m g.

Usage: ``.venv/bin/python benchmarks/closure_step.py [--steps 10000]``
"""

from __future__ import annotations

import argparse
import importlib.util
import time
import timeit
import warnings
from pathlib import Path

import numpy as np

from quadwbc import models, sim
from quadwbc.models import Command
from quadwbc.sim.closure import kkt_acceleration

_spec = importlib.util.spec_from_file_location("sim_step_bench",
                                               Path(__file__).with_name("sim_step.py"))
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)

KP, KD = 8.0, 0.1


def mujoco_fivebar(robot, dt):
    """MuJoCo model of the robot with sphere feet, a plane and the loop equalities."""
    import mujoco

    spec = mujoco.MjSpec.from_string(bench.urdf_for_mujoco(bench.urdf_path(robot)))
    spec.option.timestep = dt
    spec.worldbody.first_body().add_freejoint()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05],
                            friction=[0.8, 0.005, 0.0001])
    for f in robot.foot_frames:
        spec.body(f).add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[robot.foot_radius, 0, 0],
                              friction=[0.8, 0.005, 0.0001], condim=3)
    for lc in robot.loop_closures:
        for name in (lc.frame_a, lc.frame_b):
            spec.body(name).add_site(name=f"{name}_site", pos=[0, 0, 0])
        eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_CONNECT, objtype=mujoco.mjtObj.mjOBJ_SITE,
                               name1=f"{lc.frame_a}_site", name2=f"{lc.frame_b}_site")
        eq.solref = [4 * dt, 1.0]
    model = spec.compile()
    model.jnt_limited[:] = 0
    return model, mujoco.MjData(model)


def main() -> None:
    """Print the comparison table (markdown)."""
    import mujoco

    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=10000)
    n = ap.parse_args().steps
    robot = models.load("fivebar12")
    dt = 5e-4
    kp = np.where(robot.actuated, KP, 0.0)
    kd = np.where(robot.actuated, KD, 0.0)
    q_des = np.array(robot.q_nominal[7:])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = sim.Simulator(robot, surface="hard", physics_dt=dt)
    s.set_command(Command(tau=np.zeros(robot.nj), q_des=q_des, kp=kp, kd=kd))
    s.advance(2000)
    t0 = time.perf_counter()
    s.advance(n)
    t_sim = (time.perf_counter() - t0) / n
    fz_sim = float(s.contact_forces[:, 2].sum())

    model, d = mujoco_fivebar(robot, dt)
    qadr = np.array([model.joint(j).qposadr[0] for j in robot.joint_names])
    vadr = np.array([model.joint(j).dofadr[0] for j in robot.joint_names])
    q0 = robot.q_nominal
    d.qpos[:3] = q0[:3] + [0, 0, 0.002]
    d.qpos[3:7] = (q0[6], q0[3], q0[4], q0[5])
    d.qpos[qadr] = q0[7:]
    tmax = np.asarray(robot.tau_max)

    def mj(k):
        for _ in range(k):
            tau = kp * (q_des - d.qpos[qadr]) - kd * d.qvel[vadr]
            d.qfrc_applied[vadr] = np.clip(tau, -tmax, tmax)
            mujoco.mj_step(model, d)

    mj(2000)
    t0 = time.perf_counter()
    mj(n)
    t_mj = (time.perf_counter() - t0) / n
    f = np.zeros(6)
    fz_mj = 0.0
    for i in range(d.ncon):
        mujoco.mj_contactForce(model, d, i, f)
        fz_mj += abs(f[0]) * abs(d.contact[i].frame[2])

    dyn = s.dynamics
    q, v = s.q, s.v
    tau = np.zeros(robot.nv)
    data = robot.new_data()
    reps = 2000
    t_pin = timeit.timeit(lambda: dyn.acceleration(q, v, tau), number=reps) / reps
    t_kkt = timeit.timeit(lambda: kkt_acceleration(robot, data, dyn.closure, q, v, tau,
                                                   dyn.omega), number=reps) / reps
    print(f"physics_dt = {dt * 1e3:g} ms, {n} steps standing, single thread\n")
    print("| what | µs | ratio |")
    print("|---|---|---|")
    print(f"| sim step, fivebar12 closed chains | {1e6 * t_sim:.1f} | 1.00 |")
    print(f"| mujoco mj_step + Python PD, connect equalities | {1e6 * t_mj:.1f} | "
          f"{t_mj / t_sim:.2f} |")
    print(f"| closed-chain acceleration, pin.constraintDynamics | {1e6 * t_pin:.1f} | |")
    print(f"| same, dense KKT oracle (CRBA + RNEA + numpy) | {1e6 * t_kkt:.1f} | "
          f"{t_kkt / t_pin:.2f} × the Pinocchio call |")
    weight = robot.mass * 9.81
    print(f"\nΣFz sim {fz_sim:.2f} N, mujoco {fz_mj:.2f} N, m g {weight:.2f} N; "
          f"closure gap sim {dyn.closure_error(s.q):.1e} m")


if __name__ == "__main__":
    main()
