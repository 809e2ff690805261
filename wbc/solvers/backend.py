"""The small interface every QP backend implements."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from quadwbc.wbc.problem import Problem


@dataclass(frozen=True)
class QPSolution:
    """Outcome of one solve.

    Attributes:
        found: Whether the backend reports an optimal, finite solution.
        x: Primal solution ``(n,)`` (NaN-free only when ``found``).
        status: Backend status string.
        iterations: Iterations used (0 when the backend does not say).
        solve_time: Wall time of the backend call [s] (update + solve).
        primal_residual: Largest constraint violation of ``x`` (∞-norm).
        n_active: Number of inequality rows with a nonzero multiplier (-1: unknown).
        cold_retry: Whether a failed warm-started solve was redone cold.
    """

    found: bool
    x: np.ndarray
    status: str
    iterations: int
    solve_time: float
    primal_residual: float = float("inf")
    n_active: int = -1
    cold_retry: bool = False


class QPBackend(ABC):
    """Solve :class:`Problem` instances; may keep state between calls (warm start).

    Attributes:
        name: Backend name, as accepted by :func:`wbc.solvers.make_backend`.
    """

    name: str = "backend"

    @abstractmethod
    def solve(self, problem: Problem) -> QPSolution:
        """Solve ``problem`` (same dimensions every call for stateful backends)."""

    def reset(self) -> None:  # noqa: B027
        """Forget any warm-start state (default: nothing to forget)."""
