"""Linearized single-rigid-body dynamics of the convex MPC and their discretization.

Di Carlo et al. 2018, eqs. 16-17 and 25: with ``x = [Θ, p, ω, v]`` (ZYX Euler angles,
COM position, angular velocity and COM velocity, world frame) and the four foot forces
``u = [f_LF, f_RF, f_LH, f_RH]`` (world frame, acting on the robot), linearized about the
yaw ``ψ`` (roll and pitch small):

    Θ̇ = R_z(ψ)ᵀ ω,   ṗ = v,   I_w ω̇ = Σ r_i × f_i,   m v̇ = Σ f_i + m g,

with ``I_w = R_z(ψ) I_body R_z(ψ)ᵀ`` and ``r_i`` the foot position minus the COM.
Gravity is an affine term ``g_c`` (not a 13th state): ``ẋ = A_c x + B_c u + g_c``.
The kernels are numba-compiled (the MPC builds them at every replan).
"""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.trajopt.mpc.rigid_body import RigidBodyModel

#: ``numba.njit`` options: on-disk cache, no GIL, strict IEEE arithmetic.
NJIT = {"cache": True, "nogil": True, "fastmath": False}
#: Slices of the state.
THETA, POS, OMEGA, VEL = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)


@numba.njit(**NJIT)
def continuous_kernel(yaw, r_feet_world, inertia_inv_body, inv_mass, gravity_world):
    """``A_c (N, 12, 12)``, ``B_c (N, 12, 12)``, ``g_c (12,)``; see :func:`continuous_model`."""
    N = yaw.shape[0]
    A = np.zeros((N, 12, 12))
    B = np.zeros((N, 12, 12))
    Rz = np.zeros((3, 3))
    S = np.zeros((3, 3))
    for k in range(N):
        c, s = np.cos(yaw[k]), np.sin(yaw[k])
        Rz[0, 0], Rz[0, 1], Rz[1, 0], Rz[1, 1], Rz[2, 2] = c, -s, s, c, 1.0
        for a in range(3):
            for b in range(3):
                A[k, a, 6 + b] = Rz[b, a]  # Θ̇ = R_zᵀ ω
            A[k, 3 + a, 9 + a] = 1.0  # ṗ = v
        inv_world = Rz @ inertia_inv_body @ Rz.T
        for i in range(4):
            rx, ry, rz = r_feet_world[k, i, 0], r_feet_world[k, i, 1], r_feet_world[k, i, 2]
            S[0, 1], S[0, 2], S[1, 0] = -rz, ry, rz
            S[1, 2], S[2, 0], S[2, 1] = -rx, -ry, rx
            M = inv_world @ S  # ω̇ = I_w⁻¹ (r_i × f_i)
            for a in range(3):
                for b in range(3):
                    B[k, 6 + a, 3 * i + b] = M[a, b]
                B[k, 9 + a, 3 * i + a] = inv_mass  # v̇ = f_i / m
    g = np.zeros(12)
    g[9:12] = gravity_world
    return A, B, g


@numba.njit(**NJIT)
def discretize_kernel(A_c, B_c, g_c, dt, exact):
    """``A_d, B_d, g_d`` (``(N, 12, 12)``, ``(N, 12, 12)``, ``(N, 12)``); see :func:`discretize`."""
    N = A_c.shape[0]
    A_d = np.empty_like(A_c)
    B_d = np.empty_like(B_c)
    g_d = np.empty((N, 12))
    half = 0.5 * dt * dt if exact else 0.0
    for k in range(N):
        for a in range(12):
            for b in range(12):
                A_d[k, a, b] = (1.0 if a == b else 0.0) + dt * A_c[k, a, b]
            for b in range(B_c.shape[2]):
                acc = dt * B_c[k, a, b]
                for j in range(12):
                    if A_c[k, a, j] != 0.0:
                        acc += half * A_c[k, a, j] * B_c[k, j, b]
                B_d[k, a, b] = acc
            acc = dt * g_c[a]
            for j in range(12):
                acc += half * A_c[k, a, j] * g_c[j]
            g_d[k, a] = acc
    return A_d, B_d, g_d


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
    return continuous_kernel(np.ascontiguousarray(yaw, dtype=float),
                             np.ascontiguousarray(r_feet_world, dtype=float),
                             np.linalg.inv(body.inertia_com_in_base), 1.0 / body.mass_kg,
                             np.ascontiguousarray(gravity_world, dtype=float))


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
    return discretize_kernel(A_c, B_c, g_c, float(dt), method == "exact")
