"""Virtual sensors: exact when ideal, documented noise/bias/quantisation/saturation, rates,
seeded."""

import numpy as np
import pinocchio as pin
import pytest
from sim_helpers import HoldController, pd_hold, raised

from quadwbc import sim
from quadwbc.sim import ContactSwitch, EncoderModel, FootForceSensor, ImuModel, SensorSuite


def _standing(robot, steps=1500):
    s = sim.Simulator(robot)
    cmd = pd_hold(robot, *((5.0, 0.1) if robot.name == "solo12" else (40.0, 2.0)))
    for _ in range(steps):
        s.step(cmd)
    return s


def test_ideal_suite_is_exact_and_fills_ground_truth(solo):
    s = _standing(solo)
    r = SensorSuite(solo).read(s)
    np.testing.assert_array_equal(r.q_joints, s.q[7:])
    np.testing.assert_array_equal(r.v_joints, s.v[6:])
    np.testing.assert_array_equal(r.imu_angular_velocity_in_imu, s.v[3:6])
    np.testing.assert_array_equal(r.imu_orientation_xyzw, s.q[3:7])
    np.testing.assert_array_equal(r.ground_truth.q, s.q)
    assert r.ground_truth.t == s.t
    # standing still: the accelerometer reads +g up, the feet share the weight
    np.testing.assert_allclose(r.imu_specific_force_in_imu, [0, 0, 9.81], atol=0.05)
    assert abs(r.foot_force_normal.sum() - solo.mass * 9.81) < 0.01 * solo.mass * 9.81
    assert r.contact.all()


def test_accelerometer_reads_zero_in_free_fall_and_rotates_with_the_base(solo):
    s = sim.Simulator(solo)
    q = raised(solo.q_nominal, 1.0)
    R = pin.utils.rpyToMatrix(0.3, -0.2, 0.5)
    q[3:7] = pin.Quaternion(R).coeffs()
    v = np.zeros(solo.nv)
    v[3:6] = (0.0, 0.0, 0.0)
    s.reset(q, v)
    s.step(np.zeros(solo.nj))
    r = SensorSuite(solo).read(s)
    np.testing.assert_allclose(r.imu_specific_force_in_imu, 0.0, atol=1e-9)
    # at rest on a support (a = 0) the specific force is R^T (0, 0, g)
    s.reset(q, v)
    f = SensorSuite(solo).true_specific_force(s)
    np.testing.assert_allclose(f, R.T @ [0, 0, 9.81], atol=1e-12)


def test_encoder_quantisation_and_noise():
    robot = sim_robot()
    s = sim.Simulator(robot)
    res = 2 * np.pi / 2**12
    suite = SensorSuite(robot, encoders=EncoderModel(resolution=res, noise_std=0.0,
                                                     velocity_noise_std=0.1), seed=1)
    r = suite.read(s)
    np.testing.assert_allclose(r.q_joints / res, np.round(r.q_joints / res), atol=1e-9)
    assert np.abs(r.q_joints - s.q[7:]).max() <= res / 2 + 1e-12
    vs = np.array([suite._encoders(s.q[7:], s.v[6:])[1] for _ in range(400)])
    assert abs(vs.std() - 0.1) < 0.01 and abs(vs.mean()) < 0.01


def sim_robot():
    from quadwbc import models

    return models.load("solo12")


