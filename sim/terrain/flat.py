"""Flat ground: a horizontal plane."""

from __future__ import annotations

from typing import Any

import numpy as np

from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.terrain.base import Terrain
from quadwbc.sim.terrain.registry import register_terrain


@register_terrain("flat")
class Flat(Terrain):
    """A horizontal plane ``h(x, y) = height``.

    Args:
        height: Ground height [m].
    """


    def __init__(self, height: float = 0.0):
        if not np.isfinite(height):
            raise InvalidParameter("Flat.height", height, "a finite height [m]")
        self.height0 = float(height)
        self._n = np.array([0.0, 0.0, 1.0])

    def height(self, x, y):
        """``h = height`` everywhere."""
        return np.full(np.broadcast(x, y).shape, self.height0) if np.ndim(x) or np.ndim(y) \
            else self.height0

    def normal(self, x, y) -> np.ndarray:
        """``n = (0, 0, 1)`` everywhere."""
        return np.broadcast_to(self._n, np.broadcast(x, y).shape + (3,)).copy()

    def query(self, xy, h_out, n_out) -> None:
        """Constant height and normal (no allocation)."""
        h_out.fill(self.height0)
        n_out[:] = self._n

    def describe(self) -> dict[str, Any]:
        """``{"kind": "flat", "height": ...}``."""
        return {"kind": self.kind, "height": self.height0}
