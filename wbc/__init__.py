"""Whole-body QP controller: tasks and constraints over Pinocchio, solved by ProxQP."""

from wbc.builder import ProblemBuilder
from wbc.config import WBCConfig
from wbc.constraint import EqualityConstraint, InequalityConstraint
from wbc.contact_schedule import ContactBlender
from wbc.context import TickContext
from wbc.controller import DIAGNOSTIC_KEYS, WholeBodyController
from wbc.errors import MissingGroundTruth, QPInfeasible, UnknownSolver, WBCConfigError, WBCError
from wbc.layout import VariableLayout
from wbc.problem import Problem
from wbc.robot_state import RobotState
from wbc.solvers import QPBackend, QPSolution, make_backend
from wbc.standing import standing_reference
from wbc.task import Task
from wbc.torques import InverseDynamics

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
