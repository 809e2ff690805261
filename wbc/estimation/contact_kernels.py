"""Foot forces from joint torques and the contact-probability fusion, as numba kernels."""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def leg_force_estimate(J_feet: np.ndarray, leg_cols: np.ndarray, leg_n: np.ndarray,
                       tau_joints: np.ndarray, g_gen: np.ndarray, R: np.ndarray,
                       reg: float, fz_world: np.ndarray) -> None:
    """Vertical ground force on each foot from its leg's joint torques [N].

    The leg's rows of the equations of motion, quasi-static: ``J_iᵀ f_i = g_leg - τ_leg``
    (``J_i`` the foot's linear Jacobian on the leg's columns, base frame; ``g`` the
    generalized gravity), solved in least squares ``f_i = (J_i J_iᵀ + reg I)⁻¹ J_i
    (g_leg - τ_leg)`` (``(J_iᵀ)⁻¹`` for a 3-joint leg); ``fz_world_i = (R f_i)_z``.
    """
    for i in range(4):
        m00 = m01 = m02 = m11 = m12 = m22 = 0.0
        b0 = b1 = b2 = 0.0
        for k in range(leg_n[i]):
            c = leg_cols[i, k]
            j0, j1, j2 = J_feet[i, 0, c], J_feet[i, 1, c], J_feet[i, 2, c]
            e = g_gen[c] - tau_joints[c - 6]
            m00 += j0 * j0
            m01 += j0 * j1
            m02 += j0 * j2
            m11 += j1 * j1
            m12 += j1 * j2
            m22 += j2 * j2
            b0 += j0 * e
            b1 += j1 * e
            b2 += j2 * e
        m00 += reg
        m11 += reg
        m22 += reg
        # adjugate of the symmetric 3 x 3
        c00 = m11 * m22 - m12 * m12
        c01 = m02 * m12 - m01 * m22
        c02 = m01 * m12 - m02 * m11
        c11 = m00 * m22 - m02 * m02
        c12 = m01 * m02 - m00 * m12
        c22 = m00 * m11 - m01 * m01
        det = m00 * c00 + m01 * c01 + m02 * c02
        f0 = (c00 * b0 + c01 * b1 + c02 * b2) / det
        f1 = (c01 * b0 + c11 * b1 + c12 * b2) / det
        f2 = (c02 * b0 + c12 * b1 + c22 * b2) / det
        fz_world[i] = R[2, 0] * f0 + R[2, 1] * f1 + R[2, 2] * f2


@numba.njit(**NJIT)
def _clip(x: float, m: float) -> float:
    return m if x > m else (-m if x < -m else x)


@numba.njit(**NJIT)
def fuse_contacts(planned: np.ndarray, has_plan: bool, fn: np.ndarray, use_force: bool,
                  fz: np.ndarray, use_torque: bool, confidence: float, f0: float, fw: float,
                  t0: float, tw: float, max_lo: float, max_lo_t: float, p_on: float, p_off: float,
                  contact: np.ndarray, p: np.ndarray, trust: np.ndarray) -> None:
    """Contact probability per foot and the hysteresis state, in place.

    Log-odds ``L = logit(0.5 + (c - 0.5)(2 s - 1)) + (F_n - f0) / fw + (f_z - t0) / tw``
    over the sources present, each clipped to ``±max_lo`` (the torque term to
    ``±max_lo_t``); ``p = 1 / (1 + e^{-L})``. A foot
    in contact stays so while ``p >= p_off``, one out of contact closes at ``p > p_on``.
    ``trust = p`` in contact, else 0.
    """
    for i in range(4):
        L = 0.0
        if has_plan:
            s = min(1.0, max(0.0, planned[i]))
            ps = 0.5 + (confidence - 0.5) * (2.0 * s - 1.0)
            L += _clip(math.log(ps / (1.0 - ps)), max_lo)
        if use_force:
            L += _clip((fn[i] - f0) / fw, max_lo)
        if use_torque:
            L += _clip((fz[i] - t0) / tw, max_lo_t)
        pi = 1.0 / (1.0 + math.exp(-L))
        p[i] = pi
        if contact[i]:
            contact[i] = pi >= p_off
        else:
            contact[i] = pi > p_on
        trust[i] = pi if contact[i] else 0.0
