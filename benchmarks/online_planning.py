"""Time of the online planning pieces (trajopt.mpc) per control tick and per MPC cycle.

Usage: .venv/bin/python benchmarks/online_planning.py [--duration 6] [--horizon 16]

A kinematic walk (solo12: stand, trot 0.3 m/s, turning trot, walk, stand; the base on its
desired states, swing feet on their planned paths) is run at 1 kHz with an MPC cycle
every 10 ms, and every call is timed:

- per tick: ``PhaseScheduler.update``, with the WBC's ``ContactBlender.update`` (numba, on
  a heuristic trot reference) as the peer in the same run; ``SwingPlanner.update`` plus
  four ``sample`` calls;
- per MPC cycle: command filter + ``gait_for_command`` + ``request_gait``,
  ``contact_plan``, ``FootholdPlanner.plan``, ``horizon_feet``, ``desired_base_states``
  (horizon ``--horizon`` knots of 20 ms), their sum against the 10 ms cycle.

Medians and p99 in µs; the load average is printed at the start and the end.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from quadwbc import models
from quadwbc.models.kinematics import foot_positions
from quadwbc.trajopt import GaitSchedule
from quadwbc.trajopt.heuristic import generate
from quadwbc.trajopt.mpc import (
    CommandFilter,
    CommandSchedule,
    FeltGround,
    FootholdPlanner,
    PhaseScheduler,
    SpeedLimit,
    SwingPlanner,
    desired_base_states,
    gait_for_command,
)
from quadwbc.wbc.contact_schedule import ContactBlender

COMMANDS = "0:0,0,0:stand;0.5:0.3,0,0:trot;2.5:0.3,0.05,0.6:trot;4:0.15,0,0:walk;5.5:0,0,0:stand"


def timed(times, key, fn, *args):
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
    cmd_src = CommandFilter(CommandSchedule.parse(COMMANDS, max_speed=SpeedLimit(robot)))
    fp, sw = FootholdPlanner(robot), SwingPlanner.for_robot(robot)
    qn = robot.q_nominal
    p_feet = foot_positions(robot, qn)
    ground = FeltGround(p_feet)
    ps = PhaseScheduler(GaitSchedule.named("stand"), 0.0, blend_time=0.02)
    h = qn[2] - p_feet[:, 2].mean()
    x = np.zeros(12)
    x[3:6] = qn[:3]
    targets, cmd, times = p_feet.copy(), cmd_src(0.0), {}
    n, dt_mpc = args.horizon, 0.02
    for k in range(int(args.duration * 1000)):
        t = k * 1e-3
        if k % 10 == 0:
            t0 = time.perf_counter()
            cmd = cmd_src(t)
            ps.request_gait(gait_for_command(cmd, robot), t)
            times.setdefault("command + gait + request_gait", []).append(
                time.perf_counter() - t0)
            timed(times, f"contact_plan (n = {n})", ps.contact_plan, t, dt_mpc, n)
            targets = timed(times, "FootholdPlanner.plan", fp.plan, t, ps, x[3:6], x[2],
                            x[9:12], cmd, ground, p_feet)
            timed(times, f"horizon_feet (n = {n})", fp.horizon_feet, t, dt_mpc, n, ps, p_feet,
                  x[3:6], x[2], x[9:12], cmd, ground)
            timed(times, f"desired_base_states (n = {n})", desired_base_states, x, cmd, t,
                  dt_mpc, n, h, ground)
        timed(times, "PhaseScheduler.update", ps.update, t)
        timed(times, "ContactBlender.update (peer)", blender.update, t)
        t0 = time.perf_counter()
        sw.update(t, ps, targets, p_feet)
        for leg in range(4):
            if not ps.stance[leg]:
                p_feet[leg] = sw.sample(leg, t)[0]
        times.setdefault("SwingPlanner.update + samples", []).append(time.perf_counter() - t0)
        ground.observe(ps.stance, p_feet)
        x = desired_base_states(x, cmd, t, 1e-3, 1, h, ground)[0]
    peer = np.median(times["ContactBlender.update (peer)"])
    cycle_keys = [key for key in times if "(n =" in key or "plan" in key or "request" in key]
    print(f"\n{'call':40s} {'calls':>7s} {'median µs':>10s} {'p99 µs':>9s} {'/ peer':>7s}")
    for key, v in times.items():
        v = np.asarray(v)
        print(f"{key:40s} {len(v):7d} {np.median(v) * 1e6:10.1f} "
              f"{np.percentile(v, 99) * 1e6:9.1f} {np.median(v) / peer:7.1f}")
    per_cycle = sum(np.median(times[key]) for key in set(cycle_keys))
    print(f"\nMPC-cycle planning, sum of medians: {per_cycle * 1e6:.0f} µs "
          f"= {per_cycle / 0.01 * 100:.1f} % of a 10 ms cycle")
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
