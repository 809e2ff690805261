"""The contract of a cost term: one unweighted scalar expression.

The weight is not part of the term: it belongs to its registration in a
:class:`trajopt.ocp.costs.cost_sum.CostSum` (as in Crocoddyl's
``CostModelSum.addCost(name, cost, weight)``), so the same term serves problems that
weigh it differently. Adding a cost is one file here plus one ``add`` line in the
problem builder.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import casadi as ca

from quadwbc.trajopt.ocp.term_context import TermContext


class Cost(ABC):
    """A term of the objective (unweighted; named and weighted where it is registered)."""

    @abstractmethod
    def value(self, ctx: TermContext) -> ca.SX:
        """The unweighted scalar expression."""
