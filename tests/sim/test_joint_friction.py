"""The URDF's joint damping and Coulomb friction: a joint sticks below f_c, slides above."""

import numpy as np
import pinocchio as pin
import pytest
from sim_helpers import raised

from quadwbc import sim
from quadwbc.sim.contact_law import COMMIT_IN_PLACE
from quadwbc.sim.joint_friction import OMEGA_DT, JointFriction, joint_friction_torque


def _one_joint(tau, inertia=0.01, f_c=0.2, d=0.01, dt=5e-4, steps=2000, v0=0.0):
    """A lone joint of inertia I under ``tau``, stepped by semi-implicit Euler with the law."""
    k_s = inertia * (OMEGA_DT / dt) ** 2
    k_v = 2 * np.sqrt(k_s * inertia)
    q = z = 0.0
    v = v0
    qs, vs = [], []
    for _ in range(steps):
        t_f, z = joint_friction_torque(z, v, d, f_c, k_s, k_v)
        v += dt * (tau + t_f) / inertia
        q += dt * v
        z += dt * v  # the anchor stays: the deflection follows q
        qs.append(q)
        vs.append(v)
    return np.array(qs), np.array(vs), k_s


@pytest.mark.parametrize("tau", [0.05, 0.15, -0.19])
def test_a_torque_below_f_c_holds_the_joint(tau):
    q, v, k_s = _one_joint(tau)
    # within the bristle's deflection f_c / k_s (a step close to f_c may slip a little of
    # it at the start), then still: no creep
    assert np.abs(q).max() <= 2 * 0.2 / k_s
    assert abs(q[-1] - q[1000]) < 1e-12 and abs(v[-1]) < 1e-9
    if abs(tau) < 0.16:  # far from f_c: the spring alone holds it, q = tau / k_s
        assert q[-1] == pytest.approx(tau / k_s, rel=1e-6)


@pytest.mark.parametrize("tau", [0.3, -0.5, 1.0])
def test_above_f_c_the_joint_accelerates_at_tau_minus_f_c_over_i(tau):
    inertia, f_c, dt = 0.01, 0.2, 5e-4
    q, v, _ = _one_joint(tau, inertia=inertia, f_c=f_c, d=0.0, dt=dt, steps=400)
    a = np.diff(v[200:]) / dt
    np.testing.assert_allclose(a, (tau - np.sign(tau) * f_c) / inertia, rtol=1e-9)


def test_sliding_friction_is_coulomb_plus_viscous():
    t_f, _ = joint_friction_torque(1e-9, 2.0, 0.01, 0.2, 1e4, 10.0)
    assert t_f == pytest.approx(-0.01 * 2.0 - 0.2)
    # a deflection past f_c / k_s: the anchor slides to it; moving back, friction opposes
    t_f, z = joint_friction_torque(0.5, -1.0, 0.0, 0.2, 1e4, 10.0)
    assert z == pytest.approx(0.2 / 1e4) and t_f == pytest.approx(0.2)
    t_f, z = joint_friction_torque(1e-5, 0.0, 0.0, 0.2, 1e4, 10.0)  # stuck: the spring
    assert z == 1e-5 and t_f == pytest.approx(-0.1)


def _free_fall_knee(go1, tau_j, joint_friction=True, kernel="auto", steps=100):
    s = sim.Simulator(go1, joint_friction=joint_friction, kernel=kernel)
    s.reset(raised(go1.q_nominal, 2.0))  # free fall: no gravity torque on the joints
    j = go1.joint_names.index("FL_calf_joint")
    tau = np.zeros(go1.nj)
    tau[j] = tau_j
    q0 = s.q[7:]
    for _ in range(steps):
        s.step(tau)
    return s, j, s.q[7:] - q0


def test_go1_knee_in_free_fall_sticks_below_and_slides_above_its_urdf_friction(go1):
    f_c = go1.model.friction[6]
    assert f_c == pytest.approx(0.2) and go1.model.damping[6] == pytest.approx(0.01)
    s, j, dq = _free_fall_knee(go1, 0.15)
    assert abs(dq[j]) < 1e-3 and np.abs(dq).max() < 1e-3
    s_off, _, dq_off = _free_fall_knee(go1, 0.15, joint_friction=False)
    assert dq_off[j] > 0.03  # without friction the same torque moves it
    # above f_c: the knee accelerates at (tau - f_c) / I with I the knee's inertia with the
    # base free and the other (stuck) joints locked
    tau = 0.5
    s, j, dq = _free_fall_knee(go1, tau)
    M = pin.crba(go1.model, go1.new_data(), s.q)
    M = np.triu(M) + np.triu(M, 1).T
    idx = list(range(6)) + [6 + j]
    inertia = 1.0 / np.linalg.inv(M[np.ix_(idx, idx)])[-1, -1]
    T = 100 * s.physics_dt
    assert 2 * dq[j] / T**2 == pytest.approx((tau - f_c) / inertia, rel=0.03)
    others = np.delete(dq, j)
    assert np.abs(others).max() < 0.05 * dq[j]


def test_both_evaluation_paths_apply_the_same_friction(go1):
    a, _, dqa = _free_fall_knee(go1, 0.5, kernel="numba", steps=40)
    b, _, dqb = _free_fall_knee(go1, 0.5, kernel="numpy", steps=40)
    np.testing.assert_allclose(dqa, dqb, atol=1e-12)
    np.testing.assert_allclose(a.joint_friction.torque, b.joint_friction.torque, atol=1e-9)


def test_robots_without_urdf_friction_are_untouched(solo):
    jf = JointFriction(solo, 5e-4)
    assert not jf.active
    s = sim.Simulator(solo)
    assert s.describe()["joint_friction"] is None
    on, off = sim.Simulator(solo), sim.Simulator(solo, joint_friction=False)
    for x in (on, off):
        x.reset(raised(solo.q_nominal, 0.01))
        for _ in range(200):
            x.step(np.full(solo.nj, 0.1))
    np.testing.assert_array_equal(on.q, off.q)


def test_stage_evaluations_leave_the_anchor_and_rk4_stays_stable(go1):
    jf = JointFriction(go1, 5e-4)
    q, v = go1.q_nominal.copy(), np.zeros(go1.nv)
    jf.reset(q[7:])
    q[7] += 1.0  # far beyond the bristle
    gen = np.zeros(go1.nv)
    jf.add_to(q, v, 0, gen)  # STAGE
    np.testing.assert_array_equal(jf.arena[4], go1.q_nominal[7:])
    jf.add_to(q, v, COMMIT_IN_PLACE, np.zeros(go1.nv))
    assert jf.arena[4, 0] == pytest.approx(q[7] - 0.2 / jf.arena[2, 0])
    assert gen[6] == pytest.approx(-0.2)
    s = sim.Simulator(go1, integrator="rk4")
    s.reset(raised(go1.q_nominal, 2.0))
    for _ in range(200):
        s.step(np.full(go1.nj, 0.3))
    assert np.all(np.isfinite(s.v)) and np.abs(s.v[6:]).max() < 10.0
