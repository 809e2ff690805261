"""The MPC state from a floating-base state, against finite differences of the pose."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _mpc_fixtures import solo12

from quadwbc.trajopt.errors import InvalidMPCInput
from quadwbc.trajopt.mpc.state import cross3, quaternion_xyzw, srbd_state


def test_state_velocities_are_the_derivatives_of_the_pose():
    robot, body, _, _ = solo12()
    rng = np.random.default_rng(11)
    q = robot.q_nominal.copy()
    q[:3] += [0.2, -0.1, 0.05]
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.1, -0.2, 2.5)).coeffs()
    v = np.zeros(robot.nv)
    v[:6] = rng.standard_normal(6)
    x = srbd_state(q, v, body)
    h = 1e-6
    xp = srbd_state(pin.integrate(robot.model, q, v * h), v, body)
    xm = srbd_state(pin.integrate(robot.model, q, -v * h), v, body)
    np.testing.assert_allclose((xp[3:6] - xm[3:6]) / (2 * h), x[9:12], atol=1e-6)  # ṗ = v
    # ω_world: the rotation's derivative, R(t+h) R(t-h)ᵀ ≈ exp(2h [ω]×)
    Rp = pin.Quaternion(pin.integrate(robot.model, q, v * h)[3:7]).toRotationMatrix()
    Rm = pin.Quaternion(pin.integrate(robot.model, q, -v * h)[3:7]).toRotationMatrix()
    np.testing.assert_allclose(pin.log3(Rp @ Rm.T) / (2 * h), x[6:9], atol=1e-6)
    np.testing.assert_allclose(x[:3], [0.1, -0.2, 2.5], atol=1e-12)


def test_yaw_is_unwrapped_near_the_given_yaw():
    robot, body, _, _ = solo12()
    q = robot.q_nominal.copy()
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, 0.0, 3.0)).coeffs()
    v = np.zeros(robot.nv)
    assert srbd_state(q, v, body)[2] == pytest.approx(3.0)
    assert srbd_state(q, v, body, yaw_near=-3.0)[2] == pytest.approx(3.0 - 2 * np.pi)
    assert srbd_state(q, v, body, yaw_near=9.0)[2] == pytest.approx(3.0 + 2 * np.pi)


def test_bad_state_raises():
    _, body, _, _ = solo12()
    with pytest.raises(InvalidMPCInput, match=r"^MPC input: q, v: shapes \(5,\), \(6,\)"):
        srbd_state(np.zeros(5), np.zeros(6), body)


def _srbd_state_oracle(q, v, c_b, yaw_near):
    """The readable twin: numpy's cross and round."""
    R = pin.Quaternion(q[3:7]).normalized().toRotationMatrix()
    rpy = pin.rpy.matrixToRpy(R)
    if yaw_near is not None:
        rpy[2] += 2.0 * np.pi * np.round((yaw_near - rpy[2]) / (2.0 * np.pi))
    return np.concatenate([rpy, q[:3] + R @ c_b, R @ v[3:6],
                           R @ (v[:3] + np.cross(v[3:6], c_b))])


def test_state_equals_the_numpy_twin_bit_for_bit_at_random_states():
    _, body, _, _ = solo12()
    rng = np.random.default_rng(11)
    for k in range(300):
        q = np.concatenate([rng.normal(size=3), pin.Quaternion(*rng.normal(size=4))
                            .normalized().coeffs(), rng.normal(size=12)])
        v = rng.normal(size=18) * 2.0
        yaw_near = None if k % 3 == 0 else float(rng.uniform(-20, 20))
        got = srbd_state(q, v, body, yaw_near)
        assert np.array_equal(got, _srbd_state_oracle(q, v, body.com_in_base, yaw_near))


def test_cross3_equals_numpy_cross():
    rng = np.random.default_rng(11)
    for _ in range(200):
        a, b = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(cross3(a, b), np.cross(a, b), rtol=0, atol=1e-15)


def test_quaternion_equals_pinocchios_bit_for_bit():
    """Both branches (trace > 0, and each largest diagonal entry); a unit quaternion of R."""
    rng = np.random.default_rng(5)
    branches = set()
    for k in range(4000):
        rpy = rng.uniform(-3.3, 3.3, 3) if k % 2 else rng.uniform(-0.3, 0.3, 3) + [0, 0, 7 * k]
        R = pin.rpy.rpyToMatrix(*rpy)
        q = quaternion_xyzw(R)
        assert np.array_equal(q, pin.Quaternion(R).coeffs())
        np.testing.assert_allclose(pin.Quaternion(np.array(q)).toRotationMatrix(), R,
                                   atol=1e-12)
        d = np.diag(R)
        branches.add(-1 if d.sum() > 0 else int(np.argmax(d)))
    assert branches == {-1, 0, 1, 2}
