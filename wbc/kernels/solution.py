"""Checks and post-processing of a QP answer: finiteness, complementarity, torques."""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def all_finite(q: np.ndarray, v: np.ndarray) -> bool:
    """Whether every entry of ``q`` and ``v`` is finite."""
    for x in q:
        if not math.isfinite(x):
            return False
    for x in v:
        if not math.isfinite(x):
            return False
    return True


@numba.njit(**NJIT)
def complementarity(C: np.ndarray, x: np.ndarray, z: np.ndarray, l: np.ndarray,
                    u: np.ndarray) -> tuple:
    """``(max_k max(z_k (u_k - C_k x), -z_k (C_k x - l_k), 0), #{k: |z_k| > 1e-9})``."""
    worst = 0.0
    active = 0
    n = x.shape[0]
    for k in range(C.shape[0]):
        cx = 0.0
        for j in range(n):
            cx += C[k, j] * x[j]
        zk = z[k]
        if zk > 1e-9 or zk < -1e-9:
            active += 1
        a = zk * (u[k] - cx)
        b = -zk * (cx - l[k])
        if a > worst:
            worst = a
        if b > worst:
            worst = b
    return worst, active


@numba.njit(**NJIT)
def clip_torques(tau_full: np.ndarray, tau_max: np.ndarray, out: np.ndarray) -> float:
    """``out = clip(tau_full[6:], -tau_max, tau_max)``; returns ``|tau_full[:6]|``.

    NaN (instead of the norm) if any torque is not finite.
    """
    w = 0.0
    for i in range(6):
        w += tau_full[i] * tau_full[i]
    finite = math.isfinite(w)
    for j in range(out.shape[0]):
        x = tau_full[6 + j]
        finite = finite and math.isfinite(x)
        out[j] = max(min(x, tau_max[j]), -tau_max[j])
    return math.sqrt(w) if finite else math.nan


@numba.njit(**NJIT)
def minus_jt_f(tau_rnea: np.ndarray, J: np.ndarray, f: np.ndarray, out: np.ndarray) -> None:
    """``out = tau_rnea - Jᵀ f`` (``J`` the stacked foot Jacobians ``(12, nv)``)."""
    for c in range(out.shape[0]):
        s = 0.0
        for r in range(J.shape[0]):
            s += J[r, c] * f[r]
        out[c] = tau_rnea[c] - s


@numba.njit(**NJIT)
def eom_torques(M: np.ndarray, h: np.ndarray, J: np.ndarray, dv: np.ndarray, f: np.ndarray,
                out: np.ndarray) -> None:
    """``out = M v̇ + h − Jᵀ f``: the equations of motion solved for the generalized force.

    What RNEA returns for ``(q, v, v̇)`` with the foot forces ``f`` (stacked ``(12,)``,
    world frame, on the robot) as external forces, from the ``M``, ``h`` and stacked foot
    Jacobians ``J`` ``(12, nv)`` already computed at ``(q, v)``.
    """
    nv = out.shape[0]
    for i in range(nv):
        s = h[i]
        for j in range(nv):
            s += M[i, j] * dv[j]
        for r in range(J.shape[0]):
            s -= J[r, i] * f[r]
        out[i] = s
