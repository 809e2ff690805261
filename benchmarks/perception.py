"""Cost of perception: map update and foothold choice µs per call; the closed loop's speed.

solo12 with the default depth sensor (``sim.sensors.HeightScanModel``: 60° x 50° at 2.5°,
20 Hz) on the stepping stones (``stones``). Per call, interleaved rounds (median, p99):

- ``map update``: ``MappedGround.integrate_scan`` — the scan into the odometry frame,
  the Kalman fusion and the rays' bounds (``trajopt.perception.map_kernels``), the
  foothold score of the whole window and the base plane — on scans taken along the
  course (one every 1.5 cm of base travel, as at 0.3 m/s and 20 Hz);
- ``foothold choice``: ``MappedGround.choose_foothold`` about nominal footholds drawn
  under the robot's feet;
- its share of the 1 kHz loop: the map at 20 Hz (``20 t_update``) and 4 footholds at
  the MPC's 50 Hz replans plus 10 in its horizon (``50 · 14 t_choice``).

Then the closed loop: ``quad sim --controller mpc --scan --perception`` (the IEKF
estimate, 0.33 m/s, as in ``tests/sim/app/test_perception_courses.py``) on the stones and
on flat ground, against the same run blind on flat ground (``--scan`` only: the sensor
costs the same, the map is not built; on the stones the blind robot falls) in the same
process, interleaved: simulated over wall-clock time of the run loop (the real-time
factor; ≥ 1 is faster than real time) and the blind run's factor over each.

Usage: ``.venv/bin/python benchmarks/perception.py [--calls 200] [--rounds 5]
[--duration 4] [--loops 2]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from quadwbc import models, sim
from quadwbc.models.kinematics import foot_positions
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.sim.sensors import HeightScanModel, HeightScanner
from quadwbc.sim.sensors.height_scan import rotation_from_xyzw
from quadwbc.trajopt.perception import mapped_ground


def _stats(samples) -> tuple[float, float]:
    return float(np.median(samples)), float(np.percentile(samples, 99))


def per_call(calls: int, rounds: int) -> None:
    """The map update and foothold choice table."""
    robot = models.load("solo12")
    terrain = sim.Stones()
    q0 = np.array(sim.Simulator(robot).q)
    scanner = HeightScanner(HeightScanModel(), robot)
    rng = np.random.default_rng(0)
    poses = []
    for k in range(calls):
        q = q0.copy()
        q[0] = 0.015 * k  # along the course, 1.5 cm per scan
        poses.append(q)
    scans = [scanner.measure(0.05 * k, q, terrain, rng) for k, q in enumerate(poses)]
    feet0 = foot_positions(robot, q0)
    upd, cho = [], []
    for _ in range(rounds):
        g = mapped_ground(robot, feet0)
        t = []
        for q, s in zip(poses, scans):
            R = rotation_from_xyzw(q[3:7])
            t0 = time.perf_counter()
            g.integrate_scan(s, q[:3], R)
            t.append(time.perf_counter() - t0)
        upd.append(np.median(t[5:]) * 1e6)  # the first few: the map fills
        xy = feet0[:, :2][rng.integers(0, 4, calls)] + rng.uniform(-0.08, 0.08, (calls, 2))
        xy[:, 0] += poses[-1][0]
        t0 = time.perf_counter()
        for x, y in xy:
            g.choose_foothold(float(x), float(y))
        cho.append((time.perf_counter() - t0) / calls * 1e6)
    mu, pu = _stats(upd)
    mc, pc = _stats(cho)
    print(f"solo12 on the stones, {calls} calls x {rounds} rounds; map "
          f"{g.map.n}x{g.map.n} cells of {g.map.resolution:g} m, {scanner.model.n_rays} rays")
    print(f"{'':<18}{'median us':>11}{'p99 us':>9}{'1 kHz %':>9}")
    print(f"{'map update':<18}{mu:>11.1f}{pu:>9.1f}{20 * mu * 1e-4:>9.3f}")
    print(f"{'foothold choice':<18}{mc:>11.1f}{pc:>9.1f}{50 * 14 * mc * 1e-4:>9.3f}")


def closed_loop(duration: float, loops: int) -> None:
    """The closed loop's real-time factor with and without the map."""
    cases = {"stones, perception": ("stones", True), "flat, perception": ("flat", True),
             "flat, blind": ("flat", False)}
    wall = {k: [] for k in cases}
    for _ in range(loops):
        for name, (terrain, perception) in cases.items():
            opt = ScenarioOptions(controller="mpc", terrain=terrain, speed=(0.33, 0.0, 0.0),
                                  duration=duration, scan=True, estimator="iekf",
                                  perception=perception)
            sc = build_scenario(opt)
            t0 = time.perf_counter()
            res = run_scenario(opt, progress=False, scenario=sc)
            wall[name].append((time.perf_counter() - t0, res.log.t[-1]))
    print(f"\nclosed loop (--scan, 20 Hz), {duration:g} s each, {loops} interleaved runs, "
          "the run loop's wall time (the scenario built before)")
    print(f"{'':<20}{'wall s':>9}{'sim s':>8}{'real-time x':>13}{'vs flat blind':>15}")
    rtf = {k: float(np.median([s_ / w for w, s_ in v])) for k, v in wall.items()}
    for name, v in wall.items():
        print(f"{name:<20}{np.median([w for w, _ in v]):>9.2f}"
              f"{np.median([s_ for _, s_ in v]):>8.2f}{rtf[name]:>13.2f}"
              f"{rtf['flat, blind'] / rtf[name]:>15.2f}")


def main() -> None:
    """Print the tables."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--duration", type=float, default=4.0)
    ap.add_argument("--loops", type=int, default=2)
    args = ap.parse_args()
    per_call(args.calls, args.rounds)
    closed_loop(args.duration, args.loops)


if __name__ == "__main__":
    main()
