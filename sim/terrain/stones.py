"""Stepping stones along x: a start platform, stones over pits, an end platform."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.terrain.base import Terrain, geometry_array
from quadwbc.sim.terrain.registry import register_terrain
from quadwbc.sim.terrain.solid import GEOMETRY_STONES, column_distance


@register_terrain("stones")
class Stones(Terrain):
    """Stepping stones: a platform, ``n_stones`` stones across the path, a platform.

    Along +x: the start platform up to ``x_start``, then ``n_stones + 1`` pits of width
    ``gap`` and floor ``-depth`` with a stone of length ``stone_length`` between each
    two, then the end platform; platforms and stones have their tops at ``z = 0`` and
    span every ``y`` (the course is a profile along x). ``h(x) = 0`` over a platform or
    a stone and ``-depth`` over a pit; treads and pit floors are horizontal, so
    ``height`` / ``normal`` / ``query`` give ``n = (0, 0, 1)``. The contact meets the
    solid (``sim.terrain.solid``): a foot sphere catches on a stone's vertical faces and
    edges and stands on a pit's floor, ``depth`` below, where ``in_gap`` is True.
    ``sim.terrain.courses.stones_for(robot)`` scales the course to a robot's legs.

    Args:
        x_start: x of the start platform's edge [m].
        stone_length: Length of each stone along x [m] (> 0).
        gap: Width of each pit along x [m] (> 0).
        depth: Depth of the pits below the tops [m] (> 0).
        n_stones: Number of stones (>= 1).
    """

    def __init__(self, x_start: float = 0.5, stone_length: float = 0.12, gap: float = 0.1,
                 depth: float = 0.4, n_stones: int = 6):
        if not math.isfinite(x_start):
            raise InvalidParameter("Stones.x_start", x_start, "a finite x [m]")
        for name, value in (("stone_length", stone_length), ("gap", gap), ("depth", depth)):
            if isinstance(value, bool) or not (isinstance(value, (int, float))
                                               and math.isfinite(value) and value > 0):
                raise InvalidParameter(f"Stones.{name}", value, "a length > 0 m")
        if isinstance(n_stones, bool) or int(n_stones) != n_stones or n_stones < 1:
            raise InvalidParameter("Stones.n_stones", n_stones, "an integer >= 1")
        self.x_start = float(x_start)
        self.stone_length = float(stone_length)
        self.gap = float(gap)
        self.depth = float(depth)
        self.n_stones = int(n_stones)
        self._n = np.array([0.0, 0.0, 1.0])
        self._geometry = geometry_array(GEOMETRY_STONES, self.x_start, self.gap,
                                        self.stone_length, self.depth, self.n_stones)

    @property
    def x_end(self) -> float:
        """X of the end platform's edge [m]."""
        return self.x_start + self.n_stones * (self.gap + self.stone_length) + self.gap

    def stone_bounds(self) -> np.ndarray:
        """``(n_stones, 2)`` x ranges ``[start, end]`` of the stones [m], in order."""
        k = np.arange(self.n_stones)
        a = self.x_start + (k + 1) * self.gap + k * self.stone_length
        return np.stack([a, a + self.stone_length], axis=-1)

    def in_gap(self, x, y=None):
        """Whether ``(x, y)`` lies over a pit (open interval in x; any ``y``).

        ``u = x - x_start``, period ``p = gap + stone_length``: in a pit when
        ``0 < u < x_end - x_start`` and ``0 < u - p floor(u / p) < gap``.
        """
        u = np.asarray(x, dtype=float) - self.x_start
        p = self.gap + self.stone_length
        r = u - p * np.floor(u / p)
        out = (u > 0.0) & (u < self.x_end - self.x_start) & (r > 0.0) & (r < self.gap)
        if y is not None:
            out = np.broadcast_arrays(out, np.asarray(y))[0]
        return bool(out) if np.ndim(out) == 0 else out

    def height(self, x, y):
        """``0`` over a platform or a stone, ``-depth`` over a pit (independent of ``y``)."""
        xa = np.asarray(x, dtype=float)
        u = xa - self.x_start
        p = self.gap + self.stone_length
        r = u - p * np.floor(u / p)
        pit = (u >= 0.0) & (u < self.x_end - self.x_start) & (r < self.gap)
        h = np.where(pit, -self.depth, 0.0) + 0.0 * np.asarray(y, dtype=float)
        return float(h) if np.ndim(h) == 0 else h

    def normal(self, x, y) -> np.ndarray:
        """``(0, 0, 1)`` (tops and floors)."""
        return np.broadcast_to(self._n, np.broadcast(x, y).shape + (3,)).copy()

    @property
    def contact_geometry(self) -> np.ndarray:
        """``[GEOMETRY_STONES, x_start, gap, stone_length, depth, n_stones]``, read-only."""
        return self._geometry

    def signed_distance(self, p) -> tuple[float, np.ndarray]:
        """Signed distance [m] of the point ``p`` ``(3,)`` to the solid and its unit normal.

        ``phi > 0`` outside, ``phi < 0`` inside (``sim.terrain.solid``).
        """
        g = self._geometry
        phi, nx, nz = column_distance(float(p[0]), float(p[2]), g[0], g[1], g[2], g[3],
                                      g[4], g[5])
        return float(phi), np.array([nx, 0.0, nz])

    def query(self, xy, h_out, n_out) -> None:
        """Heights and vertical normals."""
        h_out[:] = self.height(xy[:, 0], xy[:, 1])
        n_out[:] = self._n

    def describe(self) -> dict[str, Any]:
        """Kind and parameters."""
        return {"kind": self.kind, "x_start": self.x_start,
                "stone_length": self.stone_length, "gap": self.gap, "depth": self.depth,
                "n_stones": self.n_stones}
