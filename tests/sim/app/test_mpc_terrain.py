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
from quadwbc.sim.app.locomotion import ESTIMATED_SLIP_SPEED, command_schedule
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.wbc.config.locomotion_config import LocomotionConfig
from quadwbc.wbc.controllers.mpc_locomotion import MPCLocomotionController

ICE = "friction_patch:x_start=0.5,length=1,mu=0.1"


def test_the_estimated_state_turns_slip_detection_on():
    """On the estimate the controller detects slips (``FrictionEstimator``); on the true
    state it keeps the assumed μ (the truth-state runs as they were)."""
    truth = build_scenario(ScenarioOptions(controller="mpc", duration=1.0, state="truth",
                                           sensors="ideal", latency_ticks=0)).controller
    est = build_scenario(ScenarioOptions(controller="mpc", duration=1.0)).controller
    assert truth.config.slip_speed == 0.0 and truth.friction is None
    assert est.config.slip_speed == ESTIMATED_SLIP_SPEED > 0
    assert est.friction.slip_speed == ESTIMATED_SLIP_SPEED


@pytest.mark.parametrize("robot", [
    "solo12",
    pytest.param("go1", marks=pytest.mark.xfail(strict=True, reason=(
        "not yet: with slip detection on the estimate go1 diverges at 2.7 s (pitch -16 deg "
        "at 2.4 s, sinking to 0.18 m at 2.25 s): the first front-foot slip on the patch sets "
        "mu_estimate to the ratio asked at its onset (0.15-0.17, above the ice's 0.1), the "
        "plan at 0.9 of it keeps the front feet sliding, the sliding stance feet put the "
        "estimated base velocity up to 0.2 m/s off, and the hind feet on mu 0.8 plan with "
        "the lowest foot's estimate too"))),
])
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


@pytest.mark.parametrize("estimator", ["kf", "iekf"])
def test_mu_04_told_06_tracks_without_lateral_drift(estimator):
    res, v = run_mpc(robot="solo12", duration=10.0, assumed_mu=0.6, estimator=estimator,
                  terrain="friction_patch:x_start=-5,length=100,mu=0.4,width=100")
    mean = mean_last(res, v)
    assert abs(mean[0] - 0.3) <= 0.03 and abs(mean[1]) <= 0.03 and abs(mean[2]) <= 0.03


def test_go1_walks_a_15_degree_side_slope():
    run_mpc(robot="go1", duration=10.0, terrain="slope:slope_deg=15,direction_deg=90")


@pytest.mark.xfail(strict=True, reason="not yet: the push ends 25 ms before RF/LH touch "
                   "down, so they land 0.06 m outboard (capture offset sqrt(h/g) dv = 0.26 m); "
                   "LF/RH land 0.33 s later, when the base is 0.45 m past the stance feet, its "
                   "lateral speed grown from 1.5 to 1.8 m/s (the inverted pendulum diverging "
                   "from a support line left behind): roll -23 deg at 3.45 s, fall at 3.55 s. "
                   "Missing: a shorter swing after a push (gait frequency raised with the "
                   "capture-point error)")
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
