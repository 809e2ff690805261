"""Helpers shared by the wbc tests."""

import numpy as np

from models import SensorReadings, State


def readings_for(q, v, t=0.0):
    """Ideal readings with ground truth (what sim passes through)."""
    q = np.asarray(q, float)
    v = np.asarray(v, float)
    return SensorReadings(
        t=t, q_joints=q[7:], v_joints=v[6:], imu_angular_velocity_in_imu=v[3:6],
        imu_specific_force_in_imu=np.array([0.0, 0.0, 9.81]), imu_orientation_xyzw=q[3:7],
        foot_force_normal=np.zeros(4), contact=np.ones(4, bool), ground_truth=State(t, q, v),
    )


def random_state(robot, rng):
    import pinocchio as pin

    q = pin.randomConfiguration(robot.model, -np.ones(robot.nq), np.ones(robot.nq))
    q[7:] = robot.q_nominal[7:] + 0.3 * rng.standard_normal(robot.nj)
    q[:3] = rng.standard_normal(3) * 0.1
    v = rng.standard_normal(robot.nv)
    return q, v
