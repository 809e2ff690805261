"""``ScenarioOptions.state``: the controllers on the estimate (``ScenarioOptions.estimator``).

The closed loop with the datasheet sensor models and one tick of latency (solo12, 6 s of
trot) walks within the bounds of the 30 s matrix of ``benchmarks/estimator_accuracy.py
--closed-loop``; the estimate it acts on stays close to the truth.
"""

import numpy as np
import pytest

from quadwbc.sim.app import ScenarioError
from quadwbc.sim.app.options import CLOSED_LOOP_ESTIMATOR, ScenarioOptions, state_estimator
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.wbc.estimation import InvariantEKFEstimator, KinematicKalmanEstimator
from quadwbc.wbc.latency_compensation import LatencyCompensated


def test_unknown_state_is_one_clear_line():
    with pytest.raises(ScenarioError, match="unknown state 'guess'; available: truth, estimated"):
        ScenarioOptions(state="guess")


@pytest.mark.parametrize("controller", ["wbc", "mpc"])
def test_estimated_state_gives_the_controller_the_estimator(controller):
    truth = build_scenario(ScenarioOptions(controller=controller, duration=1.0,
                                           state="truth")).controller
    est = build_scenario(ScenarioOptions(controller=controller, duration=1.0,
                                         state="estimated", latency_ticks=0)).controller
    assert truth.estimator is None
    assert isinstance(est.estimator, InvariantEKFEstimator)  # the default
    kf = build_scenario(ScenarioOptions(controller=controller, duration=1.0,
                                        state="estimated", latency_ticks=0,
                                        estimator="kf")).controller
    assert isinstance(kf.estimator, KinematicKalmanEstimator)
    assert kf.estimator.settings == CLOSED_LOOP_ESTIMATOR


def test_unknown_estimator_is_one_clear_line():
    with pytest.raises(ScenarioError, match="unknown estimator 'ukf'; available: iekf, kf"):
        ScenarioOptions(state="estimated", estimator="ukf")


def test_with_latency_the_estimate_is_predicted_over_it():
    opt = ScenarioOptions(state="estimated", latency_ticks=2, control_dt=2e-3)
    est = build_scenario(opt).controller.estimator
    assert isinstance(est, LatencyCompensated) and est.latency_s == pytest.approx(4e-3)
    assert isinstance(est.estimator, InvariantEKFEstimator)


def test_rnea_pd_needs_no_estimator():
    assert state_estimator(ScenarioOptions(state="truth"), None) is None
    c = build_scenario(ScenarioOptions(controller="rnea-pd", duration=1.0,
                                       state="estimated")).controller
    assert getattr(c, "estimator", None) is None


def test_solo12_trots_on_the_estimate_with_realistic_sensors_and_latency():
    opt = ScenarioOptions(robot="solo12", duration=6.0, state="estimated",
                          sensors="realistic", latency_ticks=1)
    sc = build_scenario(opt)
    errors = []
    est = sc.controller.estimator
    update = est.update

    def recording_update(readings, *args):
        s = update(readings, *args)
        gt = readings.ground_truth
        errors.append(np.r_[s.v[:3] - gt.v[:3], s.q[2] - gt.q[2]])
        return s

    est.update = recording_update
    res = run_scenario(opt, scenario=sc)
    s = res.summary
    assert res.diverged is None and s.stop_reason == "completed"  # no fall
    z = np.array(s.base_height_range)
    assert np.all(np.abs(z - s.base_height_nominal) < 0.02)
    assert max(map(abs, s.roll_range_deg + s.pitch_range_deg)) < 5.0
    assert abs(s.steady_speed - 0.3) < 0.1 * 0.3
    e = np.array(errors)
    assert len(e) == 6000
    assert np.sqrt(np.mean(np.sum(e[:, :3] ** 2, axis=1))) < 0.05  # base velocity [m/s]
    assert np.max(np.abs(e[:, 3])) < 0.01  # height [m]
