"""Virtual sensors (seed 000's Virtual Sensor Model): encoders, IMU, foot force, contact.

``SensorSuite.read(simulator)`` returns ``models.SensorReadings`` with ``ground_truth``
filled. Without models every reading is exact (the ideal suite).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from models import Robot, SensorReadings, State


class SensorSuite:
    """All sensors of one robot.

    The IMU sits at the base frame origin, aligned with it: gyro ``omega_base_in_base``;
    accelerometer specific force ``R^T (a_base_world - g)`` with the classical base
    acceleration ``a = a_spatial,lin + omega x v_lin`` (in the base frame) of the last
    physics step.

    Args:
        robot: The robot.
        seed: Seed of the noise generator.
    """

    def __init__(self, robot: Robot, seed: int = 0):
        self.robot = robot
        self.seed = int(seed)
        self.rng = np.random.default_rng(self.seed)
        self._g = np.asarray(robot.gravity, dtype=float)

    def reset(self) -> None:
        """Restart the noise generator."""
        self.rng = np.random.default_rng(self.seed)

    def true_specific_force(self, sim) -> np.ndarray:
        """``R^T (a_world - g)`` of the base [m/s^2]."""
        q, v = sim._q, sim._v
        a = sim.last_acceleration
        R = pin.Quaternion(q[3:7]).toRotationMatrix()
        acc = a[:3] + np.cross(v[3:6], v[:3])
        return acc - R.T @ self._g

    def read(self, sim) -> SensorReadings:
        """Readings at the simulator's current state."""
        q, v = sim._q, sim._v
        F = sim.contact_forces
        return SensorReadings(
            t=sim.t,
            q_joints=q[7:].copy(),
            v_joints=v[6:].copy(),
            imu_angular_velocity_in_imu=v[3:6].copy(),
            imu_specific_force_in_imu=self.true_specific_force(sim),
            imu_orientation_xyzw=q[3:7].copy(),
            foot_force_normal=np.linalg.norm(F, axis=1),
            contact=sim.contact_flags,
            ground_truth=State(sim.t, q.copy(), v.copy()),
        )

    def describe(self) -> dict:
        """JSON-able description."""
        return {"kind": "ideal", "seed": self.seed}
