"""Single-rigid-body (SRBD) mode: the fast variant of the gait problem.

The robot is one rigid body with the whole mass ``m`` and the composite inertia
``I_G`` of the nominal posture (Pinocchio's ``ccrba``), driven by point-foot forces
at footholds that are decision variables (one per stance phase):

    m c̈ = Σ f_i + m g,      d/dt (R I_G Rᵀ ω) = Σ (p_i − c) × f_i,

trapezoidal in time like the kinodynamic problem, with the same friction pyramid,
force bounds, periodicity and costs. Kinematics enter only through a box around each
foot's nominal position under the body (``reach``, a fraction of the leg length).
Afterwards the swing feet follow smooth arcs between the footholds with the
requested clearance, the joints come from leg IK (``models.ik``'s law, all knots
at once: :func:`trajopt.srbd.ik.trajectory_ik`), and the
torques from Pinocchio's RNEA with the optimized forces (see
:func:`trajopt.ocp.output.build_reference`, which also makes the base acceleration
consistent with the forces on the full multibody model).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.robot import Robot
from quadwbc.trajopt.errors import TrajoptError
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.ocp.constraints.foothold_reach import Reach
from quadwbc.trajopt.ocp.constraints.friction_pyramid import FrictionPyramid
from quadwbc.trajopt.ocp.constraints.integration import Integration
from quadwbc.trajopt.ocp.constraints.periodicity import Periodicity
from quadwbc.trajopt.ocp.constraints.rigid_body_dynamics import RigidBodyDynamics
from quadwbc.trajopt.ocp.constraints.tilt_limits import TiltLimits
from quadwbc.trajopt.ocp.costs.body_posture import BodyPosture
from quadwbc.trajopt.ocp.costs.cost_sum import CostSum
from quadwbc.trajopt.ocp.costs.force_regularization import ForceRegularization
from quadwbc.trajopt.ocp.costs.smoothness import Smoothness
from quadwbc.trajopt.ocp.costs.velocity_tracking import VelocityTracking
from quadwbc.trajopt.ocp.output import build_reference
from quadwbc.trajopt.ocp.parameters import PARAMETER_NAMES
from quadwbc.trajopt.ocp.problem import OCPProblem
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.ocp.settings import KinodynamicSettings
from quadwbc.trajopt.rotation import np_rot_z
from quadwbc.trajopt.srbd.context import SRBDContext
from quadwbc.trajopt.srbd.feet import foot_trajectory
from quadwbc.trajopt.srbd.ik import knot_joints, solved


class SRBDProblem(OCPProblem):
    """The single-rigid-body NLP plus its initial guess and its Reference."""

    def guess(self, schedule: KnotSchedule, dt: float, speed) -> dict:
        """Body sliding at the commanded velocity, footholds under the nominal feet."""
        ctx: SRBDContext = self.ctx
        N = schedule.n_intervals
        vx, vy, wz = speed
        t = np.arange(N) * dt
        X, U, F = np.zeros((N, 6)), np.zeros((N, 6)), np.zeros((N, 4, 3))
        X[:, 0], X[:, 1], X[:, 2], X[:, 5] = vx * t, vy * t, ctx.com_height, wz * t
        for k in range(N):
            U[k, :3] = np_rot_z(wz * t[k]) @ [vx, vy, 0.0]
        U[:, 5] = wz
        contact = schedule.contact[:N]
        F[:, :, 2] = contact / np.maximum(contact.sum(axis=1), 1)[:, None]
        fh = np.zeros(2 * ctx.n_segments)  # wrapped phases stay 0 (fixed, unused)
        for j, k_mid, leg in ctx.stance_middles:
            t = k_mid * dt  # mid-stance
            fh[2 * j:2 * j + 2] = ([vx * t, vy * t] + (np_rot_z(wz * t)
                                   @ ctx.feet_nominal[leg])[:2])
        return {"x": X, "u": U, "h": np.zeros((N, 6)), "f": F, "footholds": fh}

    def to_reference(self, sol: dict, schedule: KnotSchedule, dt: float, stride, speed,
                     p: np.ndarray):
        """Base from the body, feet from footholds and swing arcs, joints from IK."""
        ctx: SRBDContext = self.ctx
        robot = ctx.robot
        N = schedule.n_intervals
        clearance = float(p[PARAMETER_NAMES.index("clearance")])
        dx, dy, dyaw = stride
        X = np.vstack([sol["x"], sol["x"][0] + [dx, dy, 0, 0, 0, dyaw]])
        feet = foot_trajectory(ctx, sol["footholds"], X, stride, clearance)
        bases = np.zeros((N + 1, 7))
        R = np.empty((N + 1, 3, 3))
        for k in range(N + 1):
            R[k] = pin.rpy.rpyToMatrix(X[k, 3:6])
            bases[k, 3:] = pin.Quaternion(R[k]).coeffs()
        bases[:, :3] = X[:, :3] - R @ ctx.com_offset
        q, residuals = knot_joints(robot, bases, feet, ctx.data)
        bad = np.flatnonzero(~solved(residuals))
        if bad.size:
            k = int(bad[0])
            raise TrajoptError(
                f"srbd: inverse kinematics failed at knot {k} (foot residuals "
                f"{np.array2string(residuals[k], precision=4)} m); the footholds lie "
                "outside the legs' reach — lower the speed or the reach")
        # Coordinates for the shared Reference builder (x = [p, rpy, joints]).
        x = np.concatenate([q[:, :3], X[:, 3:6], q[:, 7:]], axis=1)
        # Central differences; knot −1 is knot N−1 moved back by the stride.
        xm = np.roll(x[:N], 1, axis=0)
        xm[0, :2] -= [dx, dy]
        xm[0, 5] -= dyaw
        u = (x[1:] - xm) / (2 * dt)
        return build_reference(robot, schedule, x[:N], u, sol["f"], dt, stride, speed,
                               source="trajopt.srbd", data=ctx.data)


#: IPOPT settings of the SRBD problem over :class:`trajopt.ocp.problem.OCPProblem`'s
#: defaults. Its KKT system (≈ 2600 rows with the slacks) costs ≈ 90 % of a solve in
#: MUMPS (callgrind, one cold solo12 trot solve), so:
#:
#: - ``constr_viol_tol`` 1e-7 (default here 1e-8): the rows are O(1) (forces in
#:   weights, momentum per mass, metres) and a solve must reach 1e-6; the last two of
#:   eight iterations only pushed the violation from 5e-8 to 1e-16 (objective moves
#:   by 1e-10 relative);
#: - ``constr_mult_init_max`` 0: start the constraint multipliers at zero instead of
#:   their least-squares estimate, which cost one extra KKT factorization (16 % of the
#:   instructions) and did not save an iteration;
#: - MUMPS with the AMD ordering and without its scaling/permutation passes (MC64 and
#:   the automatic choice of ordering): 45 % fewer instructions per solve, same
#:   iterates;
#: - ``min_refinement_steps`` 0: iterative refinement of the KKT solves only when
#:   their residual asks for it (IPOPT still checks it): 7 % fewer instructions,
#:   the same iterates to 1e-16;
#: - CasADi's ``calc_lam_p`` off: the parameter multipliers (an extra gradient
#:   evaluation per call, 0.4 ms) are not used.
IPOPT_OPTIONS = {
    "calc_lam_p": False,
    "ipopt.constr_viol_tol": 1e-7,
    "ipopt.constr_mult_init_max": 0.0,
    "ipopt.mumps_pivot_order": 0,
    "ipopt.mumps_scaling": 0,
    "ipopt.mumps_permuting_scaling": 0,
    "ipopt.min_refinement_steps": 0,
}


def build_srbd(robot: Robot, gait: GaitSchedule, cycles: int,
               settings: KinodynamicSettings) -> SRBDProblem:
    """Build the single-rigid-body NLP (same parameters as the kinodynamic one).

    The terms shared with the kinodynamic problem (same law, same code): the
    trapezoidal integration of the coordinates, the friction pyramid with its force
    bounds, the tilt bound and the planar periodicity gauge; costs: velocity
    tracking, smoothness and force regularization (weights from ``settings``).
    Its own: the rigid body's Newton–Euler rows, the foothold reach box and the
    body posture cost.
    """
    schedule = KnotSchedule.build(gait, cycles, settings.knots_per_cycle)
    ctx = SRBDContext(robot, schedule)
    # Constraint rows are stacked in this order (the NLP's row order).
    constraints = [
        Integration(),
        RigidBodyDynamics(),
        TiltLimits(settings.max_tilt),
        Periodicity(),
        FrictionPyramid(settings.fz_max),
        Reach(),
    ]
    costs = (CostSum()
             .add("velocity", VelocityTracking(), settings.w_velocity)
             .add("smoothness", Smoothness(), settings.w_smoothness)
             .add("force", ForceRegularization(), settings.w_force)
             .add("body_posture", BodyPosture(), settings.w_posture * 10))
    return SRBDProblem(ctx, constraints, costs,
                       {**IPOPT_OPTIONS, "ipopt.tol": settings.tol,
                        "ipopt.max_iter": settings.max_iter})
