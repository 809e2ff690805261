"""``LatencyCompensated``: the estimate predicted over the delay at constant velocity."""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.wbc import WBCConfigError
from quadwbc.wbc.latency_compensation import LatencyCompensated


class _Fixed:
    """An estimator that returns one known state (to check the prediction alone)."""

    def __init__(self, state):
        self.state, self.resets, self.contact = state, 0, np.array([True, False, True, False])

    def reset(self):
        self.resets += 1

    def update(self, readings, planned_stance=None, tau_joints=None):
        return self.state


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


def _state(robot, rng):
    q = np.array(robot.q_neutral if hasattr(robot, "q_neutral") else pin.neutral(robot.model))
    q[:3] = [0.1, -0.2, 0.25]
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.1, -0.05, 0.7)).coeffs()
    q[7:] += rng.uniform(-0.3, 0.3, robot.nj)
    v = rng.normal(0.0, 1.0, robot.nv)
    return models.State(0.5, q, v)


def test_base_moves_on_its_twist_and_joints_by_their_velocity(solo):
    s = _state(solo, np.random.default_rng(0))
    dt = 2e-3
    out = LatencyCompensated(_Fixed(s), solo, dt).update(None)
    # independent reference: the base pose times exp6 of the body twist (SE3), joints + v dt
    M0 = pin.XYZQUATToSE3(s.q[:7])
    M1 = M0 * pin.exp6(pin.Motion(s.v[:6] * dt))
    assert np.allclose(out.q[:3], M1.translation, atol=1e-12)
    assert np.allclose(pin.Quaternion(out.q[3:7]).matrix(), M1.rotation, atol=1e-12)
    assert np.allclose(out.q[7:], s.q[7:] + s.v[6:] * dt, atol=1e-12)
    assert np.array_equal(out.v, s.v) and out.t == s.t


def test_zero_latency_is_the_estimate_and_attributes_pass_through(solo):
    s = _state(solo, np.random.default_rng(1))
    inner = _Fixed(s)
    est = LatencyCompensated(inner, solo, 0.0)
    assert est.update(None) is s
    est.reset()
    assert inner.resets == 1
    assert est.contact is inner.contact


@pytest.mark.parametrize("bad", [-1e-3, float("nan"), True, "1"])
def test_bad_latency(solo, bad):
    with pytest.raises(WBCConfigError, match="latency_s"):
        LatencyCompensated(_Fixed(None), solo, bad)
