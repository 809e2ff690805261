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
   Also the tick split into its phases (``WholeBodyController.update_state``,
   ``sample_reference``, ``update_contacts``, ``build``, ``solve``, ``torques``: the
   methods ``__call__`` calls in order), each timed on the same replayed ticks.
4. The closed loop's real-time factor (simulated s per wall s, and per CPU s of this
   process, which other jobs on the machine disturb less) with the WBC, with the RNEA-PD
   baseline (wbc.RneaPdController) in the same simulator as the peer, and with the WBC's own
   recorded commands replayed open loop (no controller: the same trajectory, so its
   time is the floor set by physics, sensors and logging).

The load average (``os.getloadavg``) is printed at the start and the end.
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np

from quadwbc import (
    models,
    sim,
    wbc,
)
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import generate
from quadwbc.wbc.solvers import ProxSuiteBackend, make_backend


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


class Replay:
    """Return recorded commands in order (an open-loop peer: no controller work)."""

    def __init__(self, commands):
        self.commands, self.k = commands, 0

    def reset(self):
        self.k = 0

    def __call__(self, t, readings):
        self.k += 1
        return self.commands[self.k - 1]


class CommandRecorder:
    """Keep every command of a controller (forwarding its fast diagnostics)."""

    def __init__(self, inner):
        self.inner, self.commands = inner, []

    def reset(self):
        self.inner.reset()

    def __call__(self, t, readings):
        cmd = self.inner(t, readings)
        self.commands.append(cmd)
        return cmd

    def diagnostics(self):
        return self.inner.diagnostics()

    def diagnostics_into(self, row):
        self.inner.diagnostics_into(row)


