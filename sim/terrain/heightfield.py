"""A seeded rough heightfield with bilinear interpolation."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.terrain.base import Terrain
from quadwbc.sim.terrain.registry import register_terrain


@register_terrain("heightfield", "rough")
class Heightfield(Terrain):
    """Heights on a regular grid, interpolated bilinearly (exact height and normal).

    In the cell ``[x_i, x_i + d] x [y_j, y_j + d]`` with ``s = (x - x_i)/d``,
    ``t = (y - y_j)/d``: ``h = (1-s)(1-t) h00 + s(1-t) h10 + (1-s)t h01 + s t h11``; the
    normal is ``(-dh/dx, -dh/dy, 1)`` normalised with ``dh/dx = ((1-t)(h10-h00) +
    t(h11-h01))/d`` and ``dh/dy = ((1-s)(h01-h00) + s(h11-h10))/d``. Outside the grid
    the border heights extend (clamped coordinates). The random heights are uniform in
    ``[-amplitude, amplitude]`` from ``numpy.random.default_rng(seed)``, with the cells
    within ``flat_radius`` of the origin set to 0 so a robot can start there.

    Args:
        amplitude: Half range of the random heights [m] (>= 0).
        resolution: Grid spacing [m] (> 0).
        size_x: Extent along x [m], centred on the origin.
        size_y: Extent along y [m], centred on the origin.
        seed: Seed of the generator.
        flat_radius: Radius around the origin kept at height 0 [m].
        heights: Optional explicit grid ``(nx, ny)`` (overrides the random one).
    """


    def __init__(self, amplitude: float = 0.02, resolution: float = 0.1, size_x: float = 6.0,
                 size_y: float = 6.0, seed: int = 0, flat_radius: float = 0.5,
                 heights: np.ndarray | None = None):
        for name, value, ok, allowed in (
            ("amplitude", amplitude, amplitude >= 0, ">= 0 m"),
            ("resolution", resolution, resolution > 0, "> 0 m"),
            ("size_x", size_x, size_x > 0, "> 0 m"),
            ("size_y", size_y, size_y > 0, "> 0 m"),
            ("flat_radius", flat_radius, flat_radius >= 0, ">= 0 m"),
        ):
            if not (math.isfinite(value) and ok):
                raise InvalidParameter(f"Heightfield.{name}", value, allowed)
        self.amplitude = float(amplitude)
        self.resolution = float(resolution)
        self.seed = int(seed)
        self.flat_radius = float(flat_radius)
        heights_given = heights is not None
        if heights is None:
            nx = int(round(size_x / resolution)) + 1
            ny = int(round(size_y / resolution)) + 1
            rng = np.random.default_rng(seed)
            heights = amplitude * rng.uniform(-1.0, 1.0, size=(nx, ny))
            self.x0 = -0.5 * (nx - 1) * resolution
            self.y0 = -0.5 * (ny - 1) * resolution
            gx = self.x0 + resolution * np.arange(nx)
            gy = self.y0 + resolution * np.arange(ny)
            r = np.hypot(gx[:, None], gy[None, :])
            heights[r <= flat_radius + resolution] = 0.0
        else:
            heights = np.array(heights, dtype=float)
            if heights.ndim != 2 or min(heights.shape) < 2 or not np.all(np.isfinite(heights)):
                raise InvalidParameter("Heightfield.heights", heights.shape,
                                       "a finite (nx >= 2, ny >= 2) grid")
            self.x0 = -0.5 * (heights.shape[0] - 1) * resolution
            self.y0 = -0.5 * (heights.shape[1] - 1) * resolution
        self.explicit = heights_given
        self.heights = heights
        self.heights.setflags(write=False)
        self.nx, self.ny = heights.shape

    def _cell(self, x, y):
        d = self.resolution
        u = np.clip((np.asarray(x, dtype=float) - self.x0) / d, 0.0, self.nx - 1.0)
        w = np.clip((np.asarray(y, dtype=float) - self.y0) / d, 0.0, self.ny - 1.0)
        i = np.minimum(np.floor(u).astype(np.intp), self.nx - 2)
        j = np.minimum(np.floor(w).astype(np.intp), self.ny - 2)
        s, t = u - i, w - j
        H = self.heights
        return s, t, H[i, j], H[i + 1, j], H[i, j + 1], H[i + 1, j + 1]

    def height(self, x, y):
        """Bilinear height."""
        s, t, h00, h10, h01, h11 = self._cell(x, y)
        h = (1 - s) * (1 - t) * h00 + s * (1 - t) * h10 + (1 - s) * t * h01 + s * t * h11
        return float(h) if np.ndim(h) == 0 else h

    def gradient(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """``(dh/dx, dh/dy)`` of the bilinear interpolant (0 outside the grid)."""
        s, t, h00, h10, h01, h11 = self._cell(x, y)
        d = self.resolution
        hx = ((1 - t) * (h10 - h00) + t * (h11 - h01)) / d
        hy = ((1 - s) * (h01 - h00) + s * (h11 - h10)) / d
        xa, ya = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        x_max = self.x0 + (self.nx - 1) * d
        y_max = self.y0 + (self.ny - 1) * d
        hx = np.where((xa < self.x0) | (xa > x_max), 0.0, hx)
        hy = np.where((ya < self.y0) | (ya > y_max), 0.0, hy)
        return hx, hy

    def normal(self, x, y) -> np.ndarray:
        """``(-hx, -hy, 1) / |.|``."""
        hx, hy = self.gradient(x, y)
        n = np.stack(np.broadcast_arrays(-hx, -hy, np.ones_like(hx)), axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def describe(self) -> dict[str, Any]:
        """The constructor's arguments (``Heightfield(**params)`` rebuilds this field).

        An explicit grid is recorded as nested lists; a random one by its seed.
        """
        out = {"kind": self.kind, "amplitude": self.amplitude, "resolution": self.resolution,
               "size_x": (self.nx - 1) * self.resolution,
               "size_y": (self.ny - 1) * self.resolution, "seed": self.seed,
               "flat_radius": self.flat_radius}
        if self.explicit:
            out["heights"] = self.heights.tolist()
        return out
