"""trajopt.footholds: the base path of a (ramped) constant twist."""

import math

import numpy as np
import pytest

from quadwbc.trajopt.footholds import BasePath, SpeedProfile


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
