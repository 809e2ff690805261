"""Settings of the invariant EKF (:class:`InvariantEKFEstimator`), validated."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.estimation.settings import (
    ContactFusionSettings,
    _nonneg,
    _positive,
    check_ground_and_contact,
    check_level_gate,
)

DEG = math.pi / 180.0
G0 = 9.80665


def _schedule_and_force() -> ContactFusionSettings:
    return ContactFusionSettings(use_torque_estimate=False)


@dataclass(frozen=True)
class InvariantEKFSettings:
    """Noise model and options of :class:`InvariantEKFEstimator` (SI units).

    The IMU densities are continuous-time (per tick of ``dt`` a variance grows by
    ``std² dt``), larger than a datasheet's: they also cover what the IMU model leaves
    out (vibration, the contact's impacts sampled at the control rate). The initial bias
    spreads are the BMI088 datasheet's offsets (zero-rate ±1 °/s, zero-g ±20 mg).

    Attributes:
        gyro_noise_std: Gyro white noise [rad/s/√Hz].
        accel_noise_std: Accelerometer white noise [m/s²/√Hz].
        gyro_bias_walk_std: Gyro bias random walk [rad/s²/√Hz].
        accel_bias_walk_std: Accelerometer bias random walk [m/s³/√Hz].
        foot_slip_std: A stance foot's drift [m/√s].
        kinematic_position_std: Foot position relative to the base from the encoders [m].
        kinematic_velocity_std: Base velocity from one stance leg [m/s]; None: no
            velocity rows (the foot points alone carry it).
        foot_height_std: A stance foot's height above ``ground_height`` [m]; None: no
            flat-ground rows. On flat ground these rows make the roll and pitch (and so
            the accelerometer bias) observable from the stance feet: without them a
            straight trot cannot tell a tilt from an accelerometer bias (``b_a / g`` rad).
        height_gate: A height row whose innovation exceeds ``height_gate`` standard
            deviations is skipped (a step under the foot); 0: no gate.
        level_gate_deg: The height rows are used only while the ground the feet felt is
            level: the angle between the accelerometer's low-passed "up" and the normal
            of the plane through the four legs' last stance points at most this [deg]
            (:mod:`~wbc.estimation.ground_kernels`; an accelerometer bias ``b_a`` adds
            ``|b_a| / g`` rad to it). On a steeper slope the filter runs without them,
            as Hartley et al. 2020 publish it: roll and pitch from gravity through the
            IMU model, with the accelerometer bias learnt on level ground. Level again
            (the top of a slope or of stairs), the rows hold the stance feet at the level
            they felt there, not at ``ground_height``
            (:func:`~wbc.estimation.ground_kernels.felt_level`). None: always (the
            flat-ground prior everywhere, at ``ground_height``).
        level_time: Time constant of the low-passes of that test [s].
        ahrs_tilt_std_deg: Off level ground, the roll and pitch of the IMU unit's attitude
            output (``readings.imu_orientation_xyzw``, when it has one) correct the
            filter's, each update with this standard deviation [deg] (its error is
            correlated: 0.5° over ~1 s, a VN-100's, is ``0.5 √(2 · 1 s / dt)`` ≈ 22° per
            1 kHz update as white noise); the gravity reference a calibrated AHRS gives
            where the accelerometer's own bias cannot be told from the slope. None: not
            used.
        ground_height: Height of the flat ground [m].
        distrust_gain: A foot's measurement and slip variances are scaled by
            ``1 + (1 - trust) distrust_gain``.
        initial_tilt_std: Roll and pitch at start [rad] (from the stance feet on flat
            ground, else from the accelerometer).
        initial_yaw_std: Yaw at start (set to 0) [rad].
        initial_velocity_std: Base velocity at start (set to 0) [m/s].
        initial_gyro_bias_std: [rad/s].
        initial_accel_bias_std: [m/s²].
        contact: Contact fusion (the schedule and the foot force sensors; the joint-torque
            estimate is not a source here).
    """

    gyro_noise_std: float = 2e-3
    accel_noise_std: float = 0.1
    gyro_bias_walk_std: float = 1e-4
    accel_bias_walk_std: float = 1e-3
    foot_slip_std: float = 0.002
    kinematic_position_std: float = 0.004
    kinematic_velocity_std: float | None = 0.1
    foot_height_std: float | None = 0.005
    height_gate: float = 4.0
    level_gate_deg: float | None = 3.0
    level_time: float = 1.0
    ahrs_tilt_std_deg: float | None = 22.0
    ground_height: float = 0.0
    distrust_gain: float = 1e3
    initial_tilt_std: float = 2.0 * DEG
    initial_yaw_std: float = 0.01
    initial_velocity_std: float = 0.1
    initial_gyro_bias_std: float = 1.0 * DEG
    initial_accel_bias_std: float = 0.020 * G0
    contact: ContactFusionSettings = field(default_factory=_schedule_and_force)

    def __post_init__(self):
        o = "InvariantEKFSettings"
        for name in ("gyro_noise_std", "accel_noise_std", "gyro_bias_walk_std",
                     "accel_bias_walk_std", "foot_slip_std", "kinematic_position_std",
                     "initial_tilt_std", "initial_yaw_std", "initial_velocity_std",
                     "initial_gyro_bias_std", "initial_accel_bias_std", "level_time"):
            _positive(o, name, getattr(self, name))
        for name in ("height_gate", "distrust_gain"):
            _nonneg(o, name, getattr(self, name))
        for name in ("kinematic_velocity_std", "foot_height_std", "ahrs_tilt_std_deg"):
            if getattr(self, name) is not None:
                _positive(o, name, getattr(self, name))
        check_level_gate(o, self.level_gate_deg)
        check_ground_and_contact(o, self.ground_height, self.contact)
        if self.contact.use_torque_estimate:
            raise WBCConfigError(f"{o}.contact.use_torque_estimate",
                                 "must be False: the invariant EKF fuses the schedule and the "
                                 "foot force sensors only")
