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

Every ray also bounds the ground it passed over (elevation_mapping's visibility check):
a cell under the ray at height ``z_ray`` has its ground at most there, ``u ← min(u,
z_ray)``. An unseen cell with such a bound well below its neighbour is a drop (the
occluded side of a pit), one without is merely unseen (outside the field of view).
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
                height, var, t_update, owner, last_scan, upper):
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
        upper: ``(n, n)`` the rays' upper bounds of the ground [m] (reset with a slot).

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
        if owner[si, sj, 0] != gi or owner[si, sj, 1] != gj:
            owner[si, sj, 0], owner[si, sj, 1] = gi, gj
            height[si, sj], var[si, sj] = z, vz
            upper[si, sj] = np.inf
        elif not np.isfinite(var[si, sj]):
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
def trace_rays(points, origin, res, ci, cj, rise, var, owner, upper):
    """Bound the ground under each ray from ``origin`` to ``points`` (module docstring).

    Each ray is walked back from its end point in steps of half a cell, for as long as it
    is less than ``rise`` [m] above the end point; a slot meeting a new cell is claimed
    unknown (``var`` NaN) with the bound alone.
    """
    n = var.shape[0]
    step = 0.5 * res
    for k in range(points.shape[0]):
        px, py, pz = points[k, 0], points[k, 1], points[k, 2]
        if not (np.isfinite(px) and np.isfinite(py) and np.isfinite(pz)):
            continue
        dx, dy, dz = origin[0] - px, origin[1] - py, origin[2] - pz
        length = np.sqrt(dx * dx + dy * dy + dz * dz)
        if length <= step or dz <= 0.0:
            continue
        ux, uy, uz = dx / length, dy / length, dz / length
        m = min(int((rise / uz) / step), int(length / step))
        for s in range(2, m + 1):
            d = s * step
            zr = pz + uz * d
            gi, gj = int(np.floor((px + ux * d) / res)), int(np.floor((py + uy * d) / res))
            if not in_window(gi, gj, ci, cj, n):
                continue
            si, sj = gi % n, gj % n
            if owner[si, sj, 0] != gi or owner[si, sj, 1] != gj:
                owner[si, sj, 0], owner[si, sj, 1] = gi, gj
                var[si, sj] = np.nan
                upper[si, sj] = zr
            elif zr < upper[si, sj]:
                upper[si, sj] = zr


@numba.njit(cache=True, nogil=True)
def grow_variance(var, dvar):
    """``σ² += dvar`` for every known slot (the process noise of one update)."""
    n = var.shape[0]
    for i in range(n):
        for j in range(n):
            if np.isfinite(var[i, j]):
                var[i, j] += dvar


@numba.njit(cache=True, nogil=True)
def window_heights(height, var, owner, upper, ci, cj, out_h, out_var, out_upper):
    """The window as dense arrays in global order; NaN where unknown (bounds: inf).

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
            mine = owner[si, sj, 0] == gi and owner[si, sj, 1] == gj
            out_upper[a, b] = upper[si, sj] if mine else np.inf
            if mine and np.isfinite(var[si, sj]):
                out_h[a, b] = height[si, sj]
                out_var[a, b] = var[si, sj]
            else:
                out_h[a, b] = np.nan
                out_var[a, b] = np.nan
