"""Virtual sensors: exact when ideal, documented noise/bias/quantisation/saturation, rates,
seeded."""

import numpy as np
import pinocchio as pin
import pytest
from sim_helpers import HoldController, pd_hold, raised

from quadwbc import sim
from quadwbc.sim import ContactSwitch, EncoderModel, FootForceSensor, ImuModel, SensorSuite
from quadwbc.sim.sensors.encoder import EncoderState
from quadwbc.sim.sensors.foot import FootForceState
from quadwbc.sim.sensors.imu import ImuState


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


def test_encoder_quantisation_and_differentiated_velocity(solo):
    """Counts and gear give the joint resolution; the velocity is the low-passed finite
    difference of the quantised samples (0 before the second sample)."""
    enc = EncoderModel(counts_per_rev=4096, gear_ratio=2.0, velocity_cutoff_hz=50.0,
                       rate_hz=1000.0)
    res = 2 * np.pi / (4096 * 2.0)
    assert enc.resolution == pytest.approx(res)
    s = sim.Simulator(solo)
    suite = SensorSuite(solo, encoders=enc, seed=1)
    r = suite.read(s)
    np.testing.assert_allclose(r.q_joints / res, np.round(r.q_joints / res), atol=1e-9)
    assert np.abs(r.q_joints - s.q[7:]).max() <= res / 2 + 1e-12
    np.testing.assert_array_equal(r.v_joints, 0.0)
    # a ramp at 0.7 rad/s: after the filter settles the mean reads the slope
    state = EncoderState(enc, np.random.default_rng(0), 1)
    dt, w = 1e-3, 0.7
    v = np.array([state.measure(k * dt, np.array([0.1 + w * k * dt]))[1][0]
                  for k in range(600)])
    assert v[0] == 0.0
    assert abs(v[300:].mean() - w) < 0.01 * w
    assert np.abs(v[300:] - w).max() < res / dt  # at most one count per sample of ripple
    # without quantisation the step response is the first-order filter's
    exact = EncoderState(EncoderModel(counts_per_rev=0, velocity_cutoff_hz=50.0), None, 1)
    v = [exact.measure(k * dt, np.array([w * k * dt]))[1][0] for k in range(40)]
    a = 1 - np.exp(-2 * np.pi * 50.0 * dt)
    np.testing.assert_allclose(v[1:], w * (1 - (1 - a) ** np.arange(1, 40)), rtol=1e-9)


def sim_robot():
    from quadwbc import models

    return models.load("solo12")


def test_fsr_range_saturation_and_gain_error(solo, go1):
    fsr = FootForceSensor(range_min=0.1, range_max=20.0, gain_error=0.1, noise_rel=0.0)
    suite = SensorSuite(solo, foot_force=fsr, seed=3)
    assert np.all(np.abs(suite.fsr_gain - 1.0) <= 0.1) and np.ptp(suite.fsr_gain) > 0
    fn = np.array([0.05, 5.0, 19.0, 200.0])
    y = suite._fsr.measure(0.0, fn)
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


def test_fsr_absolute_noise_and_bandwidth():
    """``noise_std`` [N] is the reading's std; the bandwidth is a first-order lag."""
    m = FootForceSensor(range_min=0.0, range_max=1e4, gain_error=0.0, noise_rel=0.0,
                        noise_std=0.5)
    st = FootForceState(m, np.random.default_rng(4))
    y = np.array([st.measure(k * 1e-3, np.full(4, 100.0)) for k in range(4000)])
    assert abs(y.std() - 0.5) < 0.03 and abs(y.mean() - 100.0) < 0.03
    m = FootForceSensor(range_min=0.0, range_max=1e4, gain_error=0.0, noise_rel=0.0,
                        bandwidth_hz=20.0)
    st = FootForceState(m, np.random.default_rng(4))
    st.measure(0.0, np.zeros(4))
    tau = 1 / (2 * np.pi * 20.0)
    y = [st.measure(k * 1e-4, np.full(4, 10.0))[0] for k in range(1, 200)]
    k_tau = int(round(tau / 1e-4))
    assert y[k_tau - 1] == pytest.approx(10.0 * (1 - np.exp(-k_tau * 1e-4 / tau)), rel=1e-9)
    assert y[k_tau - 1] == pytest.approx(10.0 * (1 - np.exp(-1)), rel=0.01)  # 63 % at tau


