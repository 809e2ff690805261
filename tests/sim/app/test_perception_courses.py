"""Perception closed loop: the MPC on the elevation map crosses what the blind MPC cannot.

Each run is a ``quad sim --controller mpc --scan [--perception]`` scenario (solo12,
1.5 Hz trot, realistic sensors, one tick of latency, seeded) run to the end of its course;
all runs are made once, in the module's fixture. The stones course is
the default ``stones`` for solo12 (12 cm stones over 10 cm pits 0.4 m deep) and
``sim.terrain.courses.stones_for`` for go1 (a third larger); the trot strides one stone per
period (solo12 0.33 m/s, go1 0.44 m/s). The stones run on the default estimate (the
invariant EKF's), the stairs on the true state (on the estimate: a strict xfail below):
on the linear filter's (``--estimator kf``) the odometry drifts about 1 cm/s
forward, so the platform edge mapped 1–2 s earlier lies that much off under the hind feet
(a hind foot fell into the first pit). Up the stairs (5 steps of 5 cm by 30 cm) the feet's
plane is tilted 8–14° against gravity, so the filter's flat-ground rows are off and roll
and pitch come from the IMU's AHRS; the height drifts 2.5 cm up over the climb. On the top
tread the level test passes again and the rows hold the stance feet at the level they felt
there (``ground_kernels.felt_level``): the error stays at 2.5 cm, which the map, built in
the same odometry frame, shares. (When the rows held them at the start's level instead,
the estimated base fell 3 cm against the truth within 1.5 s, the map's plane tilted and
the robot fell.)
"""

from __future__ import annotations

from statistics import NormalDist

import numpy as np
import pinocchio as pin
import pytest
from mpc_runs import run_mpc

from quadwbc import models, sim
from quadwbc.models.kinematics import foot_positions
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import run_scenario
from quadwbc.sim.terrain.courses import stones_for

ROBOTS = ("solo12", "go1")
STAIRS = {"terrain": "stairs", "speed": (0.3, 0.0, 0.0), "duration": 9.0, "scan": True,
          "robot": "solo12"}
#: Measured on main after the session's merges (the WBC's eliminated QP, slip detection on
#: the estimate): the climb on the estimate falls on the third tread at 3.98 s, while the
#: same code on the true state climbs all five; on the branch that added the felt level
#: it climbed (and one run of it fell at 6.27 s after a 1 mm change of the level).
STAIRS_ON_ESTIMATE = ("not yet: on the default estimate solo12 falls on the third tread "
                      "(3.98 s); the climb flips with solver-tolerance changes upstream")


def _feet_z_min(res) -> float:
    robot = res.scenario.robot
    return min(float(foot_positions(robot, q)[:, 2].min()) for q in res.log.q[::10])


def stones(robot: str) -> dict:
    """The stones scenario of ``robot``: its course, one stone per 1.5 Hz stride.

    solo12 walks the default ``stones`` (its course to 1.4 %), go1 its scaled course.
    """
    t = sim.Stones() if robot == "solo12" else stones_for(models.load(robot))
    spec = "stones" if robot == "solo12" else (
        f"stones:x_start={t.x_start!r},stone_length={t.stone_length!r},gap={t.gap!r},"
        f"depth={t.depth!r},n_stones={t.n_stones}")
    v = round(1.5 * (t.stone_length + t.gap), 2)
    return {"terrain": spec, "speed": (v, 0.0, 0.0), "duration": 10.0, "scan": True,
            "robot": robot}


@pytest.fixture(scope="module")
def runs():
    out = {"stairs": run_mpc(perception=True, truth=True, **STAIRS)[0]}
    for robot in ROBOTS:  # the project's fall law (``quad sim``'s), see the crossing test
        out[f"stones {robot}"] = run_scenario(
            ScenarioOptions(controller="mpc", perception=True, **stones(robot)),
            progress=False)
        out[f"blind stones {robot}"] = run_scenario(
            ScenarioOptions(controller="mpc", **stones(robot)), progress=False)
    return out


@pytest.mark.parametrize("robot", ROBOTS)
def test_perception_crosses_the_stepping_stones(runs, robot):
    """Run to the end without a fall by ``sim.FALL`` (the base below half its standing
    height, or tilted past 60°, for 0.1 s), no foot in a pit, all four feet beyond.

    The lowest base over the stones is 0.20 m for solo12 (0.85 of its standing height, at
    5.1 s) and 0.25 m for go1 (0.91, at 3.8 s); solo12's feet land at least 3.1 cm from a
    stone's edge. The foothold choice keeps its side of a gap while a swing is re-planned
    (``FootholdScore``'s hysteresis): without it solo12's hind foot, re-targeted late in
    its swing from the stone ahead to the one behind as the nominal foothold crossed the
    gap's middle, landed back 2 cm behind where it took off; the trot lost its stride and
    a hind foot fell into the next pit at 5.6 s. Both robots drift sideways (their bases
    end 0.09 m and 0.21 m left of their line; solo12's estimate is 6.7 cm off sideways
    there, 0.9 cm along and 0.2 cm in height).
    """
    res = runs[f"stones {robot}"]
    assert res.log.stop_reason == "completed", res.log.stop_reason
    terrain = res.scenario.simulator.terrain
    assert _feet_z_min(res) > -0.01  # no foot ever below the stones' tops: none in a pit
    feet = foot_positions(res.scenario.robot, res.log.q[-1])
    assert np.all(feet[:, 0] > terrain.x_end)  # all four feet on the far platform


