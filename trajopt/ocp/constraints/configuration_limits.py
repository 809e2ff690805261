"""Joint position and velocity limits (variable bounds)."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.context import OCPContext


class ConfigurationLimits(Constraint):
    """``q_min ≤ q_j ≤ q_max`` and ``|q̇_j| ≤ v_max`` (the robot's documented limits).

    Both are variable bounds at every knot; the base attitude has its own family
    (:class:`~trajopt.ocp.constraints.tilt_limits.TiltLimits`).
    """

    name = "configuration_limits"

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """No rows: only bounds."""
        return []

    def bounds(self, ctx: OCPContext, lbw: np.ndarray, ubw: np.ndarray) -> None:
        """Set the joint position and velocity bounds at every knot."""
        robot = ctx.robot
        for k in range(ctx.var.n_knots):
            sx, su = ctx.var.index("x", k), ctx.var.index("u", k)
            lbw[sx.start + 6:sx.stop] = np.maximum(lbw[sx.start + 6:sx.stop], robot.q_min)
            ubw[sx.start + 6:sx.stop] = np.minimum(ubw[sx.start + 6:sx.stop], robot.q_max)
            lbw[su.start + 6:su.stop] = -robot.v_max
            ubw[su.start + 6:su.stop] = robot.v_max
