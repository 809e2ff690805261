"""Trapezoidal integration of the coordinates: ``x_{k+1} = x_k + dt (u_k + u_{k+1}) / 2``."""

from __future__ import annotations

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.constraints.trapezoid import trapezoidal_defect
from quadwbc.trajopt.ocp.term_context import TermContext


class Integration(Constraint):
    """Coordinates and their derivatives agree over every interval."""

    name = "integration"

    def rows(self, ctx: TermContext) -> list[ConstraintRows]:
        """``x_{k+1} − x_k − dt (u_k + u_{k+1}) / 2 = 0`` for ``k < N``."""
        x, u, dt = ctx.x, ctx.u, ctx.param("dt")
        return [
            ConstraintRows.equal(f"integration[{k}]",
                                 trapezoidal_defect(x[k], x[k + 1], u[k], u[k + 1], dt))
            for k in range(ctx.n_intervals)
        ]