def test_fsr_range_saturation_and_gain_error(solo, go1):
    fsr = FootForceSensor(range_min=0.1, range_max=20.0, gain_error=0.1, noise_rel=0.0)
    suite = SensorSuite(solo, foot_force=fsr, seed=3)
    assert np.all(np.abs(suite.fsr_gain - 1.0) <= 0.1) and np.ptp(suite.fsr_gain) > 0
    fn = np.array([0.05, 5.0, 19.0, 200.0])
    y = suite._fsr(fn)
    assert y[0] == 0.0  # below the 0.1 N threshold
    np.testing.assert_allclose(y[1], suite.fsr_gain[1] * 5.0)
    assert y[3] == 20.0  # saturated
    # the FSR 406's 20 N saturates under a standing Go1; for_robot widens the range
    s = _standing(go1, steps=1200)
    true = SensorSuite.true_normal_forces(s)
    y = SensorSuite(go1, foot_force=FootForceSensor(noise_rel=0.0)).read(s).foot_force_normal
    heavy = true > 20.0 / 0.925
    assert heavy.sum() >= 2 and np.all(y[heavy] == 20.0) and np.all(y <= 20.0)
    wide = FootForceSensor.for_robot(go1)
    assert wide.range_max == pytest.approx(3 * go1.mass * 9.81 / 2)
    y = SensorSuite(go1, foot_force=wide, seed=0).read(s).foot_force_normal
    assert np.all(y < wide.range_max) and abs(y.sum() / (go1.mass * 9.81) - 1) < 0.15


def test_imu_bias_and_noise_statistics(solo):
    s = _standing(solo)
    imu = ImuModel(gyro_noise_std=0.01, gyro_bias_std=0.05, accel_noise_std=0.0,
                   accel_bias_std=0.0, orientation_noise_std=0.0)
    suite = SensorSuite(solo, imu=imu, seed=11)
    g = np.array([suite.read(s).imu_angular_velocity_in_imu for _ in range(2000)])
    np.testing.assert_allclose(g.mean(0), suite.gyro_bias + s.v[3:6], atol=0.002)
    np.testing.assert_allclose(g.std(0), 0.01, rtol=0.1)
    assert np.linalg.norm(suite.gyro_bias) > 0.01  # a bias was drawn


def test_sensor_rates_sample_and_hold(solo):
    s = sim.Simulator(solo)
    s.reset(raised(solo.q_nominal, 0.3))
    suite = SensorSuite(solo, imu=ImuModel(rate_hz=100.0), contact_switch=ContactSwitch())
    vals, ts = [], []
    for _ in range(40):  # 20 ms at 0.5 ms
        vals.append(suite.read(s).imu_specific_force_in_imu[2])
        ts.append(s.t)
        s.step(np.zeros(solo.nj))
    changes = [ts[i] for i in range(1, 40) if vals[i] != vals[i - 1]]
    assert changes == pytest.approx([0.01])  # one new sample at 100 Hz in 20 ms


def test_same_seed_same_noisy_log_and_different_seed_differs(solo):
    def once(seed):
        s = sim.Simulator(solo, seed=seed)
        log = sim.run(s, HoldController(solo), 0.05, 2e-3,
                      sensors=SensorSuite.realistic(solo, seed=seed))
        log.metadata.pop("wall_time_s")
        return log

    a, b, c = once(5), once(5), once(6)
    assert a.equals(b)
    assert not np.array_equal(a.imu_angular_velocity, c.imu_angular_velocity)
    np.testing.assert_array_equal(a.q, c.q)  # noise does not touch the physics here


def test_models_without_noise_read_like_the_ideal_suite(solo):
    """One read path: every model with zero noise, bias, gain error and quantisation (and
    an unbounded FSR) reads the exact values of the ideal suite."""
    s = _standing(solo, 400)
    quiet = SensorSuite(
        solo, EncoderModel(resolution=0.0, velocity_noise_std=0.0),
        ImuModel(gyro_noise_std=0.0, gyro_bias_std=0.0, accel_noise_std=0.0,
                 accel_bias_std=0.0, orientation_noise_std=0.0),
        FootForceSensor(range_min=0.0, range_max=1e9, gain_error=0.0, noise_rel=0.0))
    ideal, r = SensorSuite(solo).read(s), quiet.read(s)
    for name in ("q_joints", "v_joints", "imu_angular_velocity_in_imu",
                 "imu_specific_force_in_imu", "imu_orientation_xyzw", "foot_force_normal",
                 "contact"):
        np.testing.assert_array_equal(getattr(r, name), getattr(ideal, name), err_msg=name)
    np.testing.assert_array_equal(r.foot_force_normal, SensorSuite.true_normal_forces(s))
    np.testing.assert_array_equal(r.imu_specific_force_in_imu, quiet.true_specific_force(s))
