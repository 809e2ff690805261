"""The online pieces composed as the controller will: a kinematic walk through gait changes.

The base follows the desired states exactly and the swing feet their planned paths; the
stance feet stay where they landed. This checks the composition (commands → gait →
phase → footholds → swings → felt ground), not dynamics.
"""

import numpy as np
import pytest

from quadwbc import models
from quadwbc.trajopt.mpc import (
    CommandSchedule,
    OnlinePlanner,
    SpeedLimit,
    desired_base_states,
)
from quadwbc.trajopt.mpc.gait_frequency import leg_limits

TICK = 1e-3
MPC_EVERY = 10  # ticks


def yaw_rotate(yaw, xy):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * xy[0] - s * xy[1], s * xy[0] + c * xy[1]])


@pytest.fixture(scope="module")
def walk():
    robot = models.load("solo12")
    text = ("0:0,0,0:stand;0.5:0.3,0,0:trot;2.5:0.3,0.05,0.6:trot;4:0.15,0,0:walk;"
            "6.5:0,0,0:stand")
    planner = OnlinePlanner(robot, CommandSchedule.parse(text, max_speed=SpeedLimit(robot)))
    p_feet = planner.targets_world.copy()
    x = np.zeros(12)
    x[3:6] = robot.q_nominal[:3]
    x[3:6] += planner.com_in_base
    x[5] = planner.height + planner.ground.height(x[3], x[4])
    log = {"t": [], "stance": [], "feet": [], "x": [], "targets": [], "gait": [],
           "plans": []}
    for k in range(int(8.0 / TICK)):
        t = k * TICK
        if k % MPC_EVERY == 0:
            plan = planner.mpc_cycle(t, x, p_feet, 0.02, 16)
            if k % 100 == 0:
                log["plans"].append(plan)
        p_des, v_des, a_des = planner.tick(t, p_feet)
        p_feet = p_des  # the feet follow exactly; stance feet stay
        ps = planner.scheduler
        log["t"].append(t)
        log["stance"].append(ps.stance.copy())
        log["feet"].append(p_feet.copy())
        log["x"].append(x.copy())
        log["targets"].append(planner.targets_world.copy())
        log["gait"].append(ps.gait.name)
        x = desired_base_states(x, planner.command, t, TICK, 1, planner.height,
                                planner.ground)[0]
    out = {k: np.array(v) for k, v in log.items() if k != "plans"}
    out.update(robot=robot, fp=planner.footholds, ground=planner.ground, plans=log["plans"],
               planner=planner)
    return out


def test_walk_uses_every_gait_and_ends_standing(walk):
    assert {"stand", "trot", "walk"} <= set(walk["gait"])
    st = walk["stance"]
    assert (~st).any(axis=0).all()  # every foot stepped
    assert st[walk["t"] > 7.5].all()  # stopped with four feet down
    np.testing.assert_allclose(walk["x"][-1, 9:12], 0.0, atol=1e-12)
    assert walk["x"][-1, 3] > 1.0  # it went somewhere


def test_feet_never_jump_and_stance_feet_stay_put(walk):
    feet, st = walk["feet"], walk["stance"]
    step = np.linalg.norm(np.diff(feet, axis=0), axis=2)
    assert step.max() < 3.0 * TICK  # under 3 m/s everywhere
    still = st[1:] & st[:-1]
    assert step[still].max() == 0.0


def test_stance_feet_stay_within_the_legs_reach(walk):
    fp, planner = walk["fp"], walk["planner"]
    r_max = 0.5 * leg_limits(walk["robot"]).sweep_max
    x, feet, st = walk["x"], walk["feet"], walk["stance"]
    worst = 0.0
    for k in range(0, len(x), 5):
        for leg in np.nonzero(st[k])[0]:
            p_base = planner.base_position(x[k])
            hip = p_base[:2] + yaw_rotate(x[k, 2], fp.neutral_in_base[leg, :2])
            worst = max(worst, np.linalg.norm(feet[k, leg, :2] - hip))
    assert worst < r_max


def test_feet_land_on_their_targets_and_the_ground_stays_level(walk):
    st, feet, targets = walk["stance"], walk["feet"], walk["targets"]
    lands = np.argwhere(st[1:] & ~st[:-1]) + [1, 0]
    assert len(lands) > 20
    err = [np.linalg.norm(feet[k, leg, :2] - targets[k - 1, leg, :2]) for k, leg in lands]
    # in a steady gait the feet land on the newest target; while the command ramps or the
    # gait changes the target moves in the frozen end of a swing (not followed) by < 15 mm
    assert np.median(err) < 1e-4 and max(err) < 0.015
    # the feet stop at their last swing sample, up to touchdown_speed · TICK = 0.05 mm high
    np.testing.assert_allclose(walk["ground"].coefficients[1:], 0.0, atol=1e-3)


def test_horizon_plans_are_consistent(walk):
    for plan in walk["plans"]:
        n = plan.contact.shape[0]
        assert plan.p_feet_world.shape == (n, 4, 3) and plan.x_ref.shape == (n, 12)
        np.testing.assert_allclose(plan.r_feet_world[1:] + plan.x_ref[:-1, None, 3:6],
                                   plan.p_feet_world[1:], atol=1e-12)
        np.testing.assert_allclose(plan.normals_world, [[0.0, 0.0, 1.0]] * 4, atol=1e-3)
        # a foot in stance at knot 0 and still at knot k has not moved
        still = plan.contact & plan.contact[0] & np.cumprod(plan.contact, axis=0).astype(bool)
        for k, leg in np.argwhere(still):
            np.testing.assert_array_equal(plan.p_feet_world[k, leg], plan.p_feet_world[0, leg])
        if plan.command.yaw_rate == 0.0:  # a straight command: one velocity all along
            np.testing.assert_allclose(plan.x_ref[:, 9:11] - plan.x_ref[0, 9:11], 0.0,
                                       atol=1e-12)


def test_tick_into_writes_what_tick_returns():
    """Two planners on one walk: ``tick_into``'s buffers equal ``tick``'s arrays, bit for bit."""
    robot = models.load("solo12")
    text = "0:0,0,0:stand;0.2:0.3,0,0:trot"
    a, b = (OnlinePlanner(robot, CommandSchedule.parse(text, max_speed=SpeedLimit(robot)))
            for _ in range(2))
    p_feet = a.targets_world.copy()
    x = np.zeros(12)
    x[3:6] = robot.q_nominal[:3] + a.com_in_base
    bufs = np.full((3, 4, 3), np.nan)
    swung = 0
    for k in range(1200):
        t = k * TICK
        if k % MPC_EVERY == 0:
            a.mpc_cycle(t, x, p_feet, 0.02, 16)
            b.mpc_cycle(t, x, p_feet, 0.02, 16)
        p, v, acc = a.tick(t, p_feet)
        b.tick_into(t, p_feet, bufs[0], bufs[1], bufs[2])
        assert np.array_equal(bufs, np.stack([p, v, acc]))
        swung += int((~a.scheduler.stance).sum())
        p_feet = p
    assert swung > 1000  # the walk swung feet (the swing samples were compared)
