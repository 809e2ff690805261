"""The felt ground and its level test (``wbc.estimation.ground_kernels``), and both
estimators standing still on a 15° slope: the attitude is the true one, the height above
the ground stays put (the flat-ground rows of the filters before assumed level ground)."""

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models import SensorReadings, State
from quadwbc.wbc import WBCConfigError
from quadwbc.wbc.estimation import (
    KF_CLOSED_LOOP,
    EstimatorSettings,
    InvariantEKFEstimator,
    InvariantEKFSettings,
    KinematicKalmanEstimator,
)
from quadwbc.wbc.estimation.evaluation import _roll_pitch
from quadwbc.wbc.estimation.ground_kernels import (
    felt_level,
    fit_plane,
    level_test,
    measured_up,
    plane_height,
    plane_normal,
)
from quadwbc.wbc.estimation.iekf_step import tilt_log


@pytest.fixture(scope="module")
def robot():
    return models.load("solo12")


@pytest.mark.parametrize("seed", range(3))
def test_fit_plane_recovers_a_plane_and_keeps_the_last_one_when_collinear(seed):
    rng = np.random.default_rng(seed)
    a, b, c = rng.normal(0.0, 0.3, 3)
    pts = np.c_[rng.uniform(-0.3, 0.3, (4, 2)), np.zeros(4)]
    pts[:, 2] = a + b * pts[:, 0] + c * pts[:, 1]
    plane = np.zeros(3)
    assert fit_plane(pts, plane)
    np.testing.assert_allclose(plane, [a, b, c], atol=1e-12)
    assert plane_height(plane, 0.1, -0.2) == pytest.approx(a + 0.1 * b - 0.2 * c, abs=1e-12)
    n = np.zeros(3)
    plane_normal(plane, n)  # orthogonal to the plane's in-plane directions, unit, upward
    assert n @ [1.0, 0.0, b] == pytest.approx(0.0, abs=1e-12)
    assert n @ [0.0, 1.0, c] == pytest.approx(0.0, abs=1e-12)
    assert np.linalg.norm(n) == pytest.approx(1.0) and n[2] > 0
    line = np.c_[np.linspace(0, 1, 4), np.linspace(0, 2, 4), np.arange(4.0)]
    before = plane.copy()
    assert not fit_plane(line, plane)
    np.testing.assert_array_equal(plane, before)


@pytest.mark.parametrize("deg", [0.0, 2.0, 15.0, 40.0])
def test_level_test_is_the_angle_between_up_and_the_normal(deg):
    th = math.radians(deg)
    plane = np.array([0.1, math.tan(th), 0.0])  # tilted by θ about y
    assert level_test(np.array([0.0, 0.0, 9.81]), plane, 0.05) == pytest.approx(th, abs=1e-12)
    up = 3.0 * np.array([-math.sin(th), 0.0, math.cos(th)])  # along the normal
    assert level_test(up, plane, 0.05) == pytest.approx(0.0, abs=1e-7)
    assert level_test(np.zeros(3), plane, 0.05) == pytest.approx(0.5 * math.pi)


def test_measured_up_removes_a_constant_acceleration():
    """``f = Rᵀ (a - g)`` with ``a`` constant, ``v = a t``: the low-passed up is ``-g``."""
    rng = np.random.default_rng(0)
    R = pin.exp3(rng.normal(0, 0.3, 3))
    g = np.array([0.0, 0.0, -9.81])
    a = np.array([0.4, -0.2, 0.1])
    f = R.T @ (a - g)
    f_lp, v_lp, up = R @ f, np.zeros(3), np.zeros(3)
    dt, tau = 1e-3, 0.5
    for k in range(1, 10001):
        measured_up(R, f, a * k * dt, dt / (tau + dt), tau, f_lp, v_lp, up)
    np.testing.assert_allclose(up, -g, atol=2e-3)


