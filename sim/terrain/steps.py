"""Steps / stairs along x."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.terrain.base import Terrain
from quadwbc.sim.terrain.registry import register_terrain


@register_terrain("steps", "stairs")
class Steps(Terrain):
    """A staircase along +x: flat at 0 before ``x_start``, then ``n_steps`` treads.

    ``h(x) = step_height * clip(floor((x - x_start) / step_length) + 1, 0, n_steps)``;
    treads are horizontal, so ``n = (0, 0, 1)`` (exact on the treads; the vertical risers
    are not modelled as collision surfaces: a foot over a riser edge sees the higher tread).
    A negative ``step_height`` makes stairs down.

    Args:
        step_height: Rise per step [m].
        step_length: Tread depth [m] (> 0).
        x_start: x of the first riser [m].
        n_steps: Number of steps (>= 1); the top stays flat beyond.
    """


    def __init__(self, step_height: float = 0.05, step_length: float = 0.3,
                 x_start: float = 0.5, n_steps: int = 5):
        if not math.isfinite(step_height):
            raise InvalidParameter("Steps.step_height", step_height, "a finite height [m]")
        if not (math.isfinite(step_length) and step_length > 0):
            raise InvalidParameter("Steps.step_length", step_length, "> 0 m")
        if not math.isfinite(x_start):
            raise InvalidParameter("Steps.x_start", x_start, "a finite x [m]")
        if int(n_steps) != n_steps or n_steps < 1:
            raise InvalidParameter("Steps.n_steps", n_steps, "an integer >= 1")
        self.step_height = float(step_height)
        self.step_length = float(step_length)
        self.x_start = float(x_start)
        self.n_steps = int(n_steps)
        self._n = np.array([0.0, 0.0, 1.0])

    def height(self, x, y):
        """Tread height at ``x`` (independent of ``y``)."""
        k = np.floor((np.asarray(x, dtype=float) - self.x_start) / self.step_length) + 1.0
        h = self.step_height * np.clip(k, 0.0, self.n_steps)
        h = h + 0.0 * np.asarray(y, dtype=float)
        return float(h) if np.ndim(h) == 0 else h

    def normal(self, x, y) -> np.ndarray:
        """``(0, 0, 1)`` (treads)."""
        return np.broadcast_to(self._n, np.broadcast(x, y).shape + (3,)).copy()

    def query(self, xy, h_out, n_out) -> None:
        """Tread heights and vertical normals."""
        h_out[:] = self.height(xy[:, 0], xy[:, 1])
        n_out[:] = self._n

    def describe(self) -> dict[str, Any]:
        """Kind and parameters."""
        return {"kind": self.kind, "step_height": self.step_height,
                "step_length": self.step_length, "x_start": self.x_start,
                "n_steps": self.n_steps}
