"""The fused Euler step (sim.fused_step) against the stepper path, and its address table."""

import numpy as np
import pytest

from quadwbc import sim
from quadwbc.models import Command
from quadwbc.sim.address_table import ArrayTable, entry_point
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.fused_step import euler_velocity


def _stepper_path(s):
    """Make ``s`` step through EulerStepper over the fused evaluation (the readable order)."""
    s._step_once = lambda: sim.Simulator._step_once(s)


def _run(robot, terrain, friction, contact, fused, steps):
    s = sim.Simulator(robot, terrain=terrain, physics_dt=5e-4, joint_friction=friction,
                      contact=contact)
    assert s._fused_step is not None
    if not fused:
        _stepper_path(s)
    rng = np.random.default_rng(3)
    load = 0.0  # the largest total normal force seen [N]
    for k in range(steps):
        if k % 50 == 0:
            cmd = Command(tau=0.2 * rng.normal(size=robot.nj),
                          q_des=robot.q_nominal[7:] + 0.1 * rng.normal(size=robot.nj),
                          v_des=np.zeros(robot.nj), kp=np.full(robot.nj, 20.0),
                          kd=np.full(robot.nj, 0.5))
        if k == steps // 2:
            s.external_force = np.r_[5.0, 0.0, 0.0, np.zeros(robot.nv - 3)]  # a push
        if k == steps // 2 + 20:
            s.external_force = None
        if k % 7 == 0:
            s.set_command(cmd)
            s.advance(3)
        else:
            s.step(cmd)
        load = max(load, float(s.contact_forces[:, 2].sum()))
    return (load, s.q, s.v, s.contact_forces, s.contact_flags, s.last_acceleration, s.tick_force,
            s.tick_tau, s.applied_torque)


@pytest.mark.parametrize("terrain, friction", [(None, False), (None, True), ("slope", True),
                                               ("steps", False)])
def test_fused_step_is_bit_identical_to_the_stepper_path(go1, terrain, friction):
    new = _run(go1, terrain, friction, "penalty", True, 1200)
    old = _run(go1, terrain, friction, "penalty", False, 1200)
    for a, b in zip(new, old):
        assert np.array_equal(a, b)
    assert new[0] > 0.5 * go1.weight  # feet carried the robot: the contact law ran


def test_fused_rigid_step_is_bit_identical_to_the_stepper_path(solo):
    new = _run(solo, None, True, "rigid", True, 300)
    old = _run(solo, None, True, "rigid", False, 300)
    for a, b in zip(new, old):
        assert np.array_equal(a, b)


def test_rk4_and_other_actuators_keep_the_stepper(solo):
    assert sim.Simulator(solo, integrator="rk4")._fused_step is None
    assert sim.Simulator(solo, actuator=sim.MotorModel(solo))._fused_step is None
    assert sim.Simulator(solo, kernel="numpy")._fused_step is None


def test_table_rejects_arrays_the_kernels_would_misread():
    t = ArrayTable(2)
    with pytest.raises(InvalidParameter, match="C-contiguous"):
        t.set(0, np.zeros((4, 6))[:, ::2])
    with pytest.raises(InvalidParameter, match="float64"):
        t.set(0, np.zeros(3, dtype=np.int64))
    with pytest.raises(InvalidParameter, match="2-D"):
        t.set(1, np.zeros((2, 2, 2)))
    t.set(1, np.asfortranarray(np.zeros((3, 3))), "F")
    assert t.table[1, 1:].tolist() == [3, 3]


def test_euler_velocity_by_table_and_entry_point():
    """``v += dt a``, ``dq = dt v`` against numpy, through the table and the entry point."""
    from quadwbc.sim import fused_step as fs

    rng = np.random.default_rng(0)
    v, a, dq = rng.normal(size=18), rng.normal(size=18), np.zeros(18)
    v0 = v.copy()
    t = ArrayTable(fs.N_ROWS)
    t.set(fs.ROW_V, v)
    t.set(fs.ROW_DDQ, a)
    t.set(fs.ROW_DQ, dq)
    entry_point(euler_velocity, t.table, 0.01)(t.table, 0.01)
    np.testing.assert_array_equal(v, v0 + a * 0.01)
    np.testing.assert_array_equal(dq, 0.01 * v)


@pytest.mark.parametrize("terrain, contact", [(None, "penalty"), ("slope", "penalty"),
                                              (None, "rigid")])
def test_the_python_calls_fallback_is_bit_identical_too(solo, monkeypatch, terrain, contact):
    """Without the direct Pinocchio calls (sim.pinocchio_calls) the step is the same."""
    new = _run(solo, terrain, True, contact, True, 200)
    from quadwbc.sim import fused_step as fs
    monkeypatch.setattr(fs, "find_native_calls", lambda model: None)
    fallback = _run(solo, terrain, True, contact, True, 200)
    for a, b in zip(new, fallback):
        assert np.array_equal(a, b)
