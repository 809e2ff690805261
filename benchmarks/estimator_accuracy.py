"""The kinematic Kalman estimator against the simulator's truth: 30 s trots, four robots.

Each robot trots at 0.3 m/s scaled by leg length (as ``tests/wbc/test_closed_loop.py``)
at 1.5 Hz, assembled like ``quad sim`` (``sim.app.scenario.build_scenario``: 0.5 s stand,
1 s speed ramp, hard flat ground, 1 kHz control). The WBC runs on the ground truth; the
estimators run open loop beside it (``wbc.estimation.evaluation``): the default one in
the run, the variants replayed on the same ticks. Sensors: ideal, and
``SensorSuite.realistic`` (noise, biases, FSR gain errors). Truth contact: the
penetration flag with a positive normal force. ``slip`` is the RMS velocity of the
stance feet's contact points in the truth (foot loaded above 30 % of m g / 4): what leg
odometry assumes is 0.

Usage: ``.venv/bin/python benchmarks/estimator_accuracy.py [--duration 30] [--robots ...]
[--sensors ideal realistic]``
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
import pinocchio as pin

from quadwbc import models, sim
from quadwbc.models.kinematics import leg_length
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario
from quadwbc.wbc.estimation import (
    ContactFusionSettings,
    EstimatorSettings,
    KinematicKalmanEstimator,
)
from quadwbc.wbc.estimation.evaluation import (
    EstimatorObserver,
    compare,
    planned_stance_of,
    replay,
)

VARIANTS = {
    "KF + Mahony (default)": EstimatorSettings(),
    "KF + AHRS attitude": EstimatorSettings(attitude="ahrs"),
    "KF + Mahony, no height rows": EstimatorSettings(foot_height_std=None),
    "KF + Mahony, raw accel": EstimatorSettings(accel_compensation_time=None),
    "KF + Mahony, FSR-only contact": EstimatorSettings(
        contact=ContactFusionSettings(use_torque_estimate=False)),
}


def stance_slip(robot, inputs) -> float:
    """RMS world velocity of loaded stance feet's contact points in the truth [m/s]."""
    m, d = robot.model, robot.new_data()
    down = np.array([0.0, 0.0, -robot.foot_radius])
    vel = []
    for readings, _, _, contact in inputs[::5]:
        s = readings.ground_truth
        pin.forwardKinematics(m, d, s.q, s.v)
        pin.updateFramePlacements(m, d)
        for i, fid in enumerate(robot.foot_frame_ids):
            if contact[i] and readings.foot_force_normal[i] > 0.3 * robot.weight / 4:
                vf = pin.getFrameVelocity(m, d, fid, pin.LOCAL_WORLD_ALIGNED)
                vel.append(vf.linear + np.cross(vf.angular, down))
    return float(np.sqrt(np.mean(np.sum(np.square(vel), axis=1))))


def run_case(name: str, sensors: str, duration: float, seed: int):
    robot = models.load(name)
    speed = 0.3 * leg_length(robot) / leg_length(models.load("solo12"))
    opt = ScenarioOptions(robot=name, speed=(speed, 0.0, 0.0), duration=duration, seed=seed)
    sc = build_scenario(opt)
    ref, s = sc.reference, sc.simulator
    def true_contact():
        return s.contact_flags & (sim.SensorSuite.true_normal_forces(s) > 0)

    est = KinematicKalmanEstimator(robot, VARIANTS["KF + Mahony (default)"])
    obs = EstimatorObserver(sc.controller, est, planned_stance_of(ref), true_contact,
                            keep_inputs=True)
    suite = sim.SensorSuite.realistic(robot, seed=seed) if sensors == "realistic" else None
    t0 = time.perf_counter()
    log = sim.run(s, obs, duration, opt.control_dt, progress=False, sensors=suite)
    wall = time.perf_counter() - t0
    rows = [("KF + Mahony (default)", compare(obs))]
    for label, settings in list(VARIANTS.items())[1:]:
        rows.append((label, compare(replay(obs.inputs, KinematicKalmanEstimator(robot, settings)))))
    return robot, speed, log, wall, rows, stance_slip(robot, obs.inputs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--robots", nargs="+", default=["solo12", "go1", "anymal_c", "bionic16"])
    ap.add_argument("--sensors", nargs="+", default=["ideal", "realistic"])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print(f"{args.duration:g} s trot per robot; criteria: v RMS <= 0.05 m/s, roll/pitch <= 1 deg, "
          "|z error| <= 1 cm, contact >= 98 %")
    head = (f"{'robot':<9}{'sensors':<10}{'estimator':<31}{'v RMS':>7}{'v max':>7}{'rp max':>7}"
            f"{'rp RMS':>7}{'|dz| max':>10}{'drift':>9}{'contact':>8}  pass")
    for name in args.robots:
        for sensors in args.sensors:
            robot, speed, log, wall, rows, slip = run_case(name, sensors, args.duration,
                                                           args.seed)
            print(f"\n{name}: {speed:.2f} m/s, run {log.metadata['stop_reason']} "
                  f"({wall:.0f} s wall), stance-foot slip in the truth {slip:.3f} m/s RMS")
            print(head)
            for label, e in rows:
                ok = (e.velocity_rms <= 0.05, e.roll_pitch_max_deg <= 1.0,
                      e.height_error_max <= 0.01, e.contact_agreement >= 0.98)
                flags = "".join("v" if ok[0] else "-") + ("a" if ok[1] else "-") + \
                    ("z" if ok[2] else "-") + ("c" if ok[3] else "-")
                print(f"{name:<9}{sensors:<10}{label:<31}{e.velocity_rms:7.3f}"
                      f"{e.velocity_max:7.3f}{e.roll_pitch_max_deg:7.2f}"
                      f"{e.roll_pitch_rms_deg:7.2f}{1e3 * e.height_error_max:8.1f}mm"
                      f"{1e3 * e.height_drift:7.1f}mm{100 * e.contact_agreement:7.2f}%  {flags}")
            d = dataclasses.asdict(rows[0][1])
            print(f"  (default estimator update in the run: median {d['update_median_us']:.1f} us)")


if __name__ == "__main__":
    main()
