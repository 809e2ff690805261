"""Robot descriptions: registry, example-robot-data loader, seed robots, kinematics, IK."""

from models.errors import (
    DescriptionFileError,
    FrameNotFound,
    ModelError,
    ParameterTableError,
    UnknownRobot,
)
from models.legs import LEG_NAMES, Leg, Legs
from models.loader import available, load
from models.robot import LimitSources, LoopClosure, Robot
from models.state import Command, SensorReadings, State

__all__ = [
    "Command",
    "LEG_NAMES",
    "DescriptionFileError",
    "FrameNotFound",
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
