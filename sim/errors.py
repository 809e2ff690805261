"""Exceptions of the ``sim`` package: one root (``SimError``), each carrying what explains it."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any


class SimError(Exception):
    """Root of every error raised by ``sim``."""


class InvalidParameter(SimError, ValueError):
    """A parameter outside its allowed range.

    Attributes:
        name: The parameter.
        value: The value given.
        allowed: What is allowed, as a phrase (e.g. ``"> 0"``).
    """

    def __init__(self, name: str, value: Any, allowed: str):
        self.name = name
        self.value = value
        self.allowed = allowed
        super().__init__(f"{name} = {value!r} is invalid; allowed: {allowed}")


class UnknownName(SimError, KeyError):
    """A name (surface, terrain, integrator, ...) that does not exist.

    Attributes:
        kind: What kind of thing was asked for (``"surface"``).
        name: The requested name.
        available: The names that exist.
    """

    def __init__(self, kind: str, name: str, available: Sequence[str]):
        self.kind = kind
        self.name = name
        self.available = tuple(available)
        super().__init__(f"unknown {kind} {name!r}; available: {', '.join(self.available)}")

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class UnknownSurface(UnknownName):
    """A surface name that is not one of the named surfaces."""

    def __init__(self, name: str, available: Sequence[str]):
        super().__init__("surface", name, available)


class UnknownTerrain(UnknownName):
    """A terrain name that is not one of the named terrains."""

    def __init__(self, name: str, available: Sequence[str]):
        super().__init__("terrain", name, available)


class TimestepTooLarge(SimError, ValueError):
    """A physics_dt above the stability bound of the explicit contact integration.

    Attributes:
        physics_dt: The requested step [s].
        bound: The stability bound [s].
        detail: How the bound was computed.
    """

    def __init__(self, physics_dt: float, bound: float, detail: str):
        self.physics_dt = physics_dt
        self.bound = bound
        self.detail = detail
        super().__init__(
            f"physics_dt = {physics_dt:g} s exceeds the stability bound {bound:.3g} s "
            f"({detail}); use physics_dt < {bound:.3g} s or a softer surface"
        )


class InvalidCommand(SimError, ValueError):
    """A torque or command of the wrong shape or with non-finite entries."""


class InvalidState(SimError, ValueError):
    """A configuration or velocity that cannot start a simulation."""


class RobotInTerrain(InvalidState):
    """The robot starts with its base or a foot inside the terrain.

    Attributes:
        what: Which body (``"base"`` or a leg name).
        depth: How deep it is below the surface [m].
        limit: The largest accepted penetration [m].
    """

    def __init__(self, what: str, depth: float, limit: float):
        self.what = what
        self.depth = depth
        self.limit = limit
        super().__init__(
            f"the robot starts inside the terrain: {what} is {depth * 1000:.1f} mm below the "
            f"surface (at most {limit * 1000:.1f} mm allowed); raise the base or lift that foot"
        )


class SimulationDiverged(SimError):
    """The simulation blew up (NaN/Inf, runaway velocity or energy, base below the terrain).

    Raised by :func:`sim.run` after the log so far was saved.

    Attributes:
        t: Simulation time of the detection [s].
        reason: What was detected.
        log: The :class:`sim.Log` up to the divergence (or None).
    """

    def __init__(self, t: float, reason: str, log: Any = None):
        self.t = float(t)
        self.reason = reason
        self.log = log
        where = ""
        path = getattr(log, "path", None) if log is not None else None
        if path:
            where = f"; log so far saved to {path}"
        super().__init__(f"simulation diverged at t = {self.t:.4f} s: {reason}{where}")
