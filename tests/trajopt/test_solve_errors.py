"""Invalid or infeasible trajopt requests: one clear message, before work where possible."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from quadwbc import models, trajopt
from quadwbc.trajopt import InvalidSolveParameter, TrajoptFailed, UnknownGait
from quadwbc.trajopt.ocp import KinodynamicSettings

sys.path.insert(0, str(Path(__file__).parent))
from _solo12_trot import optimizer  # noqa: E402


@pytest.mark.parametrize("cycles", [0, -1, 1.5, True])
def test_cycles_must_be_a_positive_integer(cycles):
    with pytest.raises(InvalidSolveParameter, match=r"cycles: must be an integer >= 1"):
        trajopt.solve("solo12", cycles=cycles)


def test_unknown_gait_lists_the_gaits():
    with pytest.raises(UnknownGait, match=r"unknown gait 'gallop'; available: trot, pace"):
        trajopt.solve("solo12", gait="gallop")


@pytest.mark.parametrize(("kwargs", "pattern"), [
    ({"frequency": 0.0}, r"frequency: must be a finite number > 0 \[Hz\]"),
    ({"frequency": float("nan")}, r"frequency: must be a finite number > 0"),
    ({"speed": (0.3, 0.0)}, r"speed: expected 3 finite numbers \(vx \[m/s\], vy"),
    ({"mu": -1.0}, r"mu: must be a number > 0"),
    ({"clearance": -0.1}, r"clearance: must be a number >= 0 \[m\]"),
    ({"mode": "fast"}, r"mode: unknown mode 'fast'; allowed: kinodynamic, srbd"),
])
def test_bad_arguments_are_rejected_before_building(kwargs, pattern):
    with pytest.raises(InvalidSolveParameter, match=pattern):
        trajopt.solve("solo12", **kwargs)


def test_knots_must_hit_the_contact_switches():
    with pytest.raises(InvalidSolveParameter, match=r"knots_per_cycle: 7 knots per cycle"):
        trajopt.TrajectoryOptimizer("solo12", settings=KinodynamicSettings(knots_per_cycle=7))


def test_speed_beyond_leg_reach_is_rejected_with_the_limit():
    """5 m/s: the stance foot would sweep far more than the leg reaches (no IPOPT run)."""
    with pytest.raises(InvalidSolveParameter,
                       match=r"speed: 5 m/s at 1.5 Hz .* sweeps each stance foot 2.00 m .*"
                             r"solo12's legs reach at most .* so \|v\| <= "):
        optimizer().solve(1.5, (5.0, 0.0, 0.0), warm=False)


def test_frequency_too_high_for_the_swing_torques_is_rejected():
    """10 Hz for solo12: 40 ms swings cannot lift the feet within the torque limits."""
    with pytest.raises(InvalidSolveParameter,
                       match=r"frequency: 10 Hz leaves 40 ms per swing; lifting a foot \d+ mm in "
                             r"it needs >= \d+ m/s² .* x the torque limit of \w+ on solo12"):
        optimizer().solve(10.0, (0.3, 0.0, 0.0), warm=False)
    with pytest.raises(InvalidSolveParameter, match=r"frequency: 10 Hz leaves 40 ms"):
        trajopt.solve("solo12", frequency=10.0)  # before building anything


def test_passive_joints_without_closures_are_rejected():
    """Closed chains are modelled (fivebar12); passive joints no closure determines are not."""
    solo = models.load("solo12")
    free_knee = replace(solo, actuated=np.arange(solo.nj) != 2)
    with pytest.raises(InvalidSolveParameter, match=r"robot: solo12 has passive joints not "
                                                    r"determined by one loop-closure row each"):
        trajopt.solve(free_knee)
    fivebar = models.load("fivebar12")
    open_leg = replace(fivebar, loop_closures=fivebar.loop_closures[:3])
    with pytest.raises(InvalidSolveParameter, match=r"robot: fivebar12 has passive joints"):
        trajopt.TrajectoryOptimizer(open_leg, "trot", 1)


def test_ipopt_iteration_cap_reports_status():
    opt = trajopt.TrajectoryOptimizer("solo12", "trot", 1, mode="srbd",
                                      settings=KinodynamicSettings(max_iter=2))
    with pytest.raises(TrajoptFailed, match=r"IPOPT failed: status Maximum_Iterations_Exceeded "
                                            r"after 2 iterations"):
        opt.solve(1.5, (0.3, 0.0, 0.0))


def test_unsupported_warm_start_in_srbd_mode():
    ref, _ = optimizer().solve(1.5, (0.3, 0.0, 0.0))
    with pytest.raises(InvalidSolveParameter, match="warm_start: a Reference initial guess"):
        optimizer("srbd").solve(1.5, (0.3, 0.0, 0.0), initial_guess=ref)
