"""trajopt.symbolic against Pinocchio at seeded random states (every registry robot)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import models
from quadwbc.trajopt.errors import UnknownFrame, UnsupportedJoint
from quadwbc.trajopt.symbolic import SymbolicModel

N_STATES = 100
TOL = 1e-9


def _states(model: pin.Model, seed: int):
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(model.lowerPositionLimit), model.lowerPositionLimit, -1.0)
    hi = np.where(np.isfinite(model.upperPositionLimit), model.upperPositionLimit, 1.0)
    lo, hi = np.maximum(lo, -3.0), np.minimum(hi, 3.0)
    for _ in range(N_STATES):
        q = rng.uniform(lo, hi)
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        yield q, rng.normal(size=model.nv), rng.normal(size=model.nv)


@pytest.fixture(scope="module", params=models.available())
def case(request):
    robot = models.load(request.param)
    m = robot.model
    frames = list(robot.foot_frames) + [m.frames[-1].name, m.frames[1].name]
    sym = SymbolicModel(m)
    funcs = {
        "placement": sym.frame_placement(frames),
        "jacobian": sym.frame_jacobian(frames),
        "com": sym.com(),
        "hg": sym.centroidal_momentum(),
        "rnea_f": sym.rnea(frames),
        "rnea": sym.rnea(),
    }
    return robot, frames, funcs, sym


def _fext(m, d, frames, F):
    fext = [pin.Force.Zero() for _ in range(m.njoints)]
    for k, name in enumerate(frames):
        fr = m.frames[m.getFrameId(name)]
        fl = d.oMi[fr.parentJoint].rotation.T @ F[:, k]
        fext[fr.parentJoint] += pin.Force(fl, np.cross(fr.placement.translation, fl))
    return fext


def test_matches_pinocchio(case):
    robot, frames, f, sym = case
    m = robot.model
    d = m.createData()
    assert abs(sym.mass - robot.mass) < 1e-12
    rng = np.random.default_rng(7)
    worst = dict.fromkeys(("p", "R", "J", "com", "hg", "rnea", "rnea_f"), 0.0)

    def err(key, got, want):
        diff = np.reshape(got.full(), np.shape(want)) - want
        worst[key] = max(worst[key], float(np.abs(diff).max()))

    for q, v, a in _states(m, seed=1):
        F = 20.0 * rng.normal(size=(3, len(frames)))
        pin.framesForwardKinematics(m, d, q)
        pin.computeJointJacobians(m, d, q)
        out = f["placement"](q)
        jac = f["jacobian"](q)
        for k, name in enumerate(frames):
            fid = m.getFrameId(name)
            err("p", out[2 * k], d.oMf[fid].translation)
            err("R", out[2 * k + 1], d.oMf[fid].rotation)
            J = pin.getFrameJacobian(m, d, fid, pin.LOCAL_WORLD_ALIGNED)
            err("J", jac[k], J)
        err("com", f["com"](q), pin.centerOfMass(m, d, q))
        pin.computeCentroidalMomentum(m, d, q, v)
        err("hg", f["hg"](q, v), d.hg.vector)
        tau0 = pin.rnea(m, d, q, v, a)
        err("rnea", f["rnea"](q, v, a), tau0)
        tau = pin.rnea(m, d, q, v, a, _fext(m, d, frames, F))
        err("rnea_f", f["rnea_f"](q, v, a, F), tau)
    scale = {"rnea": 1 + robot.mass, "rnea_f": 1 + robot.mass}  # N·m scale of heavy robots
    for key, err in worst.items():
        assert err <= TOL * scale.get(key, 1.0), (robot.name, key, err)


def test_jacobian_is_derivative_of_placement(case):
    """Finite differences on the manifold: p(q ⊕ ε e_i) − p(q) ≈ ε J[:, i]."""
    robot, frames, f, _ = case
    m = robot.model
    q, _, _ = next(_states(m, seed=3))
    eps = 1e-6
    J = f["jacobian"](q)[0].full()[:3]
    p0 = f["placement"](q)[0].full().ravel()
    for i in range(m.nv):
        dv = np.zeros(m.nv)
        dv[i] = eps
        p1 = f["placement"](pin.integrate(m, q, dv))[0].full().ravel()
        np.testing.assert_allclose((p1 - p0) / eps, J[:, i], atol=1e-5)


def test_rnea_gravity_balances_weight(case):
    """Standing still: the base wrench of RNEA equals the weight, m g."""
    robot, _, f, sym = case
    tau = f["rnea"](robot.q_nominal, np.zeros(robot.nv), np.zeros(robot.nv)).full().ravel()
    d = robot.new_data()
    pin.framesForwardKinematics(robot.model, d, robot.q_nominal)
    R = d.oMi[1].rotation
    np.testing.assert_allclose(R @ tau[:3], [0, 0, sym.mass * 9.81], rtol=1e-12, atol=1e-9)


def test_unsupported_joint_message():
    m = pin.Model()
    m.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    with pytest.raises(UnsupportedJoint, match=r"'ball' is a JointModelSpherical; .*FreeFlyer"):
        SymbolicModel(m)


def test_unknown_frame_message():
    sym = SymbolicModel(models.load("solo12").model)
    with pytest.raises(UnknownFrame, match="unknown frame 'nope'; the model has .*FL_FOOT"):
        sym.frame_placement("nope")
    with pytest.raises(UnknownFrame, match=r"frame id 9999 out of range 0\.\.\d+"):
        sym.frame_jacobian(9999)
