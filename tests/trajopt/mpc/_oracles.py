"""Readable numpy twins of the MPC's numba kernels (the tests' oracles)."""

from __future__ import annotations

import numpy as np


def rot_z(yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.zeros((len(yaw), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1] = c, -s, s, c
    R[:, 2, 2] = 1.0
    return R


def continuous_model(body, yaw, r_feet_world, gravity_world):
    """Θ̇ = R_zᵀ ω, ṗ = v, ω̇ = I_w⁻¹ Σ r_i × f_i, v̇ = Σ f_i / m + g, with cross products."""
    N = len(yaw)
    Rz = rot_z(np.asarray(yaw, dtype=float))
    A = np.zeros((N, 12, 12))
    B = np.zeros((N, 12, 12))
    for k in range(N):
        A[k, 0:3, 6:9] = Rz[k].T
        A[k, 3:6, 9:12] = np.eye(3)
        I_world = Rz[k] @ body.inertia_com_in_base @ Rz[k].T
        for i in range(4):
            for axis in range(3):
                e = np.zeros(3)
                e[axis] = 1.0
                B[k, 6:9, 3 * i + axis] = np.linalg.solve(I_world,
                                                          np.cross(r_feet_world[k, i], e))
                B[k, 9:12, 3 * i + axis] = e / body.mass_kg
    g = np.zeros(12)
    g[9:12] = gravity_world
    return A, B, g


def prediction(A_d, B_d, g_d, variables):
    """Φ, Γ (stance columns), c of X = Φ x0 + Γ U + c by the plain recursion."""
    N = len(A_d)
    cols = [np.flatnonzero(np.repeat(variables[k], 3)) for k in range(N)]
    offset = np.concatenate([[0], np.cumsum([len(c) for c in cols])])
    Phi = np.zeros((N, 12, 12))
    Gamma = np.zeros((N, 12, offset[-1]))
    c = np.zeros((N, 12))
    P, cp = np.eye(12), np.zeros(12)
    for k in range(N):
        Phi[k] = A_d[k] @ P
        c[k] = A_d[k] @ cp + g_d[k]
        if k:
            Gamma[k, :, :offset[k]] = A_d[k] @ Gamma[k - 1, :, :offset[k]]
        Gamma[k, :, offset[k]:offset[k + 1]] = B_d[k][:, cols[k]]
        P, cp = Phi[k], c[k]
    return Phi.reshape(12 * N, 12), Gamma.reshape(12 * N, -1), c.reshape(-1)


def condensed_cost(Phi, Gamma, c, x0, x_ref, weights_state, weight_force):
    """H = 2 (Γᵀ Q Γ + α I), h = 2 Γᵀ Q (Φ x0 + c − X_ref)."""
    w = np.tile(weights_state, len(x_ref))
    e = Phi @ x0 + c - x_ref.reshape(-1)
    H = 2.0 * (Gamma.T @ (w[:, None] * Gamma)) + 2.0 * weight_force * np.eye(Gamma.shape[1])
    return H, 2.0 * Gamma.T @ (w * e)
