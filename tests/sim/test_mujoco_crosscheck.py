"""Cross-check against MuJoCo (test-only dependency) on the same robot converted from the
same URDF (benchmarks/sim_step.py's converter): free flight, sliding on an incline, landing."""

import numpy as np
import pinocchio as pin
import pytest
from sim_helpers import pd_hold, raised, sim_step_bench

from quadwbc import sim

mujoco = pytest.importorskip("mujoco")

bench = sim_step_bench()


def _mj_state_to_pin(scene, robot):
    d = scene.data
    q = np.zeros(robot.nq)
    q[:3] = d.qpos[:3]
    w, x, y, z = d.qpos[3:7]
    q[3:7] = (x, y, z, w)
    q[7:] = d.qpos[scene.qadr]
    R = pin.Quaternion(q[3:7]).toRotationMatrix()
    v = np.zeros(robot.nv)
    v[:3] = R.T @ d.qvel[:3]
    v[3:6] = d.qvel[3:6]
    v[6:] = d.qvel[scene.vadr]
    return q, v


def test_free_flight_matches_mujoco(solo):
    """Same mass matrix and dynamics: with RK4 in both the trajectories agree to 1e-7."""
    dt = 2e-4
    scene = bench.MujocoScene(solo, physics_dt=dt)
    scene.model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    rng = np.random.default_rng(0)
    q0 = raised(solo.q_nominal, 2.0)
    v0 = np.concatenate([rng.normal(0, 0.3, 6), rng.normal(0, 1.0, solo.nj)])
    tau = rng.uniform(-0.2, 0.2, solo.nj)
    scene.set_state(q0, v0)
    s = sim.Simulator(solo, physics_dt=dt, integrator="rk4")
    s.reset(q0, v0)
    for _ in range(1000):  # 0.2 s
        s.step(tau)
        scene.data.qfrc_applied[scene.vadr] = tau
        mujoco.mj_step(scene.model, scene.data)
    q_mj, v_mj = _mj_state_to_pin(scene, solo)
    assert not s.contact_flags.any()
    np.testing.assert_allclose(s.q[:3], q_mj[:3], atol=1e-7)
    np.testing.assert_allclose(s.q[3:7], q_mj[3:7], atol=1e-7)
    np.testing.assert_allclose(s.q[7:], q_mj[7:], atol=1e-7)
    np.testing.assert_allclose(s.v, v_mj, atol=1e-6)


def _slide_mujoco(robot, theta, mu, kp, kd, steps, dt):
    scene = bench.MujocoScene(robot, physics_dt=dt, mu=mu)
    m, d = scene.model, scene.data
    m.opt.gravity[:] = (-9.81 * np.sin(theta), 0.0, -9.81 * np.cos(theta))  # tilted world
    m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    q = raised(robot.q_nominal, 0.001)
    scene.set_state(q)
    q_des = robot.q_nominal[7:]
    xs = []
    for k in range(steps):
        d.qfrc_applied[scene.vadr] = kp * (q_des - d.qpos[scene.qadr]) - kd * d.qvel[scene.vadr]
        mujoco.mj_step(m, d)
        if k % 10 == 9:
            xs.append(d.qpos[0])
    return np.array(xs)


def _slide_sim(robot, theta, mu, kp, kd, steps, dt):
    R = pin.utils.rotate("y", -theta)
    q = np.array(robot.q_nominal)
    q[:3] = R @ q[:3]
    q[3:7] = pin.Quaternion(R).coeffs()
    surf = sim.Surface.named("hard", robot).with_(mu=mu)
    s = sim.Simulator(robot, terrain=sim.Slope(np.degrees(theta)), surface=surf,
                      physics_dt=dt)
    s.reset(q)
    cmd = pd_hold(robot, kp, kd)
    uphill = np.array([np.cos(theta), 0.0, np.sin(theta)])
    xs = []
    for k in range(steps):
        s.step(cmd)
        if k % 10 == 9:
            xs.append(s.q[:3] @ uphill)
    return np.array(xs)


def test_sliding_acceleration_agrees_with_mujoco(solo):
    theta, mu, dt, steps = np.radians(20.0), 0.2, 5e-4, 1600
    t = dt * 10 * (np.arange(steps // 10) + 1)
    late = t >= 0.3
    a_mj = 2 * np.polyfit(t[late], _slide_mujoco(solo, theta, mu, 20.0, 0.2, steps, dt)[late],
                          2)[0]
    a_sim = 2 * np.polyfit(t[late], _slide_sim(solo, theta, mu, 20.0, 0.2, steps, dt)[late],
                           2)[0]
    a_ref = -9.81 * (np.sin(theta) - mu * np.cos(theta))
    assert abs(a_sim - a_mj) < 0.02 * abs(a_ref)
    assert abs(a_mj - a_ref) < 0.02 * abs(a_ref)


def test_landing_settles_to_the_same_posture(solo):
    dt = 5e-4
    kp, kd = 20.0, 0.3
    q0 = raised(solo.q_nominal, 0.03)
    scene = bench.MujocoScene(solo, physics_dt=dt)
    scene.set_state(q0)
    s = sim.Simulator(solo, physics_dt=dt)
    s.reset(q0)
    cmd = pd_hold(solo, kp, kd)
    q_des = solo.q_nominal[7:]
    d = scene.data
    for _ in range(2000):  # 1 s
        s.step(cmd)
        d.qfrc_applied[scene.vadr] = kp * (q_des - d.qpos[scene.qadr]) - kd * d.qvel[scene.vadr]
        mujoco.mj_step(scene.model, d)
    q_mj, _ = _mj_state_to_pin(scene, solo)
    # contact laws differ (five-bar-paper spring-damper vs MuJoCo's soft constraint, friction
    # during the impact), so the settled stance agrees loosely: sinkage 1.5 mm here and
    # about 1.6 mm in MuJoCo, base height within 3 mm, joints within 0.03 rad
    sink_mj = solo.foot_radius - min(d.geom_xpos[g][2] for g in range(1, scene.model.ngeom))
    assert abs(s.contact.delta.mean() - sink_mj) < 1e-3
    assert abs(s.q[2] - q_mj[2]) < 3e-3
    np.testing.assert_allclose(s.q[7:], q_mj[7:], atol=0.03)
    assert abs(s.contact_forces[:, 2].sum() - scene.total_contact_force_z()) < 0.02 * 24.5
