"""What every cost and constraint may read from a problem: the :class:`TermContext` protocol.

Both problems' contexts satisfy it — the kinodynamic :class:`trajopt.ocp.context.OCPContext`
and the single-rigid-body :class:`trajopt.srbd.context.SRBDContext` — so a term that
only needs these names (integration, friction pyramid, periodicity, velocity tracking,
smoothness, force regularization) serves both. The term bases
(:mod:`trajopt.ocp.constraints.base`, :mod:`trajopt.ocp.costs.base`) are typed by this
protocol and import no context, which keeps the import graph acyclic.
"""

from __future__ import annotations

from typing import Protocol

import casadi as ca
import numpy as np

from quadwbc.models.robot import Robot
from quadwbc.trajopt.ocp.parameters import PARAMETER_NAMES
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.ocp.variables import OCPVariables


class TermContext(Protocol):
    """Variables, parameters and knot expressions shared by the problems.

    Both contexts subclass it explicitly, which gives them the accessors below
    (they need ``schedule``, ``p`` and the scaled forces ``_f`` at knots ``0..N``).

    Attributes:
        robot: The robot.
        schedule: Contact schedule at the knots ``0..N``.
        var: Decision variables (knots ``0..N−1``).
        p: Parameter vector (:data:`trajopt.ocp.parameters.PARAMETER_NAMES` order).
        x, u: Coordinates and their rates per knot ``0..N`` (knot N = the stride
            motion ``G`` of knot 0: periodic by construction).
        g: ``|gravity|`` [m/s²].
        weight: ``m g`` [N]; physical force = ``weight * f``.
    """

    robot: Robot
    schedule: KnotSchedule
    var: OCPVariables
    p: ca.SX
    x: list
    u: list
    g: float
    weight: float

    _f: list

    @property
    def n_intervals(self) -> int:
        """``N``."""
        return self.schedule.n_intervals

    def param(self, name: str) -> ca.SX:
        """The parameter called ``name`` (one of ``PARAMETER_NAMES``)."""
        return self.p[PARAMETER_NAMES.index(name)]

    def scaled_forces(self, k: int) -> ca.SX:
        """``F / (m g)`` at knot ``k = 0..N``, (3, 4), zero columns in swing."""
        return self._f[k]

    def variable_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lbw, ubw)`` the variables carry themselves, before any term tightens them.

        Default: free (``∓inf``). A context with variables that enter no expression
        fixes them here (:meth:`trajopt.srbd.context.SRBDContext.variable_bounds`).
        """
        return np.full(self.var.size, -np.inf), np.full(self.var.size, np.inf)
