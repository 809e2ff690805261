"""Raibert + capture-point footholds, reach clipping, gait frequency and speed limits."""

import math

import numpy as np
import pytest

from quadwbc import models
from quadwbc.trajopt import GaitSchedule
from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.footholds import BasePath, SpeedProfile, raibert_foothold
from quadwbc.trajopt.mpc import (
    CommandSchedule,
    FeltGround,
    FootholdPlanner,
    InvalidCommand,
    PhaseScheduler,
    SpeedLimit,
    VelocityCommand,
    gait_frequency_for,
    max_frequency,
    max_speed,
)
from quadwbc.trajopt.mpc.gait_frequency import STRIDE_MARGIN, leg_limits


@pytest.fixture(scope="module")
def robot():
    return models.load("solo12")


@pytest.fixture(scope="module")
def planner(robot):
    return FootholdPlanner(robot, centripetal=False)


def hip_world(planner, leg, p_base, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    n = planner.neutral_in_base[leg]
    return np.array([p_base[0] + c * n[0] - s * n[1], p_base[1] + s * n[0] + c * n[1]])


def test_at_the_commanded_velocity_the_foothold_is_hip_plus_half_the_stance(planner):
    cmd = VelocityCommand(0.3, 0.1, 0.0, "trot")
    T = 0.4
    for leg in range(4):
        p = planner.foothold(leg, 0.0, 0.0, T, np.zeros(3), 0.0, np.array([0.3, 0.1, 0.0]), cmd)
        np.testing.assert_allclose(p[:2], hip_world(planner, leg, np.zeros(3), 0.0)
                                   + np.array([0.3, 0.1]) * T / 2, atol=1e-12)
        assert p[2] == pytest.approx(planner.z_nominal[leg])


def test_touchdown_later_moves_with_the_commanded_twist(planner):
    cmd = VelocityCommand(0.3, 0.0, 0.0, "trot")
    p0 = planner.foothold(0, 0.0, 0.0, 0.4, np.zeros(3), 0.5, np.array([0.3, 0.0, 0.0]), cmd)
    p1 = planner.foothold(0, 0.0, 0.2, 0.4, np.zeros(3), 0.5, np.array([0.3, 0.0, 0.0]), cmd)
    np.testing.assert_allclose(p1[:2] - p0[:2], 0.2 * 0.3 * np.array([math.cos(0.5),
                                                                      math.sin(0.5)]))


def test_a_lateral_velocity_error_moves_the_foothold_by_the_capture_point(planner, robot):
    cmd = VelocityCommand(0.2, 0.0, 0.0, "trot")
    v_ok, v_err = np.array([0.2, 0.0, 0.0]), np.array([0.2, 0.15, 0.0])
    a = planner.foothold(1, 0.0, 0.1, 0.4, np.zeros(3), 0.0, v_ok, cmd)
    b = planner.foothold(1, 0.0, 0.1, 0.4, np.zeros(3), 0.0, v_err, cmd)
    k = math.sqrt(robot.base_height_nominal / 9.81)
    np.testing.assert_allclose(b - a, [0.0, k * 0.15, 0.0], atol=1e-12)


def test_centripetal_term_steps_outward_in_a_turn(robot):
    fp = FootholdPlanner(robot)
    cmd = VelocityCommand(0.4, 0.0, 1.0, "trot")
    v = np.array([0.4, 0.0, 0.0])
    plain = FootholdPlanner(robot, centripetal=False).foothold(0, 0, 0, 0.3, np.zeros(3), 0, v,
                                                               cmd)
    turn = fp.foothold(0, 0, 0, 0.3, np.zeros(3), 0, v, cmd)
    h = robot.base_height_nominal
    np.testing.assert_allclose(turn - plain, [0.0, -0.5 * h / 9.81 * 0.4 * 1.0, 0.0],
                               atol=1e-12)


def test_footholds_are_clipped_to_the_reach(planner, robot):
    cmd = VelocityCommand(0.0, 0.0, 0.0, "trot")
    p = planner.foothold(2, 0.0, 0.0, 0.4, np.zeros(3), 0.0, np.array([5.0, -3.0, 0.0]), cmd)
    off = p[:2] - hip_world(planner, 2, np.zeros(3), 0.0)
    assert np.linalg.norm(off) == pytest.approx(planner.reach_radius)
    np.testing.assert_allclose(off / np.linalg.norm(off), np.array([5.0, -3.0]) / math.hypot(5, 3))
    assert planner.reach_radius == pytest.approx(0.9 * 0.5 * leg_limits(robot).sweep_max)


def test_foothold_height_comes_from_the_felt_ground(planner):
    feet = np.array([[0.2, 0.15, 0.1], [0.2, -0.15, 0.1], [-0.2, 0.15, 0.1], [-0.2, -0.15, 0.1]])
    ground = FeltGround(feet, local_radius=0.0)
    p = planner.foothold(0, 0.0, 0.0, 0.4, np.zeros(3), 0.0, np.zeros(3),
                         VelocityCommand(gait="trot"), ground)
    assert p[2] == pytest.approx(0.1)


def test_plan_targets_the_scheduled_touchdowns(planner, robot):
    g = GaitSchedule.named("trot", 2.0)
    ps = PhaseScheduler(g)
    ps.update(1.2)  # LF, RH swinging (phase 0.4 + 0.6 ... )
    cmd = VelocityCommand(0.3, 0.0, 0.0, "trot")
    v = np.array([0.3, 0.0, 0.0])
    targets = planner.plan(1.2, ps, np.zeros(3), 0.0, v, cmd)
    for leg in range(4):
        td = 1.2 + ps.time_to_touchdown(leg, 1.2)
        expect = planner.foothold(leg, 1.2, td, g.stance_duration, np.zeros(3), 0.0, v, cmd)
        np.testing.assert_allclose(targets[leg], expect)
    feet = np.tile([[0.0, 0.0, 0.02]], (4, 1))
    rows = planner.horizon_feet(1.2, 0.02, 20, ps, feet, np.zeros(3), 0.0, v, cmd)
    plan = ps.contact_plan(1.2, 0.02, 20)
    for leg in range(4):
        stance_now = plan[0, leg]
        k_first_swing = np.argmax(~plan[:, leg]) if stance_now else 0
        if stance_now and plan[:, leg].all():
            np.testing.assert_allclose(rows[:, leg], feet[leg][None].repeat(20, 0))
        else:
            np.testing.assert_allclose(rows[:k_first_swing, leg],
                                       feet[leg][None].repeat(k_first_swing, 0))
    stand = PhaseScheduler(GaitSchedule.named("stand"))
    np.testing.assert_allclose(planner.plan(0.0, stand, np.zeros(3), 0.0, v, cmd, None, feet),
                               feet)


def test_gait_frequency_grows_with_speed_up_to_the_limit(robot):
    lim = leg_limits(robot)
    f_nom = 1.5
    v_knee = STRIDE_MARGIN * lim.sweep_max * f_nom / 0.6  # where the stride fills the reach
    assert gait_frequency_for(0.5 * v_knee, "trot", f_nom, robot) == f_nom
    f = gait_frequency_for(1.5 * v_knee, "trot", f_nom, robot)
    assert f == pytest.approx(1.5 * f_nom)
    assert 1.5 * v_knee * 0.6 / f == pytest.approx(STRIDE_MARGIN * lim.sweep_max)
    f_max = max_frequency(robot, "trot")
    assert gait_frequency_for(100.0, "trot", f_nom, robot) == pytest.approx(f_max)
    assert gait_frequency_for(1.0, "stand", f_nom, robot) == f_nom
    with pytest.raises(InvalidPlannerParameter, match="f_nominal"):
        gait_frequency_for(1.0, "trot", 0.0, robot)


def test_max_speed_and_the_schedule_check(robot):
    lim = leg_limits(robot)
    v = max_speed(robot, "trot", 1.5)
    assert v == pytest.approx(STRIDE_MARGIN * lim.sweep_max * 1.5 / 0.6)
    assert max_speed(robot, "trot", 1.5, yaw_rate=1.0) == pytest.approx(v - lim.hip_radius)
    assert max_speed(robot, "stand") == 0.0
    limit = SpeedLimit(robot)
    CommandSchedule.parse(f"0:{0.9 * v},0,0:trot@1.5", max_speed=limit)
    with pytest.raises(InvalidCommand, match=r"step 1 \(t = 0 s\).*allowed 0 … "):
        CommandSchedule.parse(f"0:{1.1 * v},0,0:trot@1.5", max_speed=limit)
    with pytest.raises(InvalidCommand, match="'stand' takes no steps; allowed 0 … 0 m/s"):
        CommandSchedule.parse("0:0.1,0,0:stand", max_speed=limit)


def test_agrees_with_the_offline_generators_foothold_law(planner):
    """Straight steady motion: the online foothold is trajopt.footholds.raibert_foothold's."""
    speed = (0.25, -0.1, 0.0)
    path = BasePath(SpeedProfile(speed), np.array([0.3, -0.2]), 0.7)
    cmd = VelocityCommand(*speed, gait="trot")
    t, t_td, T = 0.0, 0.15, 0.4
    pose = path.pose(t)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    v_world = np.array([c * speed[0] - s * speed[1], s * speed[0] + c * speed[1], 0.0])
    for leg in range(4):
        online = planner.foothold(leg, t, t_td, T, np.array([*pose[:2], 0.0]), pose[2],
                                  v_world, cmd)
        offline = raibert_foothold(path, planner.neutral_in_base[leg], t_td + T / 2,
                                   planner.height, 9.81, planner.z_nominal[leg])
        np.testing.assert_allclose(online, offline, atol=1e-12)
