"""trajopt.footholds: the base path of a (ramped) constant twist."""

import math

import numpy as np
import pytest

from quadwbc import models
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt import TrajectoryOptimizer
from quadwbc.trajopt.footholds import BasePath, SpeedProfile
from quadwbc.trajopt.heuristic import HeuristicOptions
from quadwbc.trajopt.swing import DEFAULT_CLEARANCE_RATIO, default_clearance


@pytest.mark.parametrize("speed", [(0.3, 0.1, 0.8), (0.25, -0.05, 0.0), (0.0, 0.0, -1.2)])
def test_base_path_closed_form_matches_integrating_the_twist(speed):
    """BasePath's closed form = RK4 of ψ̇ = r ω, ṗ = R(ψ) r (vx, vy) (ramp included),
    forwards and backwards from the anchor pose at t = 0."""
    profile = SpeedProfile(speed, t_start=0.4, ramp_time=0.7)
    path = BasePath(profile, np.array([0.1, -0.2]), 0.3)

    def f(x, t):
        tw, _ = profile.twist(t)
        c, s = math.cos(x[2]), math.sin(x[2])
        return np.array([c * tw[0] - s * tw[1], s * tw[0] + c * tw[1], tw[2]])

    for h, t_end in ((1e-3, 2.5), (-1e-3, -1.0)):
        x, t = np.array([0.1, -0.2, 0.3]), 0.0
        for _ in range(int(round(t_end / h))):
            k1 = f(x, t)
            k2 = f(x + 0.5 * h * k1, t + 0.5 * h)
            k3 = f(x + 0.5 * h * k2, t + 0.5 * h)
            k4 = f(x + h * k3, t + h)
            x, t = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + h
            if abs(round(t / 0.05) * 0.05 - t) < 1e-9:
                assert np.allclose(path.pose(t), x, atol=1e-9, rtol=0), t
    steady = BasePath(SpeedProfile(speed), np.zeros(2), 0.0)
    assert np.allclose(steady.pose(2.0)[2], 2.0 * speed[2])


def _ramp_oracle(t, t_start, T):
    """The quintic start-up ramp and its two derivatives, written out (σ = 10s³−15s⁴+6s⁵)."""
    if t < t_start:
        return 0.0, 0.0, 0.0
    if T <= 0.0 or t >= t_start + T:
        return 1.0, 0.0, 0.0
    s = (t - t_start) / T
    return (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5, (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / T,
            (60 * s - 180 * s ** 2 + 120 * s ** 3) / T ** 2)


@pytest.mark.parametrize(("t_start", "ramp_time"), [(0.3, 0.8), (-math.inf, 0.5), (1.0, 0.0)])
def test_speed_profile_scale_derivatives_is_the_quintic_ramp(t_start, ramp_time):
    profile = SpeedProfile((0.3, 0.0, 0.0), t_start, ramp_time)
    rng = np.random.default_rng(3)
    for t in [*rng.uniform(-0.5, 2.5, 300), 0.3, 1.1, 1.0]:
        r = profile.scale_derivatives(t)
        np.testing.assert_allclose(r, _ramp_oracle(t, t_start, ramp_time), rtol=1e-9,
                                   atol=1e-9)
        assert profile.scale(t) == r[:2]  # the twist's ramp is the same law
    if ramp_time > 0 and math.isfinite(t_start):  # ṙ and r̈ are the derivatives of r
        t, h = t_start + 0.37 * ramp_time, 1e-6
        rp, rm = profile.scale_derivatives(t + h), profile.scale_derivatives(t - h)
        r = profile.scale_derivatives(t)
        assert (rp[0] - rm[0]) / (2 * h) == pytest.approx(r[1], rel=1e-6)
        assert (rp[1] - rm[1]) / (2 * h) == pytest.approx(r[2], rel=1e-6)


def test_one_default_clearance_for_the_optimizer_the_request_and_the_heuristic():
    robot = models.load("solo12")
    assert DEFAULT_CLEARANCE_RATIO == 0.15
    assert HeuristicOptions().clearance_ratio == DEFAULT_CLEARANCE_RATIO
    opt = TrajectoryOptimizer(robot, mode="srbd")
    assert opt.default_clearance() == default_clearance(leg_length(robot)) == (
        0.15 * leg_length(robot))
