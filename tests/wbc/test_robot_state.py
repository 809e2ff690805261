"""RobotState against Pinocchio's own algorithms and finite differences."""

import numpy as np
import pinocchio as pin
import pytest
from wbc_helpers import random_state

from quadwbc import models
from quadwbc.models.kinematics import FootKinematics
from quadwbc.wbc import RobotState


@pytest.mark.parametrize("name", ["solo12", "bionic16"])
def test_terms_match_pinocchio(name):
    robot = models.load(name)
    rng = np.random.default_rng(3)
    st = RobotState(robot)
    fk = FootKinematics(robot)
    d = robot.new_data()
    for _ in range(3):
        q, v = random_state(robot, rng)
        st.update(q, v)
        M = pin.crba(robot.model, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(st.M, M, atol=1e-12)
        np.testing.assert_allclose(st.M, st.M.T, atol=0)
        np.testing.assert_allclose(st.h, pin.nonLinearEffects(robot.model, d, q, v), atol=1e-10)
        fk.update(q, v)
        np.testing.assert_allclose(st.J_feet, fk.jacobians(), atol=1e-12)
        np.testing.assert_allclose(st.p_feet, fk.positions(), atol=1e-12)
        np.testing.assert_allclose(st.v_feet, fk.velocities(), atol=1e-10)


@pytest.mark.parametrize("name", ["solo12", "anymal_c", "hyq", "bionic16"])
def test_dJv_kernel_equals_pinocchio_classical_acceleration(name):
    """foot_drift (from data.J and v) against getFrameClassicalAcceleration."""
    robot = models.load(name)
    rng = np.random.default_rng(11)
    st = RobotState(robot)
    assert st._drift_kernel
    d = robot.new_data()
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for _ in range(3):
        q, v = random_state(robot, rng)
        v = v + rng.normal(0.0, 1.0, robot.nv)  # fast: the drift terms matter
        st.update(q, v)
        pin.forwardKinematics(robot.model, d, q, v, np.zeros(robot.nv))
        pin.updateFramePlacements(robot.model, d)
        ref = np.array([pin.getFrameClassicalAcceleration(robot.model, d, f, lwa).linear
                        for f in robot.foot_frame_ids])
        np.testing.assert_allclose(st.dJv_feet, ref, atol=1e-12 * max(1.0, np.abs(ref).max()))


def test_dJv_is_the_derivative_of_foot_velocity_at_zero_acceleration(solo12):
    """d/dt (J v) along q(t) = q ⊕ v t with v̇ = 0 is J̇ v (central differences)."""
    rng = np.random.default_rng(7)
    q, v = random_state(solo12, rng)
    st = RobotState(solo12)
    st.update(q, v)
    dJv = st.dJv_feet.copy()
    eps = 1e-6
    vel = []
    for s in (-eps, eps):
        st.update(pin.integrate(solo12.model, q, v * s), v)
        vel.append(st.v_feet.copy())
    np.testing.assert_allclose((vel[1] - vel[0]) / (2 * eps), dJv, atol=1e-5)


def test_kernel_log3_and_quaternion_match_pinocchio():
    from quadwbc.wbc.kernels import log3, quat_to_rot

    rng = np.random.default_rng(4)
    out = np.zeros(3)
    R = np.zeros((3, 3))
    angles = list(rng.uniform(0, np.pi, 40)) + [0.0, 1e-8, np.pi - 1e-5, np.pi - 1e-2]
    for a in angles:
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        Rp = pin.exp3(a * axis)
        log3(Rp, out)
        if a < np.pi - 1e-3:
            np.testing.assert_allclose(out, pin.log3(Rp), atol=1e-9)
        else:  # at π the sign of the axis is a convention: compare the rotation
            np.testing.assert_allclose(pin.exp3(out), Rp, atol=1e-6)
        quat = pin.Quaternion(Rp).coeffs()
        quat_to_rot(quat, R)
        np.testing.assert_allclose(R, Rp, atol=1e-12)
