"""Cost of the solid step faces: ``Simulator.advance`` per step on flat ground, on the
height-function steps (``Steps(solid=False)``) and on the solid steps (the default).

solo12 stands under a joint PD posture hold with its front feet on a 4 cm tread 1 mm past
the riser (the solid scan visits the neighbouring column every evaluation) and its hind
feet on the floor; physics_dt = 0.5 ms, single thread. Interleaved rounds (flat, height,
solid, flat, ...), per-step µs of each round; the table gives the median and p99 over
rounds and the ratio of the medians to flat ground in the same run.

Usage: ``.venv/bin/python benchmarks/solid_steps.py [--steps 20000] [--rounds 10]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from quadwbc import models, sim
from quadwbc.models import Command


def _simulator(robot, terrain):
    s = sim.Simulator(robot, terrain=terrain)
    s.set_command(Command(tau=np.zeros(robot.nj), q_des=robot.q_nominal[7:].copy(),
                          v_des=np.zeros(robot.nj), kp=np.full(robot.nj, 5.0),
                          kd=np.full(robot.nj, 0.1)))
    s.advance(2000)  # settle
    return s


def main() -> None:
    """Print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--rounds", type=int, default=10)
    args = ap.parse_args()
    robot = models.load("solo12")
    probe = sim.Simulator(robot)
    x_front = float(probe.dynamics.update(probe.q)[:2, 0].min())
    # the riser 1 mm behind the front feet: they stand on the first tread
    riser = x_front - 1e-3
    cases = {
        "flat": sim.Flat(),
        "steps, height function": sim.Steps(0.04, 0.3, riser, 1, solid=False),
        "steps, solid": sim.Steps(0.04, 0.3, riser, 1),
    }
    sims = {name: _simulator(robot, t) for name, t in cases.items()}
    times = {name: [] for name in cases}
    for _ in range(args.rounds):
        for name, s in sims.items():
            t0 = time.perf_counter()
            s.advance(args.steps)
            times[name].append((time.perf_counter() - t0) / args.steps * 1e6)
    base = float(np.median(times["flat"]))
    print(f"solo12 standing, {args.steps} steps x {args.rounds} rounds, us per step")
    print(f"{'terrain':<26}{'median':>9}{'p99':>9}{'vs flat':>9}")
    for name, ts in times.items():
        med = float(np.median(ts))
        print(f"{name:<26}{med:>9.2f}{float(np.percentile(ts, 99)):>9.2f}{med / base:>9.3f}")
    fz = {name: float(s.contact_forces[:, 2].sum()) for name, s in sims.items()}
    print("sum F_z [N] at the end: " + ", ".join(f"{k} {v:.2f}" for k, v in fz.items())
          + f" (m g = {robot.weight:.2f})")


if __name__ == "__main__":
    main()
