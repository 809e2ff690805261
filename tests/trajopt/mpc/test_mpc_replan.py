"""Replanning: the warm start from the shifted plan, the fallback of a failed QP."""

from __future__ import annotations

import numpy as np
import pytest
from _mpc_fixtures import N, solo12, standing_input, trot_contact
from _oracles import continuous_model as oracle_continuous

from quadwbc.trajopt.mpc import ConvexMPC, MPCSettings


def _walking_pair(v):
    """Two consecutive trot replans one knot apart, walking at ``v`` (m/s, x and y)."""
    _, _, x0, _ = solo12()
    x_ref = np.tile(x0, (N + 1, 1))
    x_ref[:, 9:11] = v
    x_ref[:, 3:5] += np.outer(0.03 * np.arange(1, N + 2), v)
    first = standing_input(contact=trot_contact(0), x_ref=x_ref[:N], mu=0.5)
    return first, x_ref


@pytest.mark.parametrize("solver", ["proxsuite-dense", "proxsuite-sparse", "daqp"])
def test_warm_start_from_the_shifted_plan_cuts_iterations(solver):
    robot, body, _, _ = solo12()
    first, x_ref = _walking_pair((1.0, 0.5))
    warm = ConvexMPC(body, MPCSettings(solver=solver), robot.gravity)
    plan0 = warm.solve(first)
    second = standing_input(contact=trot_contact(1), x0=plan0.states[1], x_ref=x_ref[1:],
                            mu=0.5)
    plan1 = warm.solve(second)
    cold = ConvexMPC(body, MPCSettings(solver=solver, warm_start=False), robot.gravity)
    ref = cold.solve(second)
    assert plan0.solved and plan1.solved and ref.solved
    assert ref.iterations >= 10  # friction binds: the cold solve has work to do
    assert plan1.iterations <= ref.iterations / 2
    np.testing.assert_allclose(plan1.forces_world, ref.forces_world, rtol=0,
                               atol=1e-3 * robot.weight)


@pytest.mark.parametrize(("solver", "status"), [
    ("proxsuite-dense", "PROXQP_MAX_ITER_REACHED"),
    ("proxsuite-sparse", "PROXQP_MAX_ITER_REACHED"),
    ("daqp", "DAQP exit flag -4"),  # iteration limit
])
def test_a_failed_solve_returns_the_shifted_last_plan(solver, status):
    robot, body, _, _ = solo12()
    settings = MPCSettings(solver=solver, max_iter=1, warm_start=False)
    mpc = ConvexMPC(body, settings, robot.gravity)
    standing = mpc.solve(standing_input())  # unconstrained optimum: one iteration
    assert standing.solved and mpc.fallback_count == 0
    first, _ = _walking_pair((1.0, 0.5))
    plan = mpc.solve(first)  # friction binds: one iteration is not enough
    assert not plan.solved and plan.fallback and mpc.fallback_count == 1
    assert plan.status == status
    shifted = np.concatenate([standing.forces_world[1:], standing.forces_world[-1:]])
    expected = np.where(first.contact[..., None], shifted, 0.0)
    np.testing.assert_array_equal(plan.forces_world, expected)
    assert np.all(np.isfinite(plan.states)) and np.array_equal(plan.states[0], first.x0)


def test_a_failed_first_solve_shares_the_weight_among_the_stance_feet():
    robot, body, _, _ = solo12()
    mpc = ConvexMPC(body, MPCSettings(max_iter=1, warm_start=False), robot.gravity)
    first, _ = _walking_pair((1.0, 0.5))
    plan = mpc.solve(first)
    assert plan.fallback and mpc.fallback_count == 1
    np.testing.assert_allclose(plan.forces_world.sum(axis=1),
                               np.tile([0.0, 0.0, robot.weight], (N, 1)), atol=1e-9)
    assert np.all(plan.forces_world[~first.contact] == 0.0)
    mpc.reset()
    assert mpc.last_plan is None and mpc.fallback_count == 1  # reset keeps the count


def test_closed_loop_on_its_own_model_tracks_a_velocity_command():
    """Replanning every knot and applying the first force to the linear model (numpy
    twin) brings a standing robot to the commanded trot velocity and holds its height."""
    robot, body, x0, r = solo12()
    mpc = ConvexMPC(body, MPCSettings(solver="daqp"), robot.gravity)
    v_cmd = np.array([0.5, -0.2])
    x = x0.copy()
    for j in range(40):
        x_ref = np.tile(x0, (N, 1))
        x_ref[:, 3:5] = x[3:5] + np.outer(0.03 * np.arange(1, N + 1), v_cmd)
        x_ref[:, 9:11] = v_cmd
        inp = standing_input(contact=trot_contact(j), x0=x, x_ref=x_ref)
        plan = mpc.solve(inp)
        assert plan.solved
        A, B, g = oracle_continuous(body, inp.yaw_ref[:1], inp.r_feet_world[:1], robot.gravity)
        half = 0.5 * 0.03 ** 2
        u = plan.forces_world[0].reshape(-1)
        x = (np.eye(12) + 0.03 * A[0]) @ x + (0.03 * B[0] + half * A[0] @ B[0]) @ u \
            + 0.03 * g + half * A[0] @ g
    np.testing.assert_allclose(x[9:11], v_cmd, atol=0.01)
    assert abs(x[5] - x0[5]) < 0.01 and np.abs(x[0:3]).max() < 0.05
