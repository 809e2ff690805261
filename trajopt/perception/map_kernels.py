"""Compiled kernels of the elevation map: fusing scan points into the cells, aging them.

The grid is a circular buffer (as grid_map's, Fankhauser & Hutter 2016): the cell of
global index ``(i, j)`` (``i = ⌊x / res⌋``) lives in slot ``(i mod n, j mod n)`` and
``owner`` holds the global index a slot stores, so moving the window clears nothing —
a slot whose owner is not the queried cell is unknown. The window is the ``n × n``
cells ``i ∈ [c_i − n/2, c_i + n/2)`` about the robot's cell ``c``.

Per cell, the 1-D Kalman fusion of Fankhauser et al. 2014 (their eq. 5) with the
measurement ``z`` of variance ``σ_z²``:

    h ← (σ_z² h + σ² z) / (σ² + σ_z²),   σ² ← σ² σ_z² / (σ² + σ_z²),

gated by the Mahalanobis distance ``|z − h| / σ`` (elevation_mapping's rule for several
heights in one cell: beyond the gate the same scan's higher point replaces the cell, a
lower one is ignored — the ray passed above it — and a later scan's adds variance).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def in_window(gi: int, gj: int, ci: int, cj: int, n: int) -> bool:
    """Global cell ``(gi, gj)`` lies in the window about ``(ci, cj)``."""
    h = n // 2
    return ci - h <= gi < ci + h and cj - h <= gj < cj + h


@numba.njit(cache=True, nogil=True)
def fuse_points(points, var_z, res, ci, cj, scan_id, t, gate, multi_height_var, min_var,
                height, var, t_update, owner, last_scan):
    """Fuse the rows ``(x, y, z)`` of ``points`` [m] (variances ``var_z`` [m²]) into the map.

    Args:
        points: ``(k, 3)`` points in the map frame [m] (non-finite rows are skipped).
        var_z: ``(k,)`` their height variances [m²].
        res: Cell side [m].
        ci: The window's centre cell, x index.
        cj: Its y index.
        scan_id: Number of this scan (the same scan's higher point replaces).
        t: Time of the scan [s].
        gate: Mahalanobis gate [σ].
        multi_height_var: Variance added on a rejected point of a later scan [m²].
        min_var: Variance floor [m²].
        height: ``(n, n)`` the cells' heights [m], updated in place.
        var: ``(n, n)`` their variances [m²] (NaN: unknown).
        t_update: ``(n, n)`` their times of last update [s].
        owner: ``(n, n, 2)`` the global index each slot holds.
        last_scan: ``(n, n)`` the scan that last wrote each slot.

    Returns:
        The number of points fused (initialised, replaced or averaged in).
    """
    n = height.shape[0]
    used = 0
    for k in range(points.shape[0]):
        x, y, z = points[k, 0], points[k, 1], points[k, 2]
        if not (np.isfinite(x) and np.isfinite(y) and np.isfinite(z)):
            continue
        gi, gj = int(np.floor(x / res)), int(np.floor(y / res))
        if not in_window(gi, gj, ci, cj, n):
            continue
        si, sj = gi % n, gj % n
        vz = max(var_z[k], min_var)
        if owner[si, sj, 0] != gi or owner[si, sj, 1] != gj or not np.isfinite(var[si, sj]):
            owner[si, sj, 0], owner[si, sj, 1] = gi, gj
            height[si, sj], var[si, sj] = z, vz
        else:
            h, v = height[si, sj], var[si, sj]
            if abs(z - h) > gate * np.sqrt(v):
                if last_scan[si, sj] == scan_id:
                    if z > h:  # the same scan's higher point: the top of the cell
                        height[si, sj], var[si, sj] = z, vz
                    else:
                        continue
                else:
                    var[si, sj] = v + multi_height_var
                    continue
            else:
                height[si, sj] = (vz * h + v * z) / (v + vz)
                var[si, sj] = max(v * vz / (v + vz), min_var)
        t_update[si, sj] = t
        last_scan[si, sj] = scan_id
        used += 1
    return used


@numba.njit(cache=True, nogil=True)
def grow_variance(var, dvar):
    """``σ² += dvar`` for every known slot (the process noise of one update)."""
    n = var.shape[0]
    for i in range(n):
        for j in range(n):
            if np.isfinite(var[i, j]):
                var[i, j] += dvar


@numba.njit(cache=True, nogil=True)
def window_heights(height, var, owner, ci, cj, out_h, out_var):
    """The window as dense arrays in global order; NaN where unknown.

    ``out[a, b]`` is the cell ``(ci − n/2 + a, cj − n/2 + b)``.
    """
    n = height.shape[0]
    h0 = n // 2
    for a in range(n):
        gi = ci - h0 + a
        si = gi % n
        for b in range(n):
            gj = cj - h0 + b
            sj = gj % n
            if owner[si, sj, 0] == gi and owner[si, sj, 1] == gj and np.isfinite(var[si, sj]):
                out_h[a, b] = height[si, sj]
                out_var[a, b] = var[si, sj]
            else:
                out_h[a, b] = np.nan
                out_var[a, b] = np.nan
