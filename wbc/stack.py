"""``Stack``: the tasks and constraints of a whole-body QP, registered by name.

A caller composes the controller's QP: :func:`wbc.default_stack` returns the default
registrations, ``add_task`` / ``add_constraint`` / ``remove`` / ``set_weight`` change
them, and ``WholeBodyController(robot, config, reference, stack=...)`` solves what is
registered. The controller copies the registrations into its QP arrays once, so it locks
the stack: a later change raises :class:`WBCConfigError` (build a new controller).
A task's weight belongs to its registration (as TSID's ``addMotionTask`` or Crocoddyl's
``addCost``): the cost is ``Σ_tasks s Σ_k w_k (A_k x − b_k)²`` with ``s`` the
registration weight and ``w_k`` the row weights the task writes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

from quadwbc.wbc.constraints.constraint import (
    Constraint,
    EqualityConstraint,
    InequalityConstraint,
)
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.tasks.task import Task

_LOCKED = "the stack is in use by a controller; build a new controller"


def task_error_names(name: str, error_names: tuple[str, ...]) -> tuple[str, ...]:
    """Diagnostic names of a task registered as ``name`` (``err_<name>[_<error>]``)."""
    return tuple(f"err_{name}_{e}" if e else f"err_{name}" for e in error_names)


def check_task_weight(name: str, weight: Any) -> float:
    """``weight`` as a float if it is a finite number >= 0.

    Raises:
        WBCConfigError: Otherwise (named ``name``).
    """
    if not (isinstance(weight, (int, float)) and math.isfinite(weight) and weight >= 0):
        raise WBCConfigError(name, f"task weight must be a finite number >= 0, got {weight!r}")
    return float(weight)


@dataclass(frozen=True)
class TaskEntry:
    """One cost term of the stack.

    Attributes:
        name: Unique name (row map of the problem, diagnostics ``err_<name>...``).
        task: The task.
        weight: Its weight ``s`` (>= 0, finite).
    """

    name: str
    task: Task
    weight: float


@dataclass(frozen=True)
class ConstraintEntry:
    """One constraint of the stack (an equality or an inequality).

    Attributes:
        name: Unique name (row map of the problem).
        constraint: The constraint.
    """

    name: str
    constraint: Constraint


@dataclass
class Stack:
    """The registrations of a whole-body QP, in order.

    Names are unique across tasks and constraints, and so are the tasks' diagnostic
    names (``err_<name>[_<error>]``) and the task objects (a task writes its rows and
    errors into one place). The order of tasks is the order of their error diagnostics;
    the builder places each kind's rows in registration order (diagonal tasks after the
    dense ones).

    Attributes:
        tasks: Cost terms.
        constraints: Equalities and inequalities.
        config: The ``WBCConfig`` the stack was built from (:func:`wbc.default_stack`
            records it; None for a stack composed from scratch). The controller takes
            its own settings (torque clip, contact blending, solver) from it.
        locked: Whether a controller has taken the stack (no more changes).
    """

    tasks: list[TaskEntry] = field(default_factory=list)
    constraints: list[ConstraintEntry] = field(default_factory=list)
    config: Any = None
    locked: bool = field(default=False, init=False)

    def lock(self) -> None:
        """Forbid further changes; claim every task for this stack (the controller's call).

        Raises:
            WBCConfigError: The stack is already in use by a controller, or one of its
                task objects is in use by another controller's stack.
        """
        if self.locked:
            raise WBCConfigError("stack", _LOCKED)
        for e in self.tasks:
            owner = getattr(e.task, "_wbc_stack", None)
            if owner is not None and owner is not self:
                raise WBCConfigError(e.name, "this task object is in use by another "
                                     "controller; give each controller its own task")
        for e in self.tasks:
            e.task._wbc_stack = self
        self.locked = True

    def add_task(self, name: str, task: Task, weight: float = 1.0) -> Stack:
        """Register ``task`` under ``name`` with weight ``weight``; returns the stack."""
        self._check_new(name)
        if not isinstance(task, Task):
            raise WBCConfigError(name, f"a task must be a wbc.Task, got {type(task).__name__}")
        weight = check_task_weight(name, weight)
        for e in self.tasks:
            if e.task is task:
                raise WBCConfigError(name, f"this task object is already registered as "
                                     f"{e.name!r}; register a new instance")
        taken = {n: e.name for e in self.tasks
                 for n in task_error_names(e.name, e.task.error_names)}
        for n in task_error_names(name, task.error_names):
            if n in taken:
                raise WBCConfigError(name, f"its diagnostic {n!r} clashes with that of task "
                                     f"{taken[n]!r}; choose another name")
        self.tasks.append(TaskEntry(name, task, weight))
        return self

    def add_constraint(self, name: str, constraint: Constraint) -> Stack:
        """Register an equality or inequality ``constraint`` under ``name``."""
        self._check_new(name)
        if not isinstance(constraint, (EqualityConstraint, InequalityConstraint)):
            raise WBCConfigError(name, "a constraint must be a wbc.EqualityConstraint or "
                                 f"wbc.InequalityConstraint, got {type(constraint).__name__}")
        self.constraints.append(ConstraintEntry(name, constraint))
        return self

    def remove(self, name: str) -> Stack:
        """Drop the registration ``name``."""
        self._check_unlocked()
        self._index(name)
        self.tasks = [e for e in self.tasks if e.name != name]
        self.constraints = [e for e in self.constraints if e.name != name]
        return self

    def set_weight(self, name: str, weight: float) -> Stack:
        """Change the weight of the task registered as ``name`` (finite, >= 0)."""
        self._check_unlocked()
        kind, i = self._index(name)
        if kind != "task":
            raise WBCConfigError(name, "is a constraint; only tasks have weights")
        entry = self.tasks[i]
        self.tasks[i] = replace(entry, weight=check_task_weight(name, weight))
        return self

    def __getitem__(self, name: str) -> Task | Constraint:
        """The task or constraint registered as ``name``."""
        kind, i = self._index(name)
        return self.tasks[i].task if kind == "task" else self.constraints[i].constraint

    def __contains__(self, name: str) -> bool:
        return name in self.names

    @property
    def names(self) -> tuple[str, ...]:
        """Every registered name: tasks, then constraints."""
        return tuple(e.name for e in self.tasks) + tuple(e.name for e in self.constraints)

    @property
    def equalities(self) -> list[ConstraintEntry]:
        """The equality registrations, in order."""
        return [e for e in self.constraints if isinstance(e.constraint, EqualityConstraint)]

    @property
    def inequalities(self) -> list[ConstraintEntry]:
        """The inequality registrations, in order."""
        return [e for e in self.constraints if isinstance(e.constraint, InequalityConstraint)]

    def reset(self) -> None:
        """Reset every task and constraint (a new run)."""
        for e in self.tasks:
            e.task.reset()
        for e in self.constraints:
            e.constraint.reset()

    def _check_unlocked(self) -> None:
        if self.locked:
            raise WBCConfigError("stack", _LOCKED)

    def _check_new(self, name: str) -> None:
        self._check_unlocked()
        if not isinstance(name, str) or not name:
            raise WBCConfigError("stack", f"a registration needs a non-empty name, got {name!r}")
        if name in self.names:
            raise WBCConfigError(name, "is already registered in the stack")

    def _index(self, name: str) -> tuple[str, int]:
        for i, e in enumerate(self.tasks):
            if e.name == name:
                return "task", i
        for i, e in enumerate(self.constraints):
            if e.name == name:
                return "constraint", i
        raise WBCConfigError(name, f"is not registered; the stack has {', '.join(self.names)}")
