"""Joint posture tracking (low weight: resolves the legs' null space)."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.posture import posture_rows
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.tasks.task import Task


class PostureTask(Task):
    """Rows ``v̇_j = a_ref_j + kp (q_ref_j - q_j) + kd (v_ref_j - v_j)`` for every joint.

    Row weights 1 (times the registration's weight). Error: ``|q_ref_j − q_j|`` [rad].

    Args:
        nj: Number of joints.
        kp, kd: Joint PD gains (1/s², 1/s).
    """

    diagonal = True

    def __init__(self, nj: int, kp: float, kd: float):
        super().__init__(nj)
        self.kp, self.kd = kp, kd

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Identity on the joint accelerations."""
        A[:, 6:layout.nv] = np.eye(self.dim)
        w[:] = 1.0

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Desired joint accelerations of this tick."""
        s, ref = ctx.state, ctx.ref
        self.errors[0] = posture_rows(s.q, s.v, ref.q, ref.v, ref.a, self.kp, self.kd, b)
