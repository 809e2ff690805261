"""Whole-body centroidal dynamics (Newton–Euler about the centre of mass)."""

from __future__ import annotations

import casadi as ca

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.constraints.contact_wrench import momentum_rate
from quadwbc.trajopt.ocp.constraints.trapezoid import trapezoidal_defect
from quadwbc.trajopt.ocp.context import OCPContext


class CentroidalDynamics(Constraint):
    """``m c̈ = Σ f_i + m g`` and ``L̇ = Σ (p_i − c) × f_i``, trapezoidal in time.

    In the scaled variables (``h = h_G / m``, ``f = F / (m g)``):
    ``h_{k+1} − h_k = dt/2 (ḣ_k + ḣ_{k+1})`` with
    ``ḣ = [g Σ f_i + g_vec ; g Σ (p_i − c) × f_i]``.
    """

    name = "centroidal_dynamics"

    def _rate(self, ctx: OCPContext, k: int) -> ca.SX:
        lin, ang = momentum_rate(ctx.scaled_forces(k), lambda i: ctx.feet[k][:, i], ctx.com[k],
                                 ctx.schedule.contact[k], ctx.g, ctx.robot.gravity, ctx.g)
        return ca.vertcat(lin, ang)

    def rows(self, ctx: OCPContext) -> list[ConstraintRows]:
        """``h_{k+1} − h_k − dt (ḣ_k + ḣ_{k+1}) / 2 = 0`` for ``k < N``."""
        dt = ctx.param("dt")
        rates = [self._rate(ctx, k) for k in range(ctx.n_intervals + 1)]
        h = ctx.h
        return [
            ConstraintRows.equal(f"centroidal[{k}]",
                                 trapezoidal_defect(h[k], h[k + 1], rates[k], rates[k + 1], dt))
            for k in range(ctx.n_intervals)
        ]
