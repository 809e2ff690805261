"""The stack's contract with the controller: what a stack accepts, who owns it, which config.

A stack holds only the equalities and inequalities the builder reads, checks every task
weight the same way, and has unique diagnostic names and task objects; the controller locks
the stack it takes and runs with the config the stack was built from.
"""

import dataclasses
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from wbc_helpers import readings_for

from quadwbc import models, wbc
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.wbc.constraints import Constraint
from quadwbc.wbc.controllers import HELD
from quadwbc.wbc.default_stack import joint_torque_limits
from quadwbc.wbc.tasks import BasePoseTask, PostureTask, SwingFootTask

LOCKED = r"stack: the stack is in use by a controller; build a new controller"


class BareConstraint(Constraint):
    """Neither an equality nor an inequality: the builder would never read its rows."""


def test_only_equalities_and_inequalities_are_accepted(solo12):
    stack = wbc.default_stack(solo12)
    with pytest.raises(wbc.WBCConfigError, match=r"bare: a constraint must be a "
                       r"wbc.EqualityConstraint or wbc.InequalityConstraint, got BareConstraint"):
        stack.add_constraint("bare", BareConstraint(3))
    assert "bare" not in stack


@pytest.mark.parametrize("weight", [-1.0, float("nan"), math.inf, "1"])
def test_set_weight_checks_like_add_task(solo12, weight):
    stack = wbc.default_stack(solo12)
    with pytest.raises(wbc.WBCConfigError, match=r"posture: task weight must be a finite "
                       r"number >= 0, got "):
        stack.set_weight("posture", weight)
    assert stack.tasks[2].weight == 0.05


def test_clashing_diagnostic_names_are_rejected(solo12):
    stack = wbc.default_stack(solo12)
    with pytest.raises(wbc.WBCConfigError, match=r"base_position: its diagnostic "
                       r"'err_base_position' clashes with that of task 'base'"):
        stack.add_task("base_position", PostureTask(solo12.nj, 1.0, 1.0))
    with pytest.raises(wbc.WBCConfigError, match=r"posture2: this task object is already "
                       r"registered as 'posture'; register a new instance"):
        stack.add_task("posture2", stack["posture"])
    assert stack.names[:5] == ("base", "swing", "posture", "force", "regularization")


def test_a_task_object_serves_one_controller(solo12):
    ref = wbc.standing_reference(solo12)
    first = wbc.default_stack(solo12, reference=ref)
    wbc.WholeBodyController(solo12, reference=ref, stack=first)
    second = wbc.default_stack(solo12, reference=ref).remove("posture")
    second.add_task("posture", first["posture"], 0.05)
    with pytest.raises(wbc.WBCConfigError, match=r"posture: this task object is in use by "
                       r"another controller; give each controller its own task"):
        wbc.WholeBodyController(solo12, reference=ref, stack=second)


def test_the_controller_locks_its_stack(solo12):
    ref = wbc.standing_reference(solo12)
    stack = wbc.default_stack(solo12, reference=ref)
    c = wbc.WholeBodyController(solo12, reference=ref, stack=stack)
    assert stack.locked and c.stack is stack
    for change in (lambda s: s.add_task("p2", PostureTask(solo12.nj, 1.0, 1.0)),
                   lambda s: s.add_constraint("bare", BareConstraint(1)),
                   lambda s: s.remove("posture"),
                   lambda s: s.set_weight("posture", 1.0)):
        with pytest.raises(wbc.WBCConfigError, match=LOCKED):
            change(stack)
    assert stack.tasks[2].weight == 0.05 and "posture" in stack
    with pytest.raises(wbc.WBCConfigError, match=LOCKED):
        wbc.WholeBodyController(solo12, reference=ref, stack=stack)
    stack.reset()  # a new run is still allowed


def test_the_controller_runs_with_the_stack_config(solo12):
    ref = wbc.standing_reference(solo12)
    cfg = wbc.WBCConfig(mu=0.5, tau_max=(2.0,) * solo12.nj)
    c = wbc.WholeBodyController(solo12, reference=ref, stack=wbc.default_stack(solo12, cfg, ref))
    assert c.config is c.stack.config == cfg
    np.testing.assert_array_equal(c.tau_max, 2.0)  # the clip agrees with TorqueLimits
    np.testing.assert_array_equal(c.stack["torque_limits"].tau_max, 2.0)
    # the same config again is fine; a different one would not reach the stack
    wbc.WholeBodyController(solo12, wbc.WBCConfig(mu=0.5, tau_max=(2.0,) * solo12.nj),
                            reference=ref, stack=wbc.default_stack(solo12, cfg, ref))
    with pytest.raises(wbc.WBCConfigError, match=r"config: differs from the config the stack "
                       r"was built from \(stack.config\); pass config=None or the same"):
        wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref,
                                stack=wbc.default_stack(solo12, cfg, ref))
    # a stack composed from scratch runs with the given config
    scratch = wbc.Stack()
    for e in wbc.default_stack(solo12, cfg, ref).tasks:
        scratch.add_task(e.name, e.task, e.weight)
    for e in wbc.default_stack(solo12, cfg, ref).constraints:
        scratch.add_constraint(e.name, e.constraint)
    c = wbc.WholeBodyController(solo12, cfg, reference=ref, stack=scratch)
    assert c.config is cfg and scratch.config is None


