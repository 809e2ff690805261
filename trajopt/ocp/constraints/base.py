"""The contract of a constraint family: rows ``lower <= expr <= upper`` and variable bounds.

A :class:`Constraint` returns :class:`ConstraintRows` and may tighten the
decision-variable bounds; :class:`trajopt.ocp.problem.OCPProblem` stacks the rows of the
families the problem builder registers, in registration order. Adding a constraint is
one file here plus one line in the builder.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.term_context import TermContext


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
    """A family of constraints of the problem (rows and/or variable bounds)."""

    name = "constraint"

    @abstractmethod
    def rows(self, ctx: TermContext) -> list[ConstraintRows]:
        """The constraint rows of this family."""

    def bounds(self, ctx: TermContext, lbw: np.ndarray, ubw: np.ndarray) -> None:  # noqa: B027
        """Tighten the variable bounds in place (default: nothing)."""
