"""Cost of the single-rigid-body problem: level body at height, footholds near nominal."""

from __future__ import annotations

import casadi as ca

from quadwbc.trajopt.ocp.coordinates import rotation_rpy
from quadwbc.trajopt.ocp.costs.base import Cost
from quadwbc.trajopt.ocp.costs.posture import base_deviation
from quadwbc.trajopt.ocp.rigid_body_context import RigidBodyContext


class BodyPosture(Cost):
    """``1/T Σ dt (roll² + pitch² + ((c_z − h_c)/h_c)²)`` plus footholds near nominal."""

    def value(self, ctx: RigidBodyContext) -> ca.SX:
        """Mean squared attitude/height deviation and foothold offset (in leg lengths)."""
        h = ctx.param("height") + (ctx.com_height - ctx.robot.q_nominal[2])
        total = 0
        for k in range(ctx.n_intervals):
            x = ctx.x[k]
            total += base_deviation(x, h)
            R = rotation_rpy(x[3:6])
            for i in range(4):
                p = ctx.foothold(k, i)
                if p is not None:
                    rel = R.T @ (p - x[:3]) - ca.DM(ctx.feet_nominal[i])
                    total += 0.1 * ca.sumsqr(rel[:2]) / ctx.leg_length ** 2
        return total / ctx.n_intervals
