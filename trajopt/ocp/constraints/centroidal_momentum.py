"""Centroidal momentum of the whole body: the coupling to the full kinematics."""

from __future__ import annotations

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.context import OCPContext


class CentroidalMomentum(Constraint):
    """The momentum variable equals the momentum of the multibody motion.

    ``h_k = A_G(q_k) v_k / m`` (Pinocchio's ``computeCentroidalMomentum``, generated
    symbolically), at knots ``0..N−1`` (at knot N it holds by periodicity).
    """

    name = "centroidal_momentum"

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """``h_k − h_G(q_k, v_k) / m = 0``."""
        return [ConstraintRows.equal(f"momentum[{k}]", ctx.var.h[k] - ctx.hg[k])
                for k in range(ctx.n_intervals)]
