"""Leg order and a small per-leg container.

The leg order is always LF, RF, LH, RH (the bionic-robot paper). Per-foot arrays are shaped
``(4, ...)`` in that order.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import Generic, TypeVar

T = TypeVar("T")


class Leg(IntEnum):
    """Index of a leg in every per-foot array."""

    LF = 0
    RF = 1
    LH = 2
    RH = 3


LEG_NAMES: tuple[str, str, str, str] = ("LF", "RF", "LH", "RH")


@dataclass(frozen=True)
class Legs(Generic[T]):
    """One value per leg, in the fixed order LF, RF, LH, RH."""

    LF: T
    RF: T
    LH: T
    RH: T

    def __iter__(self):
        return iter((self.LF, self.RF, self.LH, self.RH))

    def __getitem__(self, leg: int | str) -> T:
        name = LEG_NAMES[leg] if isinstance(leg, int) else leg
        return getattr(self, name)

    def as_tuple(self) -> tuple[T, T, T, T]:
        """Return the values as a tuple in leg order."""
        return (self.LF, self.RF, self.LH, self.RH)
