"""Closed-chain dynamics vs MuJoCo: fivebar12 in free flight, the loops closed in MuJoCo by
stiff `connect` equalities between sites at the two copies of each joint c."""

import numpy as np
import pinocchio as pin
import pytest
from sim_helpers import sim_step_bench

from quadwbc import models, sim
from quadwbc.sim.closure import ClosedChainDynamics

mujoco = pytest.importorskip("mujoco")

bench = sim_step_bench()


def _mujoco_fivebar(robot, dt):
    spec = mujoco.MjSpec.from_string(bench.urdf_for_mujoco(bench.urdf_path(robot)))
    spec.option.timestep = dt
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    spec.worldbody.first_body().add_freejoint()
    for lc in robot.loop_closures:  # the closure frames are (massless) URDF links
        for name in (lc.frame_a, lc.frame_b):
            spec.body(name).add_site(name=f"{name}_site", pos=[0, 0, 0])
        eq = spec.add_equality(type=mujoco.mjtEq.mjEQ_CONNECT, objtype=mujoco.mjtObj.mjOBJ_SITE,
                               name1=f"{lc.frame_a}_site", name2=f"{lc.frame_b}_site")
        eq.solref = [2 * dt, 1.0]
        eq.solimp = [0.9999, 0.9999, 0.001, 0.5, 2]
    model = spec.compile()
    model.jnt_limited[:] = 0
    return model, mujoco.MjData(model)


def test_free_flight_matches_mujoco_with_connect_equalities():
    robot = models.load("fivebar12")
    dt = 2e-4
    model, d = _mujoco_fivebar(robot, dt)
    qadr = np.array([model.joint(n).qposadr[0] for n in robot.joint_names])
    vadr = np.array([model.joint(n).dofadr[0] for n in robot.joint_names])
    rng = np.random.default_rng(0)
    q0 = np.array(robot.q_nominal)
    q0[2] += 2.0
    v0 = ClosedChainDynamics(robot).closure.velocity_map(q0) @ (0.2 * rng.standard_normal(18))
    tau = rng.uniform(-0.005, 0.005, robot.nj) * robot.actuated
    d.qpos[:3] = q0[:3]
    d.qpos[3:7] = (q0[6], q0[3], q0[4], q0[5])
    d.qpos[qadr] = q0[7:]
    R = pin.Quaternion(q0[3:7]).toRotationMatrix()
    d.qvel[:3], d.qvel[3:6], d.qvel[vadr] = R @ v0[:3], v0[3:6], v0[6:]
    mujoco.mj_forward(model, d)
    assert np.abs(d.efc_pos[: d.nefc]).max() < 1e-12  # same closed start
    s = sim.Simulator(robot, physics_dt=dt, integrator="rk4")
    s.reset(q0, v0)
    for _ in range(500):  # 0.1 s of falling with the linkages moving
        s.step(tau)
        d.qfrc_applied[vadr] = tau
        mujoco.mj_step(model, d)
    assert np.abs(s.q[7:] - q0[7:]).max() > 0.05  # the legs really moved
    np.testing.assert_allclose(s.q[7:], d.qpos[qadr], atol=1e-6)
    np.testing.assert_allclose(s.q[:3], d.qpos[:3], atol=1e-8)
    assert s.dynamics.closure_error(s.q) < 1e-12
