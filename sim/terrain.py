"""Terrain: the ground height ``h(x, y)``, its unit normal and which surface lies where.

``Terrain`` is the base class; ``Flat`` is here, the others live one per file
(``terrain_slope.py``, ``terrain_steps.py``, ``terrain_heightfield.py``,
``terrain_patches.py``). ``make_terrain(name, **params)`` builds one by name.

A foot sphere of radius ``r`` centred at ``p`` penetrates by
``delta = r - (p_z - h(p_x, p_y)) n_z`` along the normal ``n`` at ``(p_x, p_y)``: the exact
sphere-plane distance for planar pieces (flat, slope, step treads, and each bilinear
heightfield cell to first order).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from quadwbc.sim.errors import InvalidParameter, UnknownTerrain


class Terrain:
    """Base class: subclasses implement ``height`` and ``normal`` for scalars or arrays."""

    #: Registry name (``make_terrain``).
    kind: str = "terrain"

    def height(self, x, y):
        """Ground height [m] at ``(x, y)`` (scalars or broadcastable arrays)."""
        raise NotImplementedError

    def normal(self, x, y) -> np.ndarray:
        """Upward unit normal at ``(x, y)``, shape ``(..., 3)``."""
        raise NotImplementedError

    def surface_at(self, x: float, y: float):
        """The surface (``Surface`` or name) at ``(x, y)``; None means the simulator's default."""
        return None

    # -- used by the simulator -------------------------------------------------------
    @property
    def patch_surfaces(self) -> tuple:
        """The surfaces carried by the terrain itself (patches), in index order 1, 2, ..."""
        return ()

    def surface_index(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Per point: 0 for the default surface, ``i`` for ``patch_surfaces[i - 1]``."""
        return np.zeros(np.shape(x), dtype=np.intp)

    def query(self, xy: np.ndarray, h_out: np.ndarray, n_out: np.ndarray) -> None:
        """Heights and normals at the rows of ``xy`` ``(k, 2)``, written into the outputs."""
        x, y = xy[:, 0], xy[:, 1]
        h_out[:] = self.height(x, y)
        n_out[:] = self.normal(x, y)

    def describe(self) -> dict[str, Any]:
        """JSON-able description (for log metadata)."""
        return {"kind": self.kind}

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v!r}" for k, v in self.describe().items() if k != "kind")
        return f"{type(self).__name__}({params})"


class Flat(Terrain):
    """A horizontal plane ``h(x, y) = height``.

    Args:
        height: Ground height [m].
    """

    kind = "flat"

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


def _registry() -> dict[str, Any]:
    from quadwbc.sim.terrain_heightfield import Heightfield
    from quadwbc.sim.terrain_patches import ice_patch
    from quadwbc.sim.terrain_slope import Slope
    from quadwbc.sim.terrain_steps import Steps

    return {
        "flat": Flat,
        "slope": Slope,
        "steps": Steps,
        "stairs": Steps,
        "heightfield": Heightfield,
        "rough": Heightfield,
        "ice_patch": ice_patch,
    }


TERRAIN_NAMES: tuple[str, ...] = (
    "flat", "slope", "steps", "stairs", "heightfield", "rough", "ice_patch"
)


def make_terrain(name: str, **params) -> Terrain:
    """Build a terrain by name with its keyword parameters.

    Names: ``flat(height)``, ``slope(slope_deg, direction_deg)``,
    ``steps``/``stairs(step_height, step_length, x_start, n_steps)``,
    ``heightfield``/``rough(amplitude, resolution, size_x, size_y, seed)``,
    ``ice_patch(x_min, x_max, y_min, y_max)`` (an ``ice`` patch on the default surface).

    Raises:
        UnknownTerrain: The name does not exist (the message lists the names).
    """
    reg = _registry()
    if name not in reg:
        raise UnknownTerrain(name, TERRAIN_NAMES)
    return reg[name](**params)


def resolve_terrain(terrain: str | Terrain) -> Terrain:
    """A ``Terrain`` from a name (default parameters) or a ``Terrain``."""
    if isinstance(terrain, Terrain):
        return terrain
    if isinstance(terrain, str):
        return make_terrain(terrain)
    raise InvalidParameter("terrain", terrain,
                           f"a sim Terrain or one of {', '.join(TERRAIN_NAMES)}")
