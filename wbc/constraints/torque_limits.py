"""Joint torque limits through the joint rows of the equations of motion."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.constraints.constraint import InequalityConstraint
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.errors import WBCConfigError
from quadwbc.wbc.kernels.dynamics import torque_rows


class TorqueLimits(InequalityConstraint):
    """``−τ_max <= M_a v̇ + h_a − Σ_i J_{i,a}ᵀ f_i − J_{c,a}ᵀ λ <= τ_max`` (one row per joint).

    ``M_a``, ``h_a`` are the rows of ``M`` and ``h`` of the limited joints, ``J_{i,a}``
    (``J_{c,a}``) the same columns of the foot (closure) Jacobians: the torque RNEA
    returns for this solution (minus the closure forces' share,
    :meth:`wbc.torques.InverseDynamics.compute` with ``closure_forces``).

    Args:
        tau_max: Torque limits [N·m], one per limited joint.
        joints_v: Velocity indices of the limited joints (default: every joint,
            ``6 … 6 + len(tau_max) − 1``); for a closed chain, the actuated ones.
    """

    def __init__(self, tau_max: np.ndarray, joints_v: np.ndarray | None = None):
        self.tau_max = np.asarray(tau_max, float).copy()
        self.rows = (6 + np.arange(len(self.tau_max)) if joints_v is None
                     else np.asarray(joints_v, int).copy())
        if self.tau_max.shape != self.rows.shape:
            raise WBCConfigError("tau_max", f"needs {len(self.rows)} actuated limits, got "
                                 f"{self.tau_max.shape}")
        super().__init__(len(self.rows))

    def update(self, ctx: TickContext, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Copy the joint rows and shift the bounds by ``h_a``."""
        s = ctx.state
        torque_rows(s.M, s.J_stack, s.J_c, s.h, self.rows, self.tau_max, C, l, u)
