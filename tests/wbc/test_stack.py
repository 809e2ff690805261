"""The stack: callers register and remove tasks and constraints and set weights by name."""

import numpy as np
import pytest

from quadwbc import wbc
from quadwbc.wbc.constraints import FrictionPyramid
from quadwbc.wbc.tasks import BasePoseTask, PostureTask, SwingFootTask


def test_default_stack_registrations(solo12, solo12_trot_reference):
    stack = wbc.default_stack(solo12, wbc.WBCConfig(), solo12_trot_reference)
    assert stack.names == ("base", "swing", "posture", "force", "regularization",
                           "floating_base", "stance_feet", "friction", "normal_force",
                           "torque_limits")
    assert [e.weight for e in stack.tasks] == [10.0, 10.0, 0.05, 1e-2, 1.0]
    assert isinstance(stack["base"], BasePoseTask)
    assert isinstance(stack["swing"], SwingFootTask)
    task_mode = wbc.default_stack(solo12, wbc.WBCConfig(contact_mode="task"),
                                  solo12_trot_reference)
    assert "contact" in task_mode and "stance_feet" not in task_mode


def test_registration_errors(solo12):
    stack = wbc.default_stack(solo12)
    with pytest.raises(wbc.WBCConfigError, match="posture: is already registered"):
        stack.add_task("posture", PostureTask(solo12.nj, 1.0, 1.0))
    with pytest.raises(wbc.WBCConfigError, match="nope: is not registered; the stack has base"):
        stack.remove("nope")
    with pytest.raises(wbc.WBCConfigError, match="task weight must be a finite number >= 0"):
        stack.add_task("p2", PostureTask(solo12.nj, 1.0, 1.0), weight=-1.0)
    with pytest.raises(wbc.WBCConfigError, match="a task must be a wbc.Task"):
        stack.add_task("friction2", FrictionPyramid(0.5, 4))
    with pytest.raises(wbc.WBCConfigError, match="friction: is a constraint"):
        stack.set_weight("friction", 2.0)


def test_registration_weight_scales_the_task_in_the_hessian(solo12):
    """Doubling a registration's weight doubles that task's share of H, nothing else."""
    ref = wbc.standing_reference(solo12)
    hs = []
    for w in (0.05, 0.1):
        stack = wbc.default_stack(solo12, wbc.WBCConfig(), ref).set_weight("posture", w)
        c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref, stack=stack)
        s = ref.sample(0.0)
        c.state.update(s.q, s.v)
        c.sample_reference(0.0)
        c.update_contacts(0.0)
        hs.append(c.build().H.copy())
    joints = np.arange(6, solo12.nv)
    np.testing.assert_allclose(np.diag(hs[1] - hs[0])[joints], 0.05, rtol=1e-12)
    d = hs[1] - hs[0]
    d[joints, joints] = 0.0
    assert np.all(d == 0.0)


def test_a_removed_task_leaves_the_problem_and_the_diagnostics(solo12):
    ref = wbc.standing_reference(solo12)
    stack = wbc.default_stack(solo12, wbc.WBCConfig(), ref).remove("posture")
    c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref, stack=stack)
    assert "posture" not in c.builder.problem.task_rows
    assert "err_posture" not in c.diagnostic_names
    assert set(c.diagnostics()) == set(c.diagnostic_names)
