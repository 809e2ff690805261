"""The rigid body from Pinocchio against a sum over the bodies; every error line."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _mpc_fixtures import Z_UP, N, solo12, standing_input

from quadwbc.trajopt.errors import InvalidMPCInput, InvalidMPCSettings, TrajoptError
from quadwbc.trajopt.mpc import ConvexMPC, MPCInput, MPCSettings, RigidBodyModel, rigid_body_model


def _sum_over_bodies(robot, q):
    """Mass, COM and inertia about the COM (world axes) by the parallel-axis theorem."""
    model, data = robot.model, robot.new_data()
    pin.forwardKinematics(model, data, q)
    m_tot, mc = 0.0, np.zeros(3)
    parts = []
    for j in range(1, model.njoints):
        Y, M = model.inertias[j], data.oMi[j]
        c = M.act(Y.lever)
        parts.append((Y.mass, c, M.rotation @ Y.inertia @ M.rotation.T))
        m_tot += Y.mass
        mc += Y.mass * c
    com = mc / m_tot
    inertia = np.zeros((3, 3))
    for m, c, I_c in parts:
        d = c - com
        inertia += I_c + m * (d @ d * np.eye(3) - np.outer(d, d))
    return m_tot, com, inertia


@pytest.mark.parametrize("posed", [False, True])
def test_rigid_body_matches_the_sum_over_pinocchio_bodies(posed):
    robot, _, _, _ = solo12()
    q = robot.q_nominal.copy()
    if posed:  # a rotated, displaced base and bent legs: the frames must be handled
        rng = np.random.default_rng(5)
        q[:3] += [0.3, -0.2, 0.1]
        q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.2, -0.3, 1.1)).coeffs()
        q[7:] += rng.uniform(-0.3, 0.3, robot.nj)
    body = rigid_body_model(robot, q)
    m, com_world, inertia_world = _sum_over_bodies(robot, q)
    R = pin.Quaternion(q[3:7]).toRotationMatrix()
    assert body.mass_kg == pytest.approx(robot.mass, rel=1e-12)
    assert body.mass_kg == pytest.approx(m, rel=1e-12)
    np.testing.assert_allclose(R @ body.com_in_base + q[:3], com_world, atol=1e-12)
    np.testing.assert_allclose(R @ body.inertia_com_in_base @ R.T, inertia_world, atol=1e-12)
    # and pinocchio's centroidal map: its angular block at zero velocity is I_G
    data = robot.new_data()
    Ag = pin.computeCentroidalMap(robot.model, data, q)
    np.testing.assert_allclose(Ag[3:, 3:6] @ R.T, inertia_world, atol=1e-12)


def test_rigid_body_model_errors():
    robot, body, _, _ = solo12()
    with pytest.raises(InvalidMPCInput, match=r"^MPC input: q: shape \(3,\); a finite"):
        rigid_body_model(robot, np.zeros(3))
    with pytest.raises(InvalidMPCInput, match="^MPC input: mass_kg: -1.0; a finite mass"):
        RigidBodyModel(-1.0, body.inertia_com_in_base, body.com_in_base)
    with pytest.raises(InvalidMPCInput, match="^MPC input: inertia_com_in_base: a finite"):
        RigidBodyModel(1.0, -np.eye(3), body.com_in_base)
    with pytest.raises(InvalidMPCInput, match="^MPC input: com_in_base: a finite"):
        RigidBodyModel(1.0, np.eye(3), [0.0, np.nan, 0.0])


BAD_SETTINGS = [
    ("horizon", 0, "an integer >= 1"),
    ("horizon", 2.5, "an integer >= 1"),
    ("dt", 0.0, "a finite time step > 0 s"),
    ("weights_state", (1.0,) * 11, "12 finite weights >= 0"),
    ("weights_state", (1.0,) * 11 + (-1.0,), "12 finite weights >= 0"),
    ("weight_force", 0.0, "a finite weight > 0"),
    ("f_normal_min", -1.0, "a finite force >= 0 N"),
    ("f_normal_max", float("inf"), "a finite multiple > 0 of the robot's weight"),
    ("solver", "gurobi", "allowed: proxsuite-dense, proxsuite-sparse"),
    ("eps_abs", -1e-6, "a finite tolerance > 0"),
    ("max_iter", 0, "an integer >= 1"),
    ("warm_start", 1, "True or False"),
    ("discretization", "rk4", "allowed: exact, euler"),
    ("friction_pyramid", "cone", "allowed: inscribed, outer"),
    ("drop_swing", "yes", "True or False"),
]


@pytest.mark.parametrize(("field", "value", "allowed"), BAD_SETTINGS)
def test_each_bad_settings_field_raises_its_line(field, value, allowed):
    with pytest.raises(InvalidMPCSettings) as err:
        MPCSettings(**{field: value})
    msg = str(err.value)
    assert msg.startswith(f"MPC settings: {field}: {value!r} is invalid; ")
    assert allowed in msg and "\n" not in msg
    assert err.value.field == field and isinstance(err.value, TrajoptError)


def test_normal_bounds_must_leave_room():
    robot, body, _, _ = solo12()
    with pytest.raises(InvalidMPCSettings, match="^MPC settings: f_normal_min: 30.0 N is not"):
        ConvexMPC(body, MPCSettings(f_normal_min=30.0, f_normal_max=1.0), robot.gravity)


def _input_kwargs():
    inp = standing_input()
    return dict(x0=inp.x0, x_ref=inp.x_ref, contact=inp.contact,
                r_feet_world=inp.r_feet_world, normals_world=Z_UP, mu=0.8)


BAD_INPUTS = [
    ("x0", np.zeros(11), r"shape \(11,\); \(12,\) is allowed"),
    ("x0", np.full(12, np.nan), "non-finite entries"),
    ("x_ref", np.zeros((N, 11)), r"\(N, 12\) with N >= 1"),
    ("contact", np.ones((N, 4)), r"dtype float64; a bool \(16, 4\) array"),
    ("r_feet_world", np.zeros((N, 3, 3)), r"shape \(16, 3, 3\); \(16, 4, 3\)"),
    ("normals_world", np.zeros((4, 3)), "a zero normal"),
    ("mu", 0.0, "a finite coefficient > 0"),
    ("yaw_ref", np.zeros(N - 1), r"shape \(15,\); \(16,\) is allowed"),
]


@pytest.mark.parametrize(("field", "value", "reason"), BAD_INPUTS)
def test_each_bad_input_field_raises_its_line(field, value, reason):
    kwargs = _input_kwargs()
    kwargs[field] = value
    with pytest.raises(InvalidMPCInput, match=f"^MPC input: {field}: .*{reason}"):
        MPCInput(**kwargs)


def test_a_horizon_other_than_the_settings_raises():
    robot, body, _, _ = solo12()
    kwargs = _input_kwargs()
    kwargs["x_ref"] = kwargs["x_ref"][:8]
    kwargs["contact"] = kwargs["contact"][:8]
    kwargs["r_feet_world"] = kwargs["r_feet_world"][:8]
    mpc = ConvexMPC(body, MPCSettings(), robot.gravity)
    with pytest.raises(InvalidMPCInput, match="^MPC input: x_ref: 8 knots; settings.horizon"):
        mpc.solve(MPCInput(**kwargs))
