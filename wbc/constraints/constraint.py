"""Base classes of QP constraints: equalities ``A x = b`` and inequalities ``l <= C x <= u``."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.options import INF
from quadwbc.wbc.layout import VariableLayout

__all__ = ["INF", "Constraint", "EqualityConstraint", "InequalityConstraint"]


class Constraint(ABC):  # noqa: B024 (abstract through its two kinds)
    """Rows of the QP that must hold, registered by name in a :class:`wbc.Stack`.

    Attributes:
        dim: Number of rows.
        soft_in_fallback: Whether the relaxed fallback QP puts slacks on these rows.
    """

    soft_in_fallback: bool = True

    def __init__(self, dim: int):
        self.dim = dim

    def reset(self) -> None:  # noqa: B027
        """Forget any state of a previous run (default: nothing)."""


class EqualityConstraint(Constraint):
    """Rows ``A x = b``."""

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray) -> None:  # noqa: B027
        """Write the constant part (default: nothing)."""

    @abstractmethod
    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Write the rows of this tick."""


class InequalityConstraint(Constraint):
    """Rows ``l <= C x <= u``."""

    def setup(self, layout: VariableLayout, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:  # noqa: B027
        """Write the constant part (default: nothing)."""

    @abstractmethod
    def update(self, ctx: TickContext, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Write the rows and bounds of this tick."""

    def fallback_bounds(self, l: np.ndarray, u: np.ndarray) -> None:  # noqa: B027
        """Loosen hard rows' bounds in place for the relaxed fallback QP (default: keep)."""
