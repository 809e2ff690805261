"""Swing trajectories: continuity through re-plans, touchdown at the target, search."""

import numpy as np
import pytest

from quadwbc import models
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt import GaitSchedule
from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.mpc import PhaseScheduler, SwingPlanner
from quadwbc.trajopt.mpc.swing_planner import quintic_coefficients, quintic_eval
from quadwbc.trajopt.swing import default_clearance

H = 1e-6


def fd(sp, leg, t):
    """Central differences of p and v at t."""
    p1, v1, _ = sp.sample(leg, t + H)
    p0, v0, _ = sp.sample(leg, t - H)
    return (p1 - p0) / (2 * H), (v1 - v0) / (2 * H)


def test_quintic_matches_both_ends():
    rng = np.random.default_rng(3)
    ends = rng.normal(size=(6, 2))
    c = quintic_coefficients(*ends, 0.7)
    for tau, (p, v, a) in ((0.0, ends[:3]), (0.7, ends[3:])):
        got = quintic_eval(c, tau)
        for x, y in zip(got, (p, v, a)):
            np.testing.assert_allclose(x, y, atol=1e-10)


def test_swing_lands_on_target_with_zero_horizontal_velocity_and_clears():
    sp = SwingPlanner(clearance=0.05, touchdown_speed=0.05)
    A, B = np.array([0.1, 0.1, 0.02]), np.array([0.25, 0.12, 0.04])
    sp.start(0, 1.0, 1.3, A, B)
    p, v, a = sp.sample(0, 1.0)
    np.testing.assert_allclose(p, A)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)
    p, v, a = sp.sample(0, 1.3 - 1e-12)
    np.testing.assert_allclose(p, B, atol=1e-9)
    np.testing.assert_allclose(v, [0.0, 0.0, -0.05], atol=1e-8)
    np.testing.assert_allclose(a, 0.0, atol=1e-6)
    zs = [sp.sample(0, t)[0][2] for t in np.linspace(1.0, 1.3, 301)]
    assert max(zs) == pytest.approx(0.04 + 0.05, abs=1e-9)
    for t in np.linspace(1.01, 1.29, 15):  # v and a are the derivatives of p and v
        dp, dv = fd(sp, 0, t)
        _, v, a = sp.sample(0, t)
        np.testing.assert_allclose(dp, v, atol=1e-6)
        np.testing.assert_allclose(dv, a, atol=2e-3)  # O(jerk · H) at the apex


def test_replan_mid_swing_is_continuous_in_p_v_a():
    rng = np.random.default_rng(11)
    for _ in range(5):
        sp = SwingPlanner(clearance=0.06)
        A = np.array([0.0, 0.0, 0.02])
        B = np.array([0.15, 0.0, 0.02])
        sp.start(2, 0.0, 0.25, A, B)
        t_r = rng.uniform(0.03, 0.2)
        before = sp.sample(2, t_r)
        B2 = B + np.array([*rng.normal(0.0, 0.04, 2), rng.uniform(-0.02, 0.03)])
        t_td2 = 0.25 + rng.uniform(-0.02, 0.03)
        assert sp.retarget(2, t_r, B2, t_td2)
        after = sp.sample(2, t_r)
        for x, y in zip(before, after):
            np.testing.assert_allclose(x, y, atol=1e-12)
        for t in (t_r - 1e-4, t_r + 1e-4):  # finite differences across the re-plan
            dp, dv = fd(sp, 2, t)
            _, v, a = sp.sample(2, t)
            np.testing.assert_allclose(dp, v, atol=1e-5)
            np.testing.assert_allclose(dv, a, atol=2e-3)
        p, v, _ = sp.sample(2, t_td2 - 1e-12)
        np.testing.assert_allclose(p, B2, atol=1e-8)
        np.testing.assert_allclose(v[:2], 0.0, atol=1e-7)


def test_no_replan_when_frozen_or_unchanged():
    sp = SwingPlanner(clearance=0.05, freeze_fraction=0.2)
    sp.start(1, 0.0, 0.3, np.zeros(3), np.array([0.1, 0.0, 0.0]))
    assert not sp.retarget(1, 0.1, np.array([0.1, 0.0, 0.0]))
    assert not sp.retarget(1, 0.25, np.array([0.2, 0.0, 0.0]))  # inside the last 20 %
    assert sp.retarget(1, 0.2, np.array([0.2, 0.0, 0.0]))
    assert sp.n_replans[1] == 1
    assert not sp.retarget(3, 0.2, np.zeros(3))  # no swing


def test_search_continues_down_past_the_touchdown():
    sp = SwingPlanner(clearance=0.05, touchdown_speed=0.1, search_depth=0.04)
    B = np.array([0.1, 0.0, 0.0])
    sp.start(0, 0.0, 0.3, np.zeros(3), B)
    p_end, v_end, _ = sp.sample(0, 0.3 - 1e-12)
    p, v, _ = sp.sample(0, 0.3)
    np.testing.assert_allclose(v, v_end, atol=1e-8)
    p, v, _ = sp.sample(0, 10.0)
    assert p[2] == pytest.approx(-0.04, abs=1e-6) and abs(v[2]) < 1e-6
    np.testing.assert_allclose(p[:2], B[:2])


def test_update_follows_the_scheduler_and_uses_the_default_clearance():
    robot = models.load("solo12")
    sp = SwingPlanner.for_robot(robot)
    assert sp.clearance == pytest.approx(default_clearance(leg_length(robot)))
    ps = PhaseScheduler(GaitSchedule.named("trot", 2.0))
    feet = np.array([[0.2, 0.15, 0.02], [0.2, -0.15, 0.02], [-0.2, 0.15, 0.02],
                     [-0.2, -0.15, 0.02]])
    targets = feet + [0.05, 0.0, 0.0]
    prev = None
    for t in np.arange(0.0, 1.0, 0.001):
        ps.update(t)
        targets[:, 0] += 1e-5  # a target that creeps forward
        sp.update(t, ps, targets, feet)
        for leg in range(4):
            assert sp.in_swing(leg) == (not ps.stance[leg])
        if sp.in_swing(1) and prev is not None:
            p, _, _ = sp.sample(1, t)
            assert np.linalg.norm(p - prev) < 5e-3  # no jump between ticks
        prev = sp.sample(1, t)[0] if sp.in_swing(1) else None
    assert sp.n_replans.sum() > 0
    with pytest.raises(InvalidPlannerParameter, match="clearance"):
        SwingPlanner(clearance=0.0)
    with pytest.raises(InvalidPlannerParameter, match="touchdown"):
        sp.start(0, 1.0, 1.0, feet[0], feet[0])
