"""Base position and orientation tracking: an SE(3) PD law plus feed-forward."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbc._fast import cross
from wbc.context import TickContext
from wbc.layout import VariableLayout
from wbc.task import Task


def _quat_to_rot(quat_xyzw: np.ndarray) -> np.ndarray:
    return pin.Quaternion(quat_xyzw).matrix()


class BaseTask(Task):
    """Track the base pose of the reference (6 rows on ``v̇_base``).

    With ``R`` the base orientation, ``ν = (v_b, ω_b)`` the base twist in the base
    frame (Pinocchio's free-flyer ``v``), the classical world accelerations are
    ``p̈ = R (v̇_b + ω_b × v_b)`` and ``ω̇_world = R ω̇_b``. The desired ones are::

        p̈_des = p̈_ref + kp (p_ref - p) + kd (ṗ_ref - ṗ)
        ω̇_des = ω̇_ref + kp log3(R_ref Rᵀ) + kd (ω_ref - ω)        (world frame)

    so the rows are ``v̇_b = Rᵀ p̈_des - ω_b × v_b`` and ``ω̇_b = Rᵀ ω̇_des``. The
    reference ``v``/``a`` are Pinocchio velocities/derivatives (base frame).
    """

    name = "base"

    def __init__(self, kp_lin: float, kd_lin: float, kp_ang: float, kd_ang: float,
                 w_lin: float, w_ang: float):
        super().__init__(6)
        self.kp_lin, self.kd_lin, self.kp_ang, self.kd_ang = kp_lin, kd_lin, kp_ang, kd_ang
        self.w_lin, self.w_ang = w_lin, w_ang
        self.position_error = 0.0
        self.orientation_error = 0.0

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Identity on the six base accelerations."""
        A[:, :6] = np.eye(6)
        w[:3] = self.w_lin
        w[3:] = self.w_ang

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Desired base accelerations of this tick (see class docstring)."""
        s, ref = ctx.state, ctx.ref
        R = s.R_base
        v_b, w_b = s.v[:3], s.v[3:6]
        R_ref = _quat_to_rot(ref.q[3:7])
        vr_b, wr_b = ref.v[:3], ref.v[3:6]
        ar_b, alr_b = ref.a[:3], ref.a[3:6]
        e_p = ref.q[:3] - s.p_base
        e_R = pin.log3(R_ref @ R.T)
        a_ref_world = R_ref @ (ar_b + cross(wr_b, vr_b))
        a_des = a_ref_world + self.kp_lin * e_p + self.kd_lin * (R_ref @ vr_b - R @ v_b)
        al_des = R_ref @ alr_b + self.kp_ang * e_R + self.kd_ang * (R_ref @ wr_b - R @ w_b)
        b[:3] = R.T @ a_des - cross(w_b, v_b)
        b[3:] = R.T @ al_des
        self.position_error = float(np.linalg.norm(e_p))
        self.orientation_error = float(np.linalg.norm(e_R))
        self.error = self.position_error + self.orientation_error
