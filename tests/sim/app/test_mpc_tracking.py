"""The MPC controller's velocity tracking on the default sensing, and its contact replans.

Each closed-loop run is a ``quad sim`` scenario (``ScenarioOptions``) at the 1.5 Hz trot,
blind, on the estimated state, realistic sensors and one tick of latency unless stated,
over the benchmark case's full 10 s (``benchmarks/robustness.py``: the mean over the last
3 s within 10 % of each commanded component, 0.03 m/s for a zero one).
"""

from __future__ import annotations

import numpy as np
import pytest
from mpc_runs import mean_last, run_mpc

from quadwbc.sim.app.locomotion import command_schedule
from quadwbc.sim.app.options import TRUTH_STATE, ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.wbc import WBCConfigError
from quadwbc.wbc.config.locomotion_config import LocomotionConfig
from quadwbc.wbc.controllers.mpc_locomotion import MPCLocomotionController


def _within(mean, command):
    tol = np.maximum(0.1 * np.abs(command), 0.03)
    return np.abs(mean - np.asarray(command)) <= tol


@pytest.fixture(scope="module")
def go1_turn():
    return run_mpc(robot="go1", duration=10.0, speed=(0.3, 0.0, 0.5))


def test_go1_turn_tracks_speed_and_yaw_rate_without_crabbing(go1_turn):
    """0.3 m/s with 0.5 rad/s: vx and the yaw rate within 10 %, |vy| ≤ 0.03 m/s."""
    res, v = go1_turn
    mean = mean_last(res, v)
    assert np.all(_within(mean, (0.3, 0.0, 0.5))), mean


@pytest.mark.parametrize("robot", ["solo12", "go1"])
def test_lateral_command_is_tracked(robot):
    """0.2 m/s sideways: vy within 10 %, vx and the yaw rate within 0.03."""
    res, v = run_mpc(robot=robot, duration=10.0, speed=(0.0, 0.2, 0.0))
    mean = mean_last(res, v)
    assert np.all(_within(mean, (0.0, 0.2, 0.0))), mean


def _lift_off_windows(replan: bool):
    """A 2 s solo12 trot on the true state: the mean Σ f_z of the WBC's force reference
    over the 20 ms (one replan period) after each lift-off, / m g, and the contact
    replans counted."""
    opt = ScenarioOptions(controller="mpc", robot="solo12", duration=2.0, **TRUTH_STATE)
    sc = build_scenario(opt)
    c = sc.controller = MPCLocomotionController(
        sc.robot, command_schedule(opt, sc.robot),
        LocomotionConfig(f_nominal=opt.frequency, replan_on_contact_switch=replan), q0=sc.q0)
    tick, stance, fz = c.wbc.tick, [], []

    def recorded(t, t0):
        out = tick(t, t0)
        stance.append(c.contacts.stance.sum())
        fz.append(c.reference.current.f_feet[:, 2].sum())
        return out

    c.wbc.tick = recorded
    res = run_scenario(opt, progress=False, scenario=sc)
    n, fz = np.array(stance), np.array(fz) / sc.robot.weight
    lift = np.where((n[1:] < n[:-1]) & (res.log.t[1:len(n)] > 0.6))[0] + 1
    return (np.array([fz[i:i + 20].mean() for i in lift]),
            res.log.diagnostic("mpc_contact_replans")[-1])


@pytest.fixture(scope="module")
def lift_off_runs():
    return {r: _lift_off_windows(r) for r in (True, False)}


def test_a_lift_off_replans_so_the_remaining_feet_carry_the_weight(lift_off_runs):
    """After a lift-off the plan made before it still gives the lifted pair its share,
    which the reference drops: until the next periodic replan (up to 20 ms) the standing
    feet are asked for about half the weight. With the replan on the next tick the
    standing pair carries it (measured: every window 0.82–1.05 m g with the replan,
    0.62–0.90 without)."""
    fz, count = lift_off_runs[True]
    fz_off, count_off = lift_off_runs[False]
    assert count >= 4 and count_off == 0 and len(fz) == len(fz_off) >= 2
    assert fz.min() > 0.78, fz
    assert fz_off.min() < 0.7, fz_off


def test_bad_replan_on_contact_switch():
    with pytest.raises(WBCConfigError, match=r"replan_on_contact_switch: 1; allowed: True or "
                       r"False"):
        LocomotionConfig(replan_on_contact_switch=1)
