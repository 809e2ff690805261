"""The online planner on a mapped ground: footholds on the map's cells, the base plan on
its plane; without a map the planner is the blind one."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ray_scans import exact_map

from quadwbc import models
from quadwbc.models.kinematics import foot_positions
from quadwbc.trajopt.mpc import CommandSchedule, OnlinePlanner, rigid_body_model, srbd_state
from quadwbc.trajopt.perception import FootholdScore, PerceptionSettings, mapped_ground


def _planner(ground_height):
    robot = models.load("solo12")
    pl = OnlinePlanner(robot, CommandSchedule.parse("0:0.3,0,0:trot"))
    s = PerceptionSettings.for_robot(robot)
    g = mapped_ground(robot, foot_positions(robot, robot.q_nominal), s)
    g.map = exact_map(ground_height, s.map)
    g.score = FootholdScore(g.map, s.score)
    g.score.update()
    g.refit(robot.q_nominal[:3], 0.0)
    pl.use_map(g)
    q, v = robot.q_nominal.copy(), np.zeros(robot.model.nv)
    return robot, pl, srbd_state(q, v, rigid_body_model(robot))


@pytest.fixture(scope="module")
def sloped():
    return _planner(lambda x, y: 0.1 * x)


def test_base_plan_follows_the_mapped_plane(sloped):
    robot, pl, x0 = sloped
    hp = pl.mpc_cycle(0.6, x0, foot_positions(robot, robot.q_nominal), 0.03, 10)
    plane = 0.1 * hp.x_ref[:, 3] + robot.foot_radius
    assert np.allclose(hp.x_ref[:, 5], plane + pl.height, atol=1e-3)
    assert np.allclose(hp.x_ref[:, 1], -math.atan(0.1), atol=1e-3)  # nose up uphill
    assert np.allclose(hp.normals_world[0], [-0.1, 0, 1] / np.sqrt(1.01), atol=1e-4)


def test_footholds_stand_on_the_map(sloped):
    robot, pl, x0 = sloped
    hp = pl.mpc_cycle(0.6, x0, foot_positions(robot, robot.q_nominal), 0.03, 10)
    t = hp.targets_world
    assert np.allclose(t[:, 2], 0.1 * t[:, 0] + robot.foot_radius, atol=1e-9)


def test_a_gap_moves_the_foothold_and_the_blind_planner_does_not_see_it():
    gap = lambda x, y: np.where((x > 0.25) & (x < 0.35), -0.4, 0.0)  # noqa: E731
    robot, pl, x0 = _planner(gap)
    blind = OnlinePlanner(robot, CommandSchedule.parse("0:0.3,0,0:trot"))
    feet = foot_positions(robot, robot.q_nominal)
    moved = False
    for t in (0.6, 0.8, 1.0):
        seen = pl.mpc_cycle(t, x0, feet, 0.03, 10).targets_world
        nominal = blind.mpc_cycle(t, x0, feet, 0.03, 10).targets_world
        edge = pl.ground.score.settings.safe_edge_m + 0.01  # beyond it no edge cost
        near = (nominal[:, 0] > 0.25 - edge) & (nominal[:, 0] < 0.35 + edge)
        assert not ((seen[:, 0] > 0.22) & (seen[:, 0] < 0.38)).any()
        assert np.array_equal(seen[~near, :2], nominal[~near, :2])
        moved |= near.any()
    assert moved
