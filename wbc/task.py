"""Base class of a QP cost term: weighted least squares on the decision vector."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from quadwbc.wbc.context import TickContext
from quadwbc.wbc.layout import VariableLayout


class Task(ABC):
    """A cost ``Σ_k w_k (A_k x - b_k)²`` over ``dim`` rows.

    The builder gives each task views of its rows of a stacked matrix; ``setup`` writes
    what never changes (once), ``update`` what changes per tick, including the per-row
    weights ``w`` (e.g. zero for a foot not in swing). ``error`` holds the norm of the
    task's tracking error after ``update`` (for diagnostics).

    A task whose rows each have a single constant nonzero entry (written in ``setup``)
    sets ``diagonal = True``: the builder then adds ``w c²`` to the diagonal of ``H``
    instead of multiplying its rows out.

    Attributes:
        name: Short name used in diagnostics and in the problem's row map.
        diagonal: Whether every row is ``c_k x_{j_k}`` with constant ``c_k, j_k``.
        dim: Number of rows.
        error: Norm of the task error at the last update.
    """

    name: str = "task"
    diagonal: bool = False

    def __init__(self, dim: int):
        self.dim = dim
        self.error = 0.0

    def setup(self, layout: VariableLayout, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:  # noqa: B027
        """Write the constant part of the rows (default: nothing)."""

    @abstractmethod
    def update(self, ctx: TickContext, A: np.ndarray, b: np.ndarray, w: np.ndarray) -> None:
        """Write the rows ``A`` (``dim × n``), targets ``b`` and weights ``w`` of this tick."""
