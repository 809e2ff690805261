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
at once: :func:`trajopt.srbd_ik.trajectory_ik`), and the
torques from Pinocchio's RNEA with the optimized forces (see
:func:`trajopt.ocp_output.build_reference`, which also makes the base acceleration
consistent with the forces on the full multibody model).
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import leg_length
from quadwbc.models.robot import Robot
from quadwbc.trajopt.errors import TrajoptError
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.ocp_context import PARAMETER_NAMES, rot_z, rotation_rpy
from quadwbc.trajopt.ocp_contribution import Constraint, ConstraintRows, Cost
from quadwbc.trajopt.ocp_cost_force import ForceRegularization
from quadwbc.trajopt.ocp_cost_smoothness import Smoothness
from quadwbc.trajopt.ocp_cost_velocity import VelocityTracking
from quadwbc.trajopt.ocp_friction import FrictionPyramid
from quadwbc.trajopt.ocp_integration import Integration
from quadwbc.trajopt.ocp_output import build_reference
from quadwbc.trajopt.ocp_problem import OCPProblem
from quadwbc.trajopt.ocp_schedule import KnotSchedule
from quadwbc.trajopt.ocp_variables import OCPVariables
from quadwbc.trajopt.srbd_ik import solved, trajectory_ik


def _stance_segments(contact: np.ndarray) -> tuple[np.ndarray, int, dict[int, int]]:
    """Segment id of every (knot, leg) in stance, ``-1`` in swing, over knots 0..N.

    A stance phase is a run of stance knots plus its lift-off knot. The run that
    reaches knot N continues the run at knot 0 one period later.

    Returns:
        ``(ids, n_segments, wrap)`` with ``wrap[j] = j0`` when segment ``j`` is
        segment ``j0`` advanced by one stride (its foothold is ``G(foothold j0)``).
    """
    K, _ = contact.shape
    N = K - 1
    ids = -np.ones((K, 4), dtype=int)
    n = 0
    for i in range(4):
        k = 0
        while k < N:
            if contact[k, i]:
                start = k
                while k < N and contact[k, i]:
                    k += 1
                ids[start:k + 1, i] = n  # includes the lift-off knot
                n += 1
            else:
                k += 1
    # Knot N repeats knot 0: its segment is G(segment at knot 0).
    wrap = {}
    for i in range(4):
        if contact[0, i]:
            first = ids[0, i]
            last = ids[N - 1, i] if contact[N - 1, i] else -1
            if last >= 0 and last != first:
                wrap[last] = first
    return ids, n, wrap


