"""Online model-predictive control: the convex MPC and its online planning pieces."""

# online planning (gait, commands, footholds, swing, base plan)
from quadwbc.trajopt.errors import CommandFileError, InvalidCommand, InvalidPlannerParameter
from quadwbc.trajopt.mpc.base_plan import desired_base_states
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
from quadwbc.trajopt.mpc.felt_ground import FeltGround
from quadwbc.trajopt.mpc.footholds_online import FootholdPlanner
from quadwbc.trajopt.mpc.gait_frequency import (
    SpeedLimit,
    gait_for_command,
    gait_frequency_for,
    max_frequency,
    max_speed,
)
from quadwbc.trajopt.mpc.online_plan import HorizonPlan, OnlinePlanner
from quadwbc.trajopt.mpc.phase_scheduler import PhaseScheduler
from quadwbc.trajopt.mpc.swing_planner import SwingPlanner

__all__ = [
    "STAND",
    "CallbackCommandSource",
    "CommandFileError",
    "CommandFilter",
    "CommandSchedule",
    "CommandSource",
    "CommandStep",
    "FeltGround",
    "FootholdPlanner",
    "HorizonPlan",
    "InvalidCommand",
    "InvalidPlannerParameter",
    "OnlinePlanner",
    "PhaseScheduler",
    "SpeedLimit",
    "SwingPlanner",
    "VelocityCommand",
    "desired_base_states",
    "gait_for_command",
    "load_command_file",
    "parse_command_toml",
    "schedule_from_argument",
    "gait_frequency_for",
    "max_frequency",
    "max_speed",
]
