"""Base class of a QP cost term: weighted least squares on the decision vector."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.layout import VariableLayout


def array_entry(array: str, i: int, doc: str) -> property:
    """A read-only float property: entry ``i`` of the task's array attribute ``array``.

    For settings a task copies into the array its kernel reads: reading them shows what
    the kernel uses, and assigning raises ``AttributeError`` (build a new task instead).
    """
    return property(lambda self: float(getattr(self, array)[i]), doc=doc)


class Task(ABC):
    """A cost ``s Σ_k w_k (A_k x - b_k)²`` over ``dim`` rows.

    ``s`` is the weight of the task's registration in the :class:`wbc.Stack`
    (``Stack.add_task(name, task, weight)``); the task writes its rows ``A_k``, targets
    ``b_k`` and relative row weights ``w_k`` (e.g. 0 for a foot not in swing, 1
    otherwise). The builder gives each task views of its rows of a stacked matrix;
    ``setup`` writes what never changes (once), ``update`` what changes per tick.

    Errors: a task names its tracking-error norms in ``error_names`` and writes them
    into ``errors`` (same length) in ``update``; the controller logs them as
    ``err_<registration name>_<error name>`` (``err_<registration name>`` for the
    empty name). ``errors`` is written in place, never rebound: the controller may
    replace it by a view of its diagnostics row.

    A task whose rows each have a single constant nonzero entry (written in ``setup``)
    sets ``diagonal = True``: the builder then adds ``s w c²`` to the diagonal of ``H``
    instead of multiplying its rows out.

    Attributes:
        diagonal: Whether every row is ``c_k x_{j_k}`` with constant ``c_k, j_k``.
        error_names: Names of the error norms this task reports (``("",)``: one, named
            by the registration; ``()``: none).
        dim: Number of rows.
        errors: The error norms of the last update, ``(len(error_names),)``.
    """

    diagonal: bool = False
    error_names: tuple[str, ...] = ("",)

    def __init__(self, dim: int):
        self.dim = dim
        self.errors = np.zeros(len(self.error_names))

    def reset(self) -> None:  # noqa: B027
        """Forget any state of a previous run (default: nothing)."""

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:  # noqa: B027
        """Write the constant part of the rows (default: nothing)."""

    @abstractmethod
    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write the rows ``A`` (``dim × n``), targets ``b`` and weights ``w`` of this tick."""
