"""An inclined plane."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.terrain.base import Terrain
from quadwbc.sim.terrain.registry import register_terrain


@register_terrain("slope")
class Slope(Terrain):
    """A plane through ``(0, 0, height)`` rising at ``slope_deg`` towards ``direction_deg``.

    ``h(x, y) = height + tan(theta) (x cos(a) + y sin(a))`` with ``theta = slope_deg``,
    ``a = direction_deg`` (0: rising along +x); the normal is
    ``(-tan(theta) cos(a), -tan(theta) sin(a), 1) / sqrt(1 + tan(theta)^2)``.

    Args:
        slope_deg: Inclination [deg], in (-90, 90).
        direction_deg: Direction of steepest ascent in the xy plane [deg].
        height: Height at the origin [m].
    """


    def __init__(self, slope_deg: float = 10.0, direction_deg: float = 0.0, height: float = 0.0):
        if not (math.isfinite(slope_deg) and -90.0 < slope_deg < 90.0):
            raise InvalidParameter("Slope.slope_deg", slope_deg, "an angle in (-90, 90) degrees")
        if not math.isfinite(direction_deg) or not math.isfinite(height):
            raise InvalidParameter("Slope.direction_deg/height", (direction_deg, height), "finite")
        self.slope_deg = float(slope_deg)
        self.direction_deg = float(direction_deg)
        self.height0 = float(height)
        t = math.tan(math.radians(slope_deg))
        a = math.radians(direction_deg)
        self._gx, self._gy = t * math.cos(a), t * math.sin(a)
        self._n = np.array([-self._gx, -self._gy, 1.0]) / math.sqrt(1.0 + t * t)

    @property
    def angle(self) -> float:
        """Inclination [rad]."""
        return math.radians(self.slope_deg)

    @property
    def gradient_xy(self) -> tuple[float, float]:
        """``(gx, gy) = tan(theta) (cos(a), sin(a))``: the constant ``(dh/dx, dh/dy)``."""
        return self._gx, self._gy

    def height(self, x, y):
        """``h = height + gx x + gy y``."""
        return self.height0 + self._gx * np.asarray(x) + self._gy * np.asarray(y)

    def normal(self, x, y) -> np.ndarray:
        """The constant plane normal."""
        return np.broadcast_to(self._n, np.broadcast(x, y).shape + (3,)).copy()

    def query(self, xy, h_out, n_out) -> None:
        """Heights of the plane and its constant normal."""
        h_out[:] = self.height0 + self._gx * xy[:, 0] + self._gy * xy[:, 1]
        n_out[:] = self._n

    def describe(self) -> dict[str, Any]:
        """Kind and parameters."""
        return {"kind": self.kind, "slope_deg": self.slope_deg,
                "direction_deg": self.direction_deg, "height": self.height0}
