"""Constraints of the whole-body QP."""

from wbc.constraints.closure import (
    ActuatedTorqueLimits,
    ClosedChainFloatingBase,
    LoopClosureConstraint,
    PassiveJointTorque,
)
from wbc.constraints.contact_constraint import StanceFootConstraint
from wbc.constraints.floating_base import FloatingBaseDynamics
from wbc.constraints.friction_cone import FrictionPyramid, pyramid_rows
from wbc.constraints.normal_force import NormalForceBounds
from wbc.constraints.torque_limits import TorqueLimits

__all__ = [
    "ActuatedTorqueLimits",
    "ClosedChainFloatingBase",
    "FloatingBaseDynamics",
    "FrictionPyramid",
    "LoopClosureConstraint",
    "NormalForceBounds",
    "PassiveJointTorque",
    "StanceFootConstraint",
    "TorqueLimits",
    "pyramid_rows",
]