def closed_loop(robot, ref, controller, duration):
    """Run; returns (log, real-time factor per wall second, per CPU second)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt(robot))
    s.reset(ref.q[0], ref.v[0])
    t0, c0 = time.perf_counter(), time.process_time()
    log = sim.run(s, controller, duration, 1e-3, progress=False)
    return (log, duration / (time.perf_counter() - t0), duration / (time.process_time() - c0))


def tick_parts(c, ticks):
    """Time the phases of ``WholeBodyController.__call__``, in its order, per tick [µs].

    Returns ``(parts, held)``: the phase times of the ticks that produced torques, and
    the number of ticks skipped because ``__call__`` would hold the last command
    (readings not finite, no QP answer or non-finite torques).
    """
    parts = {k: [] for k in ("update_state (finite check, Pinocchio terms, foot Jacobians, "
                             "J̇v)", "sample_reference", "update_contacts (contact blend)",
                             "build (tasks, constraints, Hessian)",
                             "solve (QP update + solve, fallback)", "torques (RNEA + clip)")}
    keys = list(parts)
    pc = time.perf_counter
    held = 0
    c.reset()
    for t, r in ticks:
        t0 = pc()
        if not c.update_state(r):
            held += 1
            continue
        t1 = pc()
        c.sample_reference(t)
        t2 = pc()
        c.update_contacts(t)
        t3 = pc()
        p = c.build()
        t4 = pc()
        sol, _, _ = c.solve(p)
        t5 = pc()
        if sol is None or c.torques(sol) is None:  # HELD: no phase times for this tick
            held += 1
            continue
        t6 = pc()
        for k, a, b in zip(keys, (t0, t1, t2, t3, t4, t5), (t1, t2, t3, t4, t5, t6)):
            parts[k].append((b - a) * 1e6)
    return {k: np.array(v) for k, v in parts.items()}, held


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", default="solo12")
    ap.add_argument("--duration", type=float, default=3.0, help="recorded trot [s]")
    ap.add_argument("--loop-duration", type=float, default=10.0, help="real-time run [s]")
    ap.add_argument("--rounds", type=int, default=3, help="replays (medians over all)")
    args = ap.parse_args()
    load0 = os.getloadavg()
    print(f"load average at start: {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f} (1/5/15 min)")
    robot = models.load(args.robot)
    speed = 0.3 * leg_length(robot) / leg_length(models.load("solo12"))
    ref = generate(robot, GaitSchedule.named("trot", 1.5), speed=(speed, 0.0, 0.0), dt=0.005)
    cfg = wbc.WBCConfig()

    rec = Recorder(wbc.WholeBodyController(robot, cfg, reference=ref))
    closed_loop(robot, ref, rec, args.duration)
    ticks = rec.ticks

    # -- 2. replay: per-tick time, readings -> Command
    times, solve, problems = [], [], []
    i_solve = wbc.DIAGNOSTIC_KEYS.index("qp_solve_time_us")
    row = np.zeros(len(wbc.DIAGNOSTIC_KEYS))
    parts = None
    resets = rebuilds = held = 0
    for r in range(args.rounds):
        c = wbc.WholeBodyController(robot, cfg, reference=ref)
        c.reset()
        for t, readings in ticks:
            t0 = time.perf_counter()
            c(t, readings)
            times.append(time.perf_counter() - t0)
            c.diagnostics_into(row)
            solve.append(row[i_solve])
            if r == 0:
                problems.append(c.builder.problem.copy())
        resets += c.backend.mu_resets
        rebuilds += c.backend.rebuilds
        d = c.diagnostics()
        p, h = tick_parts(wbc.WholeBodyController(robot, cfg, reference=ref), ticks)
        held += h
        parts = p if parts is None else {k: np.concatenate([parts[k], p[k]]) for k in p}
    times = np.array(times) * 1e6
    solve = np.array(solve)
    n_ticks = len(ticks)
    print(f"{args.robot} trot, {n_ticks} ticks x {args.rounds} replays; QP {problems[0].n} "
          f"variables, {problems[0].n_eq} equalities, {problems[0].n_in} inequalities; "
          f"per replay: fallbacks {d['fallback_count']:.0f}, warm re-solves "
          f"{d['qp_cold_retries']:.0f} (of which solver rebuilds {rebuilds / args.rounds:.0f}), "
          f"proximal-parameter resets {resets / args.rounds:.0f}")
    print()
    print("| per tick | median µs | mean µs | p99 µs |")
    print("|---|---|---|---|")
    print(f"| WholeBodyController.__call__ (readings -> torques) | {np.median(times):.1f} | "
          f"{times.mean():.1f} | {np.percentile(times, 99):.1f} |")
    print(f"| of which the ProxQP update + solve | {np.median(solve):.1f} | {solve.mean():.1f} | "
          f"{np.percentile(solve, 99):.1f} |")
    print(f"| the rest (state, reference sample, build, RNEA, diagnostics) | "
          f"{np.median(times - solve):.1f} | {(times - solve).mean():.1f} | "
          f"{np.percentile(times - solve, 99):.1f} |")
    print()
    print("the phases, timed separately on the same ticks (medians do not add up exactly; "
          f"{held} held ticks skipped):")
    print()
    print("| phase | median µs | mean µs |")
    print("|---|---|---|")
    for k, v in parts.items():
        print(f"| {k} | {np.median(v):.1f} | {v.mean():.1f} |")
    total = sum(np.median(v) for v in parts.values())
    print(f"| sum of the medians (the rest of __call__: diagnostics, "
          f"Command) | {total:.1f} | |")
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
    rows = []
    for _ in range(2):
        rec_cmd = CommandRecorder(wbc.WholeBodyController(robot, cfg, reference=ref))
        _, rt_wbc, cpu_wbc = closed_loop(robot, ref, rec_cmd, args.loop_duration)
        _, rt_pd, cpu_pd = closed_loop(robot, ref, wbc.RneaPdController(robot, ref),
                                       args.loop_duration)
        _, rt_open, cpu_open = closed_loop(robot, ref, Replay(rec_cmd.commands),
                                           args.loop_duration)
        rows.append((rt_wbc, cpu_wbc, rt_pd, cpu_pd, rt_open, cpu_open))
    n = args.loop_duration / 1e-3
    print(f"closed loop, {args.loop_duration:g} s trot, 1 kHz control, physics_dt "
          f"{physics_dt(robot) * 1e3:g} ms, sim.run with logging, two passes:")
    print()
    print("| controller | real-time factor (wall) | per CPU s | CPU µs per tick | "
          "vs RNEA-PD (wall) |")
    print("|---|---|---|---|---|")
    for label, i in (("WholeBodyController", 0), ("RNEA-PD baseline (peer)", 2),
                     ("none: WBC commands replayed (physics, sensors, log)", 4)):
        print(f"| {label} | " + " / ".join(f"{r[i]:.2f}x" for r in rows) + " | "
              + " / ".join(f"{r[i + 1]:.2f}x" for r in rows) + " | "
              + " / ".join(f"{1e6 * args.loop_duration / r[i + 1] / n:.0f}" for r in rows)
              + " | " + " / ".join(f"{r[i] / r[2]:.2f}" for r in rows) + " |")
    load1 = os.getloadavg()
    print()
    print(f"load average at the end: {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
