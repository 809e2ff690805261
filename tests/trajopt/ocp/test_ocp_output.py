"""trajopt.ocp.output.build_reference: batched labelling = Pinocchio knot by knot."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.ocp.numeric_coordinates import to_pinocchio, to_pinocchio_knots
from quadwbc.trajopt.ocp.output import build_reference
from quadwbc.trajopt.ocp.schedule import KnotSchedule

sys.path.insert(0, str(Path(__file__).parents[1]))  # the shared oracles of tests/trajopt
from _rnea import rnea_with_foot_forces  # noqa: E402

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _trajectory(robot, N, seed):
    """Random (x, u, f) at N knots around the nominal posture (need not be dynamic)."""
    rng = np.random.default_rng(seed)
    x = np.zeros((N, robot.nv))
    x[:, :3] = robot.q_nominal[:3] + rng.uniform(-0.05, 0.05, (N, 3))
    x[:, 3:6] = rng.uniform(-0.3, 0.3, (N, 3))
    x[:, 6:] = robot.q_nominal[7:] + rng.uniform(-0.1, 0.1, (N, robot.nj))
    u = rng.normal(size=(N, robot.nv))
    f = np.abs(rng.normal(size=(N, 4, 3))) * 0.25
    return x, u, f


@pytest.mark.parametrize("name", ["solo12", "fivebar12"])
def test_labelled_feet_and_torques_are_pinocchio_knot_by_knot(name):
    robot = models.load(name)
    schedule = KnotSchedule.build(GaitSchedule.named("trot", 1.5), 1, 20)
    N, dt = schedule.n_intervals, 1.0 / (1.5 * 20)
    x, u, f = _trajectory(robot, N, seed=3)
    ref = build_reference(robot, schedule, x, u, f, dt, (0.1, 0.02, 0.05), (0.3, 0.0, 0.0),
                          source="test")
    m, d = robot.model, robot.new_data()
    for k in range(ref.n):
        pin.forwardKinematics(m, d, ref.q[k], ref.v[k], ref.a[k])
        pin.updateFramePlacements(m, d)
        for i, fid in enumerate(robot.foot_frame_ids):
            np.testing.assert_allclose(ref.p_feet[k, i], d.oMf[fid].translation, atol=1e-13)
            np.testing.assert_allclose(ref.v_feet[k, i],
                                       pin.getFrameVelocity(m, d, fid, LWA).linear, atol=1e-12)
            np.testing.assert_allclose(
                ref.a_feet[k, i], pin.getFrameClassicalAcceleration(m, d, fid, LWA).linear,
                atol=1e-10)
    if not robot.loop_closures:  # tree: the torques are RNEA's with the feet's forces
        k = ref.n // 2
        tau = rnea_with_foot_forces(robot, ref, k)
        np.testing.assert_allclose(tau[6:], ref.tau[k], atol=1e-9)
        np.testing.assert_allclose(tau[:6], 0.0, atol=1e-8 * robot.mass * 9.81)
    # A reused work space gives the same reference as a fresh one.
    again = build_reference(robot, schedule, x, u, f, dt, (0.1, 0.02, 0.05), (0.3, 0.0, 0.0),
                            source="test", data=d)
    for field in ("q", "v", "a", "p_feet", "v_feet", "a_feet", "tau"):
        np.testing.assert_array_equal(getattr(again, field), getattr(ref, field))


def test_batched_knot_conversion_is_to_pinocchio():
    robot = models.load("solo12")
    x, u, _ = _trajectory(robot, 7, seed=4)
    q, v = to_pinocchio_knots(x, u)
    for k in range(7):
        qk, vk = to_pinocchio(x[k], u[k])
        np.testing.assert_allclose(q[k], qk, atol=1e-15)
        np.testing.assert_allclose(v[k], vk, atol=1e-14)


def test_adjugate_inverse_is_the_inverse():
    from quadwbc.trajopt.srbd.ik import _inv3

    A = np.random.default_rng(6).normal(size=(5, 4, 3, 3))
    np.testing.assert_allclose(_inv3(A) @ A, np.broadcast_to(np.eye(3), A.shape), atol=1e-12)
    np.testing.assert_allclose(_inv3(A), np.linalg.inv(A), rtol=1e-10, atol=1e-12)
