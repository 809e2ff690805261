"""``KinematicKalmanEstimator``: IMU + leg kinematics, the linear filter of Bledt et al. 2018.

Per tick: Pinocchio's joint Jacobians of the encoder angles with the base at the origin
give each foot relative to the base (``r_i``, ``ṙ_i``, ``J_i``, base frame); the attitude
comes from the IMU (:data:`~wbc.estimation.settings.ATTITUDE_SOURCES`); the contact of
each foot is fused from the gait schedule, the foot force sensor and the joint-torque
force estimate; the 18-state linear Kalman filter predicts with the accelerometer and
corrects with the stance legs (:mod:`~wbc.estimation.kalman_kernels`). The arithmetic
after Pinocchio is one compiled call (:func:`~wbc.estimation.step_kernel.estimator_tick`).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc import models
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.estimation.attitude_kernels import quat_from_gravity
from quadwbc.wbc.estimation.errors import NonFiniteEstimate
from quadwbc.wbc.estimation.kalman_kernels import measurement_indices
from quadwbc.wbc.estimation.readings_check import check_reading_arrays, non_finite_input
from quadwbc.wbc.estimation.settings import EstimatorSettings
from quadwbc.wbc.estimation.step_kernel import PARAMS, TickBuffers, estimator_tick
from quadwbc.wbc.kernels.rotation import quat_to_rot

_F64 = np.dtype(np.float64)


def _params(robot: models.Robot, s: EstimatorSettings) -> np.ndarray:
    """The parameter vector of :func:`estimator_tick` (order :data:`PARAMS`)."""
    c = s.contact
    load = robot.weight / 2.0  # one trotting foot's share [N]
    g = np.asarray(robot.gravity, float)
    p = {"g": float(np.linalg.norm(g)), "kp": s.mahony_kp, "ki": s.mahony_ki,
         "gate": s.accel_gate, "confidence": c.schedule_confidence,
         "f0": c.force_threshold * load, "fw": c.force_width * load,
         "t0": c.torque_threshold * load, "tw": c.torque_width * load,
         "max_lo": c.max_log_odds, "max_lo_t": c.torque_max_log_odds, "p_on": c.p_on,
         "p_off": c.p_off, "var_p": s.position_process_std ** 2,
         "var_v": s.accel_process_std ** 2, "var_foot": s.foot_process_std ** 2,
         "var_swing": s.swing_process_std ** 2, "var_pos": s.kinematic_position_std ** 2,
         "var_vel": s.kinematic_velocity_std ** 2,
         "var_height": -1.0 if s.foot_height_std is None else s.foot_height_std ** 2,
         "distrust_gain": s.distrust_gain, "foot_height": s.ground_height + robot.foot_radius,
         "foot_radius": robot.foot_radius, "gx": g[0], "gy": g[1], "gz": g[2],
         "accel_lp_time": -1.0 if s.accel_compensation_time is None
         else s.accel_compensation_time, "cal_time": s.gyro_calibration_time,
         "still_rate": s.still_rate, "still_accel": s.still_accel,
         "level_gate": -1.0 if s.level_gate_deg is None else math.radians(s.level_gate_deg)}
    return np.array([float(p[k]) for k in PARAMS])


class KinematicKalmanEstimator:
    """Base pose and velocity from the IMU and the stance legs (Bledt et al. 2018).

    Args:
        robot: The robot (its legs, foot frames and foot radius).
        settings: Noise model and options (None: the defaults).

    Attributes:
        contact: Fused contact state per foot, ``(4,)`` bool.
        contact_probability: Fused contact probability per foot, ``(4,)``.
        foot_force_estimate: Vertical foot force from the joint torques [N], ``(4,)``.
        gyro_bias: Estimated gyro bias [rad/s] (complementary attitude only).
        x: Filter state ``[p_base_world, v_base_world, p_foot_world (4 × 3)]``.
        P: Its covariance, ``(18, 18)``.
        footholds: Each leg's last stance point (world, estimated), ``(4, 3)``.
        ground_plane: ``(a, b, c)`` of the plane ``z = a + b x + c y`` through them.
    """

    def __init__(self, robot: models.Robot, settings: EstimatorSettings | None = None):
        settings = EstimatorSettings() if settings is None else settings
        if not isinstance(settings, EstimatorSettings):
            raise WBCConfigError("settings", "must be an EstimatorSettings, got "
                                 f"{type(settings).__name__}")
        self.robot = robot
        self.settings = settings
        self.model = m = robot.model
        self.data = robot.new_data()
        self.data_g = robot.new_data()
        self._nq, self._nv = nv = robot.nq, robot.nv
        nv = robot.nv
        self._q_kin = np.zeros(robot.nq)
        self._q_kin[6] = 1.0
        self._q_g = self._q_kin.copy()
        self._chains = np.zeros((4, nv), bool)
        for i, fid in enumerate(robot.foot_frame_ids):
            for j in m.supports[m.frames[fid].parentJoint]:
                if j > 1:  # joints of the leg (not the free flyer): the base is at rest
                    jm = m.joints[j]
                    self._chains[i, jm.idx_v: jm.idx_v + jm.nv] = True
        cols = [np.flatnonzero(self._chains[i]) for i in range(4)]
        leg_n = np.array([len(c) for c in cols], np.int64)
        leg_cols = np.zeros((4, max(leg_n)), np.int64)
        for i, c in enumerate(cols):
            leg_cols[i, :len(c)] = c
        idx_a, idx_b = measurement_indices()
        self._ints = np.concatenate([idx_a, idx_b, leg_n, leg_cols.ravel()])
        # views into Pinocchio's data (fixed storage: they follow every update)
        self._p_views = [self.data.oMf[f].translation for f in robot.foot_frame_ids]
        self._J_view = self.data.J
        self._g_view = self.data_g.g
        self._par = _params(robot, settings)
        self._buffers = b = TickBuffers(nv)
        self.x, self.P, self.gyro_bias = b.x, b.P, b.bias
        self.contact_probability, self.foot_force_estimate = b.p_contact, b.fz
        self.r_feet, self.rdot_feet, self.J_feet = b.r_feet, b.rdot_feet, b.J_feet
        self._quat, self._R = b.quat, b.R
        self.footholds, self.ground_plane, self._level = b.holds, b.plane, b.level
        self.contact = np.zeros(4, bool)
        self._flags = np.zeros(5, np.int64)
        self._flags[1] = settings.attitude == "ahrs"
        self._flags[3] = settings.contact.use_force_sensor
        self._no_plan = np.zeros(4)
        self._no_quat = np.array([0.0, 0.0, 0.0, 1.0])
        self._no_tau = np.zeros(robot.nj)
        self.reset()

    @property
    def ground_level(self) -> bool:
        """Whether the last update held the stance feet at ``ground_height`` (level ground)."""
        return self.settings.level_gate_deg is None or bool(self._level[0])

    def reset(self) -> None:
        """Forget the state: the next update initialises from its readings."""
        self._t_prev = None
        self._buffers.buf[:] = 0.0
        self._quat[3] = 1.0
        self.contact[:] = False

    def _check_readings(self, readings: models.SensorReadings) -> None:
        """Each array the compiled tick reads is float64 of its shape (checked once)."""
        nj = self.robot.nj
        names = [("q_joints", nj), ("v_joints", nj), ("imu_angular_velocity_in_imu", 3),
                 ("imu_specific_force_in_imu", 3), ("foot_force_normal", 4)]
        if self.settings.attitude == "ahrs":  # else the orientation is not read (may be None)
            names.append(("imu_orientation_xyzw", 4))
        check_reading_arrays(readings, names)

    def _initialize(self, readings: models.SensorReadings) -> None:
        """Attitude from the IMU, the lowest foot on the ground, at rest, feet at ``R r_i``."""
        self._check_readings(readings)
        s = self.settings
        if s.attitude == "ahrs":
            self._quat[:] = readings.imu_orientation_xyzw
        else:
            quat_from_gravity(np.asarray(readings.imu_specific_force_in_imu, float), self._quat)
        self._quat /= np.linalg.norm(self._quat)
        quat_to_rot(self._quat, self._R)
        # the feet relative to the base at these encoder angles
        pin.framesForwardKinematics(self.model, self.data, self._q_kin)
        r_feet = np.array([p.copy() for p in self._p_views])
        d_feet = r_feet @ self._R.T  # R r_i, (4, 3)
        x = self.x
        x[:] = 0.0
        x[2] = s.ground_height + self.robot.foot_radius - float(np.min(d_feet[:, 2]))
        x[6:] = (x[:3] + d_feet).ravel()
        self._buffers.holds[:] = x[6:].reshape(4, 3)
        var_k = s.kinematic_position_std ** 2
        self.P[:] = np.diag(np.r_[np.full(3, var_k), np.full(3, s.initial_velocity_std ** 2),
                                  np.full(12, 2.0 * var_k)])
        self.P[:3, 6:] = np.tile(np.eye(3) * var_k, 4)
        self.P[6:, :3] = self.P[:3, 6:].T

    def update(self, readings: models.SensorReadings, planned_stance: np.ndarray | None = None,
               tau_joints: np.ndarray | None = None) -> models.State:
        """The estimated state at ``readings.t`` (see :class:`StateEstimator`).

        Raises:
            NonFiniteEstimate: The estimate is not finite (names the non-finite reading).
            WBCConfigError: At the first update after a reset, a reading that is not a
                float64 array of its shape.
        """
        m, d = self.model, self.data
        qj, vj = readings.q_joints, readings.v_joints
        qk = self._q_kin
        qk[7:] = qj
        t = float(readings.t)
        first = self._t_prev is None
        if first:
            self._initialize(readings)
        pin.computeJointJacobians(m, d, qk)
        pin.updateFramePlacements(m, d)
        dt = 0.0 if first else t - self._t_prev
        flags = self._flags
        flags[0] = dt > 0.0
        use_torque = tau_joints is not None and self.settings.contact.use_torque_estimate
        flags[4] = use_torque
        if use_torque:
            qg = self._q_g
            qg[3:7] = self._quat
            qg[7:] = qj
            pin.computeGeneralizedGravity(m, self.data_g, qg)  # into data_g.g
            tau = tau_joints if type(tau_joints) is np.ndarray and tau_joints.dtype == _F64 \
                else np.asarray(tau_joints, float)
        else:
            tau = self._no_tau
        flags[2] = planned_stance is not None
        if planned_stance is None:
            plan = self._no_plan
        elif type(planned_stance) is np.ndarray and planned_stance.dtype == _F64:
            plan = planned_stance
        else:
            plan = np.asarray(planned_stance, float)
        q = np.empty(self._nq)
        v = np.empty(self._nv)
        pv = self._p_views
        quat_meas = readings.imu_orientation_xyzw if flags[1] else self._no_quat
        ok = estimator_tick(dt, flags, readings.imu_angular_velocity_in_imu,
                            readings.imu_specific_force_in_imu, quat_meas,
                            readings.foot_force_normal, plan, tau, qj, vj, self._J_view, pv[0],
                            pv[1], pv[2], pv[3], self._g_view, self._par, self._ints, self._chains,
                            self.contact, self._buffers.buf, self._buffers.offsets, q, v)
        if not ok:
            raise NonFiniteEstimate(t, type(self).__name__,
                                    _bad_input(readings, plan, tau, quat_meas))
        self._t_prev = t
        return models.State(t, q, v)


def _bad_input(readings: models.SensorReadings, plan: np.ndarray, tau: np.ndarray,
               quat: np.ndarray) -> str:
    """Which input was not finite (for the error message)."""
    return non_finite_input(readings, (("readings.imu_orientation_xyzw", quat),
                                       ("planned_stance", plan), ("tau_joints", tau)))
