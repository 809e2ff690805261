import numpy as np
import pytest

from quadwbc import models
from quadwbc.models.errors import ModelError
from quadwbc.models.ik import (
    IKOptions,
    joint_accelerations,
    joint_velocities,
    solve_leg_ik,
    whole_body_ik,
)
from quadwbc.models.kinematics import FootKinematics, foot_positions

NAMES = models.available()


def _random_reachable(robot, rng):
    """Joints within limits; for a closed chain, motors moved and the loops re-closed."""
    q = robot.q_nominal.copy()
    if not robot.loop_closures:
        q[7:] = np.clip(q[7:] + rng.uniform(-0.5, 0.5, robot.nj), robot.q_min, robot.q_max)
        return q
    from quadwbc.models.closure import ClosureKinematics

    ck = ClosureKinematics(robot)
    while True:
        q[7:] = robot.q_nominal[7:] + robot.actuated * rng.uniform(-0.25, 0.25, robot.nj)
        p = ck.project(q)
        if np.all(p.q[7:] >= robot.q_min) and np.all(p.q[7:] <= robot.q_max):
            return p.q


@pytest.mark.parametrize("name", NAMES)
def test_ik_round_trip_200_random_targets(name):
    robot = models.load(name)
    rng = np.random.default_rng(42)
    worst = 0.0
    for _ in range(200):
        q_true = _random_reachable(robot, rng)
        P = foot_positions(robot, q_true)
        res = whole_body_ik(robot, robot.q_nominal[:7], P)
        assert res.success, res.residuals
        err = np.linalg.norm(foot_positions(robot, res.q) - P, axis=1).max()
        worst = max(worst, err)
        assert np.all(res.q[7:] >= robot.q_min - 1e-12) and np.all(res.q[7:] <= robot.q_max + 1e-12)
    assert worst < 1e-6


def test_null_space_posture_keeps_redundant_leg_near_preferred():
    robot = models.load("bionic16")
    rng = np.random.default_rng(3)
    kin = FootKinematics(robot)
    gains = []
    for _ in range(20):
        # a target near the nominal foot, and a seed displaced along the leg's redundancy
        q_target = robot.q_nominal.copy()
        q_target[7:] += rng.uniform(-0.1, 0.1, robot.nj)
        target = foot_positions(robot, q_target)[0]
        seed = robot.q_nominal.copy()
        seed[8:11] += [0.4, -0.5, 0.4]  # hip FE, knee, ankle of LF
        with_posture = solve_leg_ik(robot, seed, 0, target)
        without = solve_leg_ik(robot, seed, 0, target, options=IKOptions(posture_gain=0.0))
        for r in (with_posture, without):
            kin.update(r.q)
            assert np.linalg.norm(kin.positions()[0] - target) < 1e-6
        d_with = np.linalg.norm(with_posture.q[7:11] - robot.q_nominal[7:11])
        d_without = np.linalg.norm(without.q[7:11] - robot.q_nominal[7:11])
        gains.append(d_without - d_with)
        assert d_with <= d_without + 1e-9
        assert d_with < 0.25
    assert np.mean(gains) > 0.1


def test_unreachable_target_is_flagged_with_residual():
    robot = models.load("go1")
    P = foot_positions(robot, robot.q_nominal)
    P[0] += [0.0, 0.0, -1.0]  # a metre below the hip: out of reach
    res = whole_body_ik(robot, robot.q_nominal[:7], P)
    assert not res.success
    assert res.residuals[0] > 0.5 and np.all(res.residuals[1:] < 1e-7)


def test_bad_inputs_raise_clear_errors():
    robot = models.load("solo12")
    with pytest.raises(ModelError, match="leg must be 0..3"):
        solve_leg_ik(robot, robot.q_nominal, 4, np.zeros(3))
    with pytest.raises(ModelError, match="finite"):
        solve_leg_ik(robot, robot.q_nominal, 0, np.array([np.nan, 0, 0]))
    with pytest.raises(ModelError, match=r"\(4, 3\)"):
        whole_body_ik(robot, robot.q_nominal[:7], np.zeros((3, 3)))
    with pytest.raises(ModelError, match="unit norm"):
        whole_body_ik(robot, np.r_[0, 0, 0.2, 0, 0, 0, 2.0], np.zeros((4, 3)))
    with pytest.raises(ModelError, match="tolerance"):
        IKOptions(tolerance=0.0)


@pytest.mark.parametrize("name", ["solo12", "bionic16"])
def test_velocity_and_acceleration_ik_reproduce_foot_motion(name):
    robot = models.load(name)
    rng = np.random.default_rng(7)
    q = _random_reachable(robot, rng)
    v_base = rng.normal(size=6) * 0.3
    v_feet = rng.normal(size=(4, 3)) * 0.2
    v = joint_velocities(robot, q, v_base, v_feet)
    kin = FootKinematics(robot)
    kin.update(q, v)
    np.testing.assert_allclose(kin.velocities(), v_feet, atol=1e-9)
    a_feet = rng.normal(size=(4, 3))
    a = joint_accelerations(robot, q, v, rng.normal(size=6), a_feet)
    import pinocchio as pin

    d = robot.new_data()
    pin.forwardKinematics(robot.model, d, q, v, a)
    pin.updateFramePlacements(robot.model, d)
    for leg, fid in enumerate(robot.foot_frame_ids):
        acc = pin.getFrameClassicalAcceleration(
            robot.model, d, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
        np.testing.assert_allclose(acc, a_feet[leg], atol=1e-9)


def test_closed_chain_ik_keeps_the_loops_closed():
    from quadwbc.models.closed_chain import ClosedChainKinematics

    robot = models.load("fivebar12")
    ck = ClosedChainKinematics(robot)
    rng = np.random.default_rng(5)
    P0 = foot_positions(robot, robot.q_nominal)
    for _ in range(20):
        P = P0 + rng.uniform(-0.02, 0.02, size=(4, 3)) * [1, 0, 1]  # in each leg's plane
        res = whole_body_ik(robot, robot.q_nominal[:7], P)
        assert res.success, res.residuals
        assert np.abs(foot_positions(robot, res.q) - P).max() < 1e-9
        assert ck.closure_residual(res.q) < 1e-9
    far = P0.copy()
    far[0, 2] -= 0.5
    res = whole_body_ik(robot, robot.q_nominal[:7], far)
    assert not res.success and res.residuals[0] > 0.1
