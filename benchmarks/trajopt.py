"""Speed of trajopt.solve for solo12, 2 trot cycles at 1.5 Hz (build, cold, warm).

Rows: the kinodynamic problem (centroidal dynamics + full symbolic kinematics, RNEA
torque limits) with its per-knot functions compiled by gcc — built once with an empty
code cache (``build`` then includes compiling) and once more from the cache (the
solves use that one) —, the same problem in CasADi's virtual machine
(``codegen=False``), the single-rigid-body (SRBD) problem, and the peer measured in the
same run. The default rows solve the one-cycle problem and repeat it (what
``TrajectoryOptimizer`` does for a 2-cycle request); the "2-cycle NLP" rows
(``one_cycle=False``) solve the 40-interval problem itself. The peer: a minimal
single-rigid-body trot written the quick way with CasADi Opti (40 knots, fixed
Raibert footholds, friction pyramid, expanded to SX, IPOPT/MUMPS) — the "quick SRBD
probe". TOWR's published figure (< 100 ms per trot cycle, C++/ifopt, not
installed here) is quoted for context only.

Usage: ``.venv/bin/python -P benchmarks/trajopt.py [--repeats 3]``. Prints two tables
of medians: IPOPT's own CPU time (``SolverReport.solve_cpu_time``) and the CPU time of
the whole ``TrajectoryOptimizer.solve`` call (checks, initial guess, IPOPT, violation,
IK and labelling — what a user pays; the targets are judged on it). The machine is
shared, so CPU is the fairer measure; the load average is printed at start and end.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from quadwbc import (
    models,
    trajopt,
)
from quadwbc.trajopt.ocp import KinodynamicSettings

FREQ, CYCLES, SPEED = 1.5, 2, (0.3, 0.0, 0.0)


def _cpu() -> float:
    """CPU seconds of this process and its finished children (gcc)."""
    ch = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + ch.ru_utime + ch.ru_stime


def _timed(fn):
    t0, c0 = time.perf_counter(), _cpu()
    out = fn()
    return out, time.perf_counter() - t0, _cpu() - c0


@dataclass(frozen=True)
class Call:
    """One ``TrajectoryOptimizer.solve`` call: IPOPT's share and the whole call.

    Attributes:
        ipopt_cpu: CPU seconds inside IPOPT (``SolverReport.solve_cpu_time``).
        ipopt_wall: Wall seconds inside IPOPT (``SolverReport.solve_time``).
        call_cpu: CPU seconds of the whole call (``time.process_time``): checks,
            initial guess (heuristic generator when cold), IPOPT, violation check,
            the Reference's IK and torque labelling — what a user pays.
        call_wall: Wall seconds of the whole call.
        iterations: IPOPT iterations.
        warm_start: Whether the report says IPOPT started warm.
    """

    ipopt_cpu: float
    ipopt_wall: float
    call_cpu: float
    call_wall: float
    iterations: int
    warm_start: bool


def _call(opt, speed, **kw) -> Call:
    t0, c0 = time.perf_counter(), time.process_time()
    _, rep = opt.solve(FREQ, speed, **kw)
    c1, t1 = time.process_time(), time.perf_counter()
    return Call(rep.solve_cpu_time, rep.solve_time, c1 - c0, t1 - t0, rep.iterations,
                rep.warm_start)


def opti_probe(robot, knots: int = 40):
    """The peer: a quick SRBD trot with casadi.Opti (returns build, solve wall/CPU, iters)."""
    m, g = robot.mass, 9.81
    T = CYCLES / FREQ
    dt = T / knots
    gait = trajopt.GaitSchedule.named("trot", FREQ)
    stance = np.array([gait.in_stance(k * dt) for k in range(knots)])
    hips = models.kinematics.hip_positions_in_base(robot)
    h = robot.q_nominal[2]
    I = np.diag([0.02, 0.05, 0.06]) * m / 2.5

    def build():
        opti = ca.Opti()
        c = opti.variable(3, knots + 1)
        cd = opti.variable(3, knots + 1)
        th = opti.variable(3, knots + 1)
        w = opti.variable(3, knots + 1)
        F = [opti.variable(3, 4) for _ in range(knots)]
        cost = 0
        for k in range(knots):
            fsum = ca.sum2(F[k])
            tau = 0
            for i in range(4):
                # Raibert foothold: under the hip at mid-stance.
                p = ca.DM([hips[i, 0] + SPEED[0] * dt * k, hips[i, 1], 0.0])
                if stance[k, i]:
                    f = F[k][:, i]
                    opti.subject_to([f[2] >= 0, f[2] <= 2 * m * g,
                                     f[0] <= 0.42 * f[2], -f[0] <= 0.42 * f[2],
                                     f[1] <= 0.42 * f[2], -f[1] <= 0.42 * f[2]])
                    tau += ca.cross(p - c[:, k], f)
                else:
                    opti.subject_to(F[k][:, i] == 0)
            opti.subject_to(cd[:, k + 1] == cd[:, k] + dt * (fsum / m + ca.DM([0, 0, -g])))
            opti.subject_to(c[:, k + 1] == c[:, k] + dt * cd[:, k + 1])
            opti.subject_to(w[:, k + 1] == w[:, k] + dt * (ca.DM(np.linalg.inv(I)) @ tau))
            opti.subject_to(th[:, k + 1] == th[:, k] + dt * w[:, k + 1])
            cost += ca.sumsqr(cd[:2, k] - ca.DM(SPEED[:2])) + 1e-4 * ca.sumsqr(F[k])
            cost += ca.sumsqr(th[:2, k]) + (c[2, k] - h) ** 2
        opti.subject_to(c[:, 0] == ca.DM([0, 0, h]))
        opti.subject_to([cd[:, knots] == cd[:, 0], th[:, knots] == th[:, 0],
                         w[:, knots] == w[:, 0], c[2, knots] == c[2, 0]])
        opti.minimize(cost)
        opti.set_initial(c[2, :], h)
        opti.set_initial(cd[0, :], SPEED[0])
        opti.solver("ipopt", {"expand": True, "print_time": False},
                    {"print_level": 0, "linear_solver": "mumps", "sb": "yes"})
        return opti

    opti, tb, cb = _timed(build)
    sol, ts, cs = _timed(opti.solve)
    return tb, ts, cs, int(sol.stats()["iter_count"])


def main() -> None:
    """Measure and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    load0 = os.getloadavg()
    robot = models.load("solo12")
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        os.environ["QUADWBC_CACHE"] = cache  # empty: the first build compiles
        _, tb0, cb0 = _timed(lambda: trajopt.TrajectoryOptimizer(robot, "trot", CYCLES,
                                                                 one_cycle=False))
        vm = replace(KinodynamicSettings(), codegen=False)
        cases = [("kinodynamic", "kinodynamic", None, (tb0, cb0), True),
                 ("kinodynamic, 2-cycle NLP", "kinodynamic", None, None, False),
                 ("kinodynamic, VM", "kinodynamic", vm, None, True),
                 ("srbd", "srbd", None, None, True),
                 ("srbd, 2-cycle NLP", "srbd", None, None, False)]
        for label, mode, settings, first, one in cases:
            opt, tb, cb = _timed(lambda m=mode, s=settings, o=one: trajopt.TrajectoryOptimizer(
                robot, "trot", CYCLES, mode=m, settings=s, one_cycle=o))
            cold, warm_same, warm_new = [], [], []
            for _ in range(args.repeats):
                cold.append(_call(opt, SPEED, warm=False))
                warm_same.append(_call(opt, SPEED))
                warm_new.append(_call(opt, (0.35, 0.0, 0.0)))
                opt.solve(FREQ, SPEED)  # back to the first solution for the next repeat
            rows.append((label, first, (tb, cb), cold, warm_same, warm_new))
        del os.environ["QUADWBC_CACHE"]
    probes = [opti_probe(robot) for _ in range(args.repeats)]

    def med(xs):
        return statistics.median(xs)

    load = os.getloadavg()
    print(f"solo12, trot {FREQ} Hz, {CYCLES} cycles, speed {SPEED[0]} m/s; medians of "
          f"{args.repeats}; load average (1 min) {load0[0]:.1f} at start, {load[0]:.1f} at end "
          f"({load[1]:.1f} / {load[2]:.1f} over 5 / 15 min) on {os.cpu_count()} cores")
    head = (f"{'problem':<26}{'build s (CPU)':>15}{'cold wall s':>13}{'cold CPU s':>12}"
            f"{'iters':>7}{'warm CPU s':>12}{'iters':>7}{'warm new CPU s':>16}{'iters':>7}")
    print("IPOPT only (SolverReport.solve_time / solve_cpu_time):")
    print(head)
    print("-" * len(head))
    probe_cpu = med([p[2] for p in probes])
    for label, first, (tb, cb), cold, ws, wn in rows:
        if first is not None:
            print(f"{label + ', compiling':<26}{f'{first[0]:.2f} ({first[1]:.1f})':>15}")
        print(f"{label:<26}{f'{tb:.2f} ({cb:.2f})':>15}"
              f"{med([r.ipopt_wall for r in cold]):>13.3f}"
              f"{med([r.ipopt_cpu for r in cold]):>12.3f}"
              f"{med([r.iterations for r in cold]):>7.0f}"
              f"{med([r.ipopt_cpu for r in ws]):>12.3f}"
              f"{med([r.iterations for r in ws]):>7.0f}"
              f"{med([r.ipopt_cpu for r in wn]):>16.3f}"
              f"{med([r.iterations for r in wn]):>7.0f}")
    pb = med([p[0] for p in probes])
    print(f"{'peer: Opti SRBD probe':<26}{f'{pb:.2f}':>15}"
          f"{med([p[1] for p in probes]):>13.3f}{probe_cpu:>12.3f}"
          f"{med([p[3] for p in probes]):>7.0f}")
    print()
    print("whole TrajectoryOptimizer.solve call, CPU s (process_time; what a user pays):")
    head2 = (f"{'problem':<26}{'cold wall':>10}{'cold':>10}{'warm':>10}{'warm new':>10}"
             f"{'cold-IPOPT':>12}{'new-IPOPT':>11}")
    print(head2)
    print("-" * len(head2))
    for label, _first, _b, cold, ws, wn in rows:
        cc, cw, cn = (med([r.call_cpu for r in x]) for x in (cold, ws, wn))
        print(f"{label:<26}{med([r.call_wall for r in cold]):>10.3f}"
              f"{cc:>10.3f}{cw:>10.3f}{cn:>10.3f}"
              f"{cc - med([r.ipopt_cpu for r in cold]):>12.3f}"
              f"{cn - med([r.ipopt_cpu for r in wn]):>11.3f}")
    print()
    for label, _first, _b, cold, _ws, wn in rows:
        c = med([r.call_cpu for r in cold])
        print(f"{label}: whole-call CPU cold / peer cold = {c / probe_cpu:.1f}x; warm (new "
              f"speed) = {med([r.call_cpu for r in wn]) / probe_cpu:.1f}x the peer's cold "
              f"solve (IPOPT only: {med([r.ipopt_cpu for r in cold]) / probe_cpu:.1f}x, "
              f"{med([r.ipopt_cpu for r in wn]) / probe_cpu:.1f}x)")
    if any(not r.warm_start for *_x, ws, wn in rows for r in ws + wn):
        print("note: some warm re-solves fell back to a cold solve (counted in full)")
    print("targets: kinodynamic cold <= 0.5 s, warm <= 0.1 s; SRBD cold <= 0.05 s. "
          "TOWR (not run here) claims < 0.1 s per trot cycle.")


if __name__ == "__main__":
    main()
