"""Online model-predictive control.

The convex single-rigid-body MPC (Di Carlo et al. 2018) and the gait, command, foothold,
swing and base planning that feed it.
"""

# --- convex MPC (rigid body, dynamics, QP forms, backends) ---
from quadwbc.trajopt.errors import (
    CommandFileError,
    InvalidCommand,
    InvalidMPCInput,
    InvalidMPCSettings,
    InvalidPlannerParameter,
)

# --- online planning (gait, commands, footholds, swing, base plan) ---
from quadwbc.trajopt.mpc.base_plan import desired_base_states  # noqa: I001
from quadwbc.trajopt.mpc.command_file import (
    load_command_file,
    parse_command_toml,
    schedule_from_argument,
)
from quadwbc.trajopt.mpc.commands import (
    STAND,
    CallbackCommandSource,
    CommandFilter,
    CommandSchedule,
    CommandSource,
    CommandStep,
    VelocityCommand,
)
from quadwbc.trajopt.mpc.convex_mpc import ConvexMPC
from quadwbc.trajopt.mpc.felt_ground import FeltGround
from quadwbc.trajopt.mpc.footholds_online import FootholdPlanner
from quadwbc.trajopt.mpc.gait_frequency import (
    SpeedLimit,
    gait_for_command,
    gait_frequency_for,
    max_frequency,
    max_speed,
)
from quadwbc.trajopt.mpc.mpc_input import MPCInput
from quadwbc.trajopt.mpc.online_plan import HorizonPlan, OnlinePlanner
from quadwbc.trajopt.mpc.phase_scheduler import PhaseScheduler
from quadwbc.trajopt.mpc.plan import MPCPlan
from quadwbc.trajopt.mpc.rigid_body import RigidBodyModel, rigid_body_model
from quadwbc.trajopt.mpc.settings import MPCSettings, solver_names
from quadwbc.trajopt.mpc.state import srbd_state
from quadwbc.trajopt.mpc.swing_planner import SwingPlanner

__all__ = [
    "STAND",
    "CallbackCommandSource",
    "CommandFileError",
    "CommandFilter",
    "CommandSchedule",
    "CommandSource",
    "CommandStep",
    "ConvexMPC",
    "FeltGround",
    "FootholdPlanner",
    "HorizonPlan",
    "InvalidCommand",
    "InvalidMPCInput",
    "InvalidMPCSettings",
    "InvalidPlannerParameter",
    "MPCInput",
    "MPCPlan",
    "MPCSettings",
    "OnlinePlanner",
    "PhaseScheduler",
    "RigidBodyModel",
    "SpeedLimit",
    "SwingPlanner",
    "VelocityCommand",
    "desired_base_states",
    "gait_for_command",
    "gait_frequency_for",
    "load_command_file",
    "max_frequency",
    "max_speed",
    "parse_command_toml",
    "rigid_body_model",
    "schedule_from_argument",
    "solver_names",
    "srbd_state",
]