class SRBDContext:
    """Variables, parameters and expressions of the single-rigid-body problem.

    ``x_k = [c (3), rpy (3)]`` (centre of mass, base attitude), ``u_k = ẋ_k``;
    ``f`` scaled by the weight as in the kinodynamic problem; footholds ``(x, y)``
    per stance phase (``z`` = foot radius, flat ground).
    """

    def __init__(self, robot: Robot, schedule: KnotSchedule):
        self.robot = robot
        self.schedule = schedule
        self.mass = robot.mass
        self.g = float(np.linalg.norm(robot.gravity))
        self.weight = self.mass * self.g
        N = schedule.n_intervals
        self.segments, n_seg, self.wrap = _stance_segments(schedule.contact)
        self.n_segments = n_seg
        self.var = OCPVariables(6, schedule.contact[:N], momentum=False,
                                extra={"footholds": 2 * n_seg})
        self.p = ca.SX.sym("p", len(PARAMETER_NAMES))
        Rz = rot_z(self.param("dyaw"))
        d = ca.vertcat(self.param("dx"), self.param("dy"), 0)
        x0, u0 = self.var.x[0], self.var.u[0]
        # Knot N = G(knot 0) about the first CoM position (the gauge puts it at x = y = 0).
        self.x = [*self.var.x, ca.vertcat(x0[:3] + d, x0[3:5], x0[5] + self.param("dyaw"))]
        self.u = [*self.var.u, ca.vertcat(Rz @ u0[:3], u0[3:])]
        self._f = [self.var.force(k) for k in range(N)] + [Rz @ self.var.force(0)]
        fh = self.var.extra["footholds"]
        r = robot.foot_radius
        self._foothold = []
        for j in range(n_seg):
            if j in self.wrap:
                src = self.wrap[j]
                p0 = ca.vertcat(fh[2 * src], fh[2 * src + 1], r)
                self._foothold.append(Rz @ (p0 - ca.vertcat(x0[:2], 0)) + ca.vertcat(x0[:2], 0) + d)
            else:
                self._foothold.append(ca.vertcat(fh[2 * j], fh[2 * j + 1], r))
        # Nominal geometry: composite inertia about the CoM, CoM offset, foot offsets.
        data = robot.new_data()
        qn = robot.q_nominal
        pin.ccrba(robot.model, data, qn, np.zeros(robot.nv))
        com = pin.centerOfMass(robot.model, data, qn)
        R0 = pin.Quaternion(qn[6], qn[3], qn[4], qn[5]).matrix()
        self.inertia = R0.T @ data.Ig.inertia @ R0  # body axes
        self.com_offset = R0.T @ (com - qn[:3])  # CoM in the base frame
        pin.framesForwardKinematics(robot.model, data, qn)
        self.feet_nominal = np.array(
            [R0.T @ (data.oMf[f].translation - com) for f in robot.foot_frame_ids])
        self.com_height = float(com[2])
        self.leg_length = leg_length(robot)
        self.data = data  # work space of the IK and the labelling
        # Mean knot and leg of every stance phase that is not a wrapped copy (the
        # initial guess's footholds); a phase continued past knot N by a wrapped one
        # spans both (moved by −N).
        self.stance_middles = []
        for j in sorted(set(range(n_seg)) - set(self.wrap)):
            ks, legs = np.nonzero(self.segments == j)
            ks = np.concatenate([ks] + [np.nonzero(self.segments == jw)[0] - N
                                        for jw, j0 in self.wrap.items() if j0 == j])
            self.stance_middles.append((j, float(np.mean(ks)), int(legs[0])))
        # Swing runs ``(leg, first swing knot a, swing knots L)`` on the periodic knot
        # circle 0..N−1 (knot N is knot 0 moved by the stride): lift-off at knot a − 1,
        # touchdown at knot a + L; a run that crosses the period boundary is one swing.
        # Knot 0 is on the ground when knot N is (a lift-off at knot N is also one at 0).
        self.swing_runs = []
        for i in range(4):
            swing = self.segments[:N, i] < 0
            swing[0] &= self.segments[N, i] < 0
            if swing.all():
                continue  # no stance, no footholds (not a gait the schedules make)
            for a in np.flatnonzero(swing & ~np.roll(swing, 1)):
                n = 0
                while swing[(a + n) % N]:
                    n += 1
                self.swing_runs.append((i, int(a), n))

    @property
    def n_intervals(self) -> int:
        """``N``."""
        return self.schedule.n_intervals

    def param(self, name: str) -> ca.SX:
        """The parameter called ``name``."""
        return self.p[PARAMETER_NAMES.index(name)]

    def scaled_forces(self, k: int) -> ca.SX:
        """``F / (m g)`` at knot ``k = 0..N``, (3, 4)."""
        return self._f[k]

    def foothold(self, k: int, i: int) -> ca.SX | None:
        """World position of leg ``i``'s foot centre at stance knot ``k`` (None in swing)."""
        j = self.segments[k, i]
        return None if j < 0 else self._foothold[j]

    def angular_momentum(self, k: int) -> ca.SX:
        """``L = R I_G ω_b`` [kg·m²/s] at knot ``k``, ``ω_b = Rᵀ ω`` the body-axes rate.

        ``ω_b = (ṙ − sin p ẏ, cos r ṗ + sin r cos p ẏ, −sin r ṗ + cos r cos p ẏ)`` for
        ``R = Rz(y) Ry(p) Rx(r)`` — the same value as ``R I_G Rᵀ ω_world``, with a
        third of the Hessian instructions of the product through ``Rᵀ``.
        """
        rpy, rate = self.x[k][3:6], self.u[k][3:6]
        sr, cr, sp, cp = ca.sin(rpy[0]), ca.cos(rpy[0]), ca.sin(rpy[1]), ca.cos(rpy[1])
        w_b = ca.vertcat(rate[0] - sp * rate[2], cr * rate[1] + sr * cp * rate[2],
                         -sr * rate[1] + cr * cp * rate[2])
        return rotation_rpy(rpy) @ (ca.DM(self.inertia) @ w_b)


