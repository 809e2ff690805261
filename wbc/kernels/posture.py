"""Arithmetic of :class:`wbc.tasks.PostureTask`: joint PD targets."""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def posture_rows(q: np.ndarray, v: np.ndarray, q_ref: np.ndarray, v_ref: np.ndarray,
                 a_ref: np.ndarray, kp: float, kd: float, b: np.ndarray) -> float:
    """``b = a_ref + kp (q_ref - q) + kd (v_ref - v)`` on the joints; ``|q_ref - q|``."""
    nj = b.shape[0]
    e2 = 0.0
    for j in range(nj):
        e = q_ref[7 + j] - q[7 + j]
        e2 += e * e
        b[j] = a_ref[6 + j] + kp * e + kd * (v_ref[6 + j] - v[6 + j])
    return math.sqrt(e2)
