"""The estimator's kernels against readable numpy twins at seeded random inputs."""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.wbc.estimation.attitude_kernels import mahony_step, quat_from_gravity
from quadwbc.wbc.estimation.contact_kernels import fuse_contacts, leg_force_estimate
from quadwbc.wbc.estimation.kalman_kernels import (
    kf_measurements,
    kf_predict,
    kf_update,
    measurement_indices,
)
from quadwbc.wbc.estimation.step_kernel import gyro_still_bias


def _spd(rng, n):
    A = rng.standard_normal((n, n))
    return A @ A.T + n * np.eye(n)


def _quat(rng):
    q = rng.standard_normal(4)
    return q / np.linalg.norm(q)


def _R(quat):
    return pin.Quaternion(quat[3], *quat[:3]).toRotationMatrix()


# -- the Kalman filter --------------------------------------------------------------------
def _predict_oracle(x, P, a, dt, q_diag):
    A = np.eye(18)
    A[:3, 3:6] = dt * np.eye(3)
    B = np.zeros((18, 3))
    B[:3] = 0.5 * dt * dt * np.eye(3)
    B[3:6] = dt * np.eye(3)
    return A @ x + B @ a, A @ P @ A.T + np.diag(q_diag)


def _update_oracle(x, P, y, r, idx_a, idx_b):
    keep = r > 0
    H = np.zeros((len(y), 18))
    H[np.arange(len(y)), idx_a] = 1.0
    neg = idx_b >= 0
    H[np.flatnonzero(neg), idx_b[neg]] = -1.0
    H, y, R = H[keep], y[keep], np.diag(r[keep])
    S = H @ P @ H.T + R
    K = P @ H.T @ np.linalg.inv(S)
    return x + K @ (y - H @ x), (np.eye(18) - K @ H) @ P


