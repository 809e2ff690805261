"""The symbolic state of the problem that every cost and constraint reads.

Like pink's ``Configuration``: it holds the robot, the schedule, the decision
variables, the parameters and the per-knot kinematic expressions (generated once by
:class:`trajopt.symbolic.SymbolicModel`), so each contribution is a few lines.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.models.robot import Robot
from quadwbc.trajopt.ocp.closure import ClosureModel
from quadwbc.trajopt.ocp.coordinates import pinocchio_state, rot_z
from quadwbc.trajopt.ocp.knots import KnotFunctions
from quadwbc.trajopt.ocp.parameters import PARAMETER_NAMES
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.ocp.term_context import TermContext
from quadwbc.trajopt.ocp.variables import OCPVariables
from quadwbc.trajopt.symbolic import SymbolicModel

#: Name of the closure-force block of the decision vector (``N × n_c`` values).
CLOSURE_VARIABLE = "closure_forces"

class OCPContext(TermContext):
    """Variables, parameters and per-knot expressions of one problem.

    Attributes:
        robot: The robot.
        schedule: Contact schedule at the knots.
        var: Decision variables (knots 0..N−1).
        x, u, h: Coordinates, rates and momentum per knot ``0..N`` (knot N expressed
            through knot 0 and the stride parameters: periodic by construction).
        p: Parameter vector (``PARAMETER_NAMES`` order); ``param(name)`` picks one.
        q, v: Pinocchio configuration/velocity expressions per knot.
        a: Pinocchio acceleration per interval ``(v_{k+1} − v_k) / dt``.
        feet: Foot-centre positions per knot, (3, 4) each.
        feet_velocity: Their world velocities ``∂p/∂x · u``, (3, 4) each.
        com: Centre of mass per knot.
        hg: Centroidal momentum over mass ``h_G / m`` per knot (kinematic side).
        weight: ``m g`` [N]; physical force = ``weight * f``.

    Args:
        robot: The robot.
        schedule: Contact schedule at the knots.
        symbolic: Its symbolic model.
        per_knot: Write the heavy per-knot expressions (feet, CoM, momentum, RNEA) as
            placeholders of :class:`trajopt.ocp.knots.KnotFunctions` (one function
            mapped over the knots) instead of inlining them at every knot; the NLP is
            the same, its build and derivatives much cheaper.
    """

    def __init__(self, robot: Robot, schedule: KnotSchedule, symbolic: SymbolicModel,
                 per_knot: bool = True):
        self.robot = robot
        self.schedule = schedule
        self.symbolic = symbolic
        self.mass = symbolic.mass
        self.g = float(np.linalg.norm(robot.gravity))
        self.weight = self.mass * self.g
        N = schedule.n_intervals
        #: Loop closures (:mod:`trajopt.ocp.closure`), None for tree robots.
        self.closure = ClosureModel(robot, symbolic) if robot.loop_closures else None
        extra = {CLOSURE_VARIABLE: N * self.closure.size} if self.closure else None
        self.var = OCPVariables(robot.nv, schedule.contact[:N], extra=extra)
        self.p = ca.SX.sym("p", len(PARAMETER_NAMES))
        # Knot N = G(knot 0): the planar stride about the first base position (which
        # the Periodicity gauge puts at the origin with zero yaw).
        Rz = rot_z(self.param("dyaw"))
        x0, u0 = self.var.x[0], self.var.u[0]
        shift = ca.vertcat(self.param("dx"), self.param("dy"), 0, 0, 0, self.param("dyaw"))
        self.x = [*self.var.x, ca.vertcat(x0[:6] + shift, x0[6:])]
        self.u = [*self.var.u, ca.vertcat(Rz @ u0[:3], u0[3:])]
        self.h = [*self.var.h, ca.vertcat(Rz @ self.var.h[0][:3], Rz @ self.var.h[0][3:])]
        self._f = [self.var.force(k) for k in range(N)]
        self._f.append(Rz @ self._f[0])
        nv = robot.nv
        dt = self.param("dt")
        #: Per-knot functions (:mod:`trajopt.ocp.knots`) when ``per_knot``, else None.
        self.knots = None
        if per_knot:
            self.knots = KnotFunctions(symbolic, robot.foot_frames, self.weight, N,
                                       pinocchio_state)
        self.q, self.v = [], []
        for k in range(N + 1):
            qk, vk = pinocchio_state(self.x[k], self.u[k])
            self.q.append(qk)
            self.v.append(vk)
        self.a = [(self.v[k + 1] - self.v[k]) / dt for k in range(N)]
        if self.knots is not None:
            kn = self.knots
            self.feet = [kn.feet(k) for k in range(N + 1)]
            self.feet_velocity = [kn.feet_velocity(k) for k in range(N + 1)]
            self.com = [kn.com(k) for k in range(N + 1)]
            self.hg = [kn.hg(k) for k in range(N + 1)]
            self._tau_tree = [kn.tau(k) for k in range(N)]
            return
        xs, us = ca.SX.sym("x", nv), ca.SX.sym("u", nv)
        qs, vs = pinocchio_state(xs, us)
        feet = symbolic.frame_positions(robot.foot_frames)(qs)
        kin = ca.Function(
            "knot_kinematics", [xs, us],
            [feet, ca.jtimes(feet, xs, us), symbolic.com()(qs),
             symbolic.centroidal_momentum()(qs, vs) / self.mass],
        )
        rnea = symbolic.rnea(robot.foot_frames)
        self.feet, self.feet_velocity, self.com, self.hg = [], [], [], []
        for k in range(N + 1):
            pk, vfk, ck, hk = kin(self.x[k], self.u[k])
            self.feet.append(pk)
            self.feet_velocity.append(vfk)
            self.com.append(ck)
            self.hg.append(hk)
        self._tau_tree = [rnea(self.q[k], self.v[k], self.a[k], self.forces(k))
                          for k in range(N)]

    def knot_inputs(self) -> ca.SX:
        """``Z = (z_0, .., z_N)``, the inputs of the per-knot functions.

        (:meth:`trajopt.ocp.knots.KnotFunctions.inputs`) as an expression of ``w``
        (linear) and ``p``.
        """
        N = self.n_intervals
        return self.knots.inputs(self.x, self.u, self._f[:N])

    def forces(self, k: int) -> ca.SX:
        """Physical ground reaction forces [N] at knot ``k``, (3, 4), zero in swing."""
        return self.weight * self._f[k]

    def tau(self, k: int) -> ca.SX:
        """RNEA joint torques at knot ``k < N`` with the stance forces as external forces.

        With loop closures, minus the closure forces' share ``J_c,jᵀ λ_k``.
        """
        tau = self._tau_tree[k][6:]
        if self.closure is None:
            return tau
        return tau - self.closure.joint_force(self.q[k], self.closure_forces(k))

    def closure_forces(self, k: int) -> ca.SX:
        """Closure forces ``λ_k`` [N] at knot ``k < N`` (variables scaled by ``m g``)."""
        n = self.closure.size
        return self.weight * self.var.extra[CLOSURE_VARIABLE][k * n:(k + 1) * n]
