import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models.kinematics import FootKinematics, foot_positions


@pytest.mark.parametrize("name", ["solo12", "go1", "anymal_c", "bionic16"])
def test_foot_jacobian_and_velocity_match_finite_differences(name):
    robot = models.load(name)
    rng = np.random.default_rng(1)
    kin = FootKinematics(robot)
    for _ in range(5):
        q = pin.randomConfiguration(robot.model, -np.ones(robot.nq), np.ones(robot.nq))
        q[7:] = robot.q_nominal[7:] + rng.uniform(-0.3, 0.3, robot.nj)
        v = rng.normal(size=robot.nv)
        kin.update(q, v)
        J = kin.jacobians()
        eps = 1e-7
        P0 = kin.positions()
        Pd = foot_positions(robot, pin.integrate(robot.model, q, eps * v))
        np.testing.assert_allclose((Pd - P0) / eps, J @ v, atol=1e-5)
        np.testing.assert_allclose(kin.velocities(), J @ v, atol=1e-10)
        for i in range(robot.nv):
            dv = np.zeros(robot.nv)
            dv[i] = eps
            col = (foot_positions(robot, pin.integrate(robot.model, q, dv)) - P0) / eps
            np.testing.assert_allclose(col, J[:, :, i], atol=1e-5)
