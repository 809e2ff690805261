"""Arithmetic of :class:`wbc.tasks.ForceTask`: force targets and blended weights."""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def force_rows(f_ref: np.ndarray, activation: np.ndarray, scale: float,
               b: np.ndarray, w: np.ndarray) -> None:
    """``b = f_ref / scale`` and ``w = activation`` (per foot, three rows each)."""
    for i in range(4):
        wi = activation[i]
        for k in range(3):
            b[3 * i + k] = f_ref[i, k] / scale
            w[3 * i + k] = wi
