"""quadwbc sim: penalty-contact floating-base simulator, terrains, sensors, run loop, logs.

Kept light: no viewer or plotting imports here (``sim.viz*`` / ``sim.plots*`` import
meshcat / matplotlib themselves).
"""

from sim.actuators import Actuator, MotorModel, MotorParameters
from sim.contact import ContactModel
from sim.dynamics import ForwardDynamics, TreeDynamics
from sim.errors import (
    InvalidCommand,
    InvalidParameter,
    InvalidState,
    RobotInTerrain,
    SimError,
    SimulationDiverged,
    TimestepTooLarge,
    UnknownName,
    UnknownSurface,
    UnknownTerrain,
)
from sim.log import Log
from sim.push import Push
from sim.run import DivergenceLimits, run
from sim.sensors import ContactSwitch, EncoderModel, FootForceSensor, ImuModel, SensorSuite
from sim.simulator import Simulator, SimWarning
from sim.surface import SURFACE_NAMES, Surface
from sim.terrain import TERRAIN_NAMES, Flat, Terrain, make_terrain
from sim.terrain_heightfield import Heightfield
from sim.terrain_patches import Patch, Patches, ice_patch
from sim.terrain_slope import Slope
from sim.terrain_steps import Steps

__all__ = [
    "Actuator",
    "ContactModel",
    "ContactSwitch",
    "DivergenceLimits",
    "EncoderModel",
    "Flat",
    "FootForceSensor",
    "ForwardDynamics",
    "Heightfield",
    "ImuModel",
    "InvalidCommand",
    "InvalidParameter",
    "InvalidState",
    "Log",
    "MotorModel",
    "MotorParameters",
    "Patch",
    "Patches",
    "Push",
    "RobotInTerrain",
    "SURFACE_NAMES",
    "SensorSuite",
    "SimError",
    "SimWarning",
    "SimulationDiverged",
    "Simulator",
    "Slope",
    "Steps",
    "Surface",
    "TERRAIN_NAMES",
    "Terrain",
    "TimestepTooLarge",
    "TreeDynamics",
    "UnknownName",
    "UnknownSurface",
    "UnknownTerrain",
    "ice_patch",
    "make_terrain",
    "run",
]
