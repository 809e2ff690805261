"""The invariant EKF (the default estimator) in the loop: 30 s trots on the estimate.

``quad sim --state estimated --estimator iekf --sensors realistic --latency-ticks 1``
(predicted over the tick of latency), 1.5 Hz trot at 0.3 m/s scaled by leg length, hard
flat ground, the URDF's joint friction (go1's), sensor noise drawn with ``seed=0`` (its
accelerometer bias tilts gravity by 1.5°). The walk: no fall, base height within ±2 cm,
roll and pitch within ±5° (go1 with its joint friction: 1.5°), mean speed after the ramp
within 10 %. The estimate, at the readings' time, against their truth over the whole run:
roll and pitch within 1°, base velocity RMS within 0.05 m/s, height drift within 1 cm,
contact agreement at least 98 %, the ground taken for level on every tick after the first
(the matrix of ``benchmarks/estimator_accuracy.py --closed-loop``).
"""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models, sim
from quadwbc.models.kinematics import leg_length
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario
from quadwbc.sim.sensors import sensor_suite
from quadwbc.wbc.estimation import DEFAULT_ESTIMATOR, InvariantEKFEstimator
from quadwbc.wbc.estimation.evaluation import RecordingEstimator, compare


@pytest.mark.parametrize("name", ["solo12", "go1", "anymal_c", "bionic16"])
def test_30_s_trot_on_the_estimate_keeps_roll_and_pitch_within_1_degree(name):
    assert DEFAULT_ESTIMATOR == "iekf"
    robot = models.load(name)
    speed = 0.3 * leg_length(robot) / leg_length(models.load("solo12"))
    opt = ScenarioOptions(robot=name, speed=(speed, 0.0, 0.0), duration=30.0, seed=0,
                          sensors="realistic", latency_ticks=1, state="estimated",
                          estimator="iekf")
    sc = build_scenario(opt)
    s = sc.simulator
    holder = sc.controller.estimator  # LatencyCompensated around the invariant EKF
    assert isinstance(holder.estimator, InvariantEKFEstimator)
    rec = RecordingEstimator(holder.estimator,
                    lambda: s.contact_flags & (sim.SensorSuite.true_normal_forces(s) > 0))
    holder.estimator = rec
    log = sim.run(s, sc.controller, opt.duration, opt.control_dt, progress=False,
                  sensors=sensor_suite("realistic", robot, 0), latency_ticks=1)
    assert log.metadata["stop_reason"] == "completed"  # no fall
    assert np.max(np.abs(log.q[:, 2] - robot.base_height_nominal)) < 0.02
    rpy = np.degrees([pin.rpy.matrixToRpy(pin.Quaternion(q[3:7]).matrix()) for q in log.q])
    assert np.abs(rpy[:, :2]).max() <= 5.0
    if name == "go1":  # its URDF joint friction, compensated by the WBC
        assert np.abs(rpy[:, 0]).max() <= 1.5
    k0 = int(np.searchsorted(log.t, opt.stand_time + opt.ramp_time + 1.0 / opt.frequency))
    v_mean = (log.q[-1, 0] - log.q[k0, 0]) / (log.t[-1] - log.t[k0])
    assert abs(v_mean - speed) <= 0.1 * speed
    assert np.all(rec.ground_level[1:])  # level ground: the height rows on throughout
    e = compare(rec)
    assert len(rec.t) == 30000
    assert e.roll_pitch_max_deg <= 1.0
    assert e.velocity_rms <= 0.05
    assert e.height_drift <= 0.01
    assert e.contact_agreement >= 0.98
