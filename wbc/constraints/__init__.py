"""Constraints of the whole-body QP (registered by name in a ``Stack``)."""

from quadwbc.wbc.constraints.closure import LoopClosureConstraint, PassiveJointTorque
from quadwbc.wbc.constraints.constraint import (
    INF,
    Constraint,
    EqualityConstraint,
    InequalityConstraint,
)
from quadwbc.wbc.constraints.floating_base import FloatingBaseDynamics
from quadwbc.wbc.constraints.friction_pyramid import FrictionPyramid, pyramid_rows
from quadwbc.wbc.constraints.normal_force import NormalForceBounds
from quadwbc.wbc.constraints.stance_foot import StanceFootConstraint
from quadwbc.wbc.constraints.torque_limits import TorqueLimits

__all__ = [
    "INF",
    "Constraint",
    "EqualityConstraint",
    "FloatingBaseDynamics",
    "FrictionPyramid",
    "InequalityConstraint",
    "LoopClosureConstraint",
    "NormalForceBounds",
    "PassiveJointTorque",
    "StanceFootConstraint",
    "TorqueLimits",
    "pyramid_rows",
]
