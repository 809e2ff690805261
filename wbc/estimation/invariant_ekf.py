"""``InvariantEKFEstimator``: the contact-aided invariant EKF of Hartley et al. 2020.

The base attitude, velocity and position and the four foot points form one element of
``SE_{2+4}(3)``, with the gyro and accelerometer biases beside it; the IMU propagates it,
the stance legs' forward kinematics (and, while the ground the feet felt is level against
gravity, :mod:`~wbc.estimation.ground_kernels`, the stance feet's height) correct it, with
the right-invariant error of :mod:`~wbc.estimation.iekf_kernels`. Unlike
the linear filter (:class:`~wbc.estimation.kinematic_kf.KinematicKalmanEstimator`) the
attitude is part of the state, so the legs correct it and the accelerometer is used only
to predict: the trot's accelerations do not tilt it, and the gyro bias is estimated all
along (no start-up calibration that motion can spoil). A swing foot is re-anchored at its
kinematics every tick (Hartley et al. 2020's augmentation at touchdown). Per tick:
Pinocchio's frame placements of the encoder angles, then one compiled call
(:func:`~wbc.estimation.iekf_step.iekf_tick`).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from quadwbc import models
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.estimation.attitude_kernels import quat_from_gravity
from quadwbc.wbc.estimation.errors import NonFiniteEstimate
from quadwbc.wbc.estimation.iekf_kernels import I_D, I_P, I_R, I_V, N_ERR
from quadwbc.wbc.estimation.iekf_settings import InvariantEKFSettings
from quadwbc.wbc.estimation.iekf_step import BUFFER_SIZE, IEKF_PARAMS, OFFSETS, iekf_tick
from quadwbc.wbc.estimation.readings_check import check_reading_arrays, non_finite_input
from quadwbc.wbc.kernels.rotation import quat_to_rot

_F64 = np.dtype(np.float64)


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _leg_columns(robot: models.Robot) -> np.ndarray:
    """``[leg_n (4), leg_cols (4 × n_max)]``: the velocity columns of each leg's joints."""
    m = robot.model
    cols = []
    for fid in robot.foot_frame_ids:
        c = []
        for j in m.supports[m.frames[fid].parentJoint]:
            if j > 1:  # the leg's joints, not the free flyer
                c += range(m.joints[j].idx_v, m.joints[j].idx_v + m.joints[j].nv)
        cols.append(c)
    n_max = max(len(c) for c in cols)
    table = np.zeros((4, n_max), np.int64)
    for i, c in enumerate(cols):
        table[i, :len(c)] = c
    return np.concatenate([np.array([len(c) for c in cols], np.int64), table.ravel()])


def _params(robot: models.Robot, s: InvariantEKFSettings) -> np.ndarray:
    """The parameter vector of :func:`iekf_tick` (order :data:`IEKF_PARAMS`)."""
    c = s.contact
    load = robot.weight / 2.0  # one trotting foot's share [N]
    g = np.asarray(robot.gravity, float)
    p = {"gx": g[0], "gy": g[1], "gz": g[2], "var_gyro": s.gyro_noise_std ** 2,
         "var_acc": s.accel_noise_std ** 2, "var_bg": s.gyro_bias_walk_std ** 2,
         "var_ba": s.accel_bias_walk_std ** 2, "var_foot": s.foot_slip_std ** 2,
         "var_kin": s.kinematic_position_std ** 2,
         "var_height": -1.0 if s.foot_height_std is None else s.foot_height_std ** 2,
         "foot_height": s.ground_height + robot.foot_radius,
         "height_gate2": s.height_gate ** 2, "distrust_gain": s.distrust_gain,
         "confidence": c.schedule_confidence, "f0": c.force_threshold * load,
         "fw": c.force_width * load, "max_lo": c.max_log_odds, "p_on": c.p_on,
         "p_off": c.p_off,
         "var_vel": -1.0 if s.kinematic_velocity_std is None else s.kinematic_velocity_std ** 2,
         "foot_radius": robot.foot_radius,
         "level_gate": -1.0 if s.level_gate_deg is None else math.radians(s.level_gate_deg),
         "level_time": s.level_time,
         "var_tilt": -1.0 if s.ahrs_tilt_std_deg is None
         else math.radians(s.ahrs_tilt_std_deg) ** 2}
    return np.array([float(p[k]) for k in IEKF_PARAMS])


