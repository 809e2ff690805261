"""Whole-body QP controller: tasks and constraints over Pinocchio, solved by ProxQP."""

from quadwbc.wbc.builder import ProblemBuilder
from quadwbc.wbc.config import WBCConfig
from quadwbc.wbc.constraint import EqualityConstraint, InequalityConstraint
from quadwbc.wbc.contact_schedule import ContactBlender
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.controller import DIAGNOSTIC_KEYS, WholeBodyController
from quadwbc.wbc.errors import (
    MissingGroundTruth,
    QPInfeasible,
    UnknownSolver,
    WBCConfigError,
    WBCError,
)
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.robot_state import RobotState
from quadwbc.wbc.solvers import QPBackend, QPSolution, make_backend
from quadwbc.wbc.standing import standing_reference
from quadwbc.wbc.task import Task
from quadwbc.wbc.torques import InverseDynamics

__all__ = [
    "DIAGNOSTIC_KEYS",
    "ContactBlender",
    "EqualityConstraint",
    "InequalityConstraint",
    "InverseDynamics",
    "MissingGroundTruth",
    "Problem",
    "ProblemBuilder",
    "QPBackend",
    "QPInfeasible",
    "QPSolution",
    "RobotState",
    "Task",
    "TickContext",
    "UnknownSolver",
    "VariableLayout",
    "WBCConfig",
    "WBCConfigError",
    "WBCError",
    "WholeBodyController",
    "make_backend",
    "standing_reference",
]
