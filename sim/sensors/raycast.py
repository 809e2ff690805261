"""Exact ray casts against the terrains: the first point of the ground along each ray.

A ray ``p(t) = o + t d`` (``|d| = 1``, ``t`` the range [m]) meets the ground solid
``{z <= h(x, y)}`` at the smallest ``t`` in ``[0, t_max]`` with ``z(t) <= h(x(t), y(t))``
(``t = 0`` when the origin is inside); ``inf`` when none. By terrain:

* a plane (``Flat``, ``Slope``): ``h = h_0 + g_x x + g_y y``, so
  ``f(t) = z(t) - h(t) = f_0 + f_1 t`` and ``t = -f_0 / f_1`` when ``f_0 > 0 > f_1``;
* a column profile along x (``Steps``, ``Stones``; ``sim.terrain.solid``): the ray's
  x walks through the columns; in column ``j`` (top ``h_j``) it hits the vertical face
  at entry when ``z(t_in) <= h_j``, else the top at ``t = (h_j - o_z) / d_z`` if that is
  before its exit — the riser faces and the edges are hit exactly;
* a ``Heightfield``: from where the ray comes down to the grid's highest point it walks
  the cells it crosses (a DDA over the grid lines); on each cell the bilinear height
  along the ray is quadratic in ``t``, so ``f`` is, and its first root in the cell is
  solved exactly — the exact first hit, a bump the ray only grazes included;
* ``Patches``: their base terrain; any other ``Terrain``: its ``height`` sampled every
  ``march_step`` [m] along the ray, the first bracket of ``f <= 0`` bisected to rounding,
  vectorised over the rays (a feature thinner than ``march_step`` can be missed).

The compiled kernels are cached by numba like the simulator's (``models.cache``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from quadwbc.sim.terrain.flat import Flat
from quadwbc.sim.terrain.heightfield import Heightfield
from quadwbc.sim.terrain.patches import Patches
from quadwbc.sim.terrain.slope import Slope
from quadwbc.sim.terrain.solid import GEOMETRY_STAIRCASE, column_box, column_count, column_index
from quadwbc.sim.terrain.steps import Steps
from quadwbc.sim.terrain.stones import Stones

#: Bisection steps of a bracketed root (the bracket shrinks by 2^-60: to rounding).
BISECTIONS = 60


@njit(cache=True, nogil=True)
def plane_ranges(o, d, h0, gx, gy, t_max, out):  # pragma: no cover - compiled
    """Ranges [m] to the plane ``z = h0 + gx x + gy y`` (module docstring) into ``out``."""
    f0 = o[2] - h0 - gx * o[0] - gy * o[1]
    for i in range(d.shape[0]):
        if f0 <= 0.0:
            out[i] = 0.0
            continue
        f1 = d[i, 2] - gx * d[i, 0] - gy * d[i, 1]
        t = -f0 / f1 if f1 < 0.0 else math.inf
        out[i] = t if t <= t_max else math.inf


@njit(cache=True, nogil=True)
def column_ray(ox, oz, dx, dz, t_max, code, p1, p2, p3, p4, p5):  # pragma: no cover
    """Range [m] of one ray to a column profile (module docstring), ``inf`` if none."""
    n = column_count(code, p1, p2, p3, p4, p5)
    k = column_index(ox, code, p1, p2, p3, p4, p5)
    a, b, h = column_box(k, code, p1, p2, p3, p4, p5)
    if oz <= h:
        return 0.0
    step = 1 if dx > 0.0 else -1
    while True:
        if dx > 0.0:
            t_out = (b - ox) / dx
        elif dx < 0.0:
            t_out = (a - ox) / dx
        else:
            t_out = math.inf
        if dz < 0.0:
            t_top = (h - oz) / dz
            if t_top <= t_out:
                return t_top if t_top <= t_max else math.inf
        if t_out >= t_max:
            return math.inf
        k += step
        if k < 0 or k > n:
            return math.inf
        a, b, h = column_box(k, code, p1, p2, p3, p4, p5)
        if oz + t_out * dz <= h:
            return t_out  # the vertical face of column k


@njit(cache=True, nogil=True)
def column_ranges(o, d, t_max, tg, out):  # pragma: no cover - compiled
    """:func:`column_ray` of every row of ``d`` from ``o`` into ``out``."""
    for i in range(d.shape[0]):
        out[i] = column_ray(o[0], o[2], d[i, 0], d[i, 2], t_max, tg[0], tg[1], tg[2],
                            tg[3], tg[4], tg[5])


@njit(cache=True, nogil=True)
def _grid_cell(H, x0, y0, res, x, y):  # pragma: no cover - compiled
    """The cell ``(i, j)`` of ``(x, y)`` and its local ``(s, t)`` (``Heightfield._cell``)."""
    nx, ny = H.shape
    u = min(max((x - x0) / res, 0.0), nx - 1.0)
    w = min(max((y - y0) / res, 0.0), ny - 1.0)
    i = min(int(math.floor(u)), nx - 2)
    j = min(int(math.floor(w)), ny - 2)
    return i, j, u - i, w - j


@njit(cache=True, nogil=True)
def grid_height(H, x0, y0, res, x, y):  # pragma: no cover - compiled
    """The bilinear height of ``Heightfield`` (clamped to the grid) at ``(x, y)`` [m]."""
    i, j, s, t = _grid_cell(H, x0, y0, res, x, y)
    return ((1 - s) * (1 - t) * H[i, j] + s * (1 - t) * H[i + 1, j]
            + (1 - s) * t * H[i, j + 1] + s * t * H[i + 1, j + 1])


@njit(cache=True, nogil=True)
def _local(x0, res, o, d, t, lo_idx, n):  # pragma: no cover - compiled
    """``(s_0, s_1)``: the local coordinate ``s = s_0 + s_1 t`` of one axis in its cell.

    Clamped outside the grid (``Heightfield._cell``), where ``s`` is constant.
    """
    u = (o + t * d - x0) / res
    if u <= 0.0 or u >= n - 1.0:
        return min(max(u, 0.0), n - 1.0) - lo_idx, 0.0
    return (o - x0) / res - lo_idx, d / res


@njit(cache=True, nogil=True)
def _next_line(x0, res, o, d, t, n):  # pragma: no cover - compiled
    """The ``t`` after ``t`` where the ray crosses the next grid line of one axis (or inf)."""
    if d == 0.0:
        return math.inf
    u = (o + t * d - x0) / res
    if d > 0.0:
        if u >= n - 1.0:
            return math.inf
        k = 0.0 if u < 0.0 else math.floor(u) + 1.0
    else:
        if u <= 0.0:
            return math.inf
        k = n - 1.0 if u > n - 1.0 else math.ceil(u) - 1.0
    return (x0 + k * res - o) / d


@njit(cache=True, nogil=True)
def _segment_root(H, x0, y0, res, o, d, a, b):  # pragma: no cover - compiled
    """The first ``t`` in ``[a, b]`` with ``z(t) <= h(t)`` on one cell, or -1.

    On the cell of the segment's midpoint ``h = h_00 + p s + q w + c s w`` with ``s, w``
    linear in ``t`` (``_local``), so ``f = z - h = F_0 + F_1 t + F_2 t^2``: ``a`` if
    ``f(a) <= 0``, else its smallest root in ``[a, b]`` (a dip between the ends included).
    """
    tm = 0.5 * (a + b)
    i, j, _, _ = _grid_cell(H, x0, y0, res, o[0] + tm * d[0], o[1] + tm * d[1])
    nx, ny = H.shape
    s0, s1 = _local(x0, res, o[0], d[0], tm, i, nx)
    w0, w1 = _local(y0, res, o[1], d[1], tm, j, ny)
    h00, h10, h01, h11 = H[i, j], H[i + 1, j], H[i, j + 1], H[i + 1, j + 1]
    p, q, c = h10 - h00, h01 - h00, h00 - h10 - h01 + h11
    f0 = o[2] - h00 - p * s0 - q * w0 - c * s0 * w0
    f1 = d[2] - p * s1 - q * w1 - c * (s0 * w1 + s1 * w0)
    f2 = -c * s1 * w1
    if f0 + a * (f1 + a * f2) <= 0.0:
        return a
    best = math.inf
    if f2 == 0.0:
        if f1 < 0.0:
            best = -f0 / f1
    else:
        disc = f1 * f1 - 4.0 * f2 * f0
        if disc >= 0.0:
            r = -0.5 * (f1 + math.copysign(math.sqrt(disc), f1))
            for t in (r / f2, f0 / r if r != 0.0 else math.inf):
                if a <= t < best:
                    best = t
    return best if best <= b else -1.0


@njit(cache=True, nogil=True)
def grid_ranges(o, d, t_max, H, x0, y0, res, h_max, out):  # pragma: no cover - compiled
    """Ranges [m] to a heightfield, cell by cell (module docstring), into ``out``.

    From where the ray comes down to the grid's highest point it walks the cells it
    crosses (the next x or y grid line, as a DDA), solving each cell's quadratic ``f``
    exactly (``_segment_root``); it stops past ``t_max`` or rising above ``h_max``.
    """
    nx, ny = H.shape
    ray = np.empty(3)
    for i in range(d.shape[0]):
        ray[0], ray[1], ray[2] = d[i, 0], d[i, 1], d[i, 2]
        out[i] = math.inf
        t = 0.0
        if o[2] > h_max:  # nothing to meet above the highest point
            if ray[2] >= 0.0:
                continue
            t = (h_max - o[2]) / ray[2]
        while t <= t_max:
            t_next = min(_next_line(x0, res, o[0], ray[0], t, nx),
                         _next_line(y0, res, o[1], ray[1], t, ny), t_max)
            if t_next <= t:  # on a line to rounding: step past it
                t_next = min(t + 1e-12 * (1.0 + t), t_max) if t < t_max else math.inf
            r = _segment_root(H, x0, y0, res, o, ray, t, min(t_next, t_max))
            if r >= 0.0:
                out[i] = r
                break
            if t_next >= t_max or (ray[2] >= 0.0 and o[2] + t_next * ray[2] > h_max):
                break
            t = t_next


def march_ranges(terrain, o: np.ndarray, d: np.ndarray, t_max: float, march_step: float,
                 out: np.ndarray) -> None:
    """Ranges [m] to any terrain's ``height`` by march and bisection, vectorised."""
    n = d.shape[0]
    out.fill(math.inf)
    f0 = o[2] - float(terrain.height(o[0], o[1]))
    if f0 <= 0.0:
        out.fill(0.0)
        return
    lo = np.zeros(n)
    hi = np.full(n, math.inf)
    open_ = np.ones(n, dtype=bool)
    t = 0.0
    while t < t_max and open_.any():
        t_prev, t = t, min(t + march_step, t_max)
        p = o + t * d[open_]
        below = p[:, 2] <= terrain.height(p[:, 0], p[:, 1])
        idx = np.flatnonzero(open_)[below]
        lo[idx], hi[idx] = t_prev, t
        open_[idx] = False
    found = np.isfinite(hi)
    a, b, dd = lo[found], hi[found], d[found]
    for _ in range(BISECTIONS):
        mid = 0.5 * (a + b)
        p = o + mid[:, None] * dd
        below = p[:, 2] <= terrain.height(p[:, 0], p[:, 1])
        b = np.where(below, mid, b)
        a = np.where(below, a, mid)
    out[found] = b


