"""The estimators a closed-loop run can choose by name (``quad sim --estimator``).

``"iekf"`` (the default): the contact-aided invariant EKF (Hartley et al. 2020,
:class:`InvariantEKFEstimator`), attitude and IMU biases in its state; ``"kf"``: the linear
filter of Bledt et al. 2018 (:class:`KinematicKalmanEstimator`) with the IMU unit's attitude
output (:data:`KF_CLOSED_LOOP`). On level ground the invariant EKF is the more accurate
(the 30 s closed-loop trots of ``benchmarks/estimator_accuracy.py --closed-loop
--estimators kf iekf``: roll/pitch error max 0.19–0.34° against 1.52°, the simulated
AHRS's own error), because on level ground it takes roll and pitch from the stance feet.
That prior is used only while the ground the feet felt is level against the accelerometer's
gravity (:mod:`~wbc.estimation.ground_kernels`, ``level_gate_deg``); off level ground
roll and pitch come from the IMU unit's attitude output (``ahrs_tilt_std_deg``). On go1's
15° side slope it walks at 0.300 m/s under the MPC (roll/pitch error 0.86°), where the
filter with the prior everywhere rolled over at 1.2 s, and solo12 walks 20° up and down
(``estimator_accuracy.py --slopes``).
"""

from __future__ import annotations

from collections.abc import Callable

from quadwbc import models
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.estimation.estimator import StateEstimator
from quadwbc.wbc.estimation.invariant_ekf import InvariantEKFEstimator
from quadwbc.wbc.estimation.kinematic_kf import KinematicKalmanEstimator
from quadwbc.wbc.estimation.settings import ContactFusionSettings, EstimatorSettings

#: The linear filter as a closed loop runs it: the IMU unit's attitude output, as Bledt et
#: al. 2018 use the VectorNav's (the gyro-and-accelerometer Mahony attitude calibrates its
#: gyro at start-up while the controller already levels the base on that estimate, takes
#: the motion for bias and drifts: solo12 fell at 3-4 s with realistic sensors), the contact
#: from the gait schedule and the foot force sensors (the joint-torque force estimate is
#: circular when the torques are the controller's own for its planned stance).
KF_CLOSED_LOOP = EstimatorSettings(
    attitude="ahrs", contact=ContactFusionSettings(use_torque_estimate=False))

#: Name -> factory ``robot -> estimator``.
ESTIMATORS: dict[str, Callable[[models.Robot], StateEstimator]] = {
    "iekf": lambda robot: InvariantEKFEstimator(robot),
    "kf": lambda robot: KinematicKalmanEstimator(robot, KF_CLOSED_LOOP),
}
#: The estimator names.
ESTIMATOR_NAMES: tuple[str, ...] = tuple(ESTIMATORS)
#: What ``quad sim --state estimated`` uses unless told otherwise.
DEFAULT_ESTIMATOR = "iekf"


def make_estimator(name: str, robot: models.Robot) -> StateEstimator:
    """A new estimator of ``robot`` by its name in :data:`ESTIMATORS`.

    Raises:
        WBCConfigError: Unknown name (lists the names).
    """
    if name not in ESTIMATORS:
        raise WBCConfigError("estimator", f"unknown {name!r}; available: "
                             f"{', '.join(ESTIMATOR_NAMES)}")
    return ESTIMATORS[name](robot)
