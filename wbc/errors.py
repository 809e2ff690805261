"""Exceptions of the ``wbc`` package: one root, each carrying what explains it."""

from __future__ import annotations

from typing import Any


class WBCError(Exception):
    """Root of every error raised by ``wbc``."""


class WBCConfigError(WBCError):
    """An invalid controller configuration or an input the controller cannot run with.

    Attributes:
        field: The offending field or input.
        reason: What was wrong and what is allowed.
    """

    def __init__(self, field: str, reason: str):
        self.field = field
        self.reason = reason
        super().__init__(f"wbc: {field}: {reason}")


class UnknownSolver(WBCError):
    """A QP backend name that is not available.

    Attributes:
        name: The requested name.
        available: The names that can be used.
    """

    def __init__(self, name: str, available: tuple[str, ...]):
        self.name = name
        self.available = tuple(available)
        super().__init__(f"wbc: unknown QP solver {name!r}; available: {', '.join(self.available)}")


class QPInfeasible(WBCError):
    """A QP the backend could not solve (infeasible, not converged or non-finite).

    Attributes:
        problem: The :class:`wbc.Problem` that failed (a copy, safe to keep).
        status: The backend's status string.
    """

    def __init__(self, problem: Any, status: str):
        self.problem = problem
        self.status = status
        super().__init__(
            f"wbc: QP not solved (status {status}; {problem.n} variables, "
            f"{problem.n_eq} equalities, {problem.n_in} inequalities)"
        )


class MissingGroundTruth(WBCError):
    """The readings carry no ground-truth state and no estimator is configured."""

    def __init__(self):
        super().__init__(
            "wbc: SensorReadings.ground_truth is None; the controller needs the true state "
            "or an estimator (estimator=, wbc.estimation) - run it with a simulator that "
            "passes ground truth"
        )
