"""Settings of the kinematic Kalman estimator and of its contact fusion (validated)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from quadwbc.wbc.errors import WBCConfigError

#: Attitude sources: ``"complementary"`` (gyro + accelerometer, Mahony et al. 2008) or
#: ``"ahrs"`` (the IMU's own orientation output, as Bledt et al. 2018 use it).
ATTITUDE_SOURCES = ("complementary", "ahrs")


def _positive(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise WBCConfigError(f"{owner}.{name}", f"must be a finite number > 0, got {value!r}")


def _nonneg(owner: str, name: str, value: float) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise WBCConfigError(f"{owner}.{name}", f"must be a finite number >= 0, got {value!r}")


def _open_unit(owner: str, name: str, value: float, lo: float = 0.0) -> None:
    if not (isinstance(value, (int, float)) and lo < value < 1):
        raise WBCConfigError(f"{owner}.{name}", f"must be in ({lo:g}, 1), got {value!r}")


def check_ground_and_contact(owner: str, ground_height, contact) -> None:
    """``ground_height`` a finite height [m], ``contact`` a :class:`ContactFusionSettings`."""
    if not (isinstance(ground_height, (int, float)) and math.isfinite(ground_height)):
        raise WBCConfigError(f"{owner}.ground_height",
                             f"must be a finite height [m], got {ground_height!r}")
    if not isinstance(contact, ContactFusionSettings):
        raise WBCConfigError(f"{owner}.contact", "must be a ContactFusionSettings, got "
                             f"{type(contact).__name__}")


def check_level_gate(owner: str, level_gate_deg) -> None:
    """``level_gate_deg`` None or an angle in (0, 90) [deg]."""
    if level_gate_deg is not None and not (isinstance(level_gate_deg, (int, float))
                                           and 0.0 < level_gate_deg < 90.0):
        raise WBCConfigError(f"{owner}.level_gate_deg", "must be an angle in (0, 90) [deg] or "
                             f"None, got {level_gate_deg!r}")


@dataclass(frozen=True)
class ContactFusionSettings:
    """How the contact probability of each foot is formed (after Bledt et al. 2018).

    Each source gives log-odds, clipped (the torque estimate, one tick late and blind to
    the leg's inertia, to ``±torque_max_log_odds``; the others to ``±max_log_odds``), and
    they add (independent
    evidence): the schedule ``logit(0.5 + (c - 0.5)(2s - 1))`` for a planned stance
    ``s ∈ [0, 1]`` with confidence ``c``; the foot force sensor ``(F_n - F_0) / w`` and
    the joint-torque force estimate ``(f_z - F_0') / w'``, thresholds and widths given as
    fractions of the load of one trotting foot, ``m g / 2``. ``p = σ(Σ)``; the foot is in
    contact from ``p > p_on`` until ``p < p_off`` (hysteresis).

    Attributes:
        schedule_confidence: ``c`` in (0.5, 1).
        force_threshold: ``F_0`` [fraction of m g / 2].
        force_width: ``w`` [fraction of m g / 2].
        torque_threshold: ``F_0'`` [fraction of m g / 2].
        torque_width: ``w'`` [fraction of m g / 2].
        use_force_sensor: Whether the foot force sensor is a source.
        use_torque_estimate: Whether the joint-torque force estimate is a source (when
            the torques are given).
        max_log_odds: Clip of the schedule's and the force sensor's log-odds.
        torque_max_log_odds: Clip of the torque estimate's log-odds.
        p_on: Probability that closes the contact.
        p_off: Probability that opens it (``0 < p_off < p_on < 1``).
    """

    schedule_confidence: float = 0.8
    force_threshold: float = 0.01
    force_width: float = 0.005
    torque_threshold: float = 0.25
    torque_width: float = 0.1
    use_force_sensor: bool = True
    use_torque_estimate: bool = True
    max_log_odds: float = 4.0
    torque_max_log_odds: float = 2.0
    p_on: float = 0.6
    p_off: float = 0.4

    def __post_init__(self):
        o = "ContactFusionSettings"
        _open_unit(o, "schedule_confidence", self.schedule_confidence, 0.5)
        for name in ("force_threshold", "force_width", "torque_threshold", "torque_width",
                     "max_log_odds", "torque_max_log_odds"):
            _positive(o, name, getattr(self, name))
        _open_unit(o, "p_on", self.p_on)
        _open_unit(o, "p_off", self.p_off)
        if not self.p_off < self.p_on:
            raise WBCConfigError(f"{o}.p_off",
                                 f"must be < p_on = {self.p_on!r}, got {self.p_off!r}")


@dataclass(frozen=True)
class EstimatorSettings:
    """Noise model and options of :class:`KinematicKalmanEstimator` (SI units).

    Process noise is a white-noise density: per tick of ``dt`` the covariance grows by
    ``std² dt``. A foot's process and measurement noise are scaled by
    ``1 + (1 - trust) distrust_gain`` with its contact trust in [0, 1] (Bledt et al.
    2018 scale them by the phase; legged_control by the same factor).

    Attributes:
        attitude: ``"complementary"`` or ``"ahrs"`` (:data:`ATTITUDE_SOURCES`).
        mahony_kp: Proportional gain of the complementary filter [rad/s].
        mahony_ki: Integral (gyro bias) gain [rad/s²].
        accel_gate: The accelerometer corrects the attitude only while
            ``| |f| - g | < accel_gate g``.
        accel_compensation_time: The complementary filter compares ``f - Rᵀ a`` with
            gravity, ``a`` the filter's base acceleration (its velocity's derivative,
            low-passed with this time constant [s]); None: ``f`` as measured.
        gyro_calibration_time: For this long after a reset [s] the gyro bias is the
            mean gyro over the still samples (``|ω| < still_rate``, ``| |f| - g | <
            still_accel g``): a robot that starts standing calibrates its gyro (0: off).
        still_rate: [rad/s].
        still_accel: [fraction of g].
        position_process_std: Base position [m/√s].
        accel_process_std: Base velocity (accelerometer noise) [m/s/√s].
        foot_process_std: Stance foot position [m/√s].
        kinematic_position_std: Foot position relative to the base [m].
        kinematic_velocity_std: Base velocity from a stance leg [m/s].
        foot_height_std: A stance foot's height above ``ground_height`` [m]; None: no
            height rows (no flat-ground assumption; height then drifts slowly).
        ground_height: Height of the flat ground under the feet [m].
        level_gate_deg: The height rows hold the stance feet at ``ground_height`` while
            the plane through the four legs' last stance points is within this angle of
            level [deg]; on a steeper slope they hold them on that plane (the ground the
            feet felt) instead. None: at ``ground_height`` everywhere.
        distrust_gain: Noise scale of a foot with trust 0 is ``1 + distrust_gain``.
        swing_process_std: Swing foot position [m/√s] (it is free).
        initial_velocity_std: Initial base velocity [m/s].
        contact: Contact fusion settings.
    """

    attitude: str = "complementary"
    mahony_kp: float = 0.2
    mahony_ki: float = 0.01
    accel_gate: float = 0.5
    accel_compensation_time: float | None = 0.05
    gyro_calibration_time: float = 0.5
    still_rate: float = 0.05
    still_accel: float = 0.05
    position_process_std: float = 0.002
    accel_process_std: float = 0.2
    foot_process_std: float = 0.002
    kinematic_position_std: float = 0.002
    kinematic_velocity_std: float = 0.3
    foot_height_std: float | None = 0.005
    ground_height: float = 0.0
    level_gate_deg: float | None = 3.0
    distrust_gain: float = 1e3
    swing_process_std: float = 10.0
    initial_velocity_std: float = 0.5
    contact: ContactFusionSettings = field(default_factory=ContactFusionSettings)

    def __post_init__(self):
        o = "EstimatorSettings"
        if self.attitude not in ATTITUDE_SOURCES:
            raise WBCConfigError(f"{o}.attitude", f"must be one of {', '.join(ATTITUDE_SOURCES)}"
                                 f", got {self.attitude!r}")
        for name in ("mahony_kp", "accel_gate", "still_rate", "still_accel",
                     "position_process_std", "accel_process_std", "foot_process_std",
                     "kinematic_position_std", "kinematic_velocity_std", "swing_process_std",
                     "initial_velocity_std"):
            _positive(o, name, getattr(self, name))
        for name in ("mahony_ki", "distrust_gain", "gyro_calibration_time"):
            _nonneg(o, name, getattr(self, name))
        for name in ("foot_height_std", "accel_compensation_time"):
            if getattr(self, name) is not None:
                _positive(o, name, getattr(self, name))
        check_level_gate(o, self.level_gate_deg)
        check_ground_and_contact(o, self.ground_height, self.contact)