def test_felt_level_is_the_footholds_height_once_the_ground_turns_level_again():
    """Level from the start: the start's level is kept whatever the footholds (no drift);
    after a slope, the first level tick takes the four footholds' mean height, then holds."""
    holds = np.array([[0.2, 0.1, 0.266], [0.2, -0.1, 0.268], [-0.2, 0.1, 0.264],
                      [-0.2, -0.1, 0.266]])
    felt = np.array([0.016, 0.0])
    assert felt_level(True, holds, felt) == 0.016  # never off level: the start's level
    assert felt_level(False, holds, felt) == 0.016 and felt[1] == 1.0  # a slope: no rows
    assert felt_level(True, holds, felt) == pytest.approx(0.266)  # level again: the tread
    holds[:, 2] += 0.01  # the feet drift on level ground: the level does not follow them
    assert felt_level(True, holds, felt) == pytest.approx(0.266) and felt[1] == 0.0


def test_invariant_ekf_starts_at_the_ground_height(robot):
    est = InvariantEKFEstimator(robot, InvariantEKFSettings(ground_height=0.1))
    q, f = _standing(robot, np.eye(3))
    _stand(est, robot, q, f, 0.01)
    assert est.felt_level == pytest.approx(0.1 + robot.foot_radius)


def _standing(robot, R):
    q = robot.q_nominal.copy()
    q[3:7] = pin.Quaternion(R).coeffs()
    return q, R.T @ -np.asarray(robot.gravity, float)


def _readings(robot, t, q, f):
    return SensorReadings(
        t=t, q_joints=q[7:].copy(), v_joints=np.zeros(robot.nj),
        imu_angular_velocity_in_imu=np.zeros(3), imu_specific_force_in_imu=f.copy(),
        imu_orientation_xyzw=q[3:7].copy(), foot_force_normal=np.full(4, robot.weight / 4),
        contact=np.ones(4, bool), ground_truth=State(t, q, np.zeros(robot.nv)))


def _height_above_feet(p_base, feet):
    """Distance [m] of the base above the plane through the feet (sphere centres)."""
    plane = np.zeros(3)
    assert fit_plane(feet, plane)
    n = np.zeros(3)
    plane_normal(plane, n)
    return float(n @ (p_base - feet.mean(axis=0)))


def _stand(est, robot, q, f, seconds=5.0):
    states = [est.update(_readings(robot, k * 1e-3, q, f), np.ones(4))
              for k in range(int(seconds * 1000))]
    return states[0], states[-1]


@pytest.mark.parametrize("axis", [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0)], ids=["side", "up"])
def test_invariant_ekf_on_a_15_degree_slope_keeps_the_true_attitude(robot, axis):
    """Standing still, base parallel to a 15° slope, an exact IMU: the feet's plane is 15° off
    gravity, so the level test turns the flat-ground rows off; the attitude is gravity's
    (within 0.2° of the truth), the base stays at its height above the feet."""
    R = pin.exp3(math.radians(15.0) * np.array(axis))
    q, f = _standing(robot, R)
    est = InvariantEKFEstimator(robot)
    first, last = _stand(est, robot, q, f)
    err = np.abs(_roll_pitch(last.q[None, 3:7]) - _roll_pitch(q[None, 3:7])).max()
    assert math.degrees(err) < 0.2
    assert not est.ground_level and est.ground_tilt_deg == pytest.approx(15.0, abs=0.05)
    # the true height above the feet's plane: the base frame's z at the nominal joints
    data = robot.new_data()
    q0 = robot.q_nominal.copy()
    q0[:3] = 0.0
    pin.framesForwardKinematics(robot.model, data, q0)
    feet = np.array([data.oMf[i].translation for i in robot.foot_frame_ids])
    h_true = _height_above_feet(np.zeros(3), feet)
    assert _height_above_feet(last.q[:3], est.d) == pytest.approx(h_true, abs=1e-4)
    assert abs(last.q[2] - first.q[2]) < 1e-4
    # the filter before the level test levels the feet: 15° off
    old = InvariantEKFEstimator(robot, InvariantEKFSettings(level_gate_deg=None))
    _, last = _stand(old, robot, q, f, 1.0)
    err = np.abs(_roll_pitch(last.q[None, 3:7]) - _roll_pitch(q[None, 3:7])).max()
    assert math.degrees(err) > 14.0


