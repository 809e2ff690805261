"""Constraint families of the gait problems, one per file (base: :mod:`.base`).

A problem builder lists the families it uses; their rows are stacked in that order.
"""

from quadwbc.trajopt.ocp.constraints.base import Constraint, ConstraintRows
from quadwbc.trajopt.ocp.constraints.centroidal_dynamics import CentroidalDynamics
from quadwbc.trajopt.ocp.constraints.centroidal_momentum import CentroidalMomentum
from quadwbc.trajopt.ocp.constraints.configuration_limits import ConfigurationLimits
from quadwbc.trajopt.ocp.constraints.contact_wrench import momentum_rate
from quadwbc.trajopt.ocp.constraints.foothold_reach import Reach
from quadwbc.trajopt.ocp.constraints.friction_pyramid import FrictionPyramid
from quadwbc.trajopt.ocp.constraints.integration import Integration
from quadwbc.trajopt.ocp.constraints.loop_closure import LoopClosure
from quadwbc.trajopt.ocp.constraints.periodicity import Periodicity
from quadwbc.trajopt.ocp.constraints.rigid_body_dynamics import RigidBodyDynamics
from quadwbc.trajopt.ocp.constraints.stance_contact import StanceContact
from quadwbc.trajopt.ocp.constraints.swing_clearance import SwingClearance
from quadwbc.trajopt.ocp.constraints.tilt_limits import TiltLimits
from quadwbc.trajopt.ocp.constraints.torque_limits import TorqueLimits
from quadwbc.trajopt.ocp.constraints.trapezoid import trapezoidal_defect

__all__ = [
    "CentroidalDynamics",
    "CentroidalMomentum",
    "ConfigurationLimits",
    "Constraint",
    "ConstraintRows",
    "FrictionPyramid",
    "Integration",
    "LoopClosure",
    "Periodicity",
    "Reach",
    "RigidBodyDynamics",
    "StanceContact",
    "SwingClearance",
    "TiltLimits",
    "TorqueLimits",
    "momentum_rate",
    "trapezoidal_defect",
]
