"""Time of the online planning (trajopt.mpc) per control tick and per MPC cycle.

Usage: .venv/bin/python benchmarks/online_planning.py [--duration 6] [--horizon 16]

A kinematic walk (solo12: stand, trot 0.3 m/s, turning trot, walk, stand; the base on its
desired states, the feet on their planned paths) runs an ``OnlinePlanner`` at 1 kHz with
an MPC cycle every 10 ms (``--horizon`` knots of 20 ms), and times:

- per MPC cycle: ``OnlinePlanner.mpc_cycle`` (command filter, gait request, contact
  table, footholds, feet over the horizon, desired states), and its pieces called again
  on the same state: ``contact_plan``, ``FootholdPlanner.plan``, ``horizon_feet``,
  ``desired_base_states``;
- per tick: ``OnlinePlanner.tick`` (phase, swing re-targeting and samples, felt ground),
  ``PhaseScheduler.update`` alone, and the WBC's ``ContactBlender.update`` (numba, on a
  heuristic trot reference) as the peer in the same run.

Medians and p99 in µs, and each median over the peer's; the load average is printed at
the start and the end.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from quadwbc import models
from quadwbc.trajopt import GaitSchedule
from quadwbc.trajopt.heuristic import generate
from quadwbc.trajopt.mpc import (
    CommandSchedule,
    OnlinePlanner,
    SpeedLimit,
    desired_base_states,
)
from quadwbc.wbc.contact_schedule import ContactBlender

COMMANDS = "0:0,0,0:stand;0.5:0.3,0,0:trot;2.5:0.3,0.05,0.6:trot;4:0.15,0,0:walk;5.5:0,0,0:stand"


def timed(times, key, fn, *args):
    """Call ``fn(*args)``, append its wall time to ``times[key]``, return its result."""
    t0 = time.perf_counter()
    out = fn(*args)
    times.setdefault(key, []).append(time.perf_counter() - t0)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=6.0)
    ap.add_argument("--horizon", type=int, default=16)
    args = ap.parse_args()
    print(f"load average at start: {os.getloadavg()}")
    robot = models.load("solo12")
    ref = generate(robot, GaitSchedule.named("trot", 1.5), (0.3, 0.0, 0.0))
    blender = ContactBlender(ref.t, ref.contact, float(ref.period), 0.02)
    planner = OnlinePlanner(robot, CommandSchedule.parse(COMMANDS, max_speed=SpeedLimit(robot)))
    ps, fp, ground = planner.scheduler, planner.footholds, planner.ground
    p_feet = planner.targets_world.copy()
    x = np.zeros(12)
    x[3:6] = robot.q_nominal[:3] + planner.com_in_base
    times, n, dt = {}, args.horizon, 0.02
    for k in range(int(args.duration * 1000)):
        t = k * 1e-3
        if k % 10 == 0:
            timed(times, "OnlinePlanner.mpc_cycle", planner.mpc_cycle, t, x, p_feet, dt, n)
            cmd, p_base = planner.command, planner.base_position(x)
            timed(times, f"  contact_plan (n = {n})", ps.contact_plan, t, dt, n)
            timed(times, "  FootholdPlanner.plan", fp.plan, t, ps, p_base, x[2], x[9:12], cmd,
                  ground, p_feet)
            timed(times, f"  horizon_feet (n = {n})", fp.horizon_feet, t, dt, n, ps, p_feet,
                  p_base, x[2], x[9:12], cmd, ground)
            timed(times, f"  desired_base_states (n = {n})", desired_base_states, x, cmd, t,
                  dt, n, planner.height, ground)
        p_feet = timed(times, "OnlinePlanner.tick", planner.tick, t, p_feet)[0]
        timed(times, "  PhaseScheduler.update", ps.update, t)
        timed(times, "ContactBlender.update (peer)", blender.update, t)
        x = desired_base_states(x, planner.command, t, 1e-3, 1, planner.height, ground)[0]
    peer = np.median(times["ContactBlender.update (peer)"])
    print(f"\n{'call':40s} {'calls':>7s} {'median µs':>10s} {'p99 µs':>9s} {'/ peer':>7s}")
    for key, v in times.items():
        v = np.asarray(v)
        print(f"{key:40s} {len(v):7d} {np.median(v) * 1e6:10.1f} "
              f"{np.percentile(v, 99) * 1e6:9.1f} {np.median(v) / peer:7.1f}")
    cycle = np.median(times["OnlinePlanner.mpc_cycle"])
    print(f"\nmpc_cycle median = {cycle / 0.01 * 100:.1f} % of a 10 ms cycle; "
          f"tick median = {np.median(times['OnlinePlanner.tick']) * 1e6:.0f} µs per 1 ms")
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
