"""The WBC on a closed-chain robot (the five-bar paper's fivebar12): closure rows, closure forces λ,
zero torque on the passive joints; it stands and trots on hard and soft ground.

The rows are checked against quantities computed independently of the QP code:
``models.closure.ClosureKinematics`` (φ, J_c, J̇_c v), ``pin.rnea`` and
``models.kinematics.FootKinematics``.
"""

import warnings

import numpy as np
import pinocchio as pin
import pytest
from wbc_helpers import physics_dt_for, qp_forces, readings_for

from quadwbc import models, sim, wbc
from quadwbc.models.closure import ClosureKinematics
from quadwbc.models.kinematics import FootKinematics
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import HeuristicOptions, generate

STAND_S, TROT_S, SPEED = 3.0, 3.0, 0.1


@pytest.fixture(scope="module")
def five():
    return models.load("fivebar12")


@pytest.fixture(scope="module")
def five_trot(five):
    opt = HeuristicOptions(stand_time=STAND_S, ramp_time=0.5)
    return generate(five, GaitSchedule.named("trot", 1.5), speed=(SPEED, 0.0, 0.0),
                    duration=STAND_S + TROT_S, dt=0.005, options=opt)


def _perturbed_states(robot, ref, rng, n):
    """Reference states at random times, joints perturbed and re-closed, random v."""
    ck = ClosureKinematics(robot)
    for t in rng.uniform(ref.t[0], ref.t[-1], n):
        s = ref.sample(float(t))
        q = np.array(s.q)
        q[7:] += 0.02 * rng.standard_normal(robot.nj)
        q = ck.project(q).q
        q[7:][~robot.actuated] += 1e-4 * rng.standard_normal(int((~robot.actuated).sum()))
        v = np.array(s.v) + 0.1 * rng.standard_normal(robot.nv)
        yield float(t), q, v


def test_layout_gains_closure_forces_only_for_closed_chains(five, five_trot, solo12):
    c5 = wbc.WholeBodyController(five, wbc.WBCConfig(), reference=five_trot)
    n_c = ClosureKinematics(five).size
    assert c5.layout.n == five.nv + 12 + n_c
    assert c5.layout.closure == slice(five.nv + 12, five.nv + 12 + n_c)
    p = c5.builder.problem
    assert p.eq_rows["loop_closure"].stop - p.eq_rows["loop_closure"].start == n_c
    assert p.eq_rows["passive_torque"].stop - p.eq_rows["passive_torque"].start == int(
        (~five.actuated).sum())
    assert p.in_rows["torque_limits"].stop - p.in_rows["torque_limits"].start == int(
        five.actuated.sum())
    # tree robots: the same QP as before (no λ, no closure or passive rows)
    cs = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=wbc.standing_reference(solo12))
    assert cs.layout.n == solo12.nv + 12
    assert cs.layout.closure.start == cs.layout.closure.stop == solo12.nv + 12
    assert set(cs.builder.problem.eq_rows) == {"floating_base", "stance_feet"}
    assert cs.builder.problem.n_in == 16 + 4 + solo12.nj


def test_solved_acceleration_meets_closure_rows_and_passive_torques(five, five_trot):
    """At perturbed states: Baumgarte closure rows to the QP tolerance (eps_abs, the
    solver's bound on an equality row's residual), zero RNEA torque on passive
    joints, base rows balanced, output torque = actuated rows of RNEA − J_fᵀ f − J_cᵀ λ."""
    cfg = wbc.WBCConfig(closure_omega=30.0)
    c = wbc.WholeBodyController(five, cfg, reference=five_trot)
    ck = ClosureKinematics(five)
    fk = FootKinematics(five)
    data = five.new_data()
    w = cfg.closure_omega
    lay = c.layout
    for t, q, v in _perturbed_states(five, five_trot, np.random.default_rng(3), 12):
        cmd = c(t, readings_for(q, v, t))
        assert c.diagnostics()["qp_status"] == 0
        x = c.last_solution.x[:lay.n]
        dv, f, lam = x[lay.dv], x[lay.forces], x[lay.closure]
        phi, J, dJv = ck.terms(q, v)
        np.testing.assert_allclose(J @ dv, -dJv - 2 * w * J @ v - w * w * phi,
                                   atol=cfg.eps_abs)
        fk.update(q)
        Jf = fk.jacobians().reshape(12, five.nv)
        gen = pin.rnea(five.model, data, q, v, dv) - Jf.T @ f - J.T @ lam
        scale = five.mass * 9.81
        np.testing.assert_allclose(gen[:6], 0.0, atol=1e-6 * scale)  # floating base
        passive = 6 + np.flatnonzero(~five.actuated)
        np.testing.assert_allclose(gen[passive], 0.0, atol=1e-6 * scale)
        assert np.all(cmd.tau[~five.actuated] == 0.0)
        act = five.actuated
        expect = np.clip(gen[6:][act], -five.tau_max[act], five.tau_max[act])
        np.testing.assert_allclose(cmd.tau[act], expect, atol=1e-9)
        assert np.all(np.abs(gen[6:][act]) <= five.tau_max[act] + 1e-5)


