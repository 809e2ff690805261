"""``KinematicKalmanEstimator``: IMU + leg kinematics, the linear filter of Bledt et al. 2018.

Per tick: Pinocchio's joint Jacobians of the encoder angles with the base at the origin
give each foot relative to the base (``r_i``, ``ṙ_i``, ``J_i``, base frame); the attitude
comes from the IMU (:data:`~wbc.estimation.settings.ATTITUDE_SOURCES`); the contact of
each foot is fused from the gait schedule, the foot force sensor and the joint-torque
force estimate; the 18-state linear Kalman filter predicts with the accelerometer and
corrects with the stance legs (:mod:`~wbc.estimation.kalman_kernels`).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc import models
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.estimation.attitude_kernels import quat_from_gravity
from quadwbc.wbc.estimation.errors import NonFiniteEstimate
from quadwbc.wbc.estimation.kalman_kernels import N_STATE, ROWS_PER_FOOT, measurement_indices
from quadwbc.wbc.estimation.settings import EstimatorSettings
from quadwbc.wbc.estimation.step_kernel import estimator_step, leg_kinematics
from quadwbc.wbc.kernels.rotation import quat_to_rot


class KinematicKalmanEstimator:
    """Base pose and velocity from the IMU and the stance legs (Bledt et al. 2018).

    Args:
        robot: The robot (its legs, foot frames and foot radius).
        settings: Noise model and options.

    Attributes:
        contact: Fused contact state per foot, ``(4,)`` bool.
        contact_probability: Fused contact probability per foot, ``(4,)``.
        foot_force_estimate: Vertical foot force from the joint torques [N], ``(4,)``.
        gyro_bias: Estimated gyro bias [rad/s] (complementary attitude only).
        x: Filter state ``[p_base_world, v_base_world, p_foot_world (4 × 3)]``.
        P: Its covariance, ``(18, 18)``.
    """

    def __init__(self, robot: models.Robot, settings: EstimatorSettings | None = None):
        settings = EstimatorSettings() if settings is None else settings
        if not isinstance(settings, EstimatorSettings):
            raise WBCConfigError("settings", "must be an EstimatorSettings, got "
                                 f"{type(settings).__name__}")
        self.robot = robot
        self.settings = s = settings
        self.model = m = robot.model
        self.data = robot.new_data()
        self.data_g = robot.new_data()
        nq, nv = robot.nq, robot.nv
        self._q_kin = np.zeros(nq)
        self._q_kin[6] = 1.0
        self._v_kin = np.zeros(nv)
        self._q_g = self._q_kin.copy()
        self._chains = np.zeros((4, nv), bool)
        for i, fid in enumerate(robot.foot_frame_ids):
            for j in m.supports[m.frames[fid].parentJoint]:
                if j > 0:
                    jm = m.joints[j]
                    self._chains[i, jm.idx_v: jm.idx_v + jm.nv] = True
        self._chains[:, :6] = False  # the base is at rest in the kinematics
        cols = [np.flatnonzero(self._chains[i]) for i in range(4)]
        self._leg_n = np.array([len(c) for c in cols], np.int64)
        self._leg_cols = np.zeros((4, max(self._leg_n)), np.int64)
        for i, c in enumerate(cols):
            self._leg_cols[i, :len(c)] = c
        self._p_views = [self.data.oMf[f].translation for f in robot.foot_frame_ids]
        self._dummy_nn = np.zeros((nv, nv))
        self._dummy_n = np.zeros(nv)
        self._g_gen = np.zeros(nv)
        self._gravity = np.ascontiguousarray(robot.gravity, dtype=float)
        g = float(np.linalg.norm(self._gravity))
        c = s.contact
        load = robot.weight / 2.0  # one trotting foot's share [N]
        self._att = np.array([g, s.mahony_kp, s.mahony_ki, s.accel_gate])
        self._fuse = np.array([c.schedule_confidence, c.force_threshold * load,
                               c.force_width * load, c.torque_threshold * load,
                               c.torque_width * load, c.max_log_odds, c.p_on, c.p_off])
        var_h = -1.0 if s.foot_height_std is None else s.foot_height_std ** 2
        self._kf = np.array([s.position_process_std ** 2, s.accel_process_std ** 2,
                             s.foot_process_std ** 2, s.swing_process_std ** 2,
                             s.kinematic_position_std ** 2, s.kinematic_velocity_std ** 2,
                             var_h, s.distrust_gain, s.ground_height + robot.foot_radius])
        self._idx_a, self._idx_b = measurement_indices()
        self._use_ahrs = s.attitude == "ahrs"
        m_rows = 4 * ROWS_PER_FOOT
        self.x = np.zeros(N_STATE)
        self.P = np.zeros((N_STATE, N_STATE))
        self.r_feet = np.zeros((4, 3))
        self.rdot_feet = np.zeros((4, 3))
        self.J_feet = np.zeros((4, 3, nv))
        self._quat = np.array([0.0, 0.0, 0.0, 1.0])
        self.gyro_bias = np.zeros(3)
        self.contact = np.zeros(4, bool)
        self.contact_probability = np.full(4, 0.5)
        self._trust = np.zeros(4)
        self.foot_force_estimate = np.zeros(4)
        self._omega = np.zeros(3)
        self._R = np.eye(3)
        self._work = np.zeros(N_STATE)
        self._y = np.zeros(m_rows)
        self._r = np.zeros(m_rows)
        self._q_diag = np.zeros(N_STATE)
        self._no_plan = np.zeros(4)
        self._no_tau = np.zeros(robot.nj)
        self.reset()

    def reset(self) -> None:
        """Forget the state: the next update initialises from its readings."""
        self._t_prev = None
        self.contact[:] = False
        self.gyro_bias[:] = 0.0

    def _initialize(self, readings: models.SensorReadings) -> None:
        """Attitude from the IMU, base height from the feet on the ground, at rest."""
        if self._use_ahrs:
            self._quat[:] = readings.imu_orientation_xyzw
        else:
            quat_from_gravity(np.asarray(readings.imu_specific_force_in_imu, float), self._quat)
        self._quat /= np.linalg.norm(self._quat)
        quat_to_rot(self._quat, self._R)
        d_feet = self.r_feet @ self._R.T  # R r_i, (4, 3)
        x = self.x
        x[:] = 0.0
        x[2] = self._kf[8] - float(np.min(d_feet[:, 2]))
        x[6:] = (x[:3] + d_feet).ravel()
        s = self.settings
        var = np.r_[np.full(3, s.kinematic_position_std ** 2),
                    np.full(3, s.initial_velocity_std ** 2),
                    np.full(12, 2.0 * s.kinematic_position_std ** 2)]
        self.P[:] = np.diag(var)
        self.P[:3, 6:] = np.tile(np.eye(3) * s.kinematic_position_std ** 2, 4)
        self.P[6:, :3] = self.P[:3, 6:].T

    def update(self, readings: models.SensorReadings, planned_stance: np.ndarray | None = None,
               tau_joints: np.ndarray | None = None) -> models.State:
        """The estimated state at ``readings.t`` (see :class:`StateEstimator`).

        Raises:
            NonFiniteEstimate: The estimate is not finite (names the non-finite reading).
        """
        m, d = self.model, self.data
        qk, vk = self._q_kin, self._v_kin
        qk[7:] = readings.q_joints
        vk[6:] = readings.v_joints
        pin.computeJointJacobians(m, d, qk)
        pin.updateFramePlacements(m, d)
        pv = self._p_views
        leg_kinematics(d.J, pv[0], pv[1], pv[2], pv[3], self._chains, vk, self._dummy_nn,
                       self._dummy_n, self.r_feet, self.J_feet, self.rdot_feet)
        t = float(readings.t)
        first = self._t_prev is None
        if first:
            self._initialize(readings)
        dt = 0.0 if first else t - self._t_prev
        use_torque = tau_joints is not None and self.settings.contact.use_torque_estimate
        if use_torque:
            self._q_g[3:7] = self._quat
            self._q_g[7:] = readings.q_joints
            self._g_gen[:] = pin.computeGeneralizedGravity(m, self.data_g, self._q_g)
            tau = np.asarray(tau_joints, float)
        else:
            tau = self._no_tau
        has_plan = planned_stance is not None
        plan = np.asarray(planned_stance, float) if has_plan else self._no_plan
        ok = estimator_step(
            dt, readings.imu_angular_velocity_in_imu, readings.imu_specific_force_in_imu,
            readings.imu_orientation_xyzw, self._use_ahrs, self._att, plan, has_plan,
            readings.foot_force_normal, self.settings.contact.use_force_sensor, tau, use_torque,
            self._g_gen, self._fuse, self._kf, self._gravity, self.r_feet, self.rdot_feet,
            self.J_feet, self._leg_cols, self._leg_n, self._idx_a, self._idx_b, self._quat,
            self.gyro_bias, self.x, self.P, self.contact, self.contact_probability, self._trust,
            self.foot_force_estimate, self._omega, self._R, self._work, self._y, self._r,
            self._q_diag, dt > 0.0)
        if not ok:
            raise NonFiniteEstimate(t, type(self).__name__, _bad_input(readings, tau))
        self._t_prev = t
        nq = self.robot.nq
        q = np.empty(nq)
        q[:3] = self.x[:3]
        q[3:7] = self._quat
        q[7:] = readings.q_joints
        v = np.empty(self.robot.nv)
        v[:3] = self.x[3:6] @ self._R
        v[3:6] = self._omega
        v[6:] = readings.v_joints
        return models.State(t, q, v)


def _bad_input(readings: models.SensorReadings, tau: np.ndarray) -> str:
    """Which input was not finite (for the error message)."""
    for name in ("q_joints", "v_joints", "imu_angular_velocity_in_imu",
                 "imu_specific_force_in_imu", "imu_orientation_xyzw", "foot_force_normal"):
        x = np.asarray(getattr(readings, name), float)
        if not np.all(np.isfinite(x)):
            return f"readings.{name} has NaN/Inf"
    if not math.isfinite(readings.t):
        return "readings.t is not finite"
    if not np.all(np.isfinite(tau)):
        return "tau_joints has NaN/Inf"
    return "the filter diverged"
