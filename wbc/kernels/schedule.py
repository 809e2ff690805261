"""Arithmetic of :class:`wbc.ContactBlender`: stance flags, activations, swing progress."""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.kernels.options import NJIT


@numba.njit(**NJIT)
def blend(tau: float, td: np.ndarray, lo: np.ndarray, counts: np.ndarray, T: float,
          stance: np.ndarray, activation: np.ndarray, progress: np.ndarray,
          duration: np.ndarray) -> None:
    """Stance flags, activations and swing progress (see :class:`ContactBlender`)."""
    for i in range(4):
        n = counts[i]
        k = np.searchsorted(td[i, :n], tau, side="right") - 1
        if k >= 0 and tau < lo[i, k]:
            stance[i] = True
            if T > 0:
                x = min(tau - td[i, k], lo[i, k] - tau) / T
                x = min(1.0, max(0.0, x))
                activation[i] = x * x * (3.0 - 2.0 * x)
            else:
                activation[i] = 1.0
            progress[i] = 0.0
        else:
            stance[i] = False
            activation[i] = 0.0
            t_lo = lo[i, k] if k >= 0 else -np.inf
            t_td = td[i, k + 1] if k + 1 < n else np.inf
            span = t_td - t_lo
            if np.isfinite(span):
                progress[i] = (tau - t_lo) / span
                duration[i] = span
            else:
                progress[i] = 0.0
                duration[i] = np.inf
