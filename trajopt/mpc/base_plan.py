"""The desired base trajectory over an MPC horizon, from the command and the felt ground.

State layout (the convex MPC's, Di Carlo et al. 2018): ``x = [roll, pitch, yaw (ZYX),
p_com_world (3), ω_world (3), v_com_world (3)]``. From the current state the commanded
twist ``(vx, vy, ω)`` (heading frame) is integrated exactly over ``τ_k = k·dt``:

    ψ_k = ψ_0 + ω τ_k,   p_xy,k = p_xy,0 + Rz(ψ_0) [S vx − C vy, C vx + S vy],

``S = sin(ω τ)/ω``, ``C = (1 − cos(ω τ))/ω`` (:func:`trajopt.footholds.twist_displacement`),
an arc for a turning command. The height is ``height`` above the felt ground's plane,
``z_k = plane(x_k, y_k) + height``, and roll/pitch follow the plane
(:meth:`FeltGround.pitch_roll_for_yaw`). Velocities: ``ω = (0, 0, ω)``, ``v_xy =
Rz(ψ_k)(vx, vy)``, ``v_z = b v_x + c v_y`` (the plane's slope ``z = a + b x + c y``).
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.footholds import twist_displacement
from quadwbc.trajopt.mpc.commands import VelocityCommand
from quadwbc.trajopt.mpc.felt_ground import FeltGround

#: Column slices of the MPC state.
ATTITUDE, POSITION, OMEGA, VELOCITY = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)


def desired_base_states(x_now: np.ndarray, command: VelocityCommand, t: float, dt: float,
                        n: int, height: float, ground: FeltGround | None = None,
                        first_knot: int = 1) -> np.ndarray:
    """Desired MPC states at ``t + k·dt``, ``k = first_knot … first_knot + n − 1``, ``(n, 12)``.

    With the default ``first_knot = 1``, row ``j`` is the state the MPC reaches after
    its input ``j`` (``x_{j+1}``, the input ``j`` acting over ``[t + j dt, t + (j+1) dt)``,
    whose contacts are :meth:`PhaseScheduler.contact_plan`'s row ``j``).

    Args:
        x_now: Current state ``(12,)`` (only yaw and the x-y position are used).
        command: The commanded twist (heading frame).
        t: Now [s] (the plan depends only on ``τ = k·dt``).
        dt: Knot spacing [s], > 0.
        n: Number of knots, ≥ 1.
        height: CoM height above the felt ground [m] (absolute z without a ground).
        ground: The felt ground (None: level ground at z = 0).
        first_knot: Index of the first row's knot (0 or 1).

    Raises:
        InvalidPlannerParameter: A bad state, ``dt``, ``n`` or ``first_knot``.
    """
    x_now = np.asarray(x_now, float)
    if x_now.shape != (12,) or not np.all(np.isfinite(x_now)):
        raise InvalidPlannerParameter("x_now", f"expected 12 finite numbers, got shape "
                                      f"{x_now.shape}")
    if not (math.isfinite(dt) and dt > 0) or int(n) < 1 or first_knot not in (0, 1):
        raise InvalidPlannerParameter("horizon", f"dt = {dt!r}, n = {n!r}, first_knot = "
                                      f"{first_knot!r}; expected dt > 0, n >= 1, 0 or 1")
    del t
    yaw0 = x_now[2]
    c0, s0 = math.cos(yaw0), math.sin(yaw0)
    twist = command.twist
    d = np.array([twist_displacement(twist, (j + first_knot) * dt) for j in range(int(n))])
    out = np.zeros((int(n), 12))
    x = x_now[3] + c0 * d[:, 0] - s0 * d[:, 1]
    y = x_now[4] + s0 * d[:, 0] + c0 * d[:, 1]
    yaw = yaw0 + d[:, 2]
    c, s = np.cos(yaw), np.sin(yaw)
    vx, vy = c * command.vx - s * command.vy, s * command.vx + c * command.vy
    out[:, 2], out[:, 3], out[:, 4] = yaw, x, y
    out[:, 5] = height
    out[:, 8], out[:, 9], out[:, 10] = command.yaw_rate, vx, vy
    if ground is not None:
        a, b, cy = ground.coefficients
        out[:, 5] += a + b * x + cy * y  # FeltGround.height, for all knots at once
        out[:, 1], out[:, 0] = ground.pitch_roll_for_yaw(yaw)
        out[:, 11] = b * vx + cy * vy
    return out
