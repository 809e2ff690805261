"""Closed-chain forward dynamics (fivebar12): Pinocchio constraint dynamics vs dense KKT,
closure keeping, momentum and energy, and tree robots unaffected."""

import warnings

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models import Command
from quadwbc.sim.closure import ClosedChainDynamics, dynamics_for, kkt_acceleration
from quadwbc.sim.dynamics import TreeDynamics
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.simulator import Simulator


@pytest.fixture(scope="module")
def robot():
    return models.load("fivebar12")


def _manifold_state(robot, dyn, rng, spread=0.2, speed=1.0):
    q = np.array(robot.q_nominal)
    q[7:] += rng.uniform(-spread, spread, robot.nj) * robot.actuated
    q[3:7] = pin.Quaternion(pin.exp3(rng.uniform(-0.3, 0.3, 3))).coeffs()
    q = dyn.closure.project(q).q
    N = dyn.closure.velocity_map(q)
    v = N @ (speed * rng.standard_normal(N.shape[1]))
    return q, v


def test_pinocchio_constraint_dynamics_matches_dense_kkt(robot):
    dyn = ClosedChainDynamics(robot)
    rng = np.random.default_rng(0)
    data = robot.new_data()
    for _ in range(5):
        q, v = _manifold_state(robot, dyn, rng)
        tau = np.zeros(robot.nv)
        tau[6:] = rng.uniform(-1, 1, robot.nj) * robot.actuated
        a = dyn.acceleration(q, v, tau)
        a_kkt, lam = kkt_acceleration(robot, data, dyn.closure, q, v, tau, dyn.omega)
        np.testing.assert_allclose(a, a_kkt, atol=1e-7 * (1 + np.abs(a_kkt).max()))
        # the closure's acceleration constraint holds: J a + J̇ v = 0 on the manifold
        _, J, drift = dyn.closure.terms(q, v)
        np.testing.assert_allclose(J @ a + drift, 0.0, atol=1e-6 * (1 + np.abs(a).max()))
        # Newton-Euler: M a + h = tau - Jᵀ λ
        M = pin.crba(robot.model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        h = pin.nonLinearEffects(robot.model, data, q, v)
        np.testing.assert_allclose(M @ a_kkt + h + J.T @ lam, tau, atol=1e-8)


def test_free_floating_momentum_and_energy_conserved(robot):
    """No gravity, no contact: closure forces are internal, so the centroidal momentum and
    the kinetic energy are invariants; the RK4 error in them falls as dt⁴."""
    rng = np.random.default_rng(2)
    q0, v0 = _manifold_state(robot, ClosedChainDynamics(robot), rng, speed=0.5)
    m = robot.model.copy()
    m.gravity.linear[:] = 0.0
    d = m.createData()
    zero_g = ClosedChainDynamics(_with_model(robot, m))
    h0 = pin.computeCentroidalMomentum(m, d, q0, v0).vector.copy()
    e0 = pin.computeKineticEnergy(m, d, q0, v0)
    errors = []
    for dt in (4e-4, 2e-4):
        q, v = q0, v0
        for _ in range(round(0.1 / dt)):
            q, v = _rk4(m, zero_g, q, v, dt)
            q, v = zero_g.constrain(q, v)
        errors.append(np.abs(pin.computeCentroidalMomentum(m, d, q, v).vector - h0).max())
        assert zero_g.closure_error(q) < 1e-12
    assert errors[1] < 1e-5 * np.abs(h0).max()
    assert errors[0] / errors[1] > 10  # fourth order: integration error, not a physics leak
    assert abs(pin.computeKineticEnergy(m, d, q, v) - e0) < 1e-5 * e0


def _with_model(robot, model):
    from dataclasses import replace
    return replace(robot, model=model)


def _rk4(m, dyn, q, v, dt):
    tau = np.zeros(m.nv)

    def f(q, v):
        return dyn.acceleration(q, v, tau).copy()

    a1 = f(q, v)
    a2 = f(pin.integrate(m, q, 0.5 * dt * v), v + 0.5 * dt * a1)
    v2 = v + 0.5 * dt * a1
    a3 = f(pin.integrate(m, q, 0.5 * dt * v2), v + 0.5 * dt * a2)
    v3 = v + 0.5 * dt * a2
    a4 = f(pin.integrate(m, q, dt * v3), v + dt * a3)
    v4 = v + dt * a3
    qn = pin.integrate(m, q, dt / 6 * (v + 2 * v2 + 2 * v3 + v4))
    return qn, v + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)


