"""Linearized single-rigid-body dynamics of the convex MPC and their discretization.

Di Carlo et al. 2018, eqs. 16-17 and 25: with ``x = [Θ, p, ω, v]`` (ZYX Euler angles,
COM position, angular velocity and COM velocity, world frame) and the four foot forces
``u = [f_LF, f_RF, f_LH, f_RH]`` (world frame, acting on the robot), linearized about the
yaw ``ψ`` (roll and pitch small):

    Θ̇ = R_z(ψ)ᵀ ω,   ṗ = v,   I_w ω̇ = Σ r_i × f_i,   m v̇ = Σ f_i + m g,

with ``I_w = R_z(ψ) I_body R_z(ψ)ᵀ`` and ``r_i`` the foot position minus the COM.
Gravity is an affine term ``g_c`` (not a 13th state): ``ẋ = A_c x + B_c u + g_c``.
"""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.mpc.rigid_body import RigidBodyModel

#: Slices of the state.
THETA, POS, OMEGA, VEL = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)


def rot_z(yaw: np.ndarray) -> np.ndarray:
    """``R_z(ψ)`` for each yaw of ``yaw`` ``(N,)`` [rad]: shape ``(N, 3, 3)``."""
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.zeros((len(yaw), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1] = c, -s, s, c
    R[:, 2, 2] = 1.0
    return R


def skew(r: np.ndarray) -> np.ndarray:
    """``[r]×`` with ``[r]× f = r × f`` for each vector of ``r`` ``(..., 3)``."""
    S = np.zeros(r.shape + (3,))
    S[..., 0, 1], S[..., 0, 2] = -r[..., 2], r[..., 1]
    S[..., 1, 0], S[..., 1, 2] = r[..., 2], -r[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -r[..., 1], r[..., 0]
    return S


def continuous_model(body: RigidBodyModel, yaw: np.ndarray, r_feet_world: np.ndarray,
                     gravity_world: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A_c, B_c, g_c`` of ``ẋ = A_c x + B_c u + g_c`` for each interval.

    Args:
        body: Mass and inertia of the rigid body.
        yaw: Yaw ``ψ_k`` of each interval ``(N,)`` [rad].
        r_feet_world: Foot minus COM position per interval ``(N, 4, 3)`` [m].
        gravity_world: ``g`` ``(3,)`` [m/s²].

    Returns:
        ``A_c (N, 12, 12)`` [1/s], ``B_c (N, 12, 12)`` (rows ``ω̇``: ``I_w⁻¹ [r_i]×``
        [1/(kg·m)], rows ``v̇``: ``1/m`` [1/kg]) and ``g_c (12,)`` [m/s²].
    """
    N = len(yaw)
    Rz = rot_z(np.asarray(yaw, dtype=float))
    A = np.zeros((N, 12, 12))
    A[:, THETA, OMEGA] = np.transpose(Rz, (0, 2, 1))
    A[:, POS, VEL] = np.eye(3)
    inv_inertia_world = Rz @ np.linalg.inv(body.inertia_com_in_base) @ np.transpose(Rz, (0, 2, 1))
    B = np.zeros((N, 12, 12))
    # ω̇ rows: I_w⁻¹ [r_i]× per foot, laid side by side (N, 3, 4·3)
    ang = inv_inertia_world[:, None] @ skew(np.asarray(r_feet_world, dtype=float))
    B[:, OMEGA, :] = np.transpose(ang, (0, 2, 1, 3)).reshape(N, 3, 12)
    B[:, VEL, :] = np.tile(np.eye(3), 4) / body.mass_kg
    g = np.zeros(12)
    g[VEL] = gravity_world
    return A, B, g


def discretize(A_c: np.ndarray, B_c: np.ndarray, g_c: np.ndarray, dt: float,
               method: str = "exact") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A_d, B_d, g_d`` of ``x_{k+1} = A_d x_k + B_d u_k + g_d`` with ``u`` held over ``dt``.

    ``"exact"``: zero-order hold. ``A_c`` maps ``(ω, v)`` to ``(Θ̇, ṗ)`` and has zero
    ``(ω, v)`` rows, so ``A_c² = 0`` and the matrix exponential ends after two terms:
    ``A_d = I + A_c dt``, ``B_d = (I dt + A_c dt²/2) B_c``, ``g_d = (I dt + A_c dt²/2) g_c``
    (exact: equal to integrating the linear model with ``u`` constant).
    ``"euler"``: Di Carlo et al. 2018's first order, ``A_d = I + A_c dt``, ``B_d = B_c dt``,
    ``g_d = g_c dt`` (local error ``O(dt²)``: the force's effect on ``Θ, p`` is missed).

    Args:
        A_c: ``(N, 12, 12)`` [1/s].
        B_c: ``(N, 12, 12)``.
        g_c: ``(12,)`` [m/s²].
        dt: Step [s].
        method: ``"exact"`` or ``"euler"``.

    Returns:
        ``A_d (N, 12, 12)``, ``B_d (N, 12, 12)``, ``g_d (N, 12)``.
    """
    eye = np.eye(12)
    A_d = eye + A_c * dt
    if method == "euler":
        return A_d, B_c * dt, np.broadcast_to(g_c * dt, (len(A_c), 12)).copy()
    half = eye * dt + A_c * (0.5 * dt * dt)
    return A_d, half @ B_c, half @ g_c
