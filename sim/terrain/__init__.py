"""Terrains: the ground height ``h(x, y)``, its normal and which surface lies where.

``base.Terrain`` is the base class, ``registry`` the name → factory table that
``make_terrain`` reads, and every other module is one terrain that registers itself
(``@register_terrain(name)``). Every module of this folder is imported here, so adding
a terrain is adding one file.
"""

# Not sorted: the import order of the terrains is their registration order (TERRAIN_NAMES).
import importlib  # noqa: I001
import pkgutil

from quadwbc.sim.terrain.base import Terrain
from quadwbc.sim.terrain.registry import (
    make_terrain,
    register_terrain,
    resolve_terrain,
    terrain_names,
)
from quadwbc.sim.terrain.flat import Flat
from quadwbc.sim.terrain.slope import Slope
from quadwbc.sim.terrain.steps import Steps
from quadwbc.sim.terrain.heightfield import Heightfield
from quadwbc.sim.terrain.patches import Patch, Patches, ice_patch
from quadwbc.sim.terrain.stones import Stones

# The terrains not imported by name above register themselves on import.
for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")

#: Every name ``make_terrain`` accepts (from the registry).
TERRAIN_NAMES: tuple[str, ...] = terrain_names()

__all__ = [
    "TERRAIN_NAMES",
    "Flat",
    "Heightfield",
    "Patch",
    "Patches",
    "Slope",
    "Steps",
    "Stones",
    "Terrain",
    "ice_patch",
    "make_terrain",
    "register_terrain",
    "resolve_terrain",
    "terrain_names",
]
