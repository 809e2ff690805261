"""Arithmetic of the contact constraints: stance-foot rows, normal-force and facet bounds."""

from __future__ import annotations

import numba
import numpy as np

from quadwbc.wbc.kernels.options import INF, NJIT


@numba.njit(**NJIT)
def contact_rows(J: np.ndarray, dJv: np.ndarray, stance: np.ndarray, nv: int,
                 swing_forces_zero: bool, A: np.ndarray, b: np.ndarray) -> None:
    """``J_i v̇ = -J̇_i v`` rows for stance feet; ``f_i = 0`` or zero rows for swing feet.

    Without ``swing_forces_zero`` swing feet get zero rows and the force columns are
    not touched. ``A`` holds full rows (``n`` columns); foot ``i``'s force sits at columns
    ``nv + 3 i ... nv + 3 i + 2``.
    """
    for i in range(4):
        for k in range(3):
            r = 3 * i + k
            if stance[i]:
                for c in range(nv):
                    A[r, c] = J[r, c]
                b[r] = -dJv[i, k]
            else:
                for c in range(nv):
                    A[r, c] = 0.0
                b[r] = 0.0
            if swing_forces_zero:
                A[r, nv + r] = 0.0 if stance[i] else 1.0


@numba.njit(**NJIT)
def normal_bounds(activation: np.ndarray, stance: np.ndarray, f_min: float, f_max: float,
                  free_in_swing: bool, l: np.ndarray, u: np.ndarray) -> None:
    """Normal-force bounds ``l_i = s_i f_min``, ``u_i = s_i f_max``.

    With ``free_in_swing`` a swing foot gets ``∓INF`` (no bound): its force is then
    fixed to zero by ``contact_rows``.
    """
    for i in range(4):
        if free_in_swing and not stance[i]:
            l[i] = -INF
            u[i] = INF
        else:
            l[i] = activation[i] * f_min
            u[i] = activation[i] * f_max


@numba.njit(**NJIT)
def facet_bounds(stance: np.ndarray, facets: int, free_in_swing: bool, u: np.ndarray) -> None:
    """Upper bounds of the friction facets.

    0, or ``INF`` (no bound) for a swing foot when ``free_in_swing``.
    """
    for i in range(4):
        ui = INF if free_in_swing and not stance[i] else 0.0
        for k in range(facets):
            u[facets * i + k] = ui
