"""The five-bar paper's analytic five-bar leg vs the Pinocchio constrained model of fivebar12."""

import math

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models.closure import ClosureKinematics
from quadwbc.models.fivebar12 import GEOMETRY
from quadwbc.models.fivebar_leg import (
    FiveBarError,
    FiveBarGeometry,
    foot_position,
    inverse_kinematics,
    jacobian,
    passive_angles,
    points,
    static_torques,
)

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@pytest.fixture(scope="module")
def robot():
    return models.load("fivebar12")


@pytest.fixture(scope="module")
def ck(robot):
    return ClosureKinematics(robot)


def _grid(robot):
    """7 × 7 motor angles over ±0.45 rad about standing (LF leg)."""
    m = robot.model
    ia = m.joints[m.getJointId("q02_LF_motor_a")].idx_q
    ie = m.joints[m.getJointId("q04_LF_motor_e")].idx_q
    t1s, t3s = robot.q_nominal[ia], robot.q_nominal[ie]
    for d1 in np.linspace(-0.45, 0.45, 7):
        for d3 in np.linspace(-0.45, 0.45, 7):
            yield t1s + d1, t3s + d3


def _closed(robot, ck, theta1, theta3, seed=None):
    """The Pinocchio closed chain at LF motor angles (base at identity, hip 0)."""
    m = robot.model
    q = np.array(robot.q_nominal if seed is None else seed)
    q[:7] = [0, 0, 0, 0, 0, 0, 1]
    q[m.joints[m.getJointId("q02_LF_motor_a")].idx_q] = theta1
    q[m.joints[m.getJointId("q04_LF_motor_e")].idx_q] = theta3
    return ck.project(q).q


def _planar(robot, data, p_world):
    """World point → leg-plane coordinates (x forward, y down) from motor a."""
    a = data.oMi[robot.model.getJointId("q02_LF_motor_a")].translation
    d = p_world - a
    return np.array([d[0], -d[2]])


def test_foot_position_matches_constrained_model_to_1e9(robot, ck):
    m = robot.model
    d = robot.new_data()
    fid = robot.foot_frame_ids[0]
    ib = m.joints[m.getJointId("q03_LF_passive_b")].idx_q
    n = 0
    for t1, t3 in _grid(robot):
        q = _closed(robot, ck, t1, t3)
        pin.framesForwardKinematics(m, d, q)
        f_pin = _planar(robot, d, d.oMf[fid].translation)
        np.testing.assert_allclose(foot_position(GEOMETRY, t1, t3), f_pin, atol=1e-9)
        theta2, _ = passive_angles(GEOMETRY, t1, t3)
        assert math.remainder(q[ib] - (theta2 - t1), 2 * math.pi) == pytest.approx(0, abs=1e-9)
        n += 1
    assert n == 49


def test_jacobian_matches_fd_of_closed_chain_and_constrained_model(robot, ck):
    m = robot.model
    d = robot.new_data()
    fid = robot.foot_frame_ids[0]
    va = m.joints[m.getJointId("q02_LF_motor_a")].idx_v
    ve = m.joints[m.getJointId("q04_LF_motor_e")].idx_v
    eps = 1e-6
    for t1, t3 in list(_grid(robot))[::4]:
        J = jacobian(GEOMETRY, t1, t3)
        # central differences of the Pinocchio closed chain
        cols = []
        for dt1, dt3 in ((eps, 0.0), (0.0, eps)):
            fp, fm = [], []
            for s, out in ((1, fp), (-1, fm)):
                q = _closed(robot, ck, t1 + s * dt1, t3 + s * dt3)
                pin.framesForwardKinematics(m, d, q)
                out.append(_planar(robot, d, d.oMf[fid].translation))
            cols.append((fp[0] - fm[0]) / (2 * eps))
        np.testing.assert_allclose(J, np.column_stack(cols), atol=1e-7)
        # constrained model: foot Jacobian times the closure's velocity map
        q = _closed(robot, ck, t1, t3)
        N = ck.velocity_map(q)
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        Jf = pin.getFrameJacobian(m, d, fid, LWA)[:3] @ N
        indep = np.setdiff1d(np.arange(robot.nv), ck.passive_v)
        cols = [np.flatnonzero(indep == va)[0], np.flatnonzero(indep == ve)[0]]
        Jc = np.vstack([Jf[0, cols], -Jf[2, cols]])
        np.testing.assert_allclose(J, Jc, atol=1e-10)


