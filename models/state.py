"""``State``, ``Command`` and ``SensorReadings``: what flows around the control loop.

They live in ``models`` because every package speaks them (ARCHITECTURE.md, Layers: ``models``
imports no sibling, so the simulator and the controller can both use them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quadwbc.models.height_scan import HeightScan


@dataclass(frozen=True)
class State:
    """The true state of the robot.

    Attributes:
        t: Time [s].
        q: Configuration ``[p_base_world, quat_base_to_world (xyzw), q_joints]``, ``(nq,)``.
        v: Velocity ``[v_base_in_base, omega_base_in_base, v_joints]``, ``(nv,)``.
    """

    t: float
    q: np.ndarray
    v: np.ndarray


@dataclass(frozen=True)
class Command:
    """What a controller sends to the actuators, per joint (length ``nj``).

    The drive applies ``tau + kp (q_des - q) + kd (v_des - v)`` at physics rate;
    without gains it is a pure torque command.

    Attributes:
        tau: Feed-forward joint torques [N·m].
        q_des: Desired joint positions [rad] or None.
        v_des: Desired joint velocities [rad/s] or None.
        kp: Position gains [N·m/rad] or None.
        kd: Velocity gains [N·m·s/rad] or None.
    """

    tau: np.ndarray
    q_des: np.ndarray | None = None
    v_des: np.ndarray | None = None
    kp: np.ndarray | None = None
    kd: np.ndarray | None = None

    @property
    def has_pd(self) -> bool:
        """Whether the command carries a joint PD part."""
        return self.kp is not None or self.kd is not None


@dataclass(frozen=True)
class SensorReadings:
    """What the virtual sensors report at one control tick.

    Attributes:
        t: Time of the readings [s].
        q_joints: Joint encoder positions [rad], ``(nj,)``.
        v_joints: Joint velocities from the encoders [rad/s], ``(nj,)``.
        imu_angular_velocity_in_imu: Gyroscope reading [rad/s], ``(3,)``.
        imu_specific_force_in_imu: Accelerometer reading (a - g in the IMU frame)
            [m/s^2], ``(3,)``.
        imu_orientation_xyzw: Attitude estimate of the IMU frame in the world.
        foot_force_normal: Foot force sensor readings [N], ``(4,)`` in leg order.
        contact: Contact switches, ``(4,)`` bool in leg order.
        ground_truth: The true state, passed through for controllers that do not run
            an estimator yet (the seam where a state estimator plugs in).
        height_scan: The latest scan of the virtual depth sensor, or None when the robot
            has none (blind); the same scan repeats until the sensor takes a new one.
    """

    t: float
    q_joints: np.ndarray
    v_joints: np.ndarray
    imu_angular_velocity_in_imu: np.ndarray
    imu_specific_force_in_imu: np.ndarray
    imu_orientation_xyzw: np.ndarray
    foot_force_normal: np.ndarray
    contact: np.ndarray
    ground_truth: State | None = None
    height_scan: HeightScan | None = None
