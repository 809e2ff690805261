"""Base position and orientation tracking: an SE(3) PD law plus feed-forward."""

from __future__ import annotations

import math

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.base_pose import base_pose_targets, line_weights
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.tasks.task import Task, array_entry


class BasePoseTask(Task):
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
    attitude rows is to let the body fall. Across a line of two stance feet the
    horizontal position row is weighted down (``line_weight``, :meth:`_line_weights`).
    The reference ``v``/``a`` are Pinocchio velocities/derivatives (base frame).

    Row weights: 1 on the position rows (the registration's weight), ``orientation_weight``
    on the orientation rows. Errors: ``position`` ``|p_ref − p|`` [m] and ``orientation``
    ``|log3(R_ref Rᵀ)|`` [rad].

    Args:
        kp_lin, kd_lin: Position PD gains (1/s², 1/s).
        kp_ang, kd_ang: Orientation PD gains (1/s², 1/s).
        orientation_weight: Weight of the orientation rows relative to the position rows.
        max_position_error: Clip of the horizontal position error [m].
        max_horizontal_acceleration: Clip of the horizontal ``p̈_des`` [m/s²].
        line_weight: Floor of the horizontal position rows' weight on a line support.

    The arguments after ``kd_ang`` are keyword-only. The gains, clips and
    ``orientation_weight`` are read-only properties over what the kernel reads (build a
    new task to change them); ``line_weight`` is read every tick.
    """

    diagonal = True
    error_names = ("position", "orientation")

    def __init__(self, kp_lin: float, kd_lin: float, kp_ang: float, kd_ang: float, *,
                 orientation_weight: float = 1.0, max_position_error: float = math.inf,
                 max_horizontal_acceleration: float = math.inf, line_weight: float = 0.3):
        super().__init__(6)
        self._gains = np.array([kp_lin, kd_lin, kp_ang, kd_ang, max_position_error,
                                max_horizontal_acceleration], float)
        self._orientation_weight = float(orientation_weight)
        self.line_weight = line_weight

    kp_lin = array_entry("_gains", 0, "Position P gain [1/s²].")
    kd_lin = array_entry("_gains", 1, "Position D gain [1/s].")
    kp_ang = array_entry("_gains", 2, "Orientation P gain [1/s²].")
    kd_ang = array_entry("_gains", 3, "Orientation D gain [1/s].")
    max_position_error = array_entry("_gains", 4, "Clip of the horizontal position error [m].")
    max_horizontal_acceleration = array_entry("_gains", 5,
                                              "Clip of the horizontal ``p̈_des`` [m/s²].")

    @property
    def orientation_weight(self) -> float:
        """Weight of the orientation rows (written once, in ``setup``)."""
        return self._orientation_weight

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Identity on the six base accelerations."""
        A[:, :6] = np.eye(6)
        w[:3] = 1.0
        w[3:] = self._orientation_weight

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Desired base accelerations of this tick (see class docstring)."""
        s, ref = ctx.state, ctx.ref
        base_pose_targets(s.R_base, s.v, s.p_base, ref.q, ref.v, ref.a, self._gains, b,
                          self.errors)
        if self.line_weight < 1.0 and ctx.activation is not None:
            self._line_weights(ctx, w)

    def _line_weights(self, ctx: TickContext, w: np.ndarray) -> None:
        """Weight down the horizontal position rows across a line of two stance feet.

        On a line support (pace: two feet on one side; bound: a front or hind pair)
        the centre of mass's acceleration across the line is fixed by its offset from
        the line (``ẍ = g (x − z) / h``, the pendulum) unless the body pitches or rolls
        about the line, which only friction force can pay for. A PD on that
        coordinate then trades attitude for position. With ``a_i`` the blended
        activations and ``σ²`` the activation-weighted variance of the stance feet's
        base-frame x (y) coordinates relative to that of all four reference feet, the
        x (y) row weight is ``clip(σ²_rel / 0.25, line_weight, 1)``: full on
        four, three or two diagonal feet (trot: unchanged), ``line_weight`` across a
        line of two; the position error there is corrected by the foothold feedback
        (capture point) and on the next four-foot support. ``line_weight`` 0.3: solo12's
        pace at duty 0.6 runs 10 s with a 2.2 cm dip and 1.6° roll (0.1: 10 cm dip and
        6.2° roll at 7 s; 1.0: 9.7 cm / 6.0°; 0.2 and 0.5 as good as 0.3).
        """
        line_weights(ctx.state.R_base, ctx.state.p_feet, ctx.ref.p_feet, ctx.activation,
                     self.line_weight, w)