def test_invariant_ekf_on_level_ground_keeps_its_height_rows(robot):
    """A 2° accelerometer bias on level ground stays within the 3° gate: the rows stay on
    and the feet, not the biased accelerometer, give the attitude."""
    q, f = _standing(robot, np.eye(3))
    ba = 9.81 * math.tan(math.radians(2.0)) * np.array([1.0, 0.0, 0.0])
    est = InvariantEKFEstimator(robot)
    _, last = _stand(est, robot, q, f + ba, 3.0)
    assert est.ground_level and est.ground_tilt_deg == pytest.approx(2.0, abs=0.1)
    assert np.degrees(np.abs(_roll_pitch(last.q[None, 3:7]))).max() < 0.05


def test_linear_filter_on_a_15_degree_slope_keeps_its_height(robot):
    """The linear filter (AHRS attitude) standing on a 15° side slope: its height rows hold
    the stance feet on the plane they felt, so the base stays put; the flat-ground rows of
    before pulled every foot to ``ground_height`` and the base down by over 1 cm."""
    q, f = _standing(robot, pin.exp3(math.radians(15.0) * np.array([1.0, 0.0, 0.0])))
    est = KinematicKalmanEstimator(robot, KF_CLOSED_LOOP)
    first, last = _stand(est, robot, q, f)
    assert not est.ground_level
    assert abs(last.q[2] - first.q[2]) < 1e-4
    np.testing.assert_allclose(est.ground_plane[1:], [0.0, math.tan(math.radians(15.0))],
                               atol=1e-3)
    old = KinematicKalmanEstimator(robot, dataclasses.replace(KF_CLOSED_LOOP,
                                                              level_gate_deg=None))
    first, last = _stand(old, robot, q, f)
    assert old.ground_level and first.q[2] - last.q[2] > 0.01


@pytest.mark.parametrize("cls", [EstimatorSettings, InvariantEKFSettings])
@pytest.mark.parametrize("value", [0.0, -1.0, 90.0, float("nan"), "3"])
def test_bad_level_gate_is_one_clear_line(cls, value):
    with pytest.raises(WBCConfigError, match=rf"{cls.__name__}.level_gate_deg: must be an "
                       r"angle in \(0, 90\) \[deg\] or None"):
        cls(level_gate_deg=value)


@pytest.mark.parametrize("seed", range(3))
def test_tilt_log_is_pinocchios_log3(seed):
    rng = np.random.default_rng(seed)
    Rm = pin.exp3(rng.normal(0, 1.0, 3))
    R = pin.exp3(rng.normal(0, 0.3, 3)) @ Rm
    phi = np.zeros(3)
    tilt_log(R, Rm, phi)
    np.testing.assert_allclose(phi, pin.log3(R @ Rm.T), atol=1e-10)


def test_off_level_ground_the_ahrs_tilt_replaces_the_biased_accelerometer(robot):
    """On a 15° slope with a 2° accelerometer bias: with the IMU unit's attitude output the
    roll/pitch error stays under 0.2°; without it (``imu_orientation_xyzw=None``) the
    filter has only the biased accelerometer and sits near 2° off."""
    R = pin.exp3(math.radians(15.0) * np.array([1.0, 0.0, 0.0]))
    q, f = _standing(robot, R)
    ba = 9.81 * math.tan(math.radians(2.0)) * np.array([1.0, 0.0, 0.0])
    errs = []
    for ahrs in (True, False):
        est = InvariantEKFEstimator(robot)
        s = None
        for k in range(5000):
            r = _readings(robot, k * 1e-3, q, f + ba)
            if not ahrs:
                r = dataclasses.replace(r, imu_orientation_xyzw=None)
            s = est.update(r, np.ones(4))
        assert not est.ground_level
        errs.append(math.degrees(np.abs(_roll_pitch(s.q[None, 3:7])
                                        - _roll_pitch(q[None, 3:7])).max()))
    assert errs[0] < 0.2 and 1.5 < errs[1] < 2.5
