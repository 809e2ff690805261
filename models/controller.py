"""``Controller``: the contract between the run loop and any controller.

It lives in ``models`` beside ``SensorReadings`` and ``Command`` because both sides speak
it: the simulator's run loop calls it, the controllers in ``wbc`` implement it, and
``models`` imports no sibling. The protocols are structural: a user's class conforms by
having the methods, with no import of this module.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

from quadwbc.models.state import Command, SensorReadings


@runtime_checkable
class Controller(Protocol):
    """Turns the readings of one control tick into a command.

    The run loop calls ``reset()`` once before the first tick, then
    ``controller(t, readings)`` every ``control_dt`` seconds.
    """

    def reset(self) -> None:
        """Forget all state of a previous run (warm starts, filters, counters)."""

    def __call__(self, t: float, readings: SensorReadings) -> Command:
        """Return the command for time ``t`` [s] from the sensor ``readings``."""


@runtime_checkable
class DiagnosedController(Controller, Protocol):
    """A controller that also reports named per-tick diagnostics for the ``Log``.

    Attributes:
        diagnostic_names: The keys ``diagnostics()`` returns, in a fixed order; the
            run loop sizes the log's diagnostics columns from it.
    """

    diagnostic_names: tuple[str, ...]

    def diagnostics(self) -> Mapping[str, float]:
        """Return the last tick's diagnostics, keyed by ``diagnostic_names``."""


@runtime_checkable
class RowDiagnosedController(DiagnosedController, Protocol):
    """A diagnosed controller that can write its diagnostics into a preallocated row.

    The run loop prefers ``diagnostics_into`` (no dict per tick); the values and their
    order are those of ``diagnostics()``.
    """

    def diagnostics_into(self, row) -> None:
        """Write the last tick's diagnostics into ``row`` (``(len(diagnostic_names),)``)."""
