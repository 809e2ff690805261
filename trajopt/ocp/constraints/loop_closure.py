"""Closed kinematic chains: loops closed at every knot, no torque at passive joints."""

from __future__ import annotations

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.context import OCPContext


class LoopClosure(Constraint):
    """``φ(q_k) = 0`` at knots ``0..N−1`` and ``τ_k,passive = 0`` at intervals ``k < N``.

    Knot ``N`` is knot 0 moved rigidly by the stride (periodicity), on which ``φ`` is
    invariant, so it is closed too.
    """

    name = "loop_closure"

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """``n_c`` closure rows per knot, one passive-torque row per passive joint."""
        cm = ctx.closure
        out = [ConstraintRows.equal(f"closure[{k}]", cm.phi(ctx.q[k]))
               for k in range(ctx.n_intervals)]
        out += [ConstraintRows.equal(f"passive_torque[{k}]", ctx.tau(k)[cm.passive.tolist()])
                for k in range(ctx.n_intervals)]
        return out
