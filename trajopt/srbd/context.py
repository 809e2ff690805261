"""The symbolic state of the single-rigid-body problem (body, forces, footholds)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import leg_length
from quadwbc.models.robot import Robot
from quadwbc.trajopt.ocp.coordinates import rot_z, rotation_rpy
from quadwbc.trajopt.ocp.parameters import PARAMETER_NAMES
from quadwbc.trajopt.ocp.rigid_body_context import RigidBodyContext
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.ocp.variables import OCPVariables
from quadwbc.trajopt.srbd.segments import stance_segments


class SRBDContext(RigidBodyContext):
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
        self.weight = robot.weight
        N = schedule.n_intervals
        self.segments, n_seg, self.wrap = stance_segments(schedule.contact)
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

    def variable_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Free, except the footholds of the wrapped stance phases: fixed at 0.

        A stance phase that wraps around the horizon is an earlier one moved by the
        stride (:meth:`foothold`): its own foothold entries enter no expression. Fixed,
        IPOPT drops them; free, they made the KKT matrix singular (Hessian
        regularization every iteration, an extra factorization per iteration).
        """
        lbw, ubw = super().variable_bounds()
        fh = self.var.index("footholds", 0)
        for j in self.wrap:
            lbw[fh.start + 2 * j:fh.start + 2 * j + 2] = 0.0
            ubw[fh.start + 2 * j:fh.start + 2 * j + 2] = 0.0
        return lbw, ubw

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
