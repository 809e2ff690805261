"""The kinodynamic trot problem: whole-body centroidal dynamics + full kinematics.

:func:`build_kinodynamic` wires the contributions (one file each):

========================  ==============================================================
constraint                rows
========================  ==============================================================
Integration               ``x_{k+1} = x_k + dt (u_k + u_{k+1}) / 2``
CentroidalMomentum        ``h_k = A_G(q_k) v_k / m`` (symbolic, from the pin.Model)
CentroidalDynamics        ``m c̈ = Σ f + m g``, ``L̇ = Σ (p_i − c) × f_i``
StanceContact             stance feet on the ground, no slip
SwingClearance            swing feet above ground, ``clearance`` at mid-swing
FrictionPyramid           ``|f_t| ≤ μ f_z``, ``0 ≤ f_z ≤ f_max``
ConfigurationLimits       joint position/velocity limits, base tilt
TorqueLimits              ``|RNEA(q, v, a, F)_j| ≤ τ_max``
Periodicity               knot N = knot 0 advanced by the stride
LoopClosure               ``φ(q_k) = 0``, ``τ_passive = 0`` (closed-chain robots only)
========================  ==============================================================

costs: VelocityTracking, Smoothness, ForceRegularization, Posture, Effort,
ForceSmoothness.

The heavy per-knot expressions (feet, CoM, momentum, RNEA) are one function per knot
type (:mod:`trajopt.ocp_knots`), differentiated once and composed by the chain rule
(:mod:`trajopt.ocp_derivatives`), compiled with gcc and cached on disk
(:mod:`trajopt.codegen`); ``per_knot=False`` inlines them into one SX graph instead
(the same NLP, checked in tests/trajopt/test_ocp_knots.py; 15–20 s to build).
"""

from __future__ import annotations

from dataclasses import dataclass

from quadwbc.models.robot import Robot
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.ocp_centroidal import CentroidalDynamics
from quadwbc.trajopt.ocp_closure import LoopClosure
from quadwbc.trajopt.ocp_configuration_limits import ConfigurationLimits
from quadwbc.trajopt.ocp_contact import StanceContact
from quadwbc.trajopt.ocp_context import PARAMETER_NAMES, OCPContext
from quadwbc.trajopt.ocp_cost_effort import Effort
from quadwbc.trajopt.ocp_cost_force import ForceRegularization, ForceSmoothness
from quadwbc.trajopt.ocp_cost_posture import Posture
from quadwbc.trajopt.ocp_cost_smoothness import Smoothness
from quadwbc.trajopt.ocp_cost_velocity import VelocityTracking
from quadwbc.trajopt.ocp_friction import FrictionPyramid
from quadwbc.trajopt.ocp_integration import Integration
from quadwbc.trajopt.ocp_momentum import CentroidalMomentum
from quadwbc.trajopt.ocp_periodicity import Periodicity
from quadwbc.trajopt.ocp_problem import OCPProblem, OCPResult
from quadwbc.trajopt.ocp_schedule import KnotSchedule
from quadwbc.trajopt.ocp_swing import SwingClearance
from quadwbc.trajopt.ocp_torque_limits import TorqueLimits
from quadwbc.trajopt.symbolic import SymbolicModel

__all__ = [
    "PARAMETER_NAMES",
    "KinodynamicSettings",
    "KnotSchedule",
    "OCPProblem",
    "OCPResult",
    "build_kinodynamic",
]


@dataclass(frozen=True)
class KinodynamicSettings:
    """Structure and weights of the kinodynamic problem (everything not a parameter).

    Attributes:
        knots_per_cycle: Intervals per gait cycle.
        fz_max: Largest normal force per foot, in robot weights.
        max_tilt: Largest base roll/pitch [rad].
        torque_margin: Fraction of the documented torque limit allowed in the problem
            (its RNEA uses forward-difference accelerations; the Reference relabels
            the torques with central differences and a force-consistent base
            acceleration, which moves them by a few per cent, so the margin keeps the
            labelled torques inside the real limit).
        w_velocity: Weight of the velocity tracking cost [1/(m/s)²].
        w_smoothness: Weight of the acceleration cost.
        w_force: Weight of the force regularization.
        w_posture: Weight of the posture cost.
        w_height: Relative weight of base height and attitude inside the posture cost.
        w_effort: Weight of the joint effort ``‖τ/τ_max‖²`` (torque headroom).
        w_force_rate: Weight of the force-rate cost (rates in weights per gait cycle).
        tol: IPOPT's tolerance.
        max_iter: IPOPT's iteration cap.
        codegen: Compile the per-knot functions with gcc (cached on disk,
            :mod:`trajopt.codegen`); False evaluates them in CasADi's virtual machine.
    """

    knots_per_cycle: int = 20
    fz_max: float = 2.0
    max_tilt: float = 0.6
    torque_margin: float = 0.95
    w_velocity: float = 10.0
    w_smoothness: float = 1e-4
    w_force: float = 1.0
    w_posture: float = 1.0
    w_height: float = 100.0
    w_effort: float = 0.1
    w_force_rate: float = 0.01
    tol: float = 1e-6
    max_iter: int = 300
    codegen: bool = True


def build_kinodynamic(robot: Robot, gait: GaitSchedule, cycles: int,
                      settings: KinodynamicSettings | None = None,
                      symbolic: SymbolicModel | None = None, per_knot: bool = True) -> OCPProblem:
    """Build the kinodynamic NLP for ``cycles`` gait cycles (parameters left free).

    The knot interval, commanded velocity, stride, clearance, friction coefficient and
    nominal height are parameters (``PARAMETER_NAMES``): changing them re-solves the
    same problem without rebuilding it. ``per_knot`` evaluates the kinematics and
    dynamics through one function per knot type (:mod:`trajopt.ocp_knots`) instead of
    inlining them at every knot (same NLP, faster build and derivatives).
    """
    s = settings or KinodynamicSettings()
    schedule = KnotSchedule.build(gait, cycles, s.knots_per_cycle)
    ctx = OCPContext(robot, schedule, symbolic or SymbolicModel(robot.model), per_knot=per_knot)
    constraints = [
        Integration(), CentroidalMomentum(), CentroidalDynamics(), StanceContact(),
        SwingClearance(), FrictionPyramid(s.fz_max), ConfigurationLimits(s.max_tilt),
        TorqueLimits(s.torque_margin), Periodicity(),
    ]
    if ctx.closure is not None:
        constraints.append(LoopClosure())
    costs = [VelocityTracking(s.w_velocity), Smoothness(s.w_smoothness),
             ForceRegularization(s.w_force), Posture(s.w_posture, s.w_height),
             Effort(s.w_effort), ForceSmoothness(s.w_force_rate)]
    return OCPProblem(ctx, constraints, costs,
                      {"ipopt.tol": s.tol, "ipopt.max_iter": s.max_iter},
                      codegen=s.codegen and per_knot, fast_linear_algebra=True)
