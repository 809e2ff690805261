"""desired_base_states: the commanded twist integrated to exact arcs, on the felt ground."""

import math

import numpy as np
import pytest

from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.mpc import FeltGround, VelocityCommand, desired_base_states
from quadwbc.trajopt.mpc.base_plan import ATTITUDE, OMEGA, POSITION, VELOCITY


def test_constant_yaw_rate_follows_the_analytic_arc():
    x0 = np.zeros(12)
    x0[2], x0[3:5] = 0.4, [1.0, -2.0]
    v, w = 0.5, 0.8
    X = desired_base_states(x0, VelocityCommand(v, 0.0, w, "trot"), 3.0, 0.02, 40, 0.25)
    tau = 0.02 * np.arange(1, 41)
    R = v / w  # circle of radius v/w, centre to the left of the start heading
    cx, cy = 1.0 - R * math.sin(0.4), -2.0 + R * math.cos(0.4)
    yaw = 0.4 + w * tau
    np.testing.assert_allclose(X[:, 2], yaw)
    np.testing.assert_allclose(X[:, 3], cx + R * np.sin(yaw), atol=1e-12)
    np.testing.assert_allclose(X[:, 4], cy - R * np.cos(yaw), atol=1e-12)
    np.testing.assert_allclose(X[:, 5], 0.25)
    np.testing.assert_allclose(X[:, VELOCITY][:, :2], v * np.column_stack([np.cos(yaw),
                                                                            np.sin(yaw)]))
    np.testing.assert_allclose(X[:, OMEGA], np.tile([0.0, 0.0, w], (40, 1)))
    # the velocities are the derivatives of the positions
    np.testing.assert_allclose(np.gradient(X[:, 3], 0.02)[1:-1], X[1:-1, 9], rtol=1e-3)


def test_knot_zero_option_and_straight_lateral_motion():
    x0 = np.zeros(12)
    X = desired_base_states(x0, VelocityCommand(0.0, 0.2, 0.0, "trot"), 0.0, 0.1, 3, 0.3,
                            first_knot=0)
    np.testing.assert_allclose(X[:, POSITION], [[0, 0, 0.3], [0, 0.02, 0.3], [0, 0.04, 0.3]],
                               atol=1e-15)


def test_height_and_attitude_follow_the_felt_slope():
    s = math.tan(math.radians(10.0))
    feet = np.array([[x, y, s * x] for x, y in ((0.2, 0.15), (0.2, -0.15), (-0.2, 0.15),
                                                  (-0.2, -0.15))])
    ground = FeltGround(feet, ridge=0.0)
    X = desired_base_states(np.zeros(12), VelocityCommand(0.3, 0.0, 0.0, "trot"), 0.0, 0.05,
                            10, 0.25, ground)
    np.testing.assert_allclose(X[:, 5], 0.25 + s * X[:, 3], atol=1e-12)
    np.testing.assert_allclose(X[:, ATTITUDE][:, :2], np.tile([0.0, -math.radians(10)],
                                                              (10, 1)), atol=1e-12)
    np.testing.assert_allclose(X[:, 11], s * 0.3, atol=1e-12)


def test_bad_arguments():
    with pytest.raises(InvalidPlannerParameter, match="x_now"):
        desired_base_states(np.zeros(11), VelocityCommand(), 0.0, 0.02, 5, 0.3)
    with pytest.raises(InvalidPlannerParameter, match="horizon"):
        desired_base_states(np.zeros(12), VelocityCommand(), 0.0, 0.0, 5, 0.3)
    with pytest.raises(InvalidPlannerParameter, match="horizon"):
        desired_base_states(np.zeros(12), VelocityCommand(), 0.0, 0.02, 5, 0.3, first_knot=2)
