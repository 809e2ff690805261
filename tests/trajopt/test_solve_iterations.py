"""IPOPT's iteration count on the 1.5 Hz trot, and hyq at its leg-length-scaled speed.

The torque rows are written in units of the limits (``TorqueLimits``), so the problem's
scaling no longer depends on the robot's size; these tests pin what that bought: a cold
solo12 solve in at most 12 iterations, and hyq — the heaviest robot, 0.3 m/s × its leg
length over solo12's = 0.643 m/s — getting the heuristic reference the OCP starts from
and a solution that satisfies its dynamics.
"""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from quadwbc import models, trajopt
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt import heuristic
from quadwbc.trajopt.ocp import KinodynamicSettings
from quadwbc.trajopt.ocp.numeric_coordinates import to_pinocchio

sys.path.insert(0, str(Path(__file__).parent))
from _rnea import rnea_with_foot_forces  # noqa: E402
from _solo12_trot import optimizer  # noqa: E402

FREQUENCY = 1.5


def scaled_speed(robot) -> float:
    return 0.3 * leg_length(robot) / leg_length(models.load("solo12"))


@pytest.fixture(scope="module")
def solo12_solved():
    opt = optimizer()
    ref, report = opt.solve(FREQUENCY, (0.3, 0.0, 0.0), warm=False)
    return opt, opt._last.w.copy(), report


def test_solo12_cold_trot_within_12_iterations(solo12_solved):
    _, _, report = solo12_solved
    assert report.success and 0 < report.iterations <= 12, report.summary()


def test_torque_rows_are_pinocchio_rnea_in_units_of_the_limits(solo12_solved):
    """Row ``torque[k]`` = RNEA(q_k, v_k, (v_{k+1} − v_k)/dt, m g f_k)[6:] / τ_max ∈ ±margin."""
    opt, w, _ = solo12_solved
    robot, problem = opt.robot, opt.problem
    N, T = opt.schedule.n_intervals, opt.solved_cycles / FREQUENCY
    dt = T / N
    p = problem.parameters(dt=dt, vx=0.3, vy=0.0, yaw_rate=0.0, dx=0.3 * T, dy=0.0, dyaw=0.0,
                           clearance=opt.default_clearance(), mu=0.6 / np.sqrt(2.0),
                           height=robot.q_nominal[2])
    g = problem._g_function(w, p).full().ravel()
    sol = problem.ctx.var.unpack(w)
    names = np.array(problem.row_names)
    margin = opt.settings.torque_margin
    for k in (3, 11):
        q0, v0 = to_pinocchio(sol["x"][k], sol["u"][k])
        _, v1 = to_pinocchio(sol["x"][k + 1], sol["u"][k + 1])
        knot = SimpleNamespace(q=q0[None], v=v0[None], a=((v1 - v0) / dt)[None],
                               f_feet=robot.weight * sol["f"][k][None])
        tau = rnea_with_foot_forces(robot, knot, 0)[6:]
        rows = names == f"torque[{k}]"
        np.testing.assert_allclose(g[rows], tau / robot.tau_max, atol=1e-9)
        np.testing.assert_array_equal(problem.lbg[rows], -margin)
        np.testing.assert_array_equal(problem.ubg[rows], margin)


@pytest.fixture(scope="module")
def hyq_solved():
    robot = models.load("hyq")
    v = scaled_speed(robot)
    opt = trajopt.TrajectoryOptimizer(robot, "trot", 1,
                                      settings=KinodynamicSettings(codegen=False))
    ref, report = opt.solve(FREQUENCY, (v, 0.0, 0.0), warm=False)
    return robot, v, ref, report


def test_hyq_has_a_heuristic_reference_at_its_scaled_speed():
    """The initial guess of the OCP: the heuristic trot over the OCP's own knots."""
    robot = models.load("hyq")
    v = scaled_speed(robot)
    assert v == pytest.approx(0.643, abs=1e-3)
    gait = trajopt.GaitSchedule.named("trot", FREQUENCY)
    ref = heuristic.generate(robot, gait, speed=(v, 0.0, 0.0), duration=1 / FREQUENCY,
                             dt=1 / FREQUENCY / 20)
    assert ref.stride[0] == pytest.approx(v / FREQUENCY)


def test_hyq_trot_at_its_scaled_speed_solves_and_satisfies_its_dynamics(hyq_solved):
    robot, v, ref, report = hyq_solved
    assert report.success and report.constraint_violation <= 1e-6, report.summary()
    assert report.iterations <= 15
    assert (ref.q[-1, 0] - ref.q[0, 0]) / ref.period == pytest.approx(v)
    weight = robot.mass * 9.81
    for k in range(0, ref.n, 4):  # Newton–Euler of the base rows and the labelled torques
        tau = rnea_with_foot_forces(robot, ref, k)
        np.testing.assert_allclose(tau[:6], 0.0, atol=1e-8 * weight)
        np.testing.assert_allclose(tau[6:], ref.tau[k], atol=1e-9)
    assert np.all(np.abs(ref.tau) <= robot.tau_max * (1 + 1e-9))
