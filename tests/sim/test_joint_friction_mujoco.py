"""go1's URDF joint friction against MuJoCo's (frictionloss + damping on the same joints).

MuJoCo (a test-only dependency) treats ``frictionloss`` as a soft constraint force bounded
by ``f_c`` and ``damping`` as a passive force: the independent reference for
``sim.joint_friction``. The go1 floats (free fall: no gravity torque on the joints) and one
knee gets a torque below and above its 0.2 N·m friction.
"""

import numpy as np
import pytest
from sim_helpers import raised, sim_step_bench

from quadwbc import sim

mujoco = pytest.importorskip("mujoco")
bench = sim_step_bench()


def _mujoco_scene(robot, dt):
    scene = bench.MujocoScene(robot, physics_dt=dt)
    m = scene.model
    m.dof_frictionloss[scene.vadr] = robot.model.friction[6:]
    m.dof_damping[scene.vadr] = robot.model.damping[6:]
    return scene


@pytest.mark.parametrize("tau_knee", [0.1, 0.5, -0.8])
def test_a_knee_under_torque_moves_as_in_mujoco(go1, tau_knee):
    dt, steps = 5e-4, 200  # 0.1 s
    j = go1.joint_names.index("FL_calf_joint")
    tau = np.zeros(go1.nj)
    tau[j] = tau_knee
    q0 = raised(go1.q_nominal, 2.0)
    scene = _mujoco_scene(go1, dt)
    scene.set_state(q0)
    s = sim.Simulator(go1, physics_dt=dt)
    s.reset(q0)
    for _ in range(steps):
        s.step(tau)
        scene.data.qfrc_applied[scene.vadr] = tau
        mujoco.mj_step(scene.model, scene.data)
    dq_sim = s.q[7 + j] - q0[7 + j]
    dq_mj = scene.data.qpos[scene.qadr[j]] - q0[7 + j]
    free = sim.Simulator(go1, physics_dt=dt, joint_friction=False)
    free.reset(q0)
    for _ in range(steps):
        free.step(tau)
    dq_free = free.q[7 + j] - q0[7 + j]
    if abs(tau_knee) < 0.2:
        # both hold it: sim within the bristle's deflection, MuJoCo's soft constraint
        # creeps (7 % of the frictionless motion at half of f_c)
        assert abs(dq_sim) < 0.01 * abs(dq_free) and abs(dq_mj) < 0.1 * abs(dq_free)
    else:  # both slide at (tau - f_c) / I: the angle after 0.1 s agrees within 3 %
        assert dq_sim == pytest.approx(dq_mj, rel=0.03)
        assert abs(dq_free) > 1.2 * abs(dq_sim)  # and friction mattered
