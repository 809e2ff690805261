"""Names of the whole-body controller's per-tick diagnostics, from its stack.

``diagnostic_names(stack)`` = :data:`SOLVER_KEYS`, then each task's error norms in
registration order (``err_<name>_<error>``, see :class:`wbc.Task`), then
:data:`OUTPUT_KEYS` (the base wrench residual, the solved foot forces and the stance
activations). :data:`DIAGNOSTIC_KEYS` is that tuple for :func:`wbc.default_stack`.
"""

from __future__ import annotations

from quadwbc.models import LEG_NAMES
from quadwbc.wbc.stack import Stack, task_error_names

#: Outcome of the tick and of the QP, and the fallback counters.
SOLVER_KEYS: tuple[str, ...] = (
    "qp_status", "qp_iterations", "qp_cold_retries", "qp_solve_time_us", "tick_time_us",
    "qp_violation", "active_constraints", "fallback_count", "relaxed_count", "held_count",
)

#: What the solution did: base wrench residual [N, N·m], foot forces [N], activations.
OUTPUT_KEYS: tuple[str, ...] = (
    "base_wrench_residual",
    *(f"f_{leg}_{c}" for leg in LEG_NAMES for c in "xyz"),
    *(f"activation_{leg}" for leg in LEG_NAMES),
)


def diagnostic_names(stack: Stack) -> tuple[str, ...]:
    """The diagnostics of a controller solving ``stack``, in order."""
    errors = tuple(n for e in stack.tasks for n in task_error_names(e.name, e.task.error_names))
    return SOLVER_KEYS + errors + OUTPUT_KEYS


#: The diagnostics of the default stack.
DIAGNOSTIC_KEYS: tuple[str, ...] = (
    SOLVER_KEYS
    + ("err_base_position", "err_base_orientation", "err_swing", "err_posture")
    + OUTPUT_KEYS
)
