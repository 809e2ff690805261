"""Constraints of the whole-body QP."""

from quadwbc.wbc.constraints.closure import (
    ActuatedTorqueLimits,
    ClosedChainFloatingBase,
    LoopClosureConstraint,
    PassiveJointTorque,
)
from quadwbc.wbc.constraints.contact_constraint import StanceFootConstraint
from quadwbc.wbc.constraints.floating_base import FloatingBaseDynamics
from quadwbc.wbc.constraints.friction_cone import FrictionPyramid, pyramid_rows
from quadwbc.wbc.constraints.normal_force import NormalForceBounds
from quadwbc.wbc.constraints.torque_limits import TorqueLimits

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
