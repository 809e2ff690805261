"""The terrain base class: the ground height ``h(x, y)``, its unit normal, its surfaces.

A foot sphere of radius ``r`` centred at ``p`` penetrates by
``delta = r - (p_z - h(p_x, p_y)) n_z`` along the normal ``n`` at ``(p_x, p_y)``: the exact
sphere-plane distance for planar pieces (flat, slope, step treads, and each bilinear
heightfield cell to first order). A solid terrain (the steps) overrides
``contact_geometry``: the contact then uses the signed distance to its solid, faces and
edges included (``sim.terrain.solid``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from quadwbc.sim.terrain.solid import GEOMETRY_COLS, GEOMETRY_HEIGHT


def geometry_array(*values: float) -> np.ndarray:
    """A read-only ``contact_geometry`` array: ``values`` then zeros (``GEOMETRY_COLS``)."""
    out = np.zeros(GEOMETRY_COLS)
    out[:len(values)] = values
    out.flags.writeable = False
    return out


_HEIGHT_FUNCTION = geometry_array(GEOMETRY_HEIGHT)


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

    @property
    def contact_geometry(self) -> np.ndarray:
        """How the compiled contact meets this terrain (``sim.terrain.solid``), read-only.

        A height function here: ``[GEOMETRY_HEIGHT, 0, 0, 0, 0, 0]``.
        """
        return _HEIGHT_FUNCTION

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