def _drop(robot, surface, project, steps=2400, drop=0.03):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sim = Simulator(robot, surface=surface, physics_dt=5e-4)
    sim.dynamics.project = project
    kp = np.where(robot.actuated, 8.0, 0.0)
    kd = np.where(robot.actuated, 0.1, 0.0)
    cmd = Command(tau=np.zeros(robot.nj), q_des=np.array(robot.q_nominal[7:]), kp=kp, kd=kd)
    q0 = np.array(robot.q_nominal)
    q0[2] += drop
    sim.reset(q0)
    worst = 0.0
    for i in range(steps):
        sim.step(cmd)
        if i % 10 == 0:
            worst = max(worst, sim.dynamics.closure_error(sim.q))
    return sim, worst


@pytest.mark.parametrize("surface", ["hard", "soft"])
def test_simulator_selects_closed_chain_and_keeps_closure_through_a_drop(robot, surface):
    sim, worst = _drop(robot, surface, project=True)
    assert isinstance(sim.dynamics, ClosedChainDynamics)
    assert worst < 1e-9
    # it lands and stands: weight carried by the four feet
    assert sim.q[2] > 0.8 * robot.base_height_nominal
    fz = sim.contact_forces[:, 2].sum()
    assert fz == pytest.approx(robot.mass * 9.81, rel=0.05)


def test_baumgarte_alone_bounds_the_drift(robot):
    _, worst = _drop(robot, "hard", project=False, steps=1200)
    assert 1e-9 < worst < 1e-4  # the projection is what brings it to round-off


def test_tree_robots_unaffected():
    solo = models.load("solo12")
    sim = Simulator(solo)
    assert type(sim.dynamics) is TreeDynamics
    assert type(dynamics_for(solo)) is TreeDynamics
    q, v = solo.q_nominal, np.ones(solo.nv)
    assert sim.dynamics.constrain(q, v) == (q, v)


def test_errors_are_clear(robot):
    with pytest.raises(InvalidParameter, match="loop_closures"):
        ClosedChainDynamics(models.load("solo12"))
    with pytest.raises(InvalidParameter, match="omega"):
        ClosedChainDynamics(robot, omega=-1.0)
    with pytest.raises(InvalidParameter, match="closed-chain"):
        TreeDynamics(robot)


def test_compiled_contact_path_matches_numpy_reference(robot):
    """The simulator's fused evaluation (tree foot kinematics) with the closed-chain
    acceleration gives the same trajectory as the per-method composition."""
    sims = []
    for kernel in ("numba", "numpy"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = Simulator(robot, surface="hard", physics_dt=5e-4, kernel=kernel)
        q0 = np.array(robot.q_nominal)
        q0[2] += 0.01
        s.reset(q0)
        s.set_command(Command(tau=np.zeros(robot.nj), q_des=np.array(robot.q_nominal[7:]),
                              kp=np.where(robot.actuated, 8.0, 0.0),
                              kd=np.where(robot.actuated, 0.1, 0.0)))
        s.advance(600)  # a 1 cm drop and landing
        sims.append(s)
    assert sims[0].kernel == "numba" and sims[1].kernel == "numpy"
    np.testing.assert_allclose(sims[0].q, sims[1].q, atol=1e-9)
    np.testing.assert_allclose(sims[0].v, sims[1].v, atol=1e-7)
    assert sims[0].dynamics.closure_error(sims[0].q) < 1e-9
