"""Time per ``update`` of the state estimators, on the ticks of a recorded trot (same run).

A 2 s trot per robot (``quad sim``'s wiring, WBC on the truth) is recorded with
``wbc.estimation.evaluation.EstimatorObserver(keep_inputs=True)``; then every estimator
is fed the same ticks, one estimator over all ticks after the other (as a controller
calls one estimator per tick), ``--passes`` times with the order rotated (so machine load
hits all alike). Contenders:

* ``KF (default)``: ``KinematicKalmanEstimator`` with the planned stance and the joint
  torques (Pinocchio joint Jacobians + frame placements + generalized gravity, then one
  compiled tick);
* ``KF, no torques``: the same without ``tau_joints`` (no gravity call, no force estimate);
* ``KF, AHRS``: attitude from the IMU's orientation output (``quad sim --estimator kf``,
  ``KF_CLOSED_LOOP``, torques unused); ``KF, AHRS, flat rows``: the same before the level
  test (``level_gate_deg=None``: the height rows at ``ground_height`` everywhere);
* ``InEKF``: ``InvariantEKFEstimator`` (Hartley et al. 2020; ``quad sim``'s default) with
  the planned stance (joint Jacobians + frame placements, then one compiled tick; the
  footholds' plane and its level test in it); ``InEKF, flat rows``: before the level test;
* ``InEKF, no v rows``: the same without the stance-velocity rows (frame placements only);
* ``numpy twin``: the same filter written with numpy (Pinocchio's ``getFrameJacobian``,
  batch ``K = P Hᵀ S⁻¹`` update) — the readable version the kernels replace;
* ``ground truth``: ``GroundTruthEstimator`` (the pass-through the controllers use now).

Usage: ``.venv/bin/python benchmarks/estimator.py [--robots solo12 bionic16] [--passes 3]``
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
import pinocchio as pin

from quadwbc import models
from quadwbc.models.kinematics import leg_length
from quadwbc.sim.app.options import TRUTH_STATE, ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario
from quadwbc.sim.run import run
from quadwbc.wbc.estimation import (
    KF_CLOSED_LOOP,
    EstimatorSettings,
    GroundTruthEstimator,
    InvariantEKFEstimator,
    InvariantEKFSettings,
    KinematicKalmanEstimator,
)
from quadwbc.wbc.estimation.evaluation import EstimatorObserver, planned_stance_of

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class NumpyTwin:
    """The filter in plain numpy: ideal attitude (AHRS), contact from the FSR only."""

    def __init__(self, robot, s: EstimatorSettings):
        self.robot, self.s = robot, s
        self.m, self.d = robot.model, robot.new_data()
        self.q = np.zeros(robot.nq)
        self.q[6] = 1.0
        self.H = np.zeros((28, 18))
        for i in range(4):
            self.H[7 * i:7 * i + 3, 6 + 3 * i:9 + 3 * i] = np.eye(3)
            self.H[7 * i:7 * i + 3, :3] = -np.eye(3)
            self.H[7 * i + 3:7 * i + 6, 3:6] = np.eye(3)
            self.H[7 * i + 6, 8 + 3 * i] = 1.0
        self.reset()

    def reset(self):
        self.x, self.P, self.t = np.zeros(18), np.eye(18) * 1e-4, None

    def update(self, r, plan=None, tau=None):
        s, m, d = self.s, self.m, self.d
        self.q[7:] = r.q_joints
        pin.computeJointJacobians(m, d, self.q)
        pin.updateFramePlacements(m, d)
        quat = np.asarray(r.imu_orientation_xyzw)
        R = pin.Quaternion(quat[3], *quat[:3]).toRotationMatrix()
        w = np.asarray(r.imu_angular_velocity_in_imu)
        dt = 0.0 if self.t is None else r.t - self.t
        self.t = r.t
        A = np.eye(18)
        A[:3, 3:6] = dt * np.eye(3)
        a = R @ r.imu_specific_force_in_imu + self.robot.gravity
        self.x = A @ self.x
        self.x[3:6] += dt * a
        stance = np.asarray(r.foot_force_normal) > 0.01 * self.robot.weight / 2
        var_feet = np.where(stance, s.foot_process_std ** 2, s.swing_process_std ** 2)
        q_diag = np.r_[np.full(3, s.position_process_std ** 2),
                       np.full(3, s.accel_process_std ** 2), np.repeat(var_feet, 3)] * dt
        self.P = A @ self.P @ A.T + np.diag(q_diag)
        y, rv = np.zeros(28), np.zeros(28)
        for i, f in enumerate(self.robot.foot_frame_ids):
            p = d.oMf[f].translation
            J = pin.getFrameJacobian(m, d, f, LWA)[:3, 6:]
            y[7 * i:7 * i + 3] = R @ p
            y[7 * i + 3:7 * i + 6] = -R @ (np.cross(w, p) + J @ r.v_joints)
            y[7 * i + 6] = s.ground_height + self.robot.foot_radius
            k = 1.0 if stance[i] else 1.0 + s.distrust_gain
            rv[7 * i:7 * i + 7] = np.r_[np.full(3, s.kinematic_position_std ** 2),
                                        np.full(3, s.kinematic_velocity_std ** 2),
                                        s.foot_height_std ** 2] * k
        S = self.H @ self.P @ self.H.T + np.diag(rv)
        K = np.linalg.solve(S, self.H @ self.P).T
        self.x = self.x + K @ (y - self.H @ self.x)
        self.P = (np.eye(18) - K @ self.H) @ self.P
        v = np.r_[R.T @ self.x[3:6], w, r.v_joints]
        return models.State(r.t, np.r_[self.x[:3], quat, r.q_joints], v)


def record(name: str, duration: float):
    robot = models.load(name)
    speed = 0.3 * leg_length(robot) / leg_length(models.load("solo12"))
    opt = ScenarioOptions(robot=name, speed=(speed, 0.0, 0.0), duration=duration,
                          **TRUTH_STATE)
    sc = build_scenario(opt)
    ref = sc.reference
    obs = EstimatorObserver(sc.controller, GroundTruthEstimator(), planned_stance_of(ref),
                            keep_inputs=True)
    run(sc.simulator, obs, duration, opt.control_dt, progress=False)
    return robot, obs.inputs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robots", nargs="+", default=["solo12", "go1", "anymal_c", "bionic16"])
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--passes", type=int, default=3)
    args = ap.parse_args()
    print(f"{'robot':<10}{'estimator':<22}{'median us':>10}{'p99 us':>9}{'x default':>10}")
    for name in args.robots:
        robot, inputs = record(name, args.duration)
        contenders = {
            "KF (default)": (KinematicKalmanEstimator(robot), True),
            "KF, no torques": (KinematicKalmanEstimator(robot), False),
            "KF, AHRS": (KinematicKalmanEstimator(robot, KF_CLOSED_LOOP), True),
            "KF, AHRS, flat rows": (KinematicKalmanEstimator(robot, dataclasses.replace(
                KF_CLOSED_LOOP, level_gate_deg=None)), True),
            "InEKF": (InvariantEKFEstimator(robot), True),
            "InEKF, flat rows": (InvariantEKFEstimator(
                robot, InvariantEKFSettings(level_gate_deg=None)), True),
            "InEKF, no v rows": (InvariantEKFEstimator(
                robot, InvariantEKFSettings(kinematic_velocity_std=None)), True),
            "numpy twin": (NumpyTwin(robot, EstimatorSettings()), True),
            "ground truth": (GroundTruthEstimator(), True),
        }
        times = {k: [] for k in contenders}
        order = list(contenders)
        for p in range(args.passes):  # each pass: every contender over all ticks, rotated
            for label in order[p % len(order):] + order[:p % len(order)]:
                est, with_tau = contenders[label]
                est.reset()
                for readings, plan, tau, _ in inputs:
                    t0 = time.perf_counter_ns()
                    est.update(readings, plan, tau if with_tau else None)
                    times[label].append(time.perf_counter_ns() - t0)
        us = {k: np.asarray(ts) / 1e3 for k, ts in times.items()}
        base = np.median(us["KF (default)"])
        for label, ts in us.items():
            print(f"{name:<10}{label:<22}{np.median(ts):10.1f}{np.percentile(ts, 99):9.1f}"
                  f"{np.median(ts) / base:10.2f}")


if __name__ == "__main__":
    main()
