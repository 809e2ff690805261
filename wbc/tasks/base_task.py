"""Base position and orientation tracking: an SE(3) PD law plus feed-forward."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from wbc._fast import cross
from wbc.context import TickContext
from wbc.layout import VariableLayout
from wbc.task import Task


class BaseTask(Task):
    """Track the base pose of the reference (6 rows on ``v̇_base``).

    With ``R`` the base orientation, ``ν = (v_b, ω_b)`` the base twist in the base
    frame (Pinocchio's free-flyer ``v``), the classical world accelerations are
    ``p̈ = R (v̇_b + ω_b × v_b)`` and ``ω̇_world = R ω̇_b``. The desired ones are::

        p̈_des = p̈_ref + kp (p_ref - p) + kd (ṗ_ref - ṗ)
        ω̇_des = ω̇_ref + kp log3(R_ref Rᵀ) + kd (ω_ref - ω)        (world frame)

    so the rows are ``v̇_b = Rᵀ p̈_des - ω_b × v_b`` and ``ω̇_b = Rᵀ ω̇_des``. The
    position error fed to the PD is clipped to ``max_position_error`` [m], and the
    horizontal part of ``p̈_des`` to ``max_horizontal_acceleration`` [m/s²] — what
    friction can deliver (``μ g``). Without that clip a large error after a push asks
    for tens of m/s² sideways, and the least-squares compromise with the height and
    attitude rows is to let the body fall. The
    reference ``v``/``a`` are Pinocchio velocities/derivatives (base frame).
    """

    name = "base"
    diagonal = True

    def __init__(self, kp_lin: float, kd_lin: float, kp_ang: float, kd_ang: float,
                 w_lin: float, w_ang: float, max_position_error: float = math.inf,
                 max_horizontal_acceleration: float = math.inf):
        super().__init__(6)
        self.max_position_error = max_position_error
        self.max_horizontal_acceleration = max_horizontal_acceleration
        self.kp_lin, self.kd_lin, self.kp_ang, self.kd_ang = kp_lin, kd_lin, kp_ang, kd_ang
        self.w_lin, self.w_ang = w_lin, w_ang
        self.position_error = 0.0
        self.orientation_error = 0.0
        self._kp = np.array([kp_lin, kp_ang])
        self._kd = np.array([kd_lin, kd_ang])
        self._err = np.zeros((3, 2))

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Identity on the six base accelerations."""
        A[:, :6] = np.eye(6)
        w[:3] = self.w_lin
        w[3:] = self.w_ang

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Desired base accelerations of this tick (see class docstring).

        Linear and angular parts are handled together as the two columns of a
        ``(3, 2)`` array (one numpy call per operation instead of two).
        """
        s, ref = ctx.state, ctx.ref
        R = s.R_base
        R_ref = pin.Quaternion(ref.q[3:7]).matrix()
        V = R @ s.v[:6].reshape(2, 3).T  # world [ṗ, ω]
        V_ref = R_ref @ ref.v[:6].reshape(2, 3).T
        acc_ref_b = ref.a[:6].reshape(2, 3).T.copy()
        acc_ref_b[:, 0] += cross(ref.v[3:6], ref.v[:3])
        err = self._err
        err[:, 0] = ref.q[:3] - s.p_base
        ep = err[:, 0]
        n_ep = math.sqrt(float(ep @ ep))
        self.position_error = n_ep
        if n_ep > self.max_position_error:
            ep *= self.max_position_error / n_ep
        err[:, 1] = pin.log3(R_ref @ R.T)
        a_des = R_ref @ acc_ref_b + self._kp * err + self._kd * (V_ref - V)
        ax, ay = a_des[0, 0], a_des[1, 0]
        a_h = math.hypot(ax, ay)
        if a_h > self.max_horizontal_acceleration:
            a_des[:2, 0] *= self.max_horizontal_acceleration / a_h
        out = R.T @ a_des
        out[:, 0] -= cross(s.v[3:6], s.v[:3])
        b.reshape(2, 3).T[:] = out
        eR = err[:, 1]
        self.orientation_error = math.sqrt(float(eR @ eR))
        self.error = self.position_error + self.orientation_error
