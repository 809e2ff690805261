"""Trapezoidal integration of the coordinates: ``x_{k+1} = x_k + dt (u_k + u_{k+1}) / 2``."""

from __future__ import annotations

from quadwbc.trajopt.ocp_context import OCPContext
from quadwbc.trajopt.ocp_contribution import Constraint, ConstraintRows


class Integration(Constraint):
    """Coordinates and their derivatives agree over every interval."""

    name = "integration"

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """``x_{k+1} − x_k − dt (u_k + u_{k+1}) / 2 = 0`` for ``k < N``."""
        x, u, dt = ctx.x, ctx.u, ctx.param("dt")
        return [
            ConstraintRows.equal(f"integration[{k}]", x[k + 1] - x[k] - dt * (u[k] + u[k + 1]) / 2)
            for k in range(ctx.n_intervals)
        ]