def test_static_torques_match_constrained_equilibrium(robot, ck):
    """τ = Jᵀ F vs solving τ_act + J_footᵀ F_grf + J_cᵀ λ = 0 on the LF leg's rows."""
    m = robot.model
    d = robot.new_data()
    fid = robot.foot_frame_ids[0]
    rng = np.random.default_rng(1)
    leg_v = np.array(robot.leg_v_indices[0])
    act = leg_v[robot.actuated[leg_v - 6]]
    for t1, t3 in list(_grid(robot))[::6]:
        q = _closed(robot, ck, t1, t3)
        Jc = ck.jacobian(q)[:2]  # LF closure rows
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        Jfoot = pin.getFrameJacobian(m, d, fid, LWA)[:3]
        F_grf = np.array([rng.uniform(-5, 5), 0.0, rng.uniform(2, 20)])
        # unknowns: tau on (hip, a, e), lambda (2); equations on the 5 leg rows
        A = np.zeros((5, 5))
        for k, i in enumerate(act):
            A[list(leg_v).index(i), k] = 1.0
        A[:, 3:] = Jc[:, leg_v].T
        sol = np.linalg.solve(A, -(Jfoot[:, leg_v].T @ F_grf))
        tau_pin = sol[1:3]  # motors a, e
        F_on_ground = -np.array([F_grf[0], -F_grf[2]])
        # the URDF stores lengths to 9 significant digits: ~1e-9 N·m at 20 N
        np.testing.assert_allclose(static_torques(GEOMETRY, t1, t3, F_on_ground), tau_pin,
                                   atol=1e-8)


def test_inverse_kinematics_round_trip():
    for f in ((0.014, 0.24), (0.05, 0.22), (-0.03, 0.2), (0.0, 0.17)):
        t1, t3 = inverse_kinematics(GEOMETRY, np.array(f))
        np.testing.assert_allclose(foot_position(GEOMETRY, t1, t3), f, atol=1e-12)


def test_points_satisfy_both_chains_eq1_eq2():
    g = GEOMETRY
    p = points(g, 2.2, 1.1)
    t1, t2, t3, t4 = p.theta
    c1 = g.l1 * np.array([math.cos(t1), math.sin(t1)]) + g.l2 * np.array([math.cos(t2),
                                                                          math.sin(t2)])
    c2 = (g.l3 * np.array([math.cos(t3), math.sin(t3)])
          + g.l4 * np.array([math.cos(t4), math.sin(t4)]) + [g.l5, 0])
    np.testing.assert_allclose(c1, c2, atol=1e-14)
    assert p.c[1] > p.b[1] and p.c[1] > p.d[1]  # assembly mode: c below the cranks


def test_errors_are_clear():
    with pytest.raises(FiveBarError, match="cannot close"):
        passive_angles(GEOMETRY, math.pi, 0.0)  # cranks pointing apart
    with pytest.raises(FiveBarError, match="out of reach"):
        inverse_kinematics(GEOMETRY, np.array([0.0, 0.5]))
    with pytest.raises(FiveBarError, match="planar 2-vector"):
        static_torques(GEOMETRY, 2.3, 1.1, np.zeros(3))
    g = FiveBarGeometry(0.1, 0.1, 0.1, 0.1, 0.0, 0.05, 0.0)
    # cranks pointing apart with the couplers stretched in one line: singular
    with pytest.raises(FiveBarError, match="singular"):
        jacobian(g, math.pi, 0.0)
