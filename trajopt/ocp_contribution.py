"""The two-method contract of costs and constraints (pink-like contributions).

A :class:`Constraint` returns :class:`ConstraintRows` ``lower <= expr <= upper`` and may
tighten the decision-variable bounds; a :class:`Cost` returns one scalar expression.
:class:`trajopt.ocp_problem.OCPProblem` stacks them; adding a term is one small file.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp_context import OCPContext


@dataclass(frozen=True)
class ConstraintRows:
    """``lower <= expr <= upper`` (numeric bounds; parameters go inside ``expr``)."""

    name: str
    expr: ca.SX
    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def equal(cls, name: str, expr) -> ConstraintRows:
        """``expr = 0``."""
        n = expr.numel()
        return cls(name, ca.vec(expr), np.zeros(n), np.zeros(n))

    @classmethod
    def positive(cls, name: str, expr) -> ConstraintRows:
        """``expr >= 0``."""
        n = expr.numel()
        return cls(name, ca.vec(expr), np.zeros(n), np.full(n, np.inf))


class Constraint(ABC):
    """A family of constraints of the problem."""

    name = "constraint"

    @abstractmethod
    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """The constraint rows of this family."""

    def bounds(self, ctx: OCPContext, lbw: np.ndarray, ubw: np.ndarray) -> None:  # noqa: B027
        """Tighten the variable bounds in place (default: nothing)."""


class Cost(ABC):
    """A weighted term of the objective.

    Args:
        weight: Multiplier of :meth:`value`.
    """

    name = "cost"

    def __init__(self, weight: float):
        self.weight = float(weight)

    @abstractmethod
    def value(self, ctx: OCPContext) -> ca.SX:
        """The unweighted scalar expression."""