def test_passive_joints_without_closures_are_refused(five, five_trot):
    from dataclasses import replace

    open_chain = replace(five, loop_closures=())
    with pytest.raises(wbc.WBCConfigError, match="passive joints but no loop closures"):
        wbc.WholeBodyController(open_chain, wbc.WBCConfig(), reference=five_trot)


def test_bad_closure_omega_is_one_line():
    with pytest.raises(wbc.WBCConfigError, match="closure_omega"):
        wbc.WBCConfig(closure_omega=-1.0)


@pytest.mark.parametrize("surface", ["hard", "soft"])
def test_fivebar12_stands_and_trots(five, five_trot, surface):
    """3 s standing, then a 1.5 Hz trot at 0.1 m/s: no fall, closure gap < 1e-6 m every
    physics step, zero passive torque, forces in their cones, no QP fallback."""
    cfg = wbc.WBCConfig()
    c = wbc.WholeBodyController(five, cfg, reference=five_trot)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(five, surface=surface, physics_dt=physics_dt_for(five))
    s.reset(five_trot.q[0], five_trot.v[0])
    worst = [0.0]

    class Probe:  # closure gap of the simulated state at every control tick
        def reset(self):
            c.reset()

        def __call__(self, t, readings):
            worst[0] = max(worst[0], s.dynamics.closure_error(readings.ground_truth.q))
            return c(t, readings)

        def diagnostics(self):
            return c.diagnostics()

    log = sim.run(s, Probe(), STAND_S + TROT_S, 1e-3, progress=False)
    assert log.stop_reason == "completed"
    assert worst[0] < 1e-6
    z0 = five.base_height_nominal
    assert np.min(log.q[:, 2]) > z0 - 0.03
    stand = log.t < STAND_S
    assert np.max(np.abs(log.q[stand, 2] - z0)) < 0.01 + (0.01 if surface == "soft" else 0)
    assert log.q[-1, 0] - log.q[0, 0] > 0.5 * SPEED * (TROT_S - 0.5)  # it walks forward
    assert log.diagnostic("fallback_count")[-1] == 0
    assert np.all(log.tau[:, ~five.actuated] == 0.0)
    act = five.actuated
    assert np.all(np.abs(log.tau[:, act]) <= five.tau_max[act] + 1e-12)
    F = qp_forces(log)
    tol = 1e-6 * five.mass * 9.81
    mu_pyr = cfg.mu_effective * np.cos(np.pi / cfg.friction_facets)
    assert np.all(F[..., 2] >= -tol)
    assert np.all(np.abs(F[..., :2]) <= mu_pyr * F[..., 2:3] + tol)
    Fs = log.f_contact
    ft = np.linalg.norm(Fs[..., :2], axis=-1)
    assert np.all(ft <= s.surface.mu * Fs[..., 2] * (1 + 1e-9) + 1e-9)
    # every QP solved within the controller's violation tolerance
    assert np.max(log.diagnostic("qp_violation")) <= 1e-4
    # trot: diagonal pairs alternate (each foot both loaded and unloaded during the trot)
    trot = log.t > STAND_S + 1.0
    assert np.all(np.any(log.contact[trot], axis=0)) and np.all(np.any(~log.contact[trot], axis=0))


def test_fallback_qp_keeps_closure_and_passive_rows_hard(five, five_trot):
    """The relaxed QP slackens tasks' rows but never the closure or passive-torque rows."""
    from quadwbc.wbc.fallback import relaxed_problem
    from quadwbc.wbc.solvers import ProxSuiteBackend

    c = wbc.WholeBodyController(five, wbc.WBCConfig(), reference=five_trot)
    t, q, v = next(_perturbed_states(five, five_trot, np.random.default_rng(5), 1))
    c(t, readings_for(q, v, t))
    p = c.builder.problem
    for name in ("loop_closure", "passive_torque", "floating_base"):
        assert not np.any(p.soft_eq[p.eq_rows[name]])
    l, u = c.builder.fallback_bounds()
    r = relaxed_problem(p, l, u, 1e4)
    sol = ProxSuiteBackend(eps_abs=1e-9, max_iter=2000, warm_start=False).solve(r)
    assert sol.found
    x = sol.x[:p.n]
    for name in ("loop_closure", "passive_torque", "floating_base"):
        rows = p.eq_rows[name]
        np.testing.assert_allclose(p.A[rows] @ x, p.b[rows], atol=1e-7)


def test_closure_terms_equal_models_closure(five):
    """``RobotState``'s closure terms (read from its computeAllTerms data) equal
    ``ClosureKinematics.terms`` on and off the closure manifold."""
    from quadwbc.wbc.robot_state import RobotState

    st, ck = RobotState(five), ClosureKinematics(five)
    rng = np.random.default_rng(11)
    for k in range(6):
        q = five.q_nominal.copy()
        q[7:] += 0.2 * rng.standard_normal(five.nj)
        if k % 2 == 0:
            q = ck.project(q).q
        q[:3] += 0.1 * rng.standard_normal(3)
        q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*(0.3 * rng.standard_normal(3)))).coeffs()
        v = rng.standard_normal(five.nv)
        st.update(q, v)
        phi, J, dJv = ck.terms(q, v)
        np.testing.assert_allclose(st.phi_c, phi, atol=1e-12)
        np.testing.assert_allclose(st.J_c, J, atol=1e-12)
        np.testing.assert_allclose(st.dJv_c, dJv, atol=1e-10)
