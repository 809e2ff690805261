"""The MPC controller, blind, on slippery ground, a side slope and a hard lateral push.

Each run is a ``quad sim`` scenario (``ScenarioOptions``) over the full time of the
benchmark case (``benchmarks/robustness.py``, whose criteria these are): 1.5 Hz trot,
0.3 m/s unless stated; no controller reads the terrain (the friction estimate comes
from the feet's slip, ``trajopt.mpc.FrictionEstimator``, on by default).
"""

from __future__ import annotations

import numpy as np
import pytest
from mpc_runs import mean_last, run_mpc

from quadwbc import models, sim
from quadwbc.sim.app.locomotion import command_schedule
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.wbc.config.locomotion_config import LocomotionConfig
from quadwbc.wbc.controllers.mpc_locomotion import MPCLocomotionController

ICE = "friction_patch:x_start=0.5,length=1,mu=0.1"


@pytest.mark.xfail(strict=True, reason="not yet: even with slip detection (slip_speed "
                   "0.2; off by default) solo12 on the estimate falls at 4.5-5 s, 0.25 m "
                   "onto the patch: mu_estimate drops to its floor 0.05 at each front-foot "
                   "slip (they slide at touchdown with small asked force ratios) and "
                   "recovers at 0.2/s between the slips")
@pytest.mark.parametrize("robot", ["solo12", "go1"])
def test_ice_patch_is_crossed(robot):
    """A 1 m μ = 0.1 patch at 0.2 m/s: no fall over 12 s and past its far end."""
    res, _ = run_mpc(robot=robot, terrain=ICE, speed=(0.2, 0.0, 0.0), duration=12.0)
    assert res.log.q[-1, 0] > 1.5


@pytest.mark.parametrize("robot", ["solo12", "go1"])
def test_mu_03_told_03_tracks_without_lateral_drift(robot):
    res, v = run_mpc(robot=robot, duration=10.0, assumed_mu=0.3,
                  terrain="friction_patch:x_start=-5,length=100,mu=0.3,width=100")
    mean = mean_last(res, v)
    assert abs(mean[0] - 0.3) <= 0.03 and abs(mean[1]) <= 0.03 and abs(mean[2]) <= 0.03


@pytest.mark.parametrize("estimator", [
    "kf",
    pytest.param("iekf", marks=pytest.mark.xfail(strict=True, reason=(
        "not yet: on the slope-safe InEKF (the default) solo12 falls, at 3.8 s with slip "
        "detection on; the linear filter's run tracks 0.3 m/s"))),
])
def test_mu_04_told_06_tracks_without_lateral_drift(estimator):
    res, v = run_mpc(robot="solo12", duration=10.0, assumed_mu=0.6, estimator=estimator,
                  terrain="friction_patch:x_start=-5,length=100,mu=0.4,width=100")
    mean = mean_last(res, v)
    assert abs(mean[0] - 0.3) <= 0.03 and abs(mean[1]) <= 0.03 and abs(mean[2]) <= 0.03


def test_go1_walks_a_15_degree_side_slope():
    run_mpc(robot="go1", duration=10.0, terrain="slope:slope_deg=15,direction_deg=90")


@pytest.mark.xfail(strict=True, reason="not yet: after a 1.5 m/s lateral push go1's "
                   "stance feet fall 0.4 m behind the base before the next touchdown")
def test_go1_survives_a_lateral_push_of_1_5_m_per_s():
    f = 1.5 * models.load("go1").mass / 0.1  # impulse Δv · m over 0.1 s
    res, _ = run_mpc(robot="go1", duration=10.0,
                  pushes=(sim.Push(3.0, 0.1, (0.0, f, 0.0)),))
    assert res.log.t[-1] >= 10.0 - 2e-3


def test_slip_on_the_ice_lowers_the_friction_estimate_and_not_before():
    """With slip detection on (``LocomotionConfig.slip_speed``): μ̂ stays the assumed 0.8
    while all feet are on hard ground, and drops below 0.3 once the front feet slide on
    the μ = 0.1 patch (they reach it near t = 2 s at 0.2 m/s)."""
    opt = ScenarioOptions(controller="mpc", robot="solo12", terrain=ICE,
                          speed=(0.2, 0.0, 0.0), duration=3.5)
    sc = build_scenario(opt)
    sc.controller = MPCLocomotionController(
        sc.robot, command_schedule(opt, sc.robot),
        LocomotionConfig(mu=0.8, f_nominal=opt.frequency, slip_speed=0.25), q0=sc.q0)
    res = run_scenario(opt, progress=False, scenario=sc)
    log = res.log
    mu = log.diagnostics[:, log.diagnostic_names.index("mu_estimate")]
    assert np.all(mu[log.t < 1.5] == 0.8)
    assert mu[log.t > 2.0].min() < 0.3
