"""Loop closures in the QP: closure acceleration rows and passive joints.

For a robot with ``loop_closures`` (the five-bar paper's legs) the decision vector
gains the closure forces ``λ`` (``VariableLayout.closure``) and the equations of
motion read

    ``M v̇ + h = Sᵀ τ + Σ_i J_iᵀ f_i + J_cᵀ λ``

with ``S`` selecting the actuated joints. The objects here contribute

* :class:`LoopClosureConstraint`: ``J_c v̇ = −J̇_c v − 2ω J_c v − ω² φ`` (Baumgarte),
* :class:`PassiveJointTorque`: ``M_p v̇ + h_p − J_{f,p}ᵀ f − J_{c,p}ᵀ λ = 0`` (the
  RNEA torque of each passive joint is zero).

The six base rows with ``−J_{c,b}ᵀ λ`` are :class:`FloatingBaseDynamics`, the limits
on the actuated joints :class:`TorqueLimits` with ``joints_v`` (both write the rows of
the equations of motion through :func:`wbc.kernels.eom_rows`).
``φ``, ``J_c`` and ``J̇_c v`` come from :class:`wbc.closure_terms.ClosureTerms` through
:class:`wbc.robot_state.RobotState` (``phi_c``, ``J_c``, ``dJv_c``).
"""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.constraints.constraint import EqualityConstraint
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.kernels.dynamics import eom_rows


class LoopClosureConstraint(EqualityConstraint):
    """``J_c v̇ = −J̇_c v − 2ω J_c v − ω² φ`` (one row per closure axis).

    The closure's acceleration is driven to the critically damped Baumgarte law
    ``φ̈ + 2ω φ̇ + ω² φ = 0``, so a residual gap or gap velocity in the measured state
    decays instead of being held. Kept hard in the fallback QP (with the
    passive-torque and floating-base rows it is the constrained forward dynamics,
    always solvable for ``f = 0``).

    Args:
        dim: Number of closure rows (``wbc.closure_terms.ClosureTerms.size``).
        omega: Baumgarte rate ω [rad/s], finite and >= 0.
    """

    soft_in_fallback = False

    def __init__(self, dim: int, omega: float):
        if not (np.isfinite(omega) and omega >= 0):
            raise WBCConfigError("closure_omega", f"must be a finite number >= 0, got {omega!r}")
        super().__init__(dim)
        self.omega = float(omega)

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """``A[:, v̇] = J_c``, ``b = −J̇_c v − 2ω J_c v − ω² φ``."""
        s, w = ctx.state, self.omega
        dv = ctx.layout.dv
        A[:, dv] = s.J_c
        np.dot(s.J_c, s.v, out=b)
        b *= -2.0 * w
        b -= s.dJv_c
        b -= (w * w) * s.phi_c


class PassiveJointTorque(EqualityConstraint):
    """``M_p v̇ + h_p − J_{f,p}ᵀ f − J_{c,p}ᵀ λ = 0``: no torque on a passive joint.

    Args:
        passive_v: Velocity indices of the passive joints.
    """

    soft_in_fallback = False

    def __init__(self, passive_v: np.ndarray):
        self.rows = np.asarray(passive_v, int).copy()
        super().__init__(len(self.rows))

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Copy the passive rows of the equations of motion."""
        s = ctx.state
        eom_rows(s.M, s.J_stack, s.J_c, s.h, self.rows, A, b)