class RigidBodyDynamics(Constraint):
    """Newton–Euler of the single rigid body, trapezoidal over every interval."""

    name = "srbd_dynamics"

    def rows(self, ctx: SRBDContext) -> list[ConstraintRows]:
        """Linear (scaled by the mass) and angular momentum rows."""
        dt = ctx.param("dt")
        g_vec = ca.DM(ctx.robot.gravity)

        def rates(k):
            f = ctx.scaled_forces(k)
            lin = ctx.g * ca.sum2(f) + g_vec
            ang = ca.SX.zeros(3)
            for i in range(4):
                p = ctx.foothold(k, i)
                if p is not None and ctx.schedule.contact[k, i]:
                    ang += ctx.weight * ca.cross(p - ctx.x[k][:3], f[:, i])
            return lin, ang

        out = []
        rs = [rates(k) for k in range(ctx.n_intervals + 1)]
        for k in range(ctx.n_intervals):
            (l0, a0), (l1, a1) = rs[k], rs[k + 1]
            out.append(ConstraintRows.equal(
                f"srbd_linear[{k}]", ctx.u[k + 1][:3] - ctx.u[k][:3] - dt * (l0 + l1) / 2))
            out.append(ConstraintRows.equal(
                f"srbd_angular[{k}]",
                (ctx.angular_momentum(k + 1) - ctx.angular_momentum(k) - dt * (a0 + a1) / 2)
                / ctx.mass))
        return out

    def bounds(self, ctx: SRBDContext, lbw: np.ndarray, ubw: np.ndarray) -> None:
        """Planar gauge at knot 0 and a bounded attitude."""
        for k in range(ctx.n_intervals):
            s = ctx.var.index("x", k)
            lbw[s.start + 3:s.start + 5] = -0.6
            ubw[s.start + 3:s.start + 5] = 0.6
        s = ctx.var.index("x", 0)
        for j in (0, 1, 5):
            lbw[s.start + j] = ubw[s.start + j] = 0.0
        # A stance phase that wraps around the horizon is an earlier one moved by the
        # stride: its own foothold entries enter no expression. Fixed, IPOPT drops them;
        # free, they made the KKT matrix singular (Hessian regularization every
        # iteration, an extra factorization per iteration).
        fh = ctx.var.index("footholds", 0)
        for j in ctx.wrap:
            lbw[fh.start + 2 * j:fh.start + 2 * j + 2] = 0.0
            ubw[fh.start + 2 * j:fh.start + 2 * j + 2] = 0.0


class Reach(Constraint):
    """Each stance foot stays in a box around its nominal place under the body.

    ``|Rᵀ (p_i − c) − r_i,nom| ≤ (reach, reach, reach/2) · leg length`` (body axes).

    Args:
        reach: Half-width of the box as a fraction of the leg length.
    """

    name = "reach"

    def __init__(self, reach: float = 0.35):
        self.reach = float(reach)

    def rows(self, ctx: SRBDContext) -> list[ConstraintRows]:
        """Three two-sided rows per stance foot per knot."""
        L = ctx.leg_length
        box = np.array([self.reach, self.reach, self.reach / 2]) * L
        out = []
        for k in range(ctx.n_intervals):
            R = rotation_rpy(ctx.x[k][3:6])
            for i in range(4):
                p = ctx.foothold(k, i)
                if p is None:
                    continue
                rel = R.T @ (p - ctx.x[k][:3]) - ca.DM(ctx.feet_nominal[i])
                out.append(ConstraintRows(f"reach[{k},{i}]", rel, -box, box))
        return out


