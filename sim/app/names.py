"""Registry names in the application's messages and help strings.

The names always come from their registries (``models.available()``,
``trajopt.GAIT_NAMES``, ``sim.SURFACE_NAMES``, ``sim.TERRAIN_NAMES``, ...), never
from a hand-written list.
"""

from __future__ import annotations


def one_of(names: tuple[str, ...]) -> str:
    """``"a, b or c"``: the names for a help string."""
    names = tuple(names)
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"


def require_name(what: str, name: str, allowed: tuple[str, ...], error: type[Exception]) -> None:
    """Raise ``error("unknown WHAT 'NAME'; available: a, b, c")`` unless ``name`` is allowed."""
    if name not in allowed:
        raise error(f"unknown {what} {name!r}; available: {', '.join(allowed)}")
