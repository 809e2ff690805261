"""Gaits, the Reference type, the heuristic (seed 000) reference generator and the optimizer."""

from trajopt.errors import (
    InvalidGaitParameter,
    InvalidHeuristicParameter,
    InvalidReference,
    ReferenceFileError,
    TrajoptError,
    UnknownGait,
)
from trajopt.gait import GAIT_NAMES, GaitSchedule
from trajopt.reference import Reference, ReferenceSample

__all__ = [
    "GAIT_NAMES",
    "GaitSchedule",
    "InvalidGaitParameter",
    "InvalidHeuristicParameter",
    "InvalidReference",
    "Reference",
    "ReferenceFileError",
    "ReferenceSample",
    "TrajoptError",
    "UnknownGait",
]
