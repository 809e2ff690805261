"""Swing-foot position tracking: PD plus feed-forward, with foothold feedback."""

from __future__ import annotations

import math

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.swing_foot import foot_rows, foothold_targets, swing_weights
from quadwbc.wbc.tasks.task import Task, array_entry


class SwingFootTask(Task):
    """Track the reference position of every foot in swing (3 rows per foot).

    Rows of foot ``i``: ``J_i v̇ = a_ref + kp (p_des - p) + kd (v_des - ṗ) - J̇_i v``,
    weight 1 while the reference has the foot in swing, 0 in stance (times the
    registration's weight). Error: the largest swing foot's ``|p_des − p|`` [m].

    Foothold feedback (Raibert's rule, a capture-point step): the reference footholds
    are shifted in the horizontal plane by the base's tracking error,
    ``Δ = k_p dz(p_base - p_base,ref) + clip(k_v dz(ṗ_base - ṗ_base,ref), max_offset)``,
    so a pushed robot steps under its body (``k_p = 1``: the footholds follow the
    actual body, unclipped, and only the capture-point/Raibert velocity term, whose
    ``k_v`` includes the neutral ``T_stance / 2``, is bounded by the leg's reach —
    clipping the sum stopped the feet following a body pushed further than
    ``max_offset``, and it fell over them); ``dz`` is a dead zone
    (the error shortened by ``deadband_position`` / ``deadband_velocity``, zero
    inside), so the nominal gait's own sway does not move the feet. To keep the target
    continuous, the offset blends over the swing from the one the foot had at lift-off,
    ``Δ_lo = p_foot - p_ref`` (horizontal), to ``Δ``::

        p_des = p_ref + (1 - σ) Δ_lo + σ Δ,    σ = smoothstep(swing progress)

    and ``v_des = v_ref + σ̇ (Δ - Δ_lo)``. With zero gains the task tracks the
    reference footholds exactly.

    Args:
        kp, kd: Foot position PD gains (1/s², 1/s).
        foothold_kp: Foothold shift per metre of base position error.
        foothold_kv: Foothold shift per m/s of base velocity error [s].
        max_offset: Clip of the velocity term [m].
        deadband_position: Dead zone of the position error [m].
        deadband_velocity: Dead zone of the velocity error [m/s].

    The arguments after ``kd`` are keyword-only. The foothold settings are read-only
    properties over the array the kernel reads (build a new task to change them);
    ``kp``, ``kd`` are read every tick.
    """

    def __init__(self, kp: float, kd: float, *, foothold_kp: float = 0.0,
                 foothold_kv: float = 0.0, max_offset: float = math.inf,
                 deadband_position: float = 0.0, deadband_velocity: float = 0.0):
        super().__init__(12)
        self.kp, self.kd = kp, kd
        self.offset = np.zeros(3)
        self._d_lo = np.zeros((4, 3))
        self._was_stance = np.ones(4, bool)
        self._params = np.array([foothold_kp, foothold_kv, max_offset, deadband_position,
                                 deadband_velocity], float)
        self._p_des = np.zeros((4, 3))
        self._v_des = np.zeros((4, 3))

    foothold_kp = array_entry("_params", 0, "Foothold shift per metre of base position error.")
    foothold_kv = array_entry("_params", 1, "Foothold shift per m/s of base velocity error [s].")
    max_offset = array_entry("_params", 2, "Clip of the velocity term [m].")
    deadband_position = array_entry("_params", 3, "Dead zone of the position error [m].")
    deadband_velocity = array_entry("_params", 4, "Dead zone of the velocity error [m/s].")

    def reset(self) -> None:
        """Forget lift-off offsets."""
        self._d_lo[:] = 0.0
        self._was_stance[:] = True

    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write all four feet's rows at once; stance feet get weight 0."""
        s, ref = ctx.state, ctx.ref
        stance = ctx.stance
        if not swing_weights(stance, w):
            self._was_stance[:] = True
            self.errors[0] = 0.0
            return
        p_des, v_des = ref.p_feet, ref.v_feet
        if self._params[0] or self._params[1]:
            p_des, v_des = self._p_des, self._v_des
            foothold_targets(s.R_base, s.v, s.p_base, ref.q, ref.v, ref.p_feet, ref.v_feet,
                             stance, self._was_stance, s.p_feet, self._d_lo,
                             ctx.swing_progress, ctx.swing_duration, self._params,
                             self.offset, p_des, v_des)
        self.errors[0] = foot_rows(s.J_stack, p_des, v_des, ref.a_feet, s.p_feet, s.v_feet,
                                   s.dJv_feet, stance, self.kp, self.kd, A, b)
