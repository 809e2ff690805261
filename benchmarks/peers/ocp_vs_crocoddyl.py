"""The trot OCP (``trajopt.TrajectoryOptimizer``) against Crocoddyl's FDDP, alternated in one run.

Usage: benchmarks/peers/make_crocoddyl_venv.sh .venv-crocoddyl   (once)
       OMP_NUM_THREADS=1 .venv/bin/python -P benchmarks/peers/ocp_vs_crocoddyl.py
       [--crocoddyl-python .venv-crocoddyl/bin/python] [--robots solo12,go1,anymal_c,hyq]
       [--rounds 5] [--baseline-python OTHER/.venv/bin/python]

The same trot on both sides, per robot: 1.5 Hz (period ``T``), duty factor 0.6, 20 knots
per cycle, 2 cycles, speed ``v = 0.3 m/s × L / L_solo12`` (leg length ``L``; hyq 0.643
m/s), step length ``v T``, swing apex 15 % of the leg length, the robot's nominal
configuration.

- quadwbc: ``TrajectoryOptimizer(robot, "trot", 2)`` (built once, outside the timing);
  "cold" is ``solve(1.5, (v, 0, 0), warm=False)`` (heuristic initial guess, IPOPT),
  "warm" the next call at ``7/6 v`` from that solution. Timed: the whole call (checks,
  guess, IPOPT, labelling — what a user pays) and IPOPT alone.
- Crocoddyl (``crocoddyl_worker.py`` in its own venv, a child process: Crocoddyl 3.2.1
  needs Pinocchio 4.0): its own ``SimpleQuadrupedalGaitProblem`` trot with the matched
  timing (8 swing + 2 four-foot knots per half cycle, time step ``T / 20``, the step
  length above), FDDP from the examples' start (100 iterations at most); "warm" is
  the problem at ``7/6 v`` started from that solution. Timed: building the problem
  plus the solve (what a user pays for a new step length) and the solve alone.

The formulations differ: quadwbc's is one periodic cycle repeated (trapezoidal
collocation of the centroidal dynamics with the full kinematics, hard friction, torque
and contact constraints, an interior-point solve); Crocoddyl's starts from rest and
runs the two cycles forward (contact dynamics, Euler, penalties for the cone and the
bounds, a DDP solve). Both give a trot of the same period, speed and knots.

Each round runs quadwbc (and, with ``--baseline-python``, the same quadwbc round in
that interpreter — e.g. a checkout of main with its own ``make install`` — as a child)
and then Crocoddyl, so the sides alternate A B A B on the same load. Prints per robot the
medians and p99 (CPU s of each process; wall in its own column) and the ratios of the
medians (quadwbc / Crocoddyl; the targets are <= 0.5 cold and <= 0.25 warm), and the
load average at the start and end.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from quadwbc import models, trajopt
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt.swing import default_clearance

HERE = os.path.dirname(os.path.abspath(__file__))
FREQUENCY, CYCLES, KNOTS, DUTY = 1.5, 2, 20, 0.6
#: example-robot-data's loader name of each registry robot.
ERD_NAMES = {"solo12": "solo12", "go1": "go1", "anymal_c": "anymal_c", "hyq": "hyq"}


def scaled_speed(robot) -> float:
    """``0.3 m/s × L / L_solo12`` [m/s]."""
    return 0.3 * leg_length(robot) / leg_length(models.load("solo12"))


def case_spec(name: str) -> dict:
    """What the Crocoddyl worker needs for one robot."""
    robot = models.load(name)
    v = scaled_speed(robot)
    return {"robot": name, "robot_erd": ERD_NAMES[name], "q0": list(robot.q_nominal),
            "feet": list(robot.foot_frames), "period": 1.0 / FREQUENCY,
            "knots_per_cycle": KNOTS, "duty_factor": DUTY, "speed": v, "speed_new": v * 7 / 6,
            "clearance": default_clearance(leg_length(robot)), "cycles": CYCLES}


def _call(opt, speed, warm) -> dict:
    t0, c0 = time.perf_counter(), time.process_time()
    _, rep = opt.solve(FREQUENCY, (speed, 0.0, 0.0), warm=warm)
    c1, t1 = time.process_time(), time.perf_counter()
    return {"cpu": c1 - c0, "wall": t1 - t0, "ipopt_cpu": rep.solve_cpu_time,
            "iterations": rep.iterations, "warm_start": rep.warm_start}


_OPTIMIZERS: dict = {}


def quadwbc_round(names) -> dict:
    """One cold and one warm (new speed) solve per robot, optimizers built once."""
    out = {}
    for name in names:
        if name not in _OPTIMIZERS:
            t0 = time.perf_counter()
            _OPTIMIZERS[name] = trajopt.TrajectoryOptimizer(name, "trot", CYCLES)
            _OPTIMIZERS[name + ":build"] = time.perf_counter() - t0
        opt = _OPTIMIZERS[name]
        v = scaled_speed(opt.robot)
        cold = _call(opt, v, False)
        warm = _call(opt, v * 7 / 6, True)
        out[name] = {"cold": cold, "warm": warm, "build": _OPTIMIZERS[name + ":build"]}
    return out


def child_round(python: str, args: list[str], tag: str, env_extra=None) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS="1", **(env_extra or {}))
    proc = subprocess.run([python, *args], capture_output=True, text=True, env=env)
    line = [x for x in proc.stdout.splitlines() if x.startswith(tag + " ")]
    if not line:
        raise SystemExit(f"{tag} worker failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-4000:]}")
    return json.loads(line[0][len(tag) + 1:])


def crocoddyl_round(python: str, path: str) -> dict:
    res = child_round(python, [os.path.join(HERE, "crocoddyl_worker.py"), path], "CROCODDYL")
    return {c["robot"]: dict(c, cold=c["cold"][0], warm=c["warm"][0]) for c in res["cases"]}


def _stats(xs) -> tuple[float, float]:
    a = np.asarray(xs, dtype=float)
    return float(np.median(a)), float(np.percentile(a, 99))


def report(names, sides: dict[str, list[dict]], croc: list[dict]) -> None:
    print("| robot | case | solver | median CPU s | p99 | median wall s | iterations "
          "| solve only, CPU s | / Crocoddyl (whole) | / Crocoddyl (solve only) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in names:
        for case in ("cold", "warm"):
            cr = [r[name][case] for r in croc]
            c_tot = [x["cpu"] + x["build_cpu"] for x in cr]
            c_med = _stats(c_tot)[0]
            c_solve = _stats([x["cpu"] for x in cr])[0]
            rows = []
            for label, rounds in sides.items():
                q = [r[name][case] for r in rounds]
                med, p99 = _stats([x["cpu"] for x in q])
                wall = _stats([x["wall"] for x in q])[0]
                its = _stats([x["iterations"] for x in q])[0]
                ip = _stats([x["ipopt_cpu"] for x in q])[0]
                fell = sum(case == "warm" and not x["warm_start"] for x in q)
                tag = f"{label} (cold fallbacks: {fell})" if fell else label
                rows.append(f"| {name} | {case} | {tag} "
                            f"| {med:.3f} | {p99:.3f} | {wall:.3f} | {its:.0f} | {ip:.3f} "
                            f"| {med / c_med:.2f} | {ip / c_solve:.2f} |")
            med, p99 = _stats(c_tot)
            wall = _stats([x["wall"] + x["build_wall"] for x in cr])[0]
            its = _stats([x["iterations"] for x in cr])[0]
            conv = sum(x["converged"] for x in cr)
            rows.append(f"| {name} | {case} | Crocoddyl FDDP ({conv}/{len(cr)} converged) "
                        f"| {med:.3f} | {p99:.3f} | {wall:.3f} | {its:.0f} | {c_solve:.3f} "
                        "| 1 | 1 |")
            print("\n".join(rows))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--crocoddyl-python", default=".venv-crocoddyl/bin/python")
    ap.add_argument("--baseline-python", default=None,
                    help="another interpreter with quadwbc installed (e.g. main's), run as "
                         "a child in the same rounds")
    ap.add_argument("--robots", default="solo12,go1,anymal_c,hyq")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--maxiter", type=int, default=100, help="FDDP's iteration cap")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    names = a.robots.split(",")
    if a.worker:  # one quadwbc round in this interpreter (the baseline child)
        res = {}
        for _ in range(a.rounds):
            res = quadwbc_round(names)
        print("QUADWBC " + json.dumps(res), flush=True)
        return 0
    print(f"load average at start: {os.getloadavg()}")
    tmp = tempfile.mkdtemp(prefix="ocp_vs_crocoddyl_")
    path = os.path.join(tmp, "cases.json")
    with open(path, "w") as f:
        json.dump({"repeats": 1, "maxiter": a.maxiter, "cases": [case_spec(n) for n in names]},
                  f)
    quadwbc_round(names)  # build the optimizers (and warm the code cache) outside the rounds
    sides: dict[str, list[dict]] = {"quadwbc": []}
    if a.baseline_python:
        sides["quadwbc baseline"] = []
    croc = []
    for _ in range(a.rounds):
        sides["quadwbc"].append(quadwbc_round(names))
        if a.baseline_python:
            # two rounds in the child: the first builds its optimizers, the second is kept
            sides["quadwbc baseline"].append(child_round(
                a.baseline_python, ["-P", os.path.abspath(__file__), "--worker", "--rounds",
                                    "2", "--robots", a.robots], "QUADWBC"))
        croc.append(crocoddyl_round(a.crocoddyl_python, path))
    speeds = ", ".join(f"{n} {scaled_speed(models.load(n)):.3f}" for n in names)
    print(f"\ntrot {FREQUENCY} Hz, {CYCLES} cycles, {KNOTS} knots per cycle, duty {DUTY}; "
          f"{a.rounds} alternated rounds; speeds {speeds} m/s (warm: 7/6 of it)")
    report(names, sides, croc)
    for name in names:
        c = croc[-1][name]
        print(f"{name}: Crocoddyl {c['cold']['knots']} "
              f"knots, CoM travel {c['com_travel']:.3f} m (commanded "
              f"{CYCLES * scaled_speed(models.load(name)) / FREQUENCY:.3f} m)")
    print(f"\nload average at end: {os.getloadavg()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
