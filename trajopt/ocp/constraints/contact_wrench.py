"""Newton–Euler's right-hand side from the contact forces, for both problems' dynamics."""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca
import numpy as np


def momentum_rate(f, point: Callable[[int], ca.SX | None], com, in_contact: np.ndarray,
                  g: float, gravity: np.ndarray, moment_scale) -> tuple[ca.SX, ca.SX]:
    """``(g Σ_i f_i + g_vec, s Σ_i (p_i − c) × f_i)`` over the stance feet.

    With forces in weights (``f = F / (m g)``) the first part is ``c̈ = Σ F / m + g_vec``
    and the second ``L̇ / (m g / s)``: ``s = g`` gives ``L̇ / m`` (the kinodynamic
    problem's momentum scaling), ``s = m g`` gives ``L̇`` [N·m].

    Args:
        f: Scaled forces at the knot, (3, 4).
        point: Contact point of leg ``i`` (world frame), or None when it has none.
        com: Centre of mass.
        in_contact: Stance flags of the four legs at the knot.
        g: ``|gravity|`` [m/s²].
        gravity: The gravity vector [m/s²].
        moment_scale: ``s`` above.
    """
    lin = g * ca.sum2(f) + ca.DM(gravity)
    ang = ca.SX.zeros(3)
    for i in range(4):
        if in_contact[i]:
            p = point(i)
            if p is not None:
                ang += moment_scale * ca.cross(p - com, f[:, i])
    return lin, ang
