"""Robot descriptions: registry, example-robot-data loader, the papers' robots, kinematics, IK."""

from quadwbc.models.controller import Controller, DiagnosedController, RowDiagnosedController
from quadwbc.models.errors import (
    DescriptionFileError,
    FrameNotFound,
    ModelError,
    ParameterTableError,
    UnknownRobot,
)
from quadwbc.models.height_scan import HeightScan
from quadwbc.models.legs import LEG_NAMES, Leg, Legs
from quadwbc.models.loader import available, load
from quadwbc.models.robot import LimitSources, LoopClosure, Robot
from quadwbc.models.state import Command, SensorReadings, State

__all__ = [
    "Command",
    "Controller",
    "DiagnosedController",
    "RowDiagnosedController",
    "LEG_NAMES",
    "DescriptionFileError",
    "FrameNotFound",
    "HeightScan",
    "Leg",
    "Legs",
    "LimitSources",
    "LoopClosure",
    "ModelError",
    "ParameterTableError",
    "Robot",
    "SensorReadings",
    "State",
    "UnknownRobot",
    "available",
    "load",
]
