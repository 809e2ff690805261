"""What the single-rigid-body terms read: the :class:`RigidBodyContext` protocol.

:class:`trajopt.srbd.context.SRBDContext` satisfies it; the terms
(:mod:`trajopt.ocp.constraints.rigid_body_dynamics`,
:mod:`trajopt.ocp.constraints.foothold_reach`, :mod:`trajopt.ocp.costs.body_posture`)
import only this protocol, not the SRBD package that composes them.
"""

from __future__ import annotations

from typing import Protocol

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.term_context import TermContext


class RigidBodyContext(TermContext, Protocol):
    """A :class:`TermContext` whose ``x_k = [c, rpy]`` is the body's CoM and attitude.

    Attributes:
        mass: Body mass [kg].
        feet_nominal: Nominal foot positions relative to the CoM, body axes, (4, 3) [m].
        leg_length: The robot's leg length [m].
        com_height: Nominal CoM height [m].
        wrap: ``{j: j0}``: stance phase ``j`` is phase ``j0`` moved by one stride.
    """

    mass: float
    feet_nominal: np.ndarray
    leg_length: float
    com_height: float
    wrap: dict

    def foothold(self, k: int, i: int) -> ca.SX | None:
        """World position of leg ``i``'s foot at stance knot ``k`` (None in swing)."""

    def angular_momentum(self, k: int) -> ca.SX:
        """``L = R I_G ω_b`` [kg·m²/s] at knot ``k``."""
