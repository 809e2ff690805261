"""The kinematic Kalman estimator against the simulator's truth (open loop, seeded).

The 30 s runs on four robots are in ``benchmarks/estimator_accuracy.py``; here solo12
stands and trots for a few seconds with ideal and with realistic sensors.
"""

import numpy as np
import pytest
from estimation_runs import observe

from quadwbc import models, sim, wbc
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import HeuristicOptions, generate
from quadwbc.wbc.estimation import EstimatorSettings, KinematicKalmanEstimator
from quadwbc.wbc.estimation.evaluation import compare, replay


@pytest.fixture(scope="module")
def robot():
    return models.load("solo12")


def test_standing_robot_reads_zero_velocity_and_constant_height(robot):
    est = KinematicKalmanEstimator(robot)
    obs, _ = observe(robot, wbc.standing_reference(robot), 2.0, est, keep_inputs=True)
    v = np.array([s.v[:3] for s in obs.estimate])
    z = np.array([s.q[2] for s in obs.estimate])
    z_true = np.array([s.q[2] for s in obs.truth])
    assert np.max(np.linalg.norm(v[100:], axis=1)) < 5e-3  # m/s
    assert np.ptp(z[100:]) < 1e-3  # m
    assert np.max(np.abs(z - z_true)) < 5e-3
    assert all(c.all() for c in obs.contact_est[10:])
    # replaying the recorded ticks into a fresh estimator gives the same estimates
    again = replay(obs.inputs, KinematicKalmanEstimator(robot))
    for a, b in zip(again.estimate, obs.estimate):
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.v, b.v)


@pytest.mark.parametrize("sensors", ["ideal", "realistic"])
def test_trot_estimate_tracks_the_truth(robot, sensors):
    gait = GaitSchedule.named("trot", 1.5)
    ref = generate(robot, gait, speed=(0.3, 0.0, 0.0), duration=0.5 + 1.0 + 3 * gait.period,
                   dt=0.005, options=HeuristicOptions(stand_time=0.5, ramp_time=1.0))
    suite = sim.SensorSuite.realistic(robot, seed=3) if sensors == "realistic" else None
    est = KinematicKalmanEstimator(robot, EstimatorSettings())
    obs, log = observe(robot, ref, 4.0, est, sensors=suite)
    assert log.metadata["stop_reason"] == "completed"
    e = compare(obs, skip_s=0.5)
    assert e.velocity_rms < 0.05
    assert e.roll_pitch_max_deg < 1.0
    assert e.height_error_max < 0.01
    assert e.contact_agreement >= 0.98
    # it is an estimate, not the truth passed through
    assert e.velocity_rms > 1e-4 and e.contact_agreement < 1.0
