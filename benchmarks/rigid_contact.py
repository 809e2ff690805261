"""Speed of the rigid-contact simulator step vs MuJoCo's ``mj_step`` (same run).

solo12 (and go1 with ``--robots``) standing on four sphere feet under a joint PD posture
hold at physics_dt = 0.5 ms, single thread, interleaved rounds, each step timed alone:

* ``sim rigid``: ``Simulator(contact="rigid")`` (``sim.rigid``: Pinocchio's
  ``PointContactConstraintModel``s, ``ContactCholeskyDecomposition`` Delassus operator,
  ``ADMMConstraintSolver`` warm-started, exact cone) — ``step(Command)``, PD inside;
* ``sim rigid pgs``: the same with ``PGSConstraintSolver``;
* ``sim penalty``: the default penalty contact (the five-bar paper's law), for scale;
* ``mujoco py-PD``: the robot converted from its URDF (``benchmarks/sim_step.py``),
  elliptic (exact) friction cones, PD torques from Python into ``qfrc_applied``, then
  ``mj_step`` — the same work per step; ``mujoco native-PD``: position actuators, bare
  ``mj_step``.

Joint friction is off in ``sim`` (the converter strips it from MuJoCo's model). Printed:
median and p99 µs per step, steps/s, the ratio MuJoCo µs / sim µs (target >= 0.5x for
rigid vs MuJoCo), the mean solver iterations and ΣF_z against m g.

Usage: ``.venv/bin/python benchmarks/rigid_contact.py [--steps 20000] [--rounds 10]``
"""

from __future__ import annotations

import argparse
import importlib.util
import time
from pathlib import Path

import numpy as np

from quadwbc import models, sim
from quadwbc.models import Command
from quadwbc.sim.rigid import RigidContactSettings

_spec = importlib.util.spec_from_file_location("sim_step_bench",
                                               Path(__file__).with_name("sim_step.py"))
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


def _sim_case(robot, kp, kd, **kw):
    s = sim.Simulator(robot, physics_dt=5e-4, joint_friction=False, **kw)
    s.reset()
    cmd = Command(tau=np.zeros(robot.nj), q_des=robot.q_nominal[7:].copy(),
                  v_des=np.zeros(robot.nj), kp=np.full(robot.nj, kp), kd=np.full(robot.nj, kd))
    for _ in range(2000):  # settle onto four feet
        s.step(cmd)
    if not s.contact_flags.all():
        raise SystemExit(f"{robot.name}: sim ({kw}) is not standing on four feet")
    return s, (lambda: s.step(cmd))


def _mujoco_cases(robot, kp, kd):
    mj = __import__("mujoco")
    q = robot.q_nominal.copy()
    q[2] += 0.002
    q_des = robot.q_nominal[7:].copy()
    tmax = np.asarray(robot.tau_max)
    scene = bench.MujocoScene(robot, physics_dt=5e-4)
    native = bench.MujocoScene(robot, physics_dt=5e-4, native_pd=(kp, kd))
    for sc in (scene, native):
        sc.model.opt.cone = mj.mjtCone.mjCONE_ELLIPTIC
        sc.set_state(q)
    m, d, qadr, vadr = scene.model, scene.data, scene.qadr, scene.vadr
    nm, nd = native.model, native.data
    nd.ctrl[:] = q_des[[robot.joint_names.index(nm.actuator(i).name) for i in range(nm.nu)]]

    def py_pd():
        tau = kp * (q_des - d.qpos[qadr]) - kd * d.qvel[vadr]
        d.qfrc_applied[vadr] = np.clip(tau, -tmax, tmax)
        mj.mj_step(m, d)

    def native_pd():
        mj.mj_step(nm, nd)

    for _ in range(2000):
        py_pd()
        native_pd()
    return scene, py_pd, native_pd


def _timed(fn, n):
    out = np.empty(n)
    clock = time.perf_counter
    for k in range(n):
        t0 = clock()
        fn()
        out[k] = clock() - t0
    return out


def measure(robot, steps, rounds):
    """Per-case median / p99 µs per step over interleaved rounds, ratios vs rigid."""
    kp, kd = bench.GAINS.get(robot.name, (5.0, 0.1))
    rigid, rigid_step = _sim_case(robot, kp, kd, contact="rigid")
    pgs, pgs_step = _sim_case(robot, kp, kd, contact="rigid",
                              rigid=RigidContactSettings(solver="pgs"))
    _, penalty_step = _sim_case(robot, kp, kd)
    scene, py_pd, native_pd = _mujoco_cases(robot, kp, kd)
    cases = {"sim rigid": rigid_step, "sim rigid pgs": pgs_step, "sim penalty": penalty_step,
             "mujoco py-PD": py_pd, "mujoco native-PD": native_pd}
    rigid.rigid.statistics.__init__()  # count the timed solves only
    n = max(steps // rounds, 1)
    per = {k: [] for k in cases}
    for _ in range(rounds):
        for name, fn in cases.items():
            per[name].append(_timed(fn, n))
    t = {k: np.concatenate(v) * 1e6 for k, v in per.items()}
    med = {k: float(np.median(v)) for k, v in t.items()}
    ratio = {k: float(np.median([np.median(a) / np.median(b) for a, b in
                                 zip(per[k], per["sim rigid"])])) for k in cases}
    return t, med, ratio, rigid, scene


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=20000, help="timed steps per case")
    p.add_argument("--rounds", type=int, default=10, help="interleaved rounds")
    p.add_argument("--robots", nargs="+", default=["solo12"])
    args = p.parse_args(argv)
    print(f"physics_dt = 0.5 ms, {args.steps} steps per case standing on 4 feet, single "
          f"thread, {args.rounds} interleaved rounds, each step timed alone\n")
    print("| robot | case | median µs (k steps/s) | p99 µs | MuJoCo-elliptic py-PD µs / case µs |")
    print("|---|---|---|---|---|")
    notes = []
    for name in args.robots:
        robot = models.load(name)
        t, med, ratio, rigid, scene = measure(robot, args.steps, args.rounds)
        for case, v in t.items():
            r = 1.0 / ratio[case] * ratio["mujoco py-PD"]
            print(f"| {name} | {case} | {med[case]:.1f} ({1e3 / med[case]:.0f}) | "
                  f"{np.percentile(v, 99):.1f} | {r:.2f}× |")
        st = rigid.contact_statistics()
        notes.append(f"{name}: against MuJoCo native-PD (the like-for-like peer: the PD is "
                     f"compiled inside both steps) sim rigid "
                     f"{med['mujoco native-PD'] / med['sim rigid']:.2f}×, sim penalty "
                     f"{med['mujoco native-PD'] / med['sim penalty']:.2f}× (medians)")
        notes.append(f"{name}: rigid ADMM {st['mean_iterations']:.2f} iterations per solve "
                     f"(max {st['max_iterations_used']}, {st['non_converged']} of "
                     f"{st['solves']} not converged); ΣFz rigid "
                     f"{rigid.contact_forces[:, 2].sum():.2f} / mujoco "
                     f"{scene.total_contact_force_z():.2f} / m·g {robot.weight:.2f} N")
    print("\nratio = MuJoCo py-PD time per step / the case's (the case's steps/s over "
          "MuJoCo's), median over rounds; target >= 0.5x for sim rigid")
    for line in notes:
        print(line)


if __name__ == "__main__":
    main()