def test_imu_noise_density_bias_random_walk_and_range():
    """White noise std ``N sqrt(rate)``, bias increments ``K sqrt(dt)``, the initial bias
    drawn with ``gyro_bias_initial``, saturation at the range (Kalibr's IMU noise model)."""
    dt, n = 1e-3, 4000
    zero = np.zeros(3)
    quat = np.array([0.0, 0.0, 0.0, 1.0])
    white = ImuState(ImuModel(gyro_noise_density=2e-3, gyro_bias_random_walk=0.0,
                              gyro_bias_initial=0.05, accel_noise_density=0.02,
                              accel_bias_random_walk=0.0, accel_bias_initial=0.0,
                              orientation_noise_std=0.0), np.random.default_rng(11))
    g, a = (np.array(x) for x in zip(*[white.measure(k * dt, zero, zero, quat)[:2]
                                       for k in range(n)]))
    np.testing.assert_allclose(g.std(0), 2e-3 * np.sqrt(1000.0), rtol=0.05)
    np.testing.assert_allclose(a.std(0), 0.02 * np.sqrt(1000.0), rtol=0.05)
    np.testing.assert_allclose(g.mean(0), white.gyro_bias, atol=0.01)
    assert np.linalg.norm(white.gyro_bias) > 0.01
    walk = ImuState(ImuModel(gyro_noise_density=0.0, gyro_bias_random_walk=1e-3,
                             gyro_bias_initial=0.0, accel_noise_density=0.0,
                             accel_bias_random_walk=0.0, accel_bias_initial=0.0,
                             orientation_noise_std=0.0), np.random.default_rng(12))
    g = np.array([walk.measure(k * dt, zero, zero, quat)[0] for k in range(n)])
    np.testing.assert_allclose(np.diff(g, axis=0).std(0), 1e-3 * np.sqrt(dt), rtol=0.05)
    sat = ImuState(ImuModel(gyro_range=1.0, accel_range=50.0), np.random.default_rng(1))
    g, a, _ = sat.measure(0.0, np.array([5.0, -5.0, 0.0]), np.array([0, 0, 300.0]), quat)
    assert g[0] == 1.0 and g[1] == -1.0 and a[2] == 50.0


def test_imu_attitude_error_is_a_gauss_markov_process():
    m = ImuModel(orientation_noise_std=0.01, orientation_correlation_time=0.02)
    st = ImuState(m, np.random.default_rng(5))
    quat = np.array([0.0, 0.0, 0.0, 1.0])
    z = np.zeros(3)
    e = np.array([pin.log3(pin.Quaternion(st.measure(k * 1e-3, z, z, quat)[2])
                           .toRotationMatrix()) for k in range(20000)])
    np.testing.assert_allclose(e.std(0), 0.01, rtol=0.1)
    rho = np.mean([np.corrcoef(e[:-1, i], e[1:, i])[0, 1] for i in range(3)])
    assert rho == pytest.approx(np.exp(-1e-3 / 0.02), abs=0.01)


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
    an unbounded FSR) reads the exact values of the ideal suite (the encoder velocity is a
    finite difference by design: 0 at the first read)."""
    s = _standing(solo, 400)
    quiet = SensorSuite(
        solo, EncoderModel(counts_per_rev=0),
        ImuModel(gyro_noise_density=0.0, gyro_bias_random_walk=0.0, gyro_bias_initial=0.0,
                 gyro_range=np.inf, accel_noise_density=0.0, accel_bias_random_walk=0.0,
                 accel_bias_initial=0.0, accel_range=np.inf, orientation_noise_std=0.0),
        FootForceSensor(range_min=0.0, range_max=1e9, gain_error=0.0, noise_rel=0.0))
    ideal, r = SensorSuite.ideal(solo).read(s), quiet.read(s)
    for name in ("q_joints", "imu_angular_velocity_in_imu", "imu_specific_force_in_imu",
                 "imu_orientation_xyzw", "foot_force_normal", "contact"):
        np.testing.assert_array_equal(getattr(r, name), getattr(ideal, name), err_msg=name)
    np.testing.assert_array_equal(r.v_joints, 0.0)
    np.testing.assert_array_equal(r.foot_force_normal, SensorSuite.true_normal_forces(s))
    np.testing.assert_array_equal(r.imu_specific_force_in_imu, quiet.true_specific_force(s))
    assert SensorSuite.ideal(solo).is_ideal and not quiet.is_ideal
