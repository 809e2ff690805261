"""The MPC's QP: the backends agree, the force constraints hold, the forces push the
right way, swing feet carry nothing."""

from __future__ import annotations

import numpy as np
import pytest
from _mpc_fixtures import N, solo12, standing_input, trot_contact

from quadwbc.trajopt.mpc import ConvexMPC, MPCSettings, solver_names
from quadwbc.trajopt.mpc.friction import tangents

#: Exact (active-set or interior-point to 1e-9) backends compared with proxsuite-dense.
PEERS = [s for s in solver_names() if s != "proxsuite-dense"
         and s.split(":")[-1] in ("proxsuite-sparse", "daqp", "quadprog", "proxqp")]


def _tilted(rng, max_deg):
    axis = rng.standard_normal((4, 3))
    axis[:, 2] = 0.0
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = np.radians(rng.uniform(0, max_deg, 4))[:, None]
    return np.cos(angle) * np.array([0.0, 0.0, 1.0]) + np.sin(angle) * axis


def _random_input(seed):
    _, _, x0, _ = solo12()
    rng = np.random.default_rng(seed)
    scale = np.array([0.05, 0.05, 0.1, 0.02, 0.02, 0.01, 0.3, 0.3, 0.3, 0.3, 0.3, 0.1])
    x_start = x0 + scale * rng.standard_normal(12)
    x_ref = x0 + scale * rng.standard_normal((N, 12))
    return standing_input(contact=trot_contact(int(rng.integers(8))), x0=x_start,
                          x_ref=x_ref, normals=_tilted(rng, 15.0), mu=rng.uniform(0.4, 1.0))


@pytest.mark.parametrize("solver", PEERS)
@pytest.mark.parametrize("seed", range(4))
def test_backends_give_the_same_plan(solver, seed):
    robot, body, _, _ = solo12()
    inp = _random_input(seed)
    ref = ConvexMPC(body, MPCSettings(eps_abs=1e-9), robot.gravity).solve(inp)
    plan = ConvexMPC(body, MPCSettings(solver=solver, eps_abs=1e-9), robot.gravity).solve(inp)
    assert ref.solved and plan.solved
    np.testing.assert_allclose(plan.forces_world, ref.forces_world, rtol=0,
                               atol=1e-5 * robot.weight)
    np.testing.assert_allclose(plan.states, ref.states, rtol=0, atol=1e-6)


def _pushing_sideways(normals, mu, settings):
    """A reference that asks for a large sideways acceleration, so friction limits it."""
    robot, body, x0, _ = solo12()
    x_ref = np.tile(x0, (N, 1))
    x_ref[:, 10] = 2.0  # v_y = 2 m/s at once
    inp = standing_input(x_ref=x_ref, normals=normals, mu=mu)
    return inp, ConvexMPC(body, settings, robot.gravity).solve(inp)


@pytest.mark.parametrize("pyramid", ["inscribed", "outer"])
def test_friction_and_normal_bounds_hold_about_a_tilted_normal(pyramid):
    robot, _, _, _ = solo12()
    slope = np.radians(20.0)
    n = np.tile([-np.sin(slope), 0.0, np.cos(slope)], (4, 1))  # a 20° slope rising along x
    mu = 0.5
    settings = MPCSettings(friction_pyramid=pyramid, f_normal_min=0.5, f_normal_max=0.4,
                           eps_abs=1e-9)
    inp, plan = _pushing_sideways(n, mu, settings)
    assert plan.solved
    f = plan.forces_world
    f_n = np.einsum("kij,ij->ki", f, n)
    t1, t2 = tangents(n)
    f_t1, f_t2 = np.einsum("kij,ij->ki", f, t1), np.einsum("kij,ij->ki", f, t2)
    tol = 1e-6
    assert np.all(f_n >= 0.5 - tol) and np.all(f_n <= 0.4 * robot.weight + tol)
    if pyramid == "inscribed":
        ratio = np.hypot(f_t1, f_t2) / f_n  # the cone itself
        assert ratio.max() <= mu + tol
        assert ratio.max() >= mu / np.sqrt(2) - 1e-4  # the bound is reached: it binds
    else:
        ratio = np.maximum(np.abs(f_t1), np.abs(f_t2)) / f_n  # each pyramid axis
        assert ratio.max() <= mu + tol
        assert ratio.max() >= mu - 1e-4


@pytest.mark.parametrize("drop_swing", [True, False])
def test_swing_feet_forces_are_exactly_zero(drop_swing):
    robot, body, _, _ = solo12()
    inp = _random_input(7)
    plan = ConvexMPC(body, MPCSettings(drop_swing=drop_swing), robot.gravity).solve(inp)
    assert plan.solved
    assert np.all(plan.forces_world[~inp.contact] == 0.0)
    assert np.all(np.linalg.norm(plan.forces_world[inp.contact], axis=1) > 0.0)


def test_fixed_size_qp_gives_the_dropped_variables_plan():
    robot, body, _, _ = solo12()
    inp = _random_input(8)
    a = ConvexMPC(body, MPCSettings(eps_abs=1e-9), robot.gravity).solve(inp)
    b = ConvexMPC(body, MPCSettings(eps_abs=1e-9, drop_swing=False), robot.gravity).solve(inp)
    np.testing.assert_allclose(a.forces_world, b.forces_world, rtol=0,
                               atol=1e-5 * robot.weight)


@pytest.mark.parametrize("v_y", [0.3, -0.3])
def test_a_lateral_velocity_error_gives_an_opposing_lateral_force(v_y):
    robot, body, x0, _ = solo12()
    x_start = x0.copy()
    x_start[10] = v_y
    inp = standing_input(x0=x_start, x_ref=np.tile(x0, (N, 1)))  # reference: standing
    plan = ConvexMPC(body, MPCSettings(), robot.gravity).solve(inp)
    lateral = plan.forces_world[0].sum(axis=0)[1]
    assert np.sign(lateral) == -np.sign(v_y)
    assert abs(lateral) > 0.05 * robot.weight
    # and the predicted lateral velocity decays towards the reference (0)
    assert abs(plan.states[-1, 10]) < 0.2 * abs(v_y)


@pytest.mark.parametrize("solver", ["proxsuite-dense", "proxsuite-sparse", "daqp"])
def test_a_horizon_without_stance_is_ballistic(solver):
    robot, body, x0, _ = solo12()
    inp = standing_input(contact=np.zeros((N, 4), bool))
    plan = ConvexMPC(body, MPCSettings(solver=solver), robot.gravity).solve(inp)
    assert plan.solved and np.all(plan.forces_world == 0.0)
    t = 0.03 * np.arange(N + 1)
    np.testing.assert_allclose(plan.states[:, 5], x0[5] - 0.5 * 9.81 * t ** 2, atol=1e-12)
    np.testing.assert_allclose(plan.states[:, 11], -9.81 * t, atol=1e-12)