class InvariantEKFEstimator:
    """Base pose and velocity, IMU biases, from the IMU and the stance legs (module docstring).

    Args:
        robot: The robot (its legs, foot frames and foot radius).
        settings: Noise model and options (None: the defaults).

    Attributes:
        contact: Fused contact state per foot, ``(4,)`` bool.
        contact_probability: Fused contact probability per foot, ``(4,)``.
        R, v, p, d: The state: attitude (3 × 3), base velocity and position (world), the
            foot points (4 × 3, world) — views into the filter's buffer.
        gyro_bias, accel_bias: The estimated IMU biases [rad/s], [m/s²].
        P: The covariance of the error ``[ξ_R, ξ_v, ξ_p, ξ_d1..4, ζ_g, ζ_a]``, ``(27, 27)``.
        footholds: Each leg's last stance point (world, estimated), ``(4, 3)``.
        ground_plane: ``(a, b, c)`` of the plane ``z = a + b x + c y`` through them.
    """

    def __init__(self, robot: models.Robot, settings: InvariantEKFSettings | None = None):
        settings = InvariantEKFSettings() if settings is None else settings
        if not isinstance(settings, InvariantEKFSettings):
            raise WBCConfigError("settings", "must be an InvariantEKFSettings, got "
                                 f"{type(settings).__name__}")
        self.robot = robot
        self.settings = settings
        self.model = robot.model
        self.data = robot.new_data()
        self._nq, self._nv = robot.nq, robot.nv
        self._q_kin = np.zeros(robot.nq)
        self._q_kin[6] = 1.0
        self._p_views = [self.data.oMf[f].translation for f in robot.foot_frame_ids]
        self._J_view = self.data.J
        self._use_velocity = settings.kinematic_velocity_std is not None
        self._legs = _leg_columns(robot)
        self._par = _params(robot, settings)
        self._buf = np.zeros(BUFFER_SIZE)
        view = {k: self._buf[a:b] for k, (a, b) in OFFSETS.items()}
        self.R = view["R"].reshape(3, 3)
        self.v, self.p, self.d = view["v"], view["p"], view["d"].reshape(4, 3)
        self.gyro_bias, self.accel_bias = view["bg"], view["ba"]
        self.P = view["P"].reshape(N_ERR, N_ERR)
        self.contact_probability = view["p_contact"]
        self.footholds = view["holds"].reshape(4, 3)
        self.ground_plane = view["plane"]
        self._f_lp, self._v_lp, self._up = view["f_lp"], view["v_lp"], view["up"]
        self._level, self._felt = view["level"], view["felt"]
        self.contact = np.zeros(4, bool)
        self._flags = np.zeros(4, np.int64)
        self._flags[2] = settings.contact.use_force_sensor
        self._no_plan = np.zeros(4)
        self._no_quat = np.array([0.0, 0.0, 0.0, 1.0])
        self.reset()

    def reset(self) -> None:
        """Forget the state: the next update initialises from its readings."""
        self._t_prev = None
        self._buf[:] = 0.0
        self.R[:] = np.eye(3)
        self.contact[:] = False

    def _check_readings(self, readings: models.SensorReadings) -> None:
        """Each array the compiled tick reads is float64 of its shape (checked once)."""
        nj = self.robot.nj
        check_reading_arrays(readings, [
            ("q_joints", nj), ("v_joints", nj), ("imu_angular_velocity_in_imu", 3),
            ("imu_specific_force_in_imu", 3), ("foot_force_normal", 4)])

    @property
    def ground_level(self) -> bool:
        """Whether the last update took the ground for level (its height rows on)."""
        return bool(self._level[0])

    @property
    def felt_level(self) -> float:
        """The height [m] the level ground's rows hold the stance feet's centres at."""
        return float(self._felt[0])

    @property
    def ground_tilt_deg(self) -> float:
        """The last level test's angle [deg]: measured "up" against the footholds' normal."""
        return math.degrees(float(self._level[1]))

    def _initialize(self, readings: models.SensorReadings, plan: np.ndarray | None) -> None:
        """Roll and pitch from the feet or the accelerometer, yaw 0, at rest, on the ground.

        With the flat-ground rows on and all four feet planned in stance (or loaded), the
        base's "up" is the normal of the plane through the feet (:func:`feet_plane_normal`)
        if it is within ``level_gate_deg`` of the measured specific force (level ground:
        the accelerometer's bias, 20 mg: 1.1°, does not tilt the start); otherwise it is
        the measured specific force (on a slope the feet's plane is not level), or the AHRS's
        "up" when it reports an attitude (``ahrs_tilt_std_deg``).

        The covariance is set in the standard errors ``e = (δθ, δv, δp, n_1..4, δb)``
        (independent) and mapped to the right-invariant ones: ``ξ_v = δv + v̂×δθ``,
        ``ξ_p = δp + p̂×δθ``, ``ξ_d_i = ξ_p + n_i``.
        """
        self._check_readings(readings)
        s = self.settings
        pin.framesForwardKinematics(self.model, self.data, self._q_kin)
        r_feet = np.array([p.copy() for p in self._p_views])
        standing = plan is not None and bool(np.all(plan > 0.5)) or bool(
            np.all(readings.foot_force_normal > self._par[IEKF_PARAMS.index("f0")]))
        f = np.asarray(readings.imu_specific_force_in_imu, float)
        flat = s.foot_height_std is not None and standing
        if flat and s.level_gate_deg is not None:
            n = feet_plane_normal(r_feet)
            c = float(n @ f) / max(float(np.linalg.norm(f)), 1e-12)
            flat = math.degrees(math.acos(min(1.0, max(-1.0, c)))) <= s.level_gate_deg
        up = feet_plane_normal(r_feet) if flat else f
        if not flat and s.ahrs_tilt_std_deg is not None \
                and readings.imu_orientation_xyzw is not None:  # the AHRS's up, body frame
            up = pin.Quaternion(np.asarray(readings.imu_orientation_xyzw, float)).matrix()[2]
        quat = np.zeros(4)
        quat_from_gravity(up, quat)
        quat_to_rot(quat / np.linalg.norm(quat), self.R)
        d_feet = r_feet @ self.R.T  # R r_i
        self.p[:] = 0.0
        self.p[2] = s.ground_height + self.robot.foot_radius - float(np.min(d_feet[:, 2]))
        self.v[:] = 0.0
        self.d[:] = self.p + d_feet
        self.footholds[:] = self.d
        self._f_lp[:] = self.R @ f
        self._v_lp[:] = 0.0
        self._up[:] = self._f_lp
        self.ground_plane[:] = (float(np.mean(self.d[:, 2])), 0.0, 0.0)
        self._felt[:] = (self._par[IEKF_PARAMS.index("foot_height")], 0.0)
        self.gyro_bias[:] = 0.0
        self.accel_bias[:] = 0.0
        sigma = np.r_[s.initial_tilt_std, s.initial_tilt_std, s.initial_yaw_std,
                      np.full(3, s.initial_velocity_std), np.full(3, s.kinematic_position_std),
                      np.full(12, s.kinematic_position_std), np.full(3, s.initial_gyro_bias_std),
                      np.full(3, s.initial_accel_bias_std)]
        T = np.eye(N_ERR)
        T[I_V:I_V + 3, I_R:I_R + 3] = _skew(self.v)
        T[I_P:I_P + 3, I_R:I_R + 3] = _skew(self.p)
        for i in range(4):
            o = I_D + 3 * i
            T[o:o + 3, I_R:I_R + 3] = _skew(self.p)
            T[o:o + 3, I_P:I_P + 3] = np.eye(3)
        self.P[:] = T @ np.diag(sigma ** 2) @ T.T

    def update(self, readings: models.SensorReadings, planned_stance: np.ndarray | None = None,
               tau_joints: np.ndarray | None = None) -> models.State:
        """The estimated state at ``readings.t`` (see :class:`StateEstimator`).

        ``tau_joints`` is not used (the contact comes from the schedule and the foot force
        sensors).

        Raises:
            NonFiniteEstimate: The estimate is not finite (names the non-finite reading).
            WBCConfigError: At the first update after a reset, a reading that is not a
                float64 array of its shape.
        """
        qk = self._q_kin
        qk[7:] = readings.q_joints
        t = float(readings.t)
        first = self._t_prev is None
        if first:
            self._initialize(readings, planned_stance)
        if self._use_velocity:
            pin.computeJointJacobians(self.model, self.data, qk)
            pin.updateFramePlacements(self.model, self.data)
        else:
            pin.framesForwardKinematics(self.model, self.data, qk)
        dt = 0.0 if first else t - self._t_prev
        flags = self._flags
        flags[0] = dt > 0.0
        flags[1] = planned_stance is not None
        if planned_stance is None:
            plan = self._no_plan
        elif type(planned_stance) is np.ndarray and planned_stance.dtype == _F64:
            plan = planned_stance
        else:
            plan = np.asarray(planned_stance, float)
        quat = readings.imu_orientation_xyzw
        flags[3] = quat is not None and self._par[IEKF_PARAMS.index("var_tilt")] > 0.0
        if not flags[3]:
            quat = self._no_quat
        elif not (type(quat) is np.ndarray and quat.dtype == _F64):
            quat = np.asarray(quat, float)
        q = np.empty(self._nq)
        v = np.empty(self._nv)
        pv = self._p_views
        ok = iekf_tick(dt, flags, readings.imu_angular_velocity_in_imu,
                       readings.imu_specific_force_in_imu, readings.foot_force_normal, plan,
                       quat, readings.q_joints, readings.v_joints, pv[0], pv[1], pv[2], pv[3],
                       self._J_view, self._legs, self._par, self.contact, self._buf, q, v)
        if not ok:
            raise NonFiniteEstimate(t, type(self).__name__, non_finite_input(
                readings, (("planned_stance", plan), ("readings.imu_orientation_xyzw", quat))))
        self._t_prev = t
        return models.State(t, q, v)


def feet_plane_normal(r_feet: np.ndarray) -> np.ndarray:
    """Unit normal of the least-squares plane through the feet ``r_feet`` (4 × 3).

    It points from the feet to the base (the base frame's "up" ``Rᵀ e_z`` when they stand
    on flat ground): the right singular vector of the centred points with the least
    singular value.
    """
    c = r_feet.mean(axis=0)
    n = np.linalg.svd(r_feet - c)[2][-1]
    return -n if n @ c > 0 else n


