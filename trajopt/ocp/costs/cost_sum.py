"""The objective as a weighted sum of named cost terms (Crocoddyl's ``CostModelSum``).

``J = Σ_c w_c J_c`` over the registered terms, in registration order.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from numbers import Real

from quadwbc.trajopt.errors import InvalidProblemTerm
from quadwbc.trajopt.ocp.costs.base import Cost


@dataclass(frozen=True)
class WeightedCost:
    """One registered term ``w_c J_c``.

    Attributes:
        name: Unique name of the term in its sum.
        cost: The unweighted term ``J_c``.
        weight: Its multiplier ``w_c``.
    """

    name: str
    cost: Cost
    weight: float


class CostSum:
    """Named cost terms with their weights, in registration order."""

    def __init__(self):
        self._terms: list[WeightedCost] = []

    def add(self, name: str, cost: Cost, weight: float) -> CostSum:
        """Register ``weight * cost`` under ``name`` (returns the sum, for chaining).

        Raises:
            InvalidProblemTerm: ``name`` is already registered, or ``weight`` is not a
                finite number >= 0.
        """
        if any(t.name == name for t in self._terms):
            raise InvalidProblemTerm(name, "cost registered twice")
        if isinstance(weight, bool) or not (isinstance(weight, Real) and math.isfinite(weight)
                                            and weight >= 0):
            raise InvalidProblemTerm(name, f"cost weight must be a finite number >= 0, "
                                           f"got {weight!r}")
        self._terms.append(WeightedCost(name, cost, float(weight)))
        return self

    def __iter__(self) -> Iterator[WeightedCost]:
        return iter(self._terms)

    def __len__(self) -> int:
        return len(self._terms)

    @property
    def names(self) -> tuple[str, ...]:
        """The terms' names, in registration order."""
        return tuple(t.name for t in self._terms)
