"""WBC tick time on a closed-chain robot (fivebar12) next to a tree robot (solo12).

Usage: .venv/bin/python benchmarks/wbc_closure_tick.py [--duration 3] [--rounds 3]

For each robot a closed-loop trot (heuristic reference, 1.5 Hz, hard ground, 1 kHz
control) records the readings of every tick; a fresh ``WholeBodyController`` then
replays them in order (warm starts see the real tick-to-tick changes) and each tick
(readings -> torques, QP included) is timed. Reported: QP size, median and p99 tick,
the QP solve (the controller's own diagnostic), the loop-closure terms
(``wbc.closure_terms.ClosureTerms.update``, timed alone on the same states), and the
ratio to solo12 measured in the same run.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
import pinocchio as pin

from quadwbc import (
    models,
    sim,
    wbc,
)
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import HeuristicOptions, generate

SPEED = {"solo12": 0.3, "fivebar12": 0.1}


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


def measure(name: str, duration: float, rounds: int) -> dict:
    robot = models.load(name)
    ref = generate(robot, GaitSchedule.named("trot", 1.5), speed=(SPEED[name], 0.0, 0.0),
                   duration=duration + 1.0, dt=0.005,
                   options=HeuristicOptions(stand_time=0.5, ramp_time=0.5))
    rec = Recorder(wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=ref))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = sim.Simulator(robot, surface="hard", physics_dt=5e-4)
    s.reset(ref.q[0], ref.v[0])
    sim.run(s, rec, duration, 1e-3, progress=False)
    ticks, qp, closure = [], [], []
    for _ in range(rounds):
        c = wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=ref)
        for t, r in rec.ticks:
            t0 = time.perf_counter()
            c(t, r)
            ticks.append(time.perf_counter() - t0)
            qp.append(c.diagnostics()["qp_solve_time_us"] * 1e-6)
        if c.state.closure is not None:
            st = c.state
            for _, r in rec.ticks:
                q, v = r.ground_truth.q, r.ground_truth.v
                pin.computeAllTerms(st.model, st.data, q, v)
                pin.updateFramePlacements(st.model, st.data)
                t0 = time.perf_counter()
                st.closure.update(st.data, v)
                closure.append(time.perf_counter() - t0)
    p = c.builder.problem
    us = 1e6
    return {"robot": name, "n": p.n, "n_eq": p.n_eq, "n_in": p.n_in,
            "median": np.median(ticks) * us, "p99": np.percentile(ticks, 99) * us,
            "qp": np.median(qp) * us,
            "closure": np.median(closure) * us if closure else 0.0,
            "fallbacks": c.diagnostics()["fallback_count"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    rows = [measure(n, args.duration, args.rounds) for n in ("solo12", "fivebar12")]
    base = rows[0]["median"]
    print(f"WBC tick replay, {args.duration:g} s trot x {args.rounds} rounds "
          f"(median / p99 per tick, µs)")
    print(f"{'robot':<10}{'n':>4}{'n_eq':>6}{'n_in':>6}{'median':>9}{'p99':>9}{'QP':>8}"
          f"{'closure':>9}{'ratio':>7}")
    for r in rows:
        print(f"{r['robot']:<10}{r['n']:>4}{r['n_eq']:>6}{r['n_in']:>6}{r['median']:>9.0f}"
              f"{r['p99']:>9.0f}{r['qp']:>8.0f}{r['closure']:>9.0f}"
              f"{r['median'] / base:>7.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
