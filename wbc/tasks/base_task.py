"""Base position and orientation tracking: an SE(3) PD law plus feed-forward."""

from __future__ import annotations

import math

import numpy as np

from wbc import _kernels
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
    horizontal part of the position error fed to the PD is clipped to
    ``max_position_error`` [m] (the height error is not), and the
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
                 max_horizontal_acceleration: float = math.inf, line_weight: float = 0.1):
        super().__init__(6)
        self.max_position_error = max_position_error
        self.max_horizontal_acceleration = max_horizontal_acceleration
        self.kp_lin, self.kd_lin, self.kp_ang, self.kd_ang = kp_lin, kd_lin, kp_ang, kd_ang
        self.w_lin, self.w_ang = w_lin, w_ang
        self.position_error = 0.0
        self.orientation_error = 0.0
        self._gains = np.array([kp_lin, kd_lin, kp_ang, kd_ang, max_position_error,
                                max_horizontal_acceleration], float)
        self._errors = np.zeros(2)
        self.line_weight = line_weight

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Identity on the six base accelerations."""
        A[:, :6] = np.eye(6)
        w[:3] = self.w_lin
        w[3:] = self.w_ang

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Desired base accelerations of this tick (see class docstring)."""
        s, ref = ctx.state, ctx.ref
        _kernels.base_task(s.R_base, s.v, s.p_base, ref.q, ref.v, ref.a, self._gains, b,
                           self._errors)
        if self.line_weight < 1.0 and ctx.activation is not None:
            self._attitude_weights(ctx, w)
        self.position_error = float(self._errors[0])
        self.orientation_error = float(self._errors[1])
        self.error = self.position_error + self.orientation_error

    def _attitude_weights(self, ctx: TickContext, w: np.ndarray) -> None:
        """Weight the roll and pitch rows by how far the stance feet can make them.

        Vertical foot forces make a roll moment only as far as the stance feet are
        spread sideways, a pitch moment as far as they are spread fore and aft. With
        ``a_i`` the blended activations and ``σ²`` the activation-weighted variance of
        the stance feet's base-frame x (y) coordinates, relative to that of all four
        reference footholds, the pitch (roll) weight is
        ``w_ang · clip(σ²_rel / 0.25, line_weight, 1)``: full on four, three or two
        diagonal feet, ``line_weight`` on a line of two feet along the body (pace: roll)
        or across it (bound: pitch). There the attitude about the line can only be
        bought with friction force, which the horizontal motion needs (the centre of
        mass must keep its place relative to the line); the attitude is corrected on
        the next four-foot support.
        """
        a = ctx.activation
        s = float(a.sum())
        if s <= 1e-9:
            w[0:2] = self.w_lin
            return
        R = ctx.state.R_base
        p = ctx.state.p_feet[:, :2] @ R[:2, :2]
        pr = ctx.ref.p_feet[:, :2] @ R[:2, :2]
        mean = a @ p / s
        var = a @ (p - mean) ** 2 / s
        var_ref = np.maximum(((pr - pr.mean(axis=0)) ** 2).mean(axis=0), 1e-12)
        rel = var / var_ref
        w[0] = self.w_lin * min(1.0, max(self.line_weight, rel[0] / 0.25))
        w[1] = self.w_lin * min(1.0, max(self.line_weight, rel[1] / 0.25))
