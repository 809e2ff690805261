"""The MPC's linear model: the kernels against readable twins, the discretization
against a fine RK4 integration, the condensed prediction against stepping the model."""

from __future__ import annotations

import numpy as np
import pytest
from _mpc_fixtures import Z_UP, N, solo12, trot_contact
from _oracles import condensed_cost as oracle_cost
from _oracles import continuous_model as oracle_continuous
from _oracles import prediction as oracle_prediction

from quadwbc.trajopt.mpc import ConvexMPC, MPCInput, MPCSettings
from quadwbc.trajopt.mpc.condensed import condensed_cost, rollout
from quadwbc.trajopt.mpc.srbd_dynamics import continuous_model, discretize


def _random_model(seed):
    robot, body, x0, r = solo12()
    rng = np.random.default_rng(seed)
    yaw = rng.uniform(-np.pi, np.pi, N)
    r_feet = r + 0.05 * rng.standard_normal((N, 4, 3))
    return robot, body, x0, rng, yaw, r_feet


def test_continuous_model_matches_cross_products():
    robot, body, _, _, yaw, r_feet = _random_model(0)
    A, B, g = continuous_model(body, yaw, r_feet, robot.gravity)
    A2, B2, g2 = oracle_continuous(body, yaw, r_feet, robot.gravity)
    np.testing.assert_allclose(A, A2, atol=1e-14)
    np.testing.assert_allclose(B, B2, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(g, g2)
    assert np.all(A @ A == 0.0)  # the nilpotency the exact discretization relies on


def _rk4(A, B, g, x, u, dt, steps):
    f = lambda x: A @ x + B @ u + g  # noqa: E731
    h = dt / steps
    for _ in range(steps):
        k1 = f(x)
        k2 = f(x + 0.5 * h * k1)
        k3 = f(x + 0.5 * h * k2)
        k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


@pytest.mark.parametrize("dt", [0.01, 0.03])
def test_exact_discretization_equals_fine_rk4(dt):
    robot, body, x0, rng, yaw, r_feet = _random_model(1)
    A, B, g = continuous_model(body, yaw, r_feet, robot.gravity)
    Ad, Bd, gd = discretize(A, B, g, dt, "exact")
    for k in range(0, N, 5):
        x = x0 + rng.standard_normal(12)
        u = rng.standard_normal(12) * 5.0
        ref = _rk4(A[k], B[k], g, x, u, dt, 200)
        np.testing.assert_allclose(Ad[k] @ x + Bd[k] @ u + gd[k], ref, rtol=0, atol=1e-12)


def test_euler_discretization_error_is_second_order_in_dt():
    robot, body, x0, rng, yaw, r_feet = _random_model(2)
    A, B, g = continuous_model(body, yaw, r_feet, robot.gravity)
    x = x0 + rng.standard_normal(12)
    u = rng.standard_normal(12) * 5.0
    errors = []
    for dt in (0.04, 0.02, 0.01):
        Ad, Bd, gd = discretize(A, B, g, dt, "euler")
        ref = _rk4(A[0], B[0], g, x, u, dt, 100)
        errors.append(np.abs(Ad[0] @ x + Bd[0] @ u + gd[0] - ref).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=1e-6)  # local error exactly ½ dt² A B u


def test_condensed_cost_matches_the_batch_matrices():
    robot, body, x0, rng, yaw, r_feet = _random_model(3)
    Ad, Bd, gd = discretize(*continuous_model(body, yaw, r_feet, robot.gravity), 0.03)
    variables = trot_contact(3)
    variables[5] = True  # a four-foot interval: blocks of different sizes
    x_ref = x0 + 0.1 * rng.standard_normal((N, 12))
    w = rng.uniform(0.0, 5.0, 12)
    H, h = condensed_cost(Ad, Bd, gd, variables, x0, x_ref, w, 1e-3)
    Phi, Gamma, c = oracle_prediction(Ad, Bd, gd, variables)
    H2, h2 = oracle_cost(Phi, Gamma, c, x0, x_ref, w, 1e-3)
    np.testing.assert_allclose(H, H2, rtol=0, atol=1e-12 * np.abs(H2).max())
    np.testing.assert_allclose(h, h2, rtol=0, atol=1e-12 * np.abs(h2).max())
    np.testing.assert_array_equal(H, H.T)


def test_condensed_prediction_equals_stepping_the_model():
    robot, body, x0, rng, yaw, r_feet = _random_model(4)
    Ad, Bd, gd = discretize(*continuous_model(body, yaw, r_feet, robot.gravity), 0.03)
    variables = trot_contact(1)
    forces = rng.standard_normal((N, 4, 3)) * np.repeat(variables[..., None], 3, axis=2)
    Phi, Gamma, c = oracle_prediction(Ad, Bd, gd, variables)
    U = forces.reshape(-1)[np.repeat(variables.reshape(-1), 3)]
    batch = (Phi @ x0 + Gamma @ U + c).reshape(N, 12)
    x, stepped = x0, []
    for k in range(N):
        x = Ad[k] @ x + Bd[k] @ forces[k].reshape(-1) + gd[k]
        stepped.append(x)
    np.testing.assert_allclose(batch, stepped, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rollout(Ad, Bd, gd, x0, forces)[1:], stepped, rtol=0,
                               atol=1e-12)


@pytest.mark.parametrize("solver", ["proxsuite-dense", "proxsuite-sparse"])
@pytest.mark.parametrize("method", ["exact", "euler"])
def test_planned_states_follow_the_model_under_the_planned_forces(solver, method):
    """The plan's states are the linear model (numpy twin, forces in N) stepped with
    the plan's forces: the MPC's internal scaling and assembly change nothing."""
    robot, body, x0, rng, yaw, r_feet = _random_model(5)
    x_ref = x0 + np.array([0.0, 0.0, 0.1, 0.02, 0.01, 0.0, 0, 0, 0.3, 0.3, 0.1, 0.0])
    inp = MPCInput(x0=x0, x_ref=np.tile(x_ref, (N, 1)), contact=trot_contact(2),
                   r_feet_world=r_feet, normals_world=Z_UP, mu=0.8, yaw_ref=yaw)
    settings = MPCSettings(solver=solver, discretization=method, eps_abs=1e-9)
    plan = ConvexMPC(body, settings, robot.gravity).solve(inp)
    assert plan.solved
    A, B, g = oracle_continuous(body, yaw, r_feet, robot.gravity)
    half = 0.5 * 0.03 ** 2 if method == "exact" else 0.0
    x = x0
    for k in range(N):
        u = plan.forces_world[k].reshape(-1)
        Bd = B[k] * 0.03 + half * A[k] @ B[k]
        gd = g * 0.03 + half * A[k] @ g
        x = (np.eye(12) + 0.03 * A[k]) @ x + Bd @ u + gd
        np.testing.assert_allclose(plan.states[k + 1], x, rtol=0, atol=1e-7)
