"""heading_velocity: the world velocity in the frame a (vx, vy, yaw rate) command uses."""

import math

import numpy as np
import pinocchio as pin

from quadwbc.sim.analysis.heading import heading_velocity


def test_a_yawed_pitched_base_moving_along_its_heading():
    rng = np.random.default_rng(3)
    for _ in range(20):
        yaw, pitch = rng.uniform(-math.pi, math.pi), rng.uniform(-0.3, 0.3)
        R = pin.rpy.rpyToMatrix(0.0, pitch, yaw)
        q = np.zeros(7)
        q[3:7] = pin.Quaternion(R).coeffs()
        # world velocity: 0.4 m/s along the heading, 0.1 m/s to its left, 0.2 m/s up;
        # world angular velocity 0.5 rad/s about z
        heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        left = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
        p_dot = 0.4 * heading + 0.1 * left + np.array([0.0, 0.0, 0.2])
        v = np.concatenate([R.T @ p_dot, R.T @ np.array([0.0, 0.0, 0.5])])
        out = heading_velocity(q[None], v[None])[0]
        np.testing.assert_allclose(out, (0.4, 0.1, 0.5), atol=1e-12)
