"""fivebar12: table, generated URDF, closures, standing pose, closure kinematics."""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.models import fivebar12
from quadwbc.models.closure import ClosureError, ClosureKinematics
from quadwbc.models.kinematics import foot_positions, hip_positions_in_base


@pytest.fixture(scope="module")
def robot():
    return models.load("fivebar12")


def test_committed_urdf_is_generated_from_the_table():
    assert fivebar12.URDF_PATH.read_text() == fivebar12.urdf_text()


def test_mass_is_the_documented_estimate(robot):
    body, links = fivebar12.table()
    assert robot.mass == pytest.approx(body.m + sum(L.m for L in links), rel=1e-8)  # 9 digits
    parts = fivebar12.torso_parts()
    assert body.m == pytest.approx(sum(p.m for p in parts))
    assert 2.65 < robot.mass < 2.75  # docstring: total 2.70 kg
    assert 1.55 < body.m < 1.65  # torso 1.60 kg
    # 12 servos of 55 g
    assert sum(p.m for p in parts if "servo" in p.name) == pytest.approx(4 * 0.055)


def test_composite_parallel_axis():
    I0 = fivebar12.box_inertia(1.0, 0.1, 0.1, 0.1)
    parts = [fivebar12.Part("a", 1.0, (0.1, 0, 0), I0), fivebar12.Part("b", 1.0, (-0.1, 0, 0), I0)]
    m, c, I = fivebar12.composite(parts)
    assert m == 2.0 and np.allclose(c, 0)
    np.testing.assert_allclose(np.diag(I), 2 * np.diag(I0) + [0, 0.02, 0.02])


def test_structure_12_actuated_of_20_joints_in_leg_order(robot):
    assert robot.nj == 20 and int(robot.actuated.sum()) == 12
    assert len(robot.loop_closures) == 4
    for k, (leg, names) in enumerate(zip(robot.leg_names, robot.leg_joint_names)):
        assert [n.split("_", 2)[2] for n in names] == list(fivebar12.ROLES)
        assert all(n[4:6] == leg for n in names)
        assert robot.leg_v_indices[k] == tuple(range(6 + 5 * k, 11 + 5 * k))
    roles = [n.split("_", 2)[2] for n in robot.joint_names]
    np.testing.assert_array_equal(robot.actuated, [r in fivebar12.ACTUATED_ROLES for r in roles])
    np.testing.assert_array_equal(robot.tau_max[robot.actuated], fivebar12.SERVO_TORQUE)
    np.testing.assert_array_equal(robot.tau_max[~robot.actuated], 0.0)


def test_standing_pose_closed_feet_on_ground_under_hips(robot):
    ck = ClosureKinematics(robot)
    assert np.max(np.abs(ck.residual(robot.q_nominal))) < 1e-12
    P = foot_positions(robot, robot.q_nominal)
    np.testing.assert_allclose(P[:, 2], robot.foot_radius, atol=1e-12)
    H = hip_positions_in_base(robot) + robot.q_nominal[:3]
    np.testing.assert_allclose(P[:, 0], H[:, 0], atol=1e-9)  # feet below the hip axes
    assert robot.base_height_nominal == pytest.approx(0.28, abs=1e-6)


def test_closure_jacobian_matches_finite_differences(robot):
    ck = ClosureKinematics(robot)
    rng = np.random.default_rng(0)
    q = np.array(robot.q_nominal)
    q[7:] += rng.uniform(-0.2, 0.2, robot.nj) * robot.actuated
    q = ck.project(q).q
    J = ck.jacobian(q)
    eps = 1e-6
    for _ in range(3):
        dv = rng.standard_normal(robot.nv)
        fd = (ck.residual(pin.integrate(robot.model, q, eps * dv))
              - ck.residual(pin.integrate(robot.model, q, -eps * dv))) / (2 * eps)
        np.testing.assert_allclose(J @ dv, fd, atol=1e-8)


def test_closure_drift_is_the_derivative_of_J_v(robot):
    """d/dt (J(q) v) = J a + J̇ v along q(t) = q ⊕ (t v + t² a / 2), v(t) = v + t a."""
    ck = ClosureKinematics(robot)
    rng = np.random.default_rng(3)
    q = ck.project(robot.q_nominal).q
    v, a = rng.standard_normal(robot.nv), rng.standard_normal(robot.nv)
    _, J, drift = ck.terms(q, v)
    h = 1e-5

    def Jv(t):
        qt = pin.integrate(robot.model, q, t * v + 0.5 * t * t * a)
        return ck.jacobian(qt) @ (v + t * a)

    np.testing.assert_allclose(J @ a + drift, (Jv(h) - Jv(-h)) / (2 * h), atol=1e-6)


def test_velocity_map_is_the_closure_null_space(robot):
    ck = ClosureKinematics(robot)
    N = ck.velocity_map(robot.q_nominal)
    assert N.shape == (26, 18)
    np.testing.assert_allclose(ck.jacobian(robot.q_nominal) @ N, 0.0, atol=1e-12)


def test_project_error_names_the_robot(robot):
    ck = ClosureKinematics(robot)
    q = np.array(robot.q_nominal)
    q[8], q[10] = np.pi, 0.0  # LF cranks pointing apart: cannot close
    with pytest.raises(ClosureError, match="fivebar12: closure residual"):
        ck.project(q, max_iter=10)


def test_tree_robots_have_no_closures():
    robot = models.load("solo12")
    ck = ClosureKinematics(robot)
    assert ck.size == 0 and ck.jacobian(robot.q_nominal).shape == (0, robot.nv)


def test_leg_geometry_read_from_the_model(robot):
    for leg in range(4):
        g, foot = fivebar12.leg_geometry(robot, leg)
        for name in ("l1", "l2", "l3", "l4", "l5", "foot", "foot_angle"):
            # the URDF keeps 9 significant digits
            assert getattr(g, name) == pytest.approx(getattr(fivebar12.GEOMETRY, name), abs=1e-8)
        np.testing.assert_allclose(foot, fivebar12.STANDING_FOOT, atol=1e-9)
    with pytest.raises(models.ModelError, match="not a five-bar leg"):
        fivebar12.leg_geometry(models.load("solo12"))
