"""Periodicity: the last knot equals the first advanced by one stride."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.term_context import TermContext


class Periodicity(Constraint):
    """``knot N = G(knot 0)`` with ``G`` the planar stride ``(dx, dy, dyaw)``.

    Knot N carries no variables: :class:`~trajopt.ocp.context.OCPContext` writes it as
    ``x_N = x_0 + (dx, dy, 0, 0, 0, dyaw, 0…)``, ``u_N = (Rz u_0,lin, u_0,rest)``,
    ``h_N = Rz h_0``, ``f_N = Rz f_0`` (``Rz`` the rotation by ``dyaw``), so the motion
    is periodic to machine precision and no duplicated (singular) rows are needed.
    This family fixes the planar gauge: the first base pose is the origin of ``G``
    (``x = y = yaw = 0`` at knot 0), which is :class:`trajopt.Reference`'s periodic
    extension (rotation about the first base position, then the translation).
    """

    name = "periodicity"

    def rows(self, ctx: TermContext) -> list[ConstraintRows]:
        """No rows (periodicity is built into the knot-N expressions)."""
        return []

    def bounds(self, ctx: TermContext, lbw: np.ndarray, ubw: np.ndarray) -> None:
        """Fix the planar gauge: ``x = y = yaw = 0`` at knot 0."""
        s = ctx.var.index("x", 0)
        for j in (0, 1, 5):
            lbw[s.start + j] = ubw[s.start + j] = 0.0
