"""The Crocoddyl side of ``benchmarks/peers/ocp_vs_crocoddyl.py``; runs in the Crocoddyl venv.

Usage (by the driver): .venv-crocoddyl/bin/python benchmarks/peers/crocoddyl_worker.py CASES.json

For every case of the JSON file (robot, nominal configuration, foot frames, trot period,
speed, a second speed, clearance, knots), builds Crocoddyl's own quadruped trot
(``crocoddyl.utils.quadruped.SimpleQuadrupedalGaitProblem.createTrottingProblem``,
Mastalli et al. 2020: contact forward dynamics, Euler steps, a foot-switch impulse at every
touchdown, CoM and swing-foot tracking, friction-cone and state-bound penalties) with
the matched timing — ``stepKnots`` swing knots and ``supportKnots`` four-foot knots per
half cycle, ``timeStep`` = period / knots per cycle — and ``stepLength`` = speed ×
period (every step full: ``firstStep`` off, so the CoM moves one step length per cycle;
the cycles are concatenated, each built from the nominal pose moved by the step
length), and solves it with FDDP from the examples' start (the nominal state at every
knot, quasi-static controls). "warm": the problem of the second speed, started from the
previous solution (``xs``, ``us``). Each solve and each problem build is timed (wall
and CPU of this process). Prints one JSON line.
"""

import json
import sys
import time

import crocoddyl
import example_robot_data
import numpy as np
import pinocchio as pin
from crocoddyl.utils.quadruped import SimpleQuadrupedalGaitProblem


def trot_problem(model, feet, x0, step_length, step_height, dt, step_knots, support_knots,
                 cycles):
    """``cycles`` trot cycles of Crocoddyl's gait problem, one after the other."""
    running, terminal = [], None
    for c in range(cycles):
        gait = SimpleQuadrupedalGaitProblem(model, *feet)
        gait.firstStep = False  # every step a full step length
        xc = x0.copy()
        xc[0] += c * step_length
        p = gait.createTrottingProblem(xc, step_length, step_height, dt, step_knots,
                                       support_knots)
        running += list(p.runningModels)
        terminal = p.terminalModel
    return crocoddyl.ShootingProblem(x0, running, terminal)


def timed(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t0, time.process_time() - c0


def run_case(case: dict, repeats: int, maxiter: int) -> dict:
    model = example_robot_data.load(case["robot_erd"]).model
    q0 = np.asarray(case["q0"], dtype=float)
    if q0.size != model.nq:
        raise SystemExit(f"{case['robot']}: nq {model.nq} here, {q0.size} in the driver")
    model.referenceConfigurations["standing"] = q0.copy()
    x0 = np.concatenate([q0, np.zeros(model.nv)])
    period, kpc, duty = case["period"], case["knots_per_cycle"], case["duty_factor"]
    step_knots = int(round((1.0 - duty) * kpc))
    support_knots = kpc // 2 - step_knots
    dt = period / kpc
    out = {"robot": case["robot"], "step_knots": step_knots, "support_knots": support_knots,
           "dt": dt, "cold": [], "warm": []}

    def build(speed):
        return trot_problem(model, case["feet"], x0, speed * period, case["clearance"], dt,
                            step_knots, support_knots, case["cycles"])

    for _ in range(repeats):
        problem, tb, cb = timed(lambda: build(case["speed"]))
        solver = crocoddyl.SolverFDDP(problem)
        xs = [x0] * (problem.T + 1)
        us = problem.quasiStatic([x0] * problem.T)
        ok, ts, cs = timed(lambda s=solver, xs=xs, us=us: s.solve(xs, us, maxiter, False))
        out["cold"].append({"build_wall": tb, "build_cpu": cb, "wall": ts, "cpu": cs,
                            "iterations": int(solver.iter), "converged": bool(ok),
                            "cost": float(solver.cost), "knots": int(problem.T)})
        xs_prev, us_prev = list(solver.xs), list(solver.us)
        problem2, tb, cb = timed(lambda: build(case["speed_new"]))
        solver2 = crocoddyl.SolverFDDP(problem2)
        ok, ts, cs = timed(lambda s=solver2, xs=xs_prev, us=us_prev: s.solve(xs, us, maxiter,
                                                                             False))
        out["warm"].append({"build_wall": tb, "build_cpu": cb, "wall": ts, "cpu": cs,
                            "iterations": int(solver2.iter), "converged": bool(ok),
                            "cost": float(solver2.cost)})
        # the distance travelled by the CoM over the horizon (a check of the matched speed)
        data = model.createData()
        c_first = pin.centerOfMass(model, data, np.asarray(solver.xs[0][:model.nq]))
        c_last = pin.centerOfMass(model, data, np.asarray(solver.xs[-1][:model.nq]))
        out["com_travel"] = float(c_last[0] - c_first[0])
    return out


def main():
    with open(sys.argv[1]) as f:
        spec = json.load(f)
    res = [run_case(c, spec["repeats"], spec["maxiter"]) for c in spec["cases"]]
    print("CROCODDYL " + json.dumps({"cases": res, "version": crocoddyl.__version__}),
          flush=True)


if __name__ == "__main__":
    main()
