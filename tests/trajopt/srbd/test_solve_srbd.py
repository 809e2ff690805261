"""trajopt.solve(mode="srbd"): the single-rigid-body problem and its whole-body reference."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).parents[1]))  # the shared oracles of tests/trajopt
from _rnea import rnea_with_foot_forces  # noqa: E402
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
    k = ref.n // 3
    tau = rnea_with_foot_forces(robot, ref, k)
    np.testing.assert_allclose(tau[6:], ref.tau[k], atol=1e-9)
    np.testing.assert_allclose(tau[:6], 0.0, atol=1e-8 * robot.mass * 9.81)


def test_srbd_warm_resolve(solved):
    _, _, rep0 = solved
    _, rep = optimizer("srbd").solve(1.5, (0.35, 0.0, 0.0))
    assert rep.warm_start and rep.success and rep.iterations <= rep0.iterations


def test_srbd_bound_is_refused_when_its_torques_exceed_the_limits():
    """SRBD has no torque model: the labelled solo12 bound needs > tau_max and is refused."""
    from quadwbc import trajopt

    with pytest.raises(trajopt.TrajoptFailed, match=r"exceeds the torque limits once labelled: "
                                                    r"status Solve_Succeeded .* x tau_max"):
        trajopt.solve("solo12", "bound", 1.5, 1, (0.3, 0.0, 0.0), mode="srbd")


@pytest.mark.parametrize("gait", ["pace", "walk"])
def test_srbd_other_gaits(gait):
    from quadwbc import trajopt

    ref, rep = trajopt.solve("solo12", gait, 1.5, 1, (0.3, 0.0, 0.0), mode="srbd")
    assert rep.success and ref.gait == gait
    T = 1.0 / ref.frequency
    ts = np.linspace(0.0, T, 1001)
    fz = np.array([ref.sample(t).f_feet[:, 2].sum() for t in ts])
    mass = optimizer("srbd").robot.mass
    assert np.trapezoid(fz, ts) == pytest.approx(mass * 9.81 * T, rel=0.01)


@pytest.mark.parametrize("name", ["solo12", "go1"])
def test_batched_ik_agrees_with_knot_by_knot_ik(name):
    """trajectory_ik (all knots at once) = models.ik.whole_body_ik knot by knot."""
    from quadwbc import models
    from quadwbc.models.ik import ACCEPT, whole_body_ik
    from quadwbc.models.kinematics import foot_positions
    from quadwbc.trajopt.srbd.ik import solved, trajectory_ik

    robot = models.load(name)
    rng = np.random.default_rng(5)
    K = 12
    bases = np.tile(robot.q_nominal[:7], (K, 1))
    bases[:, 0] = np.linspace(0.0, 0.3, K)
    rpy = rng.uniform(-0.15, 0.15, (K, 3))
    for k in range(K):
        bases[k, 3:] = pin.Quaternion(pin.rpy.rpyToMatrix(*rpy[k])).coeffs()
    h = robot.base_height_nominal
    feet = foot_positions(robot, robot.q_nominal)[None] + rng.uniform(-0.1, 0.1, (K, 4, 3)) * h
    feet[:, :, 0] += bases[:, :1]
    feet[-1, 0] += [5.0 * h, 0.0, 0.0]  # out of reach: that knot alone fails
    q, res = trajectory_ik(robot, bases, feet)
    ok = solved(res)
    assert ok[:-1].all() and not ok[-1] and res[-1, 0] > 0.1 * h
    for k in range(K - 1):
        ref = whole_body_ik(robot, bases[k], feet[k])
        np.testing.assert_allclose(q[k], ref.q, atol=1e-6)
        np.testing.assert_allclose(foot_positions(robot, q[k]), feet[k], atol=ACCEPT)


def test_srbd_unreachable_footholds_name_the_knot():
    """A solution whose foothold lies out of the legs' reach: one line naming the knot."""
    from dataclasses import replace

    from quadwbc.trajopt.errors import TrajoptError
    from quadwbc.trajopt.solve import stride_of

    opt = optimizer("srbd")
    prob, ctx = opt.problem, opt.problem.ctx
    N = ctx.n_intervals
    dt = 2 / 1.5 / N
    speed = (0.3, 0.0, 0.0)
    stride = stride_of(speed, N * dt)
    p = prob.parameters(dt=dt, vx=0.3, vy=0.0, yaw_rate=0.0, dx=stride[0], dy=0.0, dyaw=0.0,
                        clearance=opt.default_clearance(), mu=MU / np.sqrt(2.0),
                        height=opt.robot.q_nominal[2])
    schedule = replace(opt.schedule, gait=replace(opt.schedule.gait, frequency=1.5))
    sol = ctx.var.unpack(prob.ctx.var.pack(**prob.guess(schedule, dt, speed)))
    sol["footholds"][0] += 1.0  # leg LF's first stance one metre ahead
    with pytest.raises(TrajoptError, match=r"^srbd: inverse kinematics failed at knot 0 \(foot "
                                           r"residuals \[.*\] m\); the footholds lie outside "
                                           r"the legs' reach — lower the speed or the reach$"):
        prob.to_reference(sol, schedule, dt, stride, speed, p)
