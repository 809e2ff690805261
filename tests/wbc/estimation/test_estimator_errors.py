"""The estimator seam: ground truth, the protocol, bad settings and non-finite input."""

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest
from estimation_runs import observe

from quadwbc import models, wbc
from quadwbc.models import SensorReadings, State
from quadwbc.sim import Log
from quadwbc.wbc import MissingGroundTruth, WBCConfigError
from quadwbc.wbc.estimation import (
    ContactFusionSettings,
    EstimatorSettings,
    GroundTruthEstimator,
    KinematicKalmanEstimator,
    NonFiniteEstimate,
    StateEstimator,
    require_finite,
)


@pytest.fixture(scope="module")
def robot():
    return models.load("solo12")


def _readings(robot, t=0.0, truth=True, **change):
    q, v = robot.q_nominal.copy(), np.zeros(robot.nv)
    fields = dict(t=t, q_joints=q[7:].copy(), v_joints=v[6:].copy(),
                  imu_angular_velocity_in_imu=np.zeros(3),
                  imu_specific_force_in_imu=np.array([0.0, 0.0, 9.81]),
                  imu_orientation_xyzw=np.array([0.0, 0.0, 0.0, 1.0]),
                  foot_force_normal=np.full(4, robot.weight / 4), contact=np.ones(4, bool),
                  ground_truth=State(t, q, v) if truth else None)
    fields.update(change)
    return SensorReadings(**fields)


def test_ground_truth_estimator_round_trip(robot):
    est = GroundTruthEstimator()
    r = _readings(robot)
    assert est.update(r) is r.ground_truth
    assert est.update(r, np.ones(4), np.zeros(robot.nj)) is r.ground_truth
    with pytest.raises(MissingGroundTruth):
        est.update(_readings(robot, truth=False))


def test_both_estimators_satisfy_the_protocol(robot):
    assert isinstance(GroundTruthEstimator(), StateEstimator)
    assert isinstance(KinematicKalmanEstimator(robot), StateEstimator)


def test_kalman_estimator_returns_the_project_state_layout(robot):
    est = KinematicKalmanEstimator(robot)
    r = _readings(robot)
    s = est.update(r)
    assert s.q.shape == (robot.nq,) and s.v.shape == (robot.nv,)
    np.testing.assert_array_equal(s.q[7:], r.q_joints)
    np.testing.assert_array_equal(s.v[6:], r.v_joints)
    assert np.linalg.norm(s.q[3:7]) == pytest.approx(1.0)
    # the lowest foot sphere rests on the ground
    assert s.q[2] == pytest.approx(r.ground_truth.q[2] - _lowest_foot(robot) + robot.foot_radius,
                                   abs=1e-9)
    s2 = est.update(_readings(robot, t=1e-3))
    assert s2 is not s and s2.q is not s.q  # fresh arrays every tick


def _lowest_foot(robot):
    d = robot.new_data()
    pin.framesForwardKinematics(robot.model, d, robot.q_nominal)
    return min(d.oMf[f].translation[2] for f in robot.foot_frame_ids)


def test_reset_starts_over(robot):
    est = KinematicKalmanEstimator(robot)
    first = est.update(_readings(robot))
    for k in range(1, 50):
        est.update(_readings(robot, t=k * 1e-3, imu_specific_force_in_imu=np.array([1., 0, 9.81])))
    est.reset()
    again = est.update(_readings(robot, t=5.0))
    np.testing.assert_array_equal(again.q, first.q)
    np.testing.assert_array_equal(again.v, first.v)


@pytest.mark.parametrize("field", ["q_joints", "v_joints", "imu_angular_velocity_in_imu",
                                   "imu_specific_force_in_imu", "foot_force_normal"])
def test_non_finite_reading_raises_naming_it(robot, field):
    est = KinematicKalmanEstimator(robot)
    est.update(_readings(robot))
    bad = np.array(getattr(_readings(robot), field), float)
    bad[0] = math.nan
    with pytest.raises(NonFiniteEstimate, match=rf"readings\.{field} has NaN/Inf"):
        est.update(_readings(robot, t=1e-3, **{field: bad}))


def test_complementary_attitude_does_not_read_the_orientation(robot):
    """An IMU with gyro + accelerometer only (orientation None or NaN) is enough."""
    est = KinematicKalmanEstimator(robot)
    a = est.update(_readings(robot, imu_orientation_xyzw=None))
    b = est.update(_readings(robot, t=1e-3, imu_orientation_xyzw=np.full(4, math.nan)))
    assert np.all(np.isfinite(a.q)) and np.all(np.isfinite(b.q))
    ahrs = KinematicKalmanEstimator(robot, EstimatorSettings(attitude="ahrs"))
    with pytest.raises(WBCConfigError, match=r"readings\.imu_orientation_xyzw: must be"):
        ahrs.update(_readings(robot, imu_orientation_xyzw=None))
    ahrs.update(_readings(robot))
    with pytest.raises(NonFiniteEstimate, match=r"readings\.imu_orientation_xyzw has NaN"):
        ahrs.update(_readings(robot, t=1e-3, imu_orientation_xyzw=np.full(4, math.nan)))


