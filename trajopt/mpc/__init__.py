"""Online model-predictive control.

The convex single-rigid-body MPC (Di Carlo et al. 2018) and the gait, foothold, swing
and base planning that feed it.
"""

# --- convex MPC (rigid body, dynamics, QP forms, backends) ---
from quadwbc.trajopt.errors import InvalidMPCInput, InvalidMPCSettings
from quadwbc.trajopt.mpc.convex_mpc import ConvexMPC
from quadwbc.trajopt.mpc.mpc_input import MPCInput
from quadwbc.trajopt.mpc.plan import MPCPlan
from quadwbc.trajopt.mpc.rigid_body import RigidBodyModel, rigid_body_model
from quadwbc.trajopt.mpc.settings import MPCSettings, solver_names
from quadwbc.trajopt.mpc.state import srbd_state

# --- gait scheduler, commands, footholds, swing, base plan: imports here ---

__all__ = [
    # --- convex MPC ---
    "ConvexMPC",
    "InvalidMPCInput",
    "InvalidMPCSettings",
    "MPCInput",
    "MPCPlan",
    "MPCSettings",
    "RigidBodyModel",
    "rigid_body_model",
    "solver_names",
    "srbd_state",
    # --- gait scheduler, commands, footholds, swing, base plan: names here ---
]
