"""Loop closures in the QP: closure acceleration rows, closure forces, passive joints.

For a robot with ``loop_closures`` (seed 001's five-bar legs) the decision vector
gains the closure forces ``λ`` (``VariableLayout.closure``) and the equations of
motion read

    ``M v̇ + h = Sᵀ τ + Σ_i J_iᵀ f_i + J_cᵀ λ``

with ``S`` selecting the actuated joints. The objects here contribute

* :class:`LoopClosureConstraint`: ``J_c v̇ = −J̇_c v − 2ω J_c v − ω² φ`` (Baumgarte),
* :class:`ClosedChainFloatingBase`: the six base rows with ``−J_{c,b}ᵀ λ``,
* :class:`PassiveJointTorque`: ``M_p v̇ + h_p − J_{f,p}ᵀ f − J_{c,p}ᵀ λ = 0`` (the
  RNEA torque of each passive joint is zero),
* :class:`ActuatedTorqueLimits`: ``|M_a v̇ + h_a − J_{f,a}ᵀ f − J_{c,a}ᵀ λ| <= τ_max``
  on the actuated joints only.

``φ``, ``J_c`` and ``J̇_c v`` come from ``models.closure.ClosureKinematics`` through
:class:`wbc.robot_state.RobotState` (``phi_c``, ``J_c``, ``dJv_c``).
"""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.constraint import EqualityConstraint, InequalityConstraint
from quadwbc.wbc.constraints.floating_base import FloatingBaseDynamics
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.errors import WBCConfigError


class LoopClosureConstraint(EqualityConstraint):
    """``J_c v̇ = −J̇_c v − 2ω J_c v − ω² φ`` (one row per closure axis).

    The closure's acceleration is driven to the critically damped Baumgarte law
    ``φ̈ + 2ω φ̇ + ω² φ = 0``, so a residual gap or gap velocity in the measured state
    decays instead of being held. Kept hard in the fallback QP (with the
    passive-torque and floating-base rows it is the constrained forward dynamics,
    always solvable for ``f = 0``).

    Args:
        dim: Number of closure rows (``ClosureKinematics.size``).
        omega: Baumgarte rate ω [rad/s], finite and >= 0.
    """

    name = "loop_closure"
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


class ClosedChainFloatingBase(FloatingBaseDynamics):
    """:class:`FloatingBaseDynamics` plus the closure forces: ``… − J_{c,b}ᵀ λ``."""

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Tree rows, then the ``λ`` columns."""
        super().update(ctx, A, b)
        A[:, ctx.layout.closure] = -ctx.state.J_c[:, :6].T


@numba.njit(cache=True, nogil=True, fastmath=False)
def _rows_kernel(M: np.ndarray, J_f: np.ndarray, J_c: np.ndarray, h: np.ndarray,
                 rows: np.ndarray, A: np.ndarray, rhs: np.ndarray) -> None:
    nv, nf, nc = M.shape[0], J_f.shape[0], J_c.shape[0]
    for k in range(rows.shape[0]):
        r = rows[k]
        for c in range(nv):
            A[k, c] = M[r, c]
        for c in range(nf):
            A[k, nv + c] = -J_f[c, r]
        for c in range(nc):
            A[k, nv + nf + c] = -J_c[c, r]
        rhs[k] = -h[r]


def _dynamics_rows(ctx: TickContext, rows: np.ndarray, A: np.ndarray, rhs: np.ndarray) -> None:
    """Rows ``rows`` of ``[M, −J_fᵀ, −J_cᵀ]`` into ``A`` and ``−h`` into ``rhs``.

    (Columns in the layout's order ``[v̇, f, λ]``, as ``VariableLayout`` places them.)
    """
    s = ctx.state
    _rows_kernel(s.M, s.J_stack, s.J_c, s.h, rows, A, rhs)


class PassiveJointTorque(EqualityConstraint):
    """``M_p v̇ + h_p − J_{f,p}ᵀ f − J_{c,p}ᵀ λ = 0``: no torque on a passive joint.

    Args:
        passive_v: Velocity indices of the passive joints.
    """

    name = "passive_torque"
    soft_in_fallback = False

    def __init__(self, passive_v: np.ndarray):
        self.rows = np.asarray(passive_v, int).copy()
        super().__init__(len(self.rows))

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray) -> None:
        """Copy the passive rows of the equations of motion."""
        _dynamics_rows(ctx, self.rows, A, b)


class ActuatedTorqueLimits(InequalityConstraint):
    """``−τ_max <= M_a v̇ + h_a − J_{f,a}ᵀ f − J_{c,a}ᵀ λ <= τ_max`` (actuated joints).

    The torque RNEA returns for this solution minus the closure forces' share
    (:meth:`wbc.torques.InverseDynamics.compute` with ``closure_forces``).

    Args:
        actuated_v: Velocity indices of the actuated joints.
        tau_max: Their torque limits [N·m], same length.
    """

    name = "torque_limits"

    def __init__(self, actuated_v: np.ndarray, tau_max: np.ndarray):
        self.rows = np.asarray(actuated_v, int).copy()
        self.tau_max = np.asarray(tau_max, float).copy()
        if self.tau_max.shape != self.rows.shape:
            raise WBCConfigError("tau_max", f"needs {len(self.rows)} actuated limits, got "
                                 f"{self.tau_max.shape}")
        super().__init__(len(self.rows))

    def update(self, ctx: TickContext, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Copy the actuated rows and shift the bounds by ``h_a``."""
        _dynamics_rows(ctx, self.rows, C, l)  # l = -h_a
        np.add(l, self.tau_max, out=u)
        np.subtract(l, self.tau_max, out=l)
