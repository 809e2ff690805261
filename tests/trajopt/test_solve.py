"""trajopt.solve (kinodynamic): IPOPT success and the physics of the optimized references.

Each case is solved once (module-scoped fixture) and every physics check reads it. The
solo12 trot uses the defaults (2 cycles); the other cases optimize one cycle, which halves
their build time (the problem is periodic either way).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from quadwbc import models, trajopt
from quadwbc.models.kinematics import leg_length
from quadwbc.trajopt.ocp import KinodynamicSettings

sys.path.insert(0, str(Path(__file__).parent))
from _rnea import rnea_with_foot_forces  # noqa: E402
from _solo12_trot import optimizer  # noqa: E402

CASES = [("solo12", "trot", 2), ("go1", "trot", 1), ("anymal_c", "trot", 1), ("hyq", "trot", 1),
         ("bionic16", "trot", 1), ("solo12", "pace", 1), ("solo12", "bound", 1)]
FREQUENCY, SPEED, MU = 1.5, (0.3, 0.0, 0.0), 0.6


@pytest.fixture(scope="module", params=CASES, ids=[f"{r}-{g}" for r, g, _ in CASES])
def case(request):
    name, gait, cycles = request.param
    robot = models.load(name)
    if (name, gait) == ("solo12", "trot"):  # share the optimizer built for other tests
        ref, report = optimizer().solve(FREQUENCY, SPEED, mu=MU, warm=False)
    elif name == "solo12":  # its knot functions are compiled once for every solo12 case
        ref, report = trajopt.solve(robot, gait, FREQUENCY, cycles, SPEED, mu=MU)
    else:  # the VM: compiling for one solve costs more than it saves (ocp/test_ocp_knots.py)
        ref, report = trajopt.solve(robot, gait, FREQUENCY, cycles, SPEED, mu=MU,
                                    settings=KinodynamicSettings(codegen=False))
    return robot, ref, report


def _fine_samples(ref, t0, t1, n=1201):
    ts = np.linspace(t0, t1, n)
    return ts, [ref.sample(t) for t in ts]


def test_ipopt_success(case):
    robot, ref, report = case
    assert report.success and report.status == "Solve_Succeeded", report.summary()
    assert report.constraint_violation <= 1e-6
    assert report.iterations > 0 and report.mode == "kinodynamic"
    assert ref.robot_name == robot.name and ref.source == "trajopt.kinodynamic"


def test_vertical_impulse_equals_weight_over_each_cycle(case):
    """∫ Σ f_z dt over one gait cycle = m g T (within 1 %)."""
    robot, ref, _ = case
    T = 1.0 / FREQUENCY
    weight = robot.mass * 9.81
    for c in range(round(ref.period * FREQUENCY)):
        ts, samples = _fine_samples(ref, c * T, (c + 1) * T, 2001)
        fz = np.array([s.f_feet[:, 2].sum() for s in samples])
        impulse = np.trapezoid(fz, ts)
        assert impulse == pytest.approx(weight * T, rel=0.01)


def test_forces_inside_friction_cones_and_zero_in_swing(case):
    robot, ref, _ = case
    F, C = ref.f_feet, ref.contact
    fz, ft = F[..., 2], np.linalg.norm(F[..., :2], axis=-1)
    tol = 1e-6 * robot.mass * 9.81  # IPOPT's tolerance in the weight-scaled forces
    assert np.all(fz[C] >= -tol)
    assert np.all(ft[C] <= MU * fz[C] + tol)
    assert np.all(F[~C] == 0.0)
    assert np.any(fz[C] > 0.1 * ref.f_feet[..., 2].max())  # not a trivial zero solution


def test_stance_feet_fixed_and_swing_clearance_met(case):
    robot, ref, _ = case
    r = robot.foot_radius
    clearance = 0.15 * leg_length(robot)
    ts, samples = _fine_samples(ref, 0.0, ref.duration, 4001)
    P = np.array([s.p_feet for s in samples])
    C = np.array([s.contact for s in samples])
    for i in range(4):
        c = C[:, i]
        edges = np.flatnonzero(np.diff(c.astype(int))) + 1
        for seg in np.split(np.arange(len(ts)), edges):
            if c[seg[0]]:
                drift = np.abs(P[seg, i] - P[seg[0], i]).max()
                assert drift <= 1e-3, (robot.name, i, drift)
                assert np.abs(P[seg, i, 2] - r).max() <= 1e-3
            elif len(seg) > 20:  # a full swing phase: apex at least the clearance
                assert P[seg, i, 2].max() >= r + clearance - 1e-6
    assert P[..., 2].min() >= r - 1e-3  # never more than 1 mm into the ground


def test_periodic_with_the_commanded_stride(case):
    robot, ref, _ = case
    assert ref.period * FREQUENCY == pytest.approx(round(ref.period * FREQUENCY))
    assert ref.stride == pytest.approx((SPEED[0] * ref.period, 0.0, 0.0))
    for t in np.linspace(0.0, ref.period, 7):
        a, b = ref.sample(t), ref.sample(t + ref.period)
        np.testing.assert_allclose(b.q[:2], a.q[:2] + ref.stride[:2], atol=1e-6)
        np.testing.assert_allclose(b.q[2:], a.q[2:], atol=1e-6)
        np.testing.assert_allclose(b.v, a.v, atol=1e-6)
        np.testing.assert_allclose(b.f_feet, a.f_feet, atol=1e-6)
    np.testing.assert_allclose(ref.q[-1, 2:], ref.q[0, 2:], atol=1e-9)


def test_torques_are_pinocchio_rnea_with_contact_forces(case):
    """tau = RNEA(q, v, a, f_ext)[6:], and the base rows of RNEA vanish (consistent a, f)."""
    robot, ref, _ = case
    for k in range(0, ref.n, 5):
        tau = rnea_with_foot_forces(robot, ref, k)
        np.testing.assert_allclose(tau[:6], 0.0, atol=1e-8 * robot.mass * 9.81)
        np.testing.assert_allclose(tau[6:], ref.tau[k], atol=1e-9)


def test_joint_limits_and_commanded_velocity(case):
    robot, ref, _ = case
    qj = ref.q[:, 7:]
    tol = 1e-6  # IPOPT relaxes bounds by 1e-8 relative (bound_relax_factor)
    assert np.all(qj >= robot.q_min - tol) and np.all(qj <= robot.q_max + tol)
    assert np.all(np.abs(ref.v[:, 6:]) <= robot.v_max + 1e-6)
    # Mean world velocity of the base over the period is the command (periodicity).
    assert (ref.q[-1, 0] - ref.q[0, 0]) / ref.period == pytest.approx(SPEED[0])


def test_labelled_torques_within_limits(case):
    robot, ref, _ = case
    assert np.all(np.abs(ref.tau) <= robot.tau_max * (1 + 1e-9))
