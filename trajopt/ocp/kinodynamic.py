"""The kinodynamic trot problem: whole-body centroidal dynamics + full kinematics.

:func:`build_kinodynamic` composes the terms (one file each, in
:mod:`trajopt.ocp.constraints` and :mod:`trajopt.ocp.costs`; a cost's weight is given
where it is registered):

========================  ==============================================================
constraint                rows
========================  ==============================================================
Integration               ``x_{k+1} = x_k + dt (u_k + u_{k+1}) / 2``
CentroidalMomentum        ``h_k = A_G(q_k) v_k / m`` (symbolic, from the pin.Model)
CentroidalDynamics        ``m c̈ = Σ f + m g``, ``L̇ = Σ (p_i − c) × f_i``
StanceContact             stance feet on the ground, no slip
SwingClearance            swing feet above ground, ``clearance`` at mid-swing
FrictionPyramid           ``|f_t| ≤ μ f_z``, ``0 ≤ f_z ≤ f_max``
ConfigurationLimits       joint position/velocity limits
TiltLimits                ``|roll|, |pitch| ≤ max_tilt``
TorqueLimits              ``|RNEA(q, v, a, F)_j| ≤ τ_max``
Periodicity               knot N = knot 0 advanced by the stride
LoopClosure               ``φ(q_k) = 0``, ``τ_passive = 0`` (closed-chain robots only)
========================  ==============================================================

costs: VelocityTracking, Smoothness, ForceRegularization, Posture, Effort,
ForceSmoothness (weights from :class:`trajopt.ocp.settings.KinodynamicSettings`).

The heavy per-knot expressions (feet, CoM, momentum, RNEA) are one function per knot
type (:mod:`trajopt.ocp.knots`), differentiated once and composed by the chain rule
(:mod:`trajopt.ocp.derivatives`), compiled with gcc and cached on disk
(:mod:`trajopt.codegen`); ``per_knot=False`` inlines them into one SX graph instead
(the same NLP, checked in tests/trajopt/ocp/test_ocp_knots.py; 15–20 s to build).
"""

from __future__ import annotations

from quadwbc.models.robot import Robot
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.ocp.constraints.centroidal_dynamics import CentroidalDynamics
from quadwbc.trajopt.ocp.constraints.centroidal_momentum import CentroidalMomentum
from quadwbc.trajopt.ocp.constraints.configuration_limits import ConfigurationLimits
from quadwbc.trajopt.ocp.constraints.friction_pyramid import FrictionPyramid
from quadwbc.trajopt.ocp.constraints.integration import Integration
from quadwbc.trajopt.ocp.constraints.loop_closure import LoopClosure
from quadwbc.trajopt.ocp.constraints.periodicity import Periodicity
from quadwbc.trajopt.ocp.constraints.stance_contact import StanceContact
from quadwbc.trajopt.ocp.constraints.swing_clearance import SwingClearance
from quadwbc.trajopt.ocp.constraints.tilt_limits import TiltLimits
from quadwbc.trajopt.ocp.constraints.torque_limits import TorqueLimits
from quadwbc.trajopt.ocp.context import OCPContext
from quadwbc.trajopt.ocp.costs.cost_sum import CostSum
from quadwbc.trajopt.ocp.costs.effort import Effort
from quadwbc.trajopt.ocp.costs.force_regularization import ForceRegularization
from quadwbc.trajopt.ocp.costs.force_smoothness import ForceSmoothness
from quadwbc.trajopt.ocp.costs.posture import Posture
from quadwbc.trajopt.ocp.costs.smoothness import Smoothness
from quadwbc.trajopt.ocp.costs.velocity_tracking import VelocityTracking
from quadwbc.trajopt.ocp.problem import OCPProblem
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.ocp.settings import KinodynamicSettings
from quadwbc.trajopt.symbolic import SymbolicModel


def build_kinodynamic(robot: Robot, gait: GaitSchedule, cycles: int,
                      settings: KinodynamicSettings | None = None,
                      symbolic: SymbolicModel | None = None, per_knot: bool = True) -> OCPProblem:
    """Build the kinodynamic NLP for ``cycles`` gait cycles (parameters left free).

    The knot interval, commanded velocity, stride, clearance, friction coefficient and
    nominal height are parameters (``PARAMETER_NAMES``): changing them re-solves the
    same problem without rebuilding it. ``per_knot`` evaluates the kinematics and
    dynamics through one function per knot type (:mod:`trajopt.ocp.knots`) instead of
    inlining them at every knot (same NLP, faster build and derivatives).
    """
    s = settings or KinodynamicSettings()
    schedule = KnotSchedule.build(gait, cycles, s.knots_per_cycle)
    ctx = OCPContext(robot, schedule, symbolic or SymbolicModel(robot.model), per_knot=per_knot)
    # Constraint rows are stacked in this order (the NLP's row order).
    constraints = [
        Integration(),
        CentroidalMomentum(),
        CentroidalDynamics(),
        StanceContact(),
        SwingClearance(),
        FrictionPyramid(s.fz_max),
        ConfigurationLimits(),
        TiltLimits(s.max_tilt),
        TorqueLimits(s.torque_margin),
        Periodicity(),
    ]
    if ctx.closure is not None:
        constraints.append(LoopClosure())
    costs = (CostSum()
             .add("velocity", VelocityTracking(), s.w_velocity)
             .add("smoothness", Smoothness(), s.w_smoothness)
             .add("force", ForceRegularization(), s.w_force)
             .add("posture", Posture(s.w_height), s.w_posture)
             .add("effort", Effort(), s.w_effort)
             .add("force_smoothness", ForceSmoothness(), s.w_force_rate))
    return OCPProblem(ctx, constraints, costs,
                      {"ipopt.tol": s.tol, "ipopt.max_iter": s.max_iter},
                      codegen=s.codegen and per_knot, fast_linear_algebra=True)