def profile_geometry(terrain) -> np.ndarray | None:
    """The column-profile array of a ``Steps`` (solid or not) or ``Stones``, else None."""
    if isinstance(terrain, Stones):
        return np.asarray(terrain.contact_geometry, dtype=float)
    if isinstance(terrain, Steps):
        return np.array([GEOMETRY_STAIRCASE, terrain.x_start, terrain.step_length,
                         terrain.step_height, float(terrain.n_steps), 0.0])
    return None


def cast_rays(terrain, o_world: np.ndarray, d_world: np.ndarray, t_max: float,
              march_step: float = 0.01, out: np.ndarray | None = None) -> np.ndarray:
    """Range [m] along each unit ray ``d_world`` ``(N, 3)`` from ``o_world`` to the ground.

    ``inf`` where the ground is farther than ``t_max`` [m] or never met; 0 when the origin
    is in the ground (module docstring for the method per terrain).
    """
    o = np.ascontiguousarray(o_world, dtype=float)
    d = np.ascontiguousarray(d_world, dtype=float)
    out = np.empty(d.shape[0]) if out is None else out
    while isinstance(terrain, Patches):
        terrain = terrain.base
    if type(terrain) is Flat:
        plane_ranges(o, d, terrain.height0, 0.0, 0.0, t_max, out)
    elif type(terrain) is Slope:
        gx, gy = terrain.gradient_xy
        plane_ranges(o, d, terrain.height0, gx, gy, t_max, out)
    elif (tg := profile_geometry(terrain)) is not None:
        column_ranges(o, d, t_max, tg, out)
    elif type(terrain) is Heightfield:
        H = np.ascontiguousarray(terrain.heights)
        grid_ranges(o, d, t_max, H, terrain.x0, terrain.y0, terrain.resolution,
                    float(H.max()), out)
    else:
        march_ranges(terrain, o, d, t_max, march_step, out)
    return out