@pytest.mark.parametrize("robot", ROBOTS)
def test_blind_mpc_fails_on_the_same_stones(runs, robot):
    res = runs[f"blind stones {robot}"]
    fell = res.log.stop_reason == "fell"
    assert fell or _feet_z_min(res) < -0.05, res.log.stop_reason
    assert res.log.q[-1, 0] < res.scenario.simulator.terrain.x_end  # it did not get across


def _assert_on_the_top_tread(res):
    terrain = res.scenario.simulator.terrain
    top = terrain.n_steps * terrain.step_height
    last = res.log.t > res.log.t[-1] - 1.0  # every foot's lowest point: the top tread
    z = np.array([foot_positions(res.scenario.robot, q)[:, 2] for q in res.log.q[last]])
    assert np.allclose(z.min(axis=0), top + res.scenario.robot.foot_radius, atol=0.01)
    assert res.log.q[-1, 2] - top == pytest.approx(res.scenario.robot.base_height_nominal,
                                                   abs=0.03)


def test_perception_climbs_five_stairs(runs):
    """On the true state: all four feet on the top tread, the base at its standing height
    above it."""
    _assert_on_the_top_tread(runs["stairs"])


@pytest.mark.xfail(strict=True, reason=STAIRS_ON_ESTIMATE)
def test_perception_climbs_five_stairs_on_the_estimate():
    """As above on the default estimate; and the filter's felt level is the top tread in
    its own frame: the estimated base's height error (2.5 cm) minus that of the level it
    holds the feet at within 5 mm."""
    res = run_mpc(perception=True, **STAIRS)[0]
    _assert_on_the_top_tread(res)
    terrain = res.scenario.simulator.terrain
    top = terrain.n_steps * terrain.step_height
    est = res.scenario.controller.estimator
    err_base = res.scenario.controller.wbc.state.p_base[2] - res.log.q[-1, 2]
    err_level = est.felt_level - (top + res.scenario.robot.foot_radius)
    assert est.ground_level and abs(err_level - err_base) < 0.005, (err_level, err_base)


@pytest.mark.parametrize("course", ["stairs", "stones go1"])
def test_the_map_is_within_a_centimetre_where_seen_in_the_last_second(runs, course):
    """Cells updated in the last second of the run, against the true terrain.

    The map lives in the odometry frame: a cell's centre and height are brought into the
    world with the last tick's estimated and true base poses, ``p_w = R_t R_eᵀ (p_o −
    p_e) + p_t`` (the identity on the true state). Cells within a cell of a drop or a
    riser hold two heights and are left out. The range noise is 5 mm, so a cell seen by
    one ray can be off by 1.5 cm (3σ): the bound is on 99 % of the cells, and every
    cell's error is within kσ of its own variance (plus, on the estimate, 5 mm of pose
    error the map does not know of), k the family-wise bound of n Gaussian cells,
    ``P(any |e| > kσ) = 10⁻³`` (k = 4.9 for 1000 cells; a fixed 4σ failed on one stairs
    cell of 1062 on the flat top, 2.0 cm off with σ 4.6 mm, after the WBC's QP changed).
    """
    res = runs[course]
    ctrl = res.scenario.controller
    m = ctrl.planner.ground.map
    terrain = res.scenario.simulator.terrain
    q = res.log.q[-1]
    R_t = pin.Quaternion(q[3:7]).matrix()
    s = ctrl.wbc.state
    xs, ys = m.cell_centers()
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    recent = m.update_times() > res.log.t[-1] - 1.0
    P = np.stack([X[recent], Y[recent], m.heights[recent]], -1)
    Pw = (P - s.p_base) @ (R_t @ s.R_base.T).T + q[:3]
    near = [terrain.height(Pw[:, 0] + dx, Pw[:, 1]) for dx in (-m.resolution, 0.0,
                                                              m.resolution)]
    flat = np.ptp(near, axis=0) < 1e-3
    assert flat.sum() > 200
    err = np.abs(Pw[:, 2] - terrain.height(Pw[:, 0], Pw[:, 1]))[flat]
    sigma = np.sqrt(m.variances[recent][flat])
    pose = 0.0 if res.scenario.options.state == "truth" else 0.005
    p99 = np.percentile(err, 99)
    assert p99 <= 0.01, f"p99 {p99:.4f} m, max {err.max():.4f} m"
    k = NormalDist().inv_cdf(1.0 - 0.5e-3 / len(err))
    worst = np.max(err - k * sigma - pose)
    assert worst <= 0.0, f"{worst:.4f} m beyond {k:.2f}σ; max {err.max():.4f} m"
