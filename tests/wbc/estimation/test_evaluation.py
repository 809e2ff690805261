"""The evaluation helpers: roll/pitch, and compare() on records with known errors."""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc.models import State
from quadwbc.wbc.estimation.evaluation import EstimatorRecord, _roll_pitch, compare


@pytest.mark.parametrize("seed", range(3))
def test_roll_pitch_equals_pinocchio_and_ignores_yaw(seed):
    rng = np.random.default_rng(seed)
    rpy = rng.uniform([-0.5, -0.5, -3.0], [0.5, 0.5, 3.0], (20, 3))
    quats = np.array([pin.Quaternion(pin.rpy.rpyToMatrix(*a)).coeffs() for a in rpy])
    np.testing.assert_allclose(_roll_pitch(quats), rpy[:, :2], atol=1e-12)
    yawed = np.array([pin.Quaternion(pin.rpy.rpyToMatrix(a[0], a[1], 0.0)).coeffs()
                      for a in rpy])
    np.testing.assert_allclose(_roll_pitch(yawed), _roll_pitch(quats), atol=1e-12)


def test_compare_reports_known_errors():
    rec = EstimatorRecord()
    n, dt = 3000, 1e-3
    rng = np.random.default_rng(0)
    tilt = np.radians(0.5)
    q_est_quat = pin.Quaternion(pin.rpy.rpyToMatrix(tilt, 0.0, 0.2)).coeffs()
    for k in range(n):
        t = k * dt
        q_true = np.r_[0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 1.0]
        v_true = np.r_[rng.standard_normal(3), np.zeros(3)]
        q_est = np.r_[0.0, 0.0, 0.3 + 0.002 * t, q_est_quat]  # 2 mm/s height drift
        v_est = v_true + np.r_[0.03, 0.04, 0.0, 0.0, 0.0, 0.0]  # |dv| = 0.05
        rec.t.append(t)
        rec.truth.append(State(t, q_true, v_true))
        rec.estimate.append(State(t, q_est, v_est))
        rec.contact_true.append(np.array([True, False, True, False]))
        rec.contact_est.append(np.array([True, k % 10 == 0, True, False]))
        rec.update_time_s.append(1e-5)
    e = compare(rec)
    assert e.velocity_rms == pytest.approx(0.05)
    assert e.roll_pitch_max_deg == pytest.approx(0.5, abs=1e-9)
    assert e.height_error_max == pytest.approx(0.002 * (n - 1) * dt)
    assert e.height_drift == pytest.approx(0.002 * 2.0, rel=1e-3)  # mean of last s - first s
    assert e.contact_agreement == pytest.approx(1 - 0.1 / 4)
    assert e.update_median_us == pytest.approx(10.0)