def test_wrongly_shaped_reading_one_line(robot):
    est = KinematicKalmanEstimator(robot)
    with pytest.raises(WBCConfigError, match=r"readings\.foot_force_normal: must be a float64 "
                                             r"array of shape \(4,\), got float64 array of "
                                             r"shape \(3,\)"):
        est.update(_readings(robot, foot_force_normal=np.zeros(3)))
    with pytest.raises(WBCConfigError, match=r"readings\.q_joints: .* got list"):
        est.update(_readings(robot, q_joints=list(robot.q_nominal[7:])))


def test_non_finite_torque_raises(robot):
    est = KinematicKalmanEstimator(robot)
    est.update(_readings(robot))
    tau = np.zeros(robot.nj)
    tau[2] = math.inf
    with pytest.raises(NonFiniteEstimate, match=r"tau_joints has NaN/Inf"):
        est.update(_readings(robot, t=1e-3), np.ones(4), tau)


def test_require_finite(robot):
    q, v = robot.q_nominal.copy(), np.zeros(robot.nv)
    s = State(0.5, q, v)
    assert require_finite(s, "mine") is s
    v[4] = math.nan
    with pytest.raises(NonFiniteEstimate, match=r"mine estimate at t = 0.5000 s is not finite "
                                                r"\(v\[4\] = nan\)"):
        require_finite(s, "mine")


class _NanAfter:
    """An estimator whose state turns NaN at t >= 0.05 s (checked with require_finite)."""

    def reset(self):
        pass

    def update(self, readings, planned_stance=None, tau_joints=None):
        s = readings.ground_truth
        if readings.t >= 0.05:
            s = State(s.t, s.q * math.nan, s.v)
        return require_finite(s, "NanAfter")


def test_non_finite_estimate_stops_the_run_and_keeps_the_log(robot, tmp_path):
    path = tmp_path / "run"
    with pytest.raises(NonFiniteEstimate):
        observe(robot, wbc.standing_reference(robot), 1.0, _NanAfter(), log_path=path)
    log = Log.load(next(tmp_path.iterdir()))
    assert log.metadata["stop_reason"].startswith("error: NonFiniteEstimate: wbc: NanAfter "
                                                  "estimate at t = 0.05")
    assert 40 <= len(log.t) <= 60


_BAD_SETTINGS = [
    ("attitude", "gps", r"EstimatorSettings\.attitude: must be one of complementary, ahrs"),
    ("mahony_kp", 0.0, r"EstimatorSettings\.mahony_kp: must be a finite number > 0"),
    ("mahony_ki", -1.0, r"EstimatorSettings\.mahony_ki: must be a finite number >= 0"),
    ("accel_process_std", math.nan, r"EstimatorSettings\.accel_process_std: must be a finite"),
    ("foot_height_std", -0.1, r"EstimatorSettings\.foot_height_std: must be a finite number"),
    ("accel_compensation_time", 0.0, r"EstimatorSettings\.accel_compensation_time: must be"),
    ("ground_height", math.inf, r"EstimatorSettings\.ground_height: must be a finite height"),
    ("gyro_calibration_time", -1.0, r"EstimatorSettings\.gyro_calibration_time: must be"),
    ("contact", "yes", r"EstimatorSettings\.contact: must be a ContactFusionSettings"),
]


@pytest.mark.parametrize("field,value,message", _BAD_SETTINGS)
def test_estimator_settings_out_of_range_one_line(field, value, message):
    with pytest.raises(WBCConfigError, match=message) as exc:
        EstimatorSettings(**{field: value})
    assert "\n" not in str(exc.value)


_BAD_CONTACT = [
    ("schedule_confidence", 0.5, r"schedule_confidence: must be in \(0.5, 1\)"),
    ("force_threshold", 0.0, r"force_threshold: must be a finite number > 0"),
    ("torque_width", -1.0, r"torque_width: must be a finite number > 0"),
    ("p_on", 1.0, r"p_on: must be in \(0, 1\)"),
    ("p_off", 0.7, r"p_off: must be < p_on = 0.6, got 0.7"),
]


@pytest.mark.parametrize("field,value,message", _BAD_CONTACT)
def test_contact_settings_out_of_range_one_line(field, value, message):
    with pytest.raises(WBCConfigError, match=r"ContactFusionSettings\." + message) as exc:
        ContactFusionSettings(**{field: value})
    assert "\n" not in str(exc.value)


def test_estimator_rejects_other_settings(robot):
    with pytest.raises(WBCConfigError, match=r"settings: must be an EstimatorSettings"):
        KinematicKalmanEstimator(robot, {"attitude": "ahrs"})


def test_settings_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        EstimatorSettings().mahony_kp = 3.0
