"""Time per WBC tick (readings -> torques, QP included) and the same QPs on other solvers.

Usage: .venv/bin/python benchmarks/wbc_tick.py [--robot solo12] [--duration 3]
       [--loop-duration 10] [--rounds 3]

1. A closed-loop trot (heuristic reference, 1.5 Hz, 0.3 m/s scaled with leg length, hard
   ground, 1 kHz control, 0.5 ms physics) records the readings of every tick.
2. Replay: a fresh ``WholeBodyController`` is called on the recorded readings in order
   (so warm starts see the real tick-to-tick changes); per-tick wall time, median and
   p99, with a breakdown (QP solve from the controller's own diagnostic).
3. The QP of every replayed tick is solved again by each qpsolvers backend (one-shot,
   as qpsolvers does) and by a tight reference (ProxQP cold, eps_abs = 1e-11): solve
   time side by side and the largest / p99 foot-force difference to the tight answer.
4. The closed loop's real-time factor (simulated s per wall s) with the WBC, and with
   the RNEA-PD baseline (wbc.baseline) in the same simulator as the peer.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings

# benchmarks/trajopt.py would shadow the trajopt package: drop this directory from the path.
sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(
    os.path.abspath(__file__))]

import numpy as np  # noqa: E402

import models  # noqa: E402
import sim  # noqa: E402
import wbc  # noqa: E402
from models.kinematics import leg_length  # noqa: E402
from trajopt.gait import GaitSchedule  # noqa: E402
from trajopt.heuristic import generate  # noqa: E402
from wbc.solvers import ProxSuiteBackend, make_backend  # noqa: E402


class Recorder:
    """Wrap a controller and keep (t, readings) of every tick."""

    def __init__(self, inner):
        self.inner, self.ticks = inner, []

    def reset(self):
        self.inner.reset()

    def __call__(self, t, readings):
        self.ticks.append((t, readings))
        return self.inner(t, readings)

    def diagnostics(self):
        return self.inner.diagnostics()


def physics_dt(robot):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bound = sim.Simulator(robot, surface="hard", physics_dt=1e-5).stability_dt
    return 1e-3 / np.ceil(1e-3 / min(5e-4, 0.9 * bound))


def closed_loop(robot, ref, controller, duration):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt(robot))
    s.reset(ref.q[0], ref.v[0])
    t0 = time.perf_counter()
    log = sim.run(s, controller, duration, 1e-3, progress=False)
    return log, duration / (time.perf_counter() - t0)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", default="solo12")
    ap.add_argument("--duration", type=float, default=3.0, help="recorded trot [s]")
    ap.add_argument("--loop-duration", type=float, default=10.0, help="real-time run [s]")
    ap.add_argument("--rounds", type=int, default=3, help="replays (medians over all)")
    args = ap.parse_args()
    robot = models.load(args.robot)
    speed = 0.3 * leg_length(robot) / leg_length(models.load("solo12"))
    ref = generate(robot, GaitSchedule.named("trot", 1.5), speed=(speed, 0.0, 0.0), dt=0.005)
    cfg = wbc.WBCConfig()

    rec = Recorder(wbc.WholeBodyController(robot, cfg, reference=ref))
    closed_loop(robot, ref, rec, args.duration)
    ticks = rec.ticks

    # -- 2. replay: per-tick time, readings -> Command
    times, solve, problems = [], [], []
    for r in range(args.rounds):
        c = wbc.WholeBodyController(robot, cfg, reference=ref)
        c.reset()
        for t, readings in ticks:
            t0 = time.perf_counter()
            c(t, readings)
            times.append(time.perf_counter() - t0)
            solve.append(c.diagnostics()["qp_solve_time_us"])
            if r == 0:
                problems.append(c.builder.problem.copy())
    times = np.array(times) * 1e6
    solve = np.array(solve)
    n_ticks = len(ticks)
    d = c.diagnostics()
    print(f"{args.robot} trot, {n_ticks} ticks x {args.rounds} replays; QP {problems[0].n} "
          f"variables, {problems[0].n_eq} equalities, {problems[0].n_in} inequalities; "
          f"fallbacks {d['fallback_count']:.0f}, warm re-solves {d['qp_cold_retries']:.0f}")
    print()
    print("| per tick | median µs | p99 µs |")
    print("|---|---|---|")
    print(f"| WholeBodyController.__call__ (readings -> torques) | {np.median(times):.1f} | "
          f"{np.percentile(times, 99):.1f} |")
    print(f"| of which the ProxQP update + solve | {np.median(solve):.1f} | "
          f"{np.percentile(solve, 99):.1f} |")
    print(f"| the rest (state, reference sample, build, RNEA, diagnostics) | "
          f"{np.median(times - solve):.1f} | {np.percentile(times - solve, 99):.1f} |")
    print()

    # -- 3. the same QPs on every backend vs a tight solution
    tight = []
    for p in problems:
        s = ProxSuiteBackend(eps_abs=1e-11, max_iter=100000, warm_start=False,
                             eps_infeasible=1e-16).solve(p)
        tight.append(s.x[p.layout.forces] if s.found else None)
    ok = [k for k, x in enumerate(tight) if x is not None]
    backends = [("proxsuite (wbc: persistent, warm, eps 1e-7)", make_backend("proxsuite"))]
    backends += [(f"qpsolvers {n}", make_backend(n))
                 for n in ("proxqp", "osqp", "daqp", "quadprog")]
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for label, b in backends:
            ts, err, fails = [], [], 0
            for k in ok:
                s = b.solve(problems[k])
                ts.append(s.solve_time * 1e6)
                if not s.found:
                    fails += 1
                    continue
                err.append(np.max(np.abs(s.x[problems[k].layout.forces] - tight[k])))
            err = np.array(err) if err else np.array([np.nan])
            rows.append((label, np.median(ts), np.percentile(ts, 99), err.max(),
                         np.percentile(err, 99), fails))
    base = rows[0][1]
    print(f"same {len(ok)} QPs (tight reference: ProxQP cold, eps_abs 1e-11); force error = "
          f"max over feet and axes of |f - f_tight| [N], robot weight "
          f"{robot.mass * 9.81:.1f} N")
    print()
    print("| backend | median µs | p99 µs | time / wbc backend | force error max [N] | "
          "p99 [N] | failed |")
    print("|---|---|---|---|---|---|---|")
    for label, med, p99, emax, e99, fails in rows:
        print(f"| {label} | {med:.1f} | {p99:.1f} | {med / base:.2f}x | {emax:.2e} | "
              f"{e99:.2e} | {fails} |")
    print()

    # -- 4. real-time factor of the closed loop, WBC vs the RNEA-PD baseline
    from wbc.baseline import RneaPdController

    _, rt_wbc = closed_loop(robot, ref, wbc.WholeBodyController(robot, cfg, reference=ref),
                            args.loop_duration)
    _, rt_pd = closed_loop(robot, ref, RneaPdController(robot, ref), args.loop_duration)
    print(f"closed loop, {args.loop_duration:g} s trot, 1 kHz control, physics_dt "
          f"{physics_dt(robot) * 1e3:g} ms: real-time factor WBC {rt_wbc:.2f}x, "
          f"RNEA-PD baseline {rt_pd:.2f}x (WBC / baseline = {rt_wbc / rt_pd:.2f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