@pytest.mark.parametrize("seed", range(5))
def test_kf_predict_equals_oracle(seed):
    rng = np.random.default_rng(seed)
    x, P = rng.standard_normal(18), _spd(rng, 18)
    a, dt, q = rng.standard_normal(3), 10 ** rng.uniform(-4, -2), rng.uniform(0, 1e-3, 18)
    x_ref, P_ref = _predict_oracle(x, P, a, dt, q)
    kf_predict(x, P, a, dt, q)
    np.testing.assert_allclose(x, x_ref, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(P, P_ref, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_kf_update_equals_batch_oracle(seed):
    rng = np.random.default_rng(seed)
    x, P = rng.standard_normal(18), _spd(rng, 18) * 1e-2
    idx_a, idx_b = measurement_indices()
    y = rng.standard_normal(28)
    r = rng.uniform(1e-4, 1e-1, 28)
    r[rng.random(28) < 0.25] = -1.0  # skipped rows
    x_ref, P_ref = _update_oracle(x, P, y, r, idx_a, idx_b)
    kf_update(x, P, y, r, idx_a, idx_b, np.zeros(18))
    np.testing.assert_allclose(x, x_ref, rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(P, P_ref, rtol=1e-9, atol=1e-11)
    assert np.array_equal(P, P.T)  # symmetric by construction
    assert np.all(np.linalg.eigvalsh(P) > 0)


def test_measurement_rows_match_their_layout():
    idx_a, idx_b = measurement_indices()
    # foot 2: position rows x[12:15] - x[0:3], velocity rows x[3:6], height row x[14]
    assert list(idx_a[14:21]) == [12, 13, 14, 3, 4, 5, 14]
    assert list(idx_b[14:21]) == [0, 1, 2, -1, -1, -1, -1]


def _measurements_oracle(R, r_feet, rdot, w_feet, omega, trust, h, rho, vp, vv, vh, gain):
    y, r = np.zeros(28), np.zeros(28)
    n = R.T @ np.array([0.0, 0.0, 1.0])
    for i in range(4):
        scale = 1 + (1 - trust[i]) * gain
        u = np.cross(omega, r_feet[i]) + rdot[i] - rho * np.cross(omega + w_feet[i], n)
        y[7 * i:7 * i + 3] = R @ r_feet[i]
        y[7 * i + 3:7 * i + 6] = -R @ u
        y[7 * i + 6] = h
        r[7 * i:7 * i + 3] = vp * scale
        r[7 * i + 3:7 * i + 6] = vv * scale if trust[i] > 0 else -1
        r[7 * i + 6] = vh * scale if (trust[i] > 0 and vh > 0) else -1
    return y, r


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("var_height", [2.5e-5, -1.0])
def test_kf_measurements_equal_oracle(seed, var_height):
    rng = np.random.default_rng(seed)
    R = _R(_quat(rng))
    r_feet, rdot, w = (rng.standard_normal((4, 3)) for _ in range(3))
    omega = rng.standard_normal(3)
    trust = np.array([0.0, 0.3, 1.0, 0.9])
    args = (0.02, 0.016, 4e-6, 2.5e-3, var_height, 100.0)
    y, r = np.zeros(28), np.zeros(28)
    kf_measurements(R, r_feet, rdot, w, omega, trust, *args, y, r)
    y_ref, r_ref = _measurements_oracle(R, r_feet, rdot, w, omega, trust, *args)
    np.testing.assert_allclose(y, y_ref, rtol=1e-13, atol=1e-14)
    np.testing.assert_array_equal(r, r_ref)


def test_stance_velocity_row_is_exact_for_a_rolling_foot():
    """A sphere rolling without slip: its lowest point still; the row gives v_base."""
    rng = np.random.default_rng(7)
    R = _R(_quat(rng))
    v_base_world, omega = rng.standard_normal(3), rng.standard_normal(3)
    r_i, w_i, rho = rng.standard_normal(3), rng.standard_normal(3), 0.02
    n = R.T @ np.array([0.0, 0.0, 1.0])
    # choose rdot so that the contact point's world velocity is zero
    v_centre_world = np.cross(R @ (omega + w_i), rho * np.array([0.0, 0.0, 1.0]))
    rdot = R.T @ (v_centre_world - v_base_world) - np.cross(omega, r_i)
    y, r = np.zeros(28), np.zeros(28)
    feet = np.tile(r_i, (4, 1))
    kf_measurements(R, feet, np.tile(rdot, (4, 1)), np.tile(w_i, (4, 1)), omega, np.ones(4),
                    0.0, rho, 1.0, 1.0, 1.0, 0.0, y, r)
    np.testing.assert_allclose(y[3:6], v_base_world, atol=1e-12)
    assert n.shape == (3,)


# -- attitude -------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(5))
def test_quat_from_gravity_points_up_along_f(seed):
    rng = np.random.default_rng(seed)
    f = rng.standard_normal(3)
    f[2] = abs(f[2]) + 0.5
    q = np.zeros(4)
    quat_from_gravity(f, q)
    R = _R(q)
    np.testing.assert_allclose(R.T @ [0, 0, 1], f / np.linalg.norm(f), atol=1e-12)
    assert abs(pin.rpy.matrixToRpy(R)[2]) < 1e-12  # yaw 0


def _mahony_oracle(quat, bias, gyro, f, dt, g, kp, ki, gate):
    R = _R(quat)
    v_hat = R.T @ [0.0, 0.0, 1.0]
    e = np.zeros(3)
    if abs(np.linalg.norm(f) - g) < gate * g:
        e = np.cross(f / np.linalg.norm(f), v_hat)
    bias = bias - ki * e * dt
    omega = gyro - bias
    R_new = R @ pin.exp3((omega + kp * e) * dt)
    return pin.Quaternion(R_new).coeffs(), bias, omega


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("gated", [False, True])
def test_mahony_step_equals_oracle(seed, gated):
    rng = np.random.default_rng(seed)
    quat, bias, gyro = _quat(rng), 0.01 * rng.standard_normal(3), rng.standard_normal(3)
    f = 9.81 * _R(_quat(rng)).T @ [0, 0, 1] * (3.0 if gated else 1.05)
    args = (1e-3, 9.81, 2.0, 0.5, 0.5)
    q_ref, b_ref, w_ref = _mahony_oracle(quat, bias, gyro, f, *args)
    omega = np.zeros(3)
    mahony_step(quat, bias, gyro, f, *args, omega)
    if np.dot(quat, q_ref) < 0:
        q_ref = -q_ref
    np.testing.assert_allclose(quat, q_ref, atol=1e-12)
    np.testing.assert_allclose(bias, b_ref, atol=1e-15)
    np.testing.assert_allclose(omega, w_ref, atol=1e-15)


def test_mahony_converges_to_the_measured_tilt_and_the_gyro_bias():
    """A still, tilted IMU with a biased gyro: the filter finds the tilt and the bias."""
    rng = np.random.default_rng(3)
    R_true = pin.rpy.rpyToMatrix(0.1, -0.15, 0.0)
    f = 9.81 * R_true.T @ [0, 0, 1]
    b_true = 0.01 * rng.standard_normal(3)
    quat, bias, omega = np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(3), np.zeros(3)
    for _ in range(60000):
        mahony_step(quat, bias, b_true, f, 1e-3, 9.81, 1.0, 0.25, 0.5, omega)
    np.testing.assert_allclose(_R(quat).T @ [0, 0, 1], R_true.T @ [0, 0, 1], atol=1e-6)
    up = R_true.T @ [0, 0, 1]  # a bias about the vertical is unobservable: the rest is found
    np.testing.assert_allclose((np.eye(3) - np.outer(up, up)) @ (bias - b_true), 0, atol=1e-6)


def test_gyro_still_bias_averages_only_still_samples():
    cal, bias = np.zeros(5), np.zeros(3)
    f_still = np.array([0.0, 0.0, 9.81])
    gyro_still_bias(cal, np.array([0.01, 0.0, 0.0]), f_still, 9.81, 0.05, 0.05, bias)
    gyro_still_bias(cal, np.array([0.03, 0.0, 0.0]), f_still, 9.81, 0.05, 0.05, bias)
    gyro_still_bias(cal, np.array([0.5, 0.0, 0.0]), f_still, 9.81, 0.05, 0.05, bias)  # moving
    gyro_still_bias(cal, np.array([0.0, 0.0, 0.0]), 2 * f_still, 9.81, 0.05, 0.05, bias)
    np.testing.assert_allclose(bias, [0.02, 0.0, 0.0])
    assert cal[4] == 2


# -- contacts -------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("name", ["solo12", "bionic16"])
def test_leg_force_estimate_recovers_static_foot_forces(seed, name):
    """Static robot (v = 0): torques that balance known foot forces and gravity on the
    leg rows, τ = g - Σ Jᵢᵀ fᵢ, give back the vertical forces (exactly for 3-joint legs,
    in least squares otherwise: compared with numpy's lstsq)."""
    rng = np.random.default_rng(seed)
    robot = models.load(name)
    m, d = robot.model, robot.new_data()
    q = robot.q_nominal.copy()
    q[7:] += 0.2 * rng.standard_normal(robot.nj)
    quat = _quat(rng) * np.sign(rng.standard_normal())
    q[3:7] = quat / np.linalg.norm(quat)
    R = _R(q[3:7])
    q_base = q.copy()
    q_base[:7] = [0, 0, 0, 0, 0, 0, 1]
    pin.computeJointJacobians(m, d, q_base)
    pin.updateFramePlacements(m, d)
    J = np.array([pin.getFrameJacobian(m, d, f, pin.LOCAL_WORLD_ALIGNED)[:3]
                  for f in robot.foot_frame_ids])  # base frame, (4, 3, nv)
    g = pin.computeGeneralizedGravity(m, robot.new_data(), q)
    f_base = rng.standard_normal((4, 3)) * 10
    tau = g[6:] - sum(J[i, :, 6:].T @ f_base[i] for i in range(4))
    cols = [np.array(c) for c in robot.leg_v_indices]
    leg_n = np.array([len(c) for c in cols])
    leg_cols = np.zeros((4, leg_n.max()), np.int64)
    for i, c in enumerate(cols):
        leg_cols[i, :len(c)] = c
    fz = np.zeros(4)
    leg_force_estimate(np.ascontiguousarray(J), leg_cols, leg_n, tau, g, R, 0.0, fz)
    for i, c in enumerate(cols):
        f_ls = np.linalg.lstsq(J[i][:, c].T, g[c] - tau[c - 6], rcond=None)[0]
        assert fz[i] == pytest.approx((R @ f_ls)[2], abs=1e-8)
        if len(c) == 3:
            assert fz[i] == pytest.approx((R @ f_base[i])[2], abs=1e-8)


def _fuse_oracle(plan, fn, fz, c, f0, fw, t0, tw, lo, lo_t, sources):
    L = np.zeros(4)
    if "plan" in sources:
        ps = 0.5 + (c - 0.5) * (2 * np.clip(plan, 0, 1) - 1)
        L += np.clip(np.log(ps / (1 - ps)), -lo, lo)
    if "force" in sources:
        L += np.clip((fn - f0) / fw, -lo, lo)
    if "torque" in sources:
        L += np.clip((fz - t0) / tw, -lo_t, lo_t)
    return 1 / (1 + np.exp(-L))


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("sources", [("plan", "force", "torque"), ("force",), ("plan",)])
def test_fuse_contacts_equals_oracle_with_hysteresis(seed, sources):
    rng = np.random.default_rng(seed)
    plan, fn, fz = rng.random(4), rng.uniform(0, 20, 4), rng.uniform(-5, 30, 4)
    par = (0.8, 2.0, 1.0, 6.0, 3.0, 4.0, 2.0)
    p_ref = _fuse_oracle(plan, fn, fz, *par, sources)
    contact = rng.random(4) < 0.5
    was = contact.copy()
    p, trust = np.zeros(4), np.zeros(4)
    fuse_contacts(plan, "plan" in sources, fn, "force" in sources, fz, "torque" in sources,
                  *par, 0.6, 0.4, contact, p, trust)
    np.testing.assert_allclose(p, p_ref, rtol=1e-13)
    np.testing.assert_array_equal(contact, np.where(was, p_ref >= 0.4, p_ref > 0.6))
    np.testing.assert_array_equal(trust, np.where(contact, p_ref, 0.0))


def test_hysteresis_holds_between_the_thresholds():
    """p = 0.5 keeps whatever state the foot had; above p_on closes, below p_off opens."""
    p, trust = np.zeros(4), np.zeros(4)
    contact = np.array([True, False, True, False])
    plan = np.full(4, 0.5)  # log-odds 0: p = 0.5
    z = np.zeros(4)
    fuse_contacts(plan, True, z, False, z, False, 0.8, 1, 1, 1, 1, 4, 2, 0.6, 0.4, contact, p,
                  trust)
    np.testing.assert_array_equal(contact, [True, False, True, False])
    fuse_contacts(np.ones(4), True, z, False, z, False, 0.9, 1, 1, 1, 1, 4, 2, 0.6, 0.4,
                  contact, p, trust)  # p = 0.9
    assert contact.all()
    fuse_contacts(np.zeros(4), True, z, False, z, False, 0.9, 1, 1, 1, 1, 4, 2, 0.6, 0.4,
                  contact, p, trust)  # p = 0.1
    assert not contact.any()