class BodyPosture(Cost):
    """``1/T Σ dt (roll² + pitch² + ((c_z − h_c)/h_c)²)`` plus footholds near nominal."""

    name = "body_posture"

    def value(self, ctx: SRBDContext) -> ca.SX:
        """Mean squared attitude/height deviation and foothold offset (in leg lengths)."""
        h = ctx.param("height") + (ctx.com_height - ctx.robot.q_nominal[2])
        total = 0
        for k in range(ctx.n_intervals):
            x = ctx.x[k]
            total += x[3] ** 2 + x[4] ** 2 + ((x[2] - h) / h) ** 2
            R = rotation_rpy(x[3:6])
            for i in range(4):
                p = ctx.foothold(k, i)
                if p is not None:
                    rel = R.T @ (p - x[:3]) - ca.DM(ctx.feet_nominal[i])
                    total += 0.1 * ca.sumsqr(rel[:2]) / ctx.leg_length ** 2
        return total / ctx.n_intervals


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
        fh = sol["footholds"]
        Rz = np_rot_z(dyaw)
        holds = []
        for j in range(ctx.n_segments):
            if j in ctx.wrap:
                src = ctx.wrap[j]
                p0 = np.array([fh[2 * src], fh[2 * src + 1], robot.foot_radius])
                o = np.r_[X[0, :2], 0.0]
                holds.append(Rz @ (p0 - o) + o + [dx, dy, 0.0])
            else:
                holds.append(np.array([fh[2 * j], fh[2 * j + 1], robot.foot_radius]))
        feet = np.zeros((N + 1, 4, 3))
        stance = ctx.segments >= 0
        feet[stance] = np.array(holds)[ctx.segments[stance]]
        # Swing knots: arcs between the lift-off and the next touchdown footholds.
        # One period later a point is G(p) = R_z p + d (the gauge puts the first CoM
        # at the planar origin); a swing across the period boundary is one arc whose
        # knots beyond N are stored one period back, at knots 0, 1, ...
        d = np.array([dx, dy, 0.0])

        def ahead(pt):
            return Rz @ pt + d

        def back(pt):
            return Rz.T @ (pt - d)

        for i in range(4):  # a lift-off at knot N is one at knot 0, a period earlier
            if ctx.segments[0, i] < 0 <= ctx.segments[N, i]:
                feet[0, i] = back(feet[N, i])
        for i, a, n_swing in ctx.swing_runs:
            lo = feet[a - 1, i] if a > 0 else back(feet[N - 1, i])
            m = a + n_swing
            td = feet[m, i] if m < N else ahead(feet[m - N, i])
            n = n_swing + 1
            s = np.arange(1, n)[:, None] / n
            blend = s * s * (3 - 2 * s)
            arc = (1 - blend) * lo + blend * td
            arc[:, 2] = robot.foot_radius + clearance * np.sin(np.pi * s[:, 0])
            for j in range(n_swing):
                k = a + j
                if k < N:
                    feet[k, i] = arc[j]
                else:
                    feet[k - N, i] = back(arc[j])
        feet[N] = [ahead(pt) for pt in feet[0]]
        bases = np.zeros((N + 1, 7))
        R = np.empty((N + 1, 3, 3))
        for k in range(N + 1):
            R[k] = pin.rpy.rpyToMatrix(X[k, 3:6])
            bases[k, 3:] = pin.Quaternion(R[k]).coeffs()
        bases[:, :3] = X[:, :3] - R @ ctx.com_offset
        q, residuals = _joints(robot, bases, feet, ctx.data)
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


def _joints(robot: Robot, bases: np.ndarray, feet: np.ndarray,
            data: pin.Data) -> tuple[np.ndarray, np.ndarray]:
    """Joint angles of every knot: batched leg IK, closed-chain IK knot by knot."""
    if not robot.loop_closures:
        return trajectory_ik(robot, bases, feet, data=data)
    from quadwbc.models.ik import whole_body_ik

    q = np.zeros((len(bases), robot.nq))
    res = np.zeros((len(bases), 4))
    q_seed = robot.q_nominal.copy()
    for k in range(len(bases)):
        r = whole_body_ik(robot, bases[k], feet[k], q_seed=q_seed)
        q[k], res[k] = r.q, r.residuals
        q_seed = r.q
    return q, res


def np_rot_z(a: float) -> np.ndarray:
    """Numeric rotation about z."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


#: IPOPT settings of the SRBD problem over :class:`trajopt.ocp_problem.OCPProblem`'s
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


def build_srbd(robot: Robot, gait: GaitSchedule, cycles: int, settings) -> SRBDProblem:
    """Build the single-rigid-body NLP (same parameters as the kinodynamic one)."""
    schedule = KnotSchedule.build(gait, cycles, settings.knots_per_cycle)
    ctx = SRBDContext(robot, schedule)
    constraints = [Integration(), RigidBodyDynamics(), FrictionPyramid(settings.fz_max),
                   Reach()]
    costs = [VelocityTracking(settings.w_velocity), Smoothness(settings.w_smoothness),
             ForceRegularization(settings.w_force), BodyPosture(settings.w_posture * 10)]
    return SRBDProblem(ctx, constraints, costs,
                       {**IPOPT_OPTIONS, "ipopt.tol": settings.tol,
                        "ipopt.max_iter": settings.max_iter})
