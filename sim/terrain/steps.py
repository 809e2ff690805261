"""Steps / stairs along x."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.terrain.base import Terrain, geometry_array
from quadwbc.sim.terrain.registry import register_terrain
from quadwbc.sim.terrain.solid import GEOMETRY_STAIRCASE, staircase_distance


@register_terrain("steps", "stairs")
class Steps(Terrain):
    """A staircase along +x: flat at 0 before ``x_start``, then ``n_steps`` treads.

    ``h(x) = step_height * clip(floor((x - x_start) / step_length) + 1, 0, n_steps)``;
    treads are horizontal, so ``height`` / ``normal`` / ``query`` give ``n = (0, 0, 1)``.
    The contact treats the stairs as a solid (``solid``, the default): a foot sphere meets
    the treads, the vertical riser faces and the edges, with the penetration and normal
    of the signed distance to the solid (``sim.terrain.solid``), so a toe can catch on
    a riser. With ``solid=False`` the stairs are a height function: a sphere over a
    riser sees the tread under its centre. A negative ``step_height`` makes stairs down.

    Args:
        step_height: Rise per step [m].
        step_length: Tread depth [m] (> 0).
        x_start: x of the first riser [m].
        n_steps: Number of steps (>= 1); the top stays flat beyond.
        solid: Contact with the solid (faces and edges) rather than the height function.
    """

    def __init__(self, step_height: float = 0.05, step_length: float = 0.3,
                 x_start: float = 0.5, n_steps: int = 5, solid: bool = True):
        if not math.isfinite(step_height):
            raise InvalidParameter("Steps.step_height", step_height, "a finite height [m]")
        if not (math.isfinite(step_length) and step_length > 0):
            raise InvalidParameter("Steps.step_length", step_length, "> 0 m")
        if not math.isfinite(x_start):
            raise InvalidParameter("Steps.x_start", x_start, "a finite x [m]")
        if int(n_steps) != n_steps or n_steps < 1:
            raise InvalidParameter("Steps.n_steps", n_steps, "an integer >= 1")
        if solid not in (True, False):  # 1.0 / 0.0 from the command line count
            raise InvalidParameter("Steps.solid", solid, "True/False (1/0)")
        self.step_height = float(step_height)
        self.step_length = float(step_length)
        self.x_start = float(x_start)
        self.n_steps = int(n_steps)
        self.solid = bool(solid)
        self._n = np.array([0.0, 0.0, 1.0])
        self._geometry = geometry_array(GEOMETRY_STAIRCASE, self.x_start, self.step_length,
                                        self.step_height, self.n_steps) if self.solid \
            else super().contact_geometry

    def height(self, x, y):
        """Tread height at ``x`` (independent of ``y``)."""
        k = np.floor((np.asarray(x, dtype=float) - self.x_start) / self.step_length) + 1.0
        h = self.step_height * np.clip(k, 0.0, self.n_steps)
        h = h + 0.0 * np.asarray(y, dtype=float)
        return float(h) if np.ndim(h) == 0 else h

    def normal(self, x, y) -> np.ndarray:
        """``(0, 0, 1)`` (treads)."""
        return np.broadcast_to(self._n, np.broadcast(x, y).shape + (3,)).copy()

    @property
    def contact_geometry(self) -> np.ndarray:
        """The read-only contact geometry: the staircase solid, or the height function.

        ``[GEOMETRY_STAIRCASE, x_start, step_length, step_height, n_steps]`` if ``solid``.
        """
        return self._geometry

    def signed_distance(self, p) -> tuple[float, np.ndarray]:
        """Signed distance [m] of the point ``p`` ``(3,)`` to the solid and its unit normal.

        ``phi > 0`` outside (the normal points from the closest point of the solid to
        ``p``), ``phi < 0`` inside (towards the exit of least depth); see
        ``sim.terrain.solid``.
        """
        phi, nx, nz = staircase_distance(float(p[0]), float(p[2]), self.x_start,
                                         self.step_length, self.step_height,
                                         float(self.n_steps))
        return float(phi), np.array([nx, 0.0, nz])

    def query(self, xy, h_out, n_out) -> None:
        """Tread heights and vertical normals."""
        h_out[:] = self.height(xy[:, 0], xy[:, 1])
        n_out[:] = self._n

    def describe(self) -> dict[str, Any]:
        """Kind and parameters."""
        return {"kind": self.kind, "step_height": self.step_height,
                "step_length": self.step_length, "x_start": self.x_start,
                "n_steps": self.n_steps, **({} if self.solid else {"solid": False})}