def test_joint_torque_limits_checks_the_limits(solo12):
    np.testing.assert_array_equal(joint_torque_limits(solo12, wbc.WBCConfig()), solo12.tau_max)
    with pytest.raises(wbc.WBCConfigError, match=r"tau_max: needs 12 limits for solo12, got 3"):
        joint_torque_limits(solo12, wbc.WBCConfig(tau_max=(1.0, 1.0, 1.0)))
    robot = dataclasses.replace(solo12, tau_max=np.zeros(solo12.nj))
    with pytest.raises(wbc.WBCConfigError, match=r"tau_max: joint 'FL_HAA' of solo12 has "
                       r"torque limit 0.0 N·m; every limit must be > 0"):
        wbc.default_stack(robot)


def test_optional_task_arguments_are_keyword_only():
    with pytest.raises(TypeError):
        SwingFootTask(900.0, 60.0, 10.0)  # the old (kp, kd, weight) call
    with pytest.raises(TypeError):
        BasePoseTask(400.0, 40.0, 200.0, 28.0, 1.0)
    t = SwingFootTask(900.0, 60.0, foothold_kp=1.0, foothold_kv=0.35)
    assert (t.foothold_kp, t.foothold_kv) == (1.0, 0.35)


def test_copied_gains_are_read_only_and_what_the_kernel_reads():
    sw = SwingFootTask(900.0, 60.0, foothold_kp=1.0, foothold_kv=0.35, max_offset=0.1,
                       deadband_position=0.03, deadband_velocity=0.3)
    assert (sw.foothold_kp, sw.foothold_kv, sw.max_offset, sw.deadband_position,
            sw.deadband_velocity) == tuple(sw._params)
    bp = BasePoseTask(400.0, 40.0, 200.0, 28.0, orientation_weight=2.0,
                      max_position_error=0.02, max_horizontal_acceleration=5.0)
    assert (bp.kp_lin, bp.kd_lin, bp.kp_ang, bp.kd_ang, bp.max_position_error,
            bp.max_horizontal_acceleration) == tuple(bp._gains)
    for task, name in ((sw, "foothold_kv"), (sw, "deadband_position"), (bp, "kp_lin"),
                       (bp, "max_horizontal_acceleration"), (bp, "orientation_weight")):
        with pytest.raises(AttributeError):
            setattr(task, name, 0.0)


def test_reference_checks_are_shared(solo12):
    """Both controllers reject a reference of the wrong width with the same line."""
    five = models.load("fivebar12")
    ref = dataclasses.replace(wbc.standing_reference(five), robot_name="solo12")
    msg = rf"reference: has nq = {five.nq}, solo12 has {solo12.nq}"
    with pytest.raises(wbc.WBCConfigError, match=msg):
        wbc.WholeBodyController(solo12, reference=ref)
    with pytest.raises(wbc.WBCConfigError, match=msg):
        wbc.RneaPdController(solo12, ref)


def test_servo_trot_reset_clears_diagnostics():
    robot = models.load("fivebar12")
    c = wbc.ServoTrotController(robot, GaitSchedule.named("trot", 1.5))
    c(0.3, readings_for(robot.q_nominal, np.zeros(robot.nv)))
    assert any(v != 0.0 for v in c.diagnostics().values())
    c.reset()
    assert c.diagnostics() == dict.fromkeys(c.diagnostic_names, 0.0)


def _load_benchmark():
    path = Path(__file__).parents[2] / "benchmarks" / "wbc_tick.py"
    spec = importlib.util.spec_from_file_location("wbc_tick_benchmark", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_tick_benchmark_skips_held_ticks(standing_controller, solo12):
    bench = _load_benchmark()
    c = standing_controller
    ticks = [(0.001 * k, readings_for(solo12.q_nominal, np.zeros(solo12.nv))) for k in range(6)]
    parts, held = bench.tick_parts(c, ticks)
    assert held == 0 and all(len(v) == 6 for v in parts.values())
    solve = c.solve
    calls = []

    def held_every_other(p):  # the controller's own outcome when both QPs fail
        calls.append(1)
        return (None, HELD, math.inf) if len(calls) % 2 else solve(p)

    c.solve = held_every_other
    parts, held = bench.tick_parts(c, ticks)
    assert held == 3 and all(len(v) == 3 for v in parts.values())
