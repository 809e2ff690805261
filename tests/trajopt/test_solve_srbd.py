"""trajopt.solve(mode="srbd"): the single-rigid-body problem and its whole-body reference."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from _solo12_trot import optimizer  # noqa: E402

MU = 0.6


@pytest.fixture(scope="module")
def solved():
    opt = optimizer("srbd")
    ref, report = opt.solve(1.5, (0.3, 0.0, 0.0), mu=MU, warm=False)
    return opt.robot, ref, report


def test_srbd_solves(solved):
    _, ref, report = solved
    assert report.success and report.status == "Solve_Succeeded" and report.mode == "srbd"
    assert report.constraint_violation <= 1e-6
    assert ref.source == "trajopt.srbd"


def test_srbd_impulse_cones_and_periodicity(solved):
    robot, ref, _ = solved
    T = 1.0 / ref.frequency
    ts = np.linspace(0.0, T, 2001)
    fz = np.array([ref.sample(t).f_feet[:, 2].sum() for t in ts])
    assert np.trapezoid(fz, ts) == pytest.approx(robot.mass * 9.81 * T, rel=0.01)
    F, C = ref.f_feet, ref.contact
    tol = 1e-6 * robot.mass * 9.81
    assert np.all(np.linalg.norm(F[..., :2], axis=-1)[C] <= MU * F[..., 2][C] + tol)
    assert np.all(F[~C] == 0.0)
    a, b = ref.sample(0.1), ref.sample(0.1 + ref.period)
    np.testing.assert_allclose(b.q[2:], a.q[2:], atol=1e-6)
    np.testing.assert_allclose(b.q[:2], a.q[:2] + ref.stride[:2], atol=1e-6)


def test_srbd_stance_feet_on_their_footholds(solved):
    """At knots the IK puts each stance foot on its optimized foothold (on the ground)."""
    robot, ref, _ = solved
    for i in range(4):
        c = ref.contact[:, i]
        assert np.all(np.abs(ref.p_feet[c, i, 2] - robot.foot_radius) <= 1e-6)
        runs = np.split(np.arange(ref.n), np.flatnonzero(np.diff(c.astype(int))) + 1)
        for run in runs:
            if c[run[0]]:
                drift = np.abs(ref.p_feet[run, i] - ref.p_feet[run[0], i]).max()
                assert drift <= 1e-6, (i, run, drift)


def test_srbd_torques_are_rnea(solved):
    robot, ref, _ = solved
    m, d = robot.model, robot.new_data()
    k = ref.n // 3
    pin.framesForwardKinematics(m, d, ref.q[k])
    fext = [pin.Force.Zero() for _ in range(m.njoints)]
    for i, fid in enumerate(robot.foot_frame_ids):
        fr = m.frames[fid]
        fl = d.oMi[fr.parentJoint].rotation.T @ ref.f_feet[k, i]
        fext[fr.parentJoint] += pin.Force(fl, np.cross(fr.placement.translation, fl))
    tau = pin.rnea(m, d, ref.q[k], ref.v[k], ref.a[k], fext)
    np.testing.assert_allclose(tau[6:], ref.tau[k], atol=1e-9)
    np.testing.assert_allclose(tau[:6], 0.0, atol=1e-8 * robot.mass * 9.81)


def test_srbd_warm_resolve(solved):
    _, _, rep0 = solved
    _, rep = optimizer("srbd").solve(1.5, (0.35, 0.0, 0.0))
    assert rep.warm_start and rep.success and rep.iterations <= rep0.iterations


def test_srbd_bound_is_refused_when_its_torques_exceed_the_limits():
    """SRBD has no torque model: the labelled solo12 bound needs > tau_max and is refused."""
    import trajopt

    with pytest.raises(trajopt.TrajoptFailed, match=r"exceeds the torque limits once labelled: "
                                                    r"status Solve_Succeeded .* x tau_max"):
        trajopt.solve("solo12", "bound", 1.5, 1, (0.3, 0.0, 0.0), mode="srbd")


@pytest.mark.parametrize("gait", ["pace", "walk"])
def test_srbd_other_gaits(gait):
    import trajopt

    ref, rep = trajopt.solve("solo12", gait, 1.5, 1, (0.3, 0.0, 0.0), mode="srbd")
    assert rep.success and ref.gait == gait
    T = 1.0 / ref.frequency
    ts = np.linspace(0.0, T, 1001)
    fz = np.array([ref.sample(t).f_feet[:, 2].sum() for t in ts])
    mass = optimizer("srbd").robot.mass
    assert np.trapezoid(fz, ts) == pytest.approx(mass * 9.81 * T, rel=0.01)
