"""Joint position and velocity limits, and a bounded base attitude."""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.ocp_context import OCPContext
from quadwbc.trajopt.ocp_contribution import Constraint, ConstraintRows


class ConfigurationLimits(Constraint):
    """``q_min ≤ q_j ≤ q_max``, ``|q̇_j| ≤ v_max`` and ``|roll|, |pitch| ≤ max_tilt``.

    All are variable bounds (the robot's documented limits). The tilt bound keeps the
    roll-pitch-yaw chart away from its singularity at ``|pitch| = π/2``.

    Args:
        max_tilt: Largest base roll and pitch [rad].
    """

    name = "configuration_limits"

    def __init__(self, max_tilt: float = 0.6):
        self.max_tilt = float(max_tilt)

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """No rows: only bounds."""
        return []

    def bounds(self, ctx: OCPContext, lbw: np.ndarray, ubw: np.ndarray) -> None:
        """Set the joint and attitude bounds at every knot."""
        robot = ctx.robot
        for k in range(ctx.var.n_knots):
            sx, su = ctx.var.index("x", k), ctx.var.index("u", k)
            lbw[sx.start + 6:sx.stop] = np.maximum(lbw[sx.start + 6:sx.stop], robot.q_min)
            ubw[sx.start + 6:sx.stop] = np.minimum(ubw[sx.start + 6:sx.stop], robot.q_max)
            lbw[sx.start + 3:sx.start + 5] = -self.max_tilt
            ubw[sx.start + 3:sx.start + 5] = self.max_tilt
            lbw[su.start + 6:su.stop] = -robot.v_max
            ubw[su.start + 6:su.stop] = robot.v_max
