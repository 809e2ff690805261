"""Structure and weights of the gait problems (everything that is not a parameter)."""

from __future__ import annotations

from dataclasses import dataclass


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
