"""Constrained forward dynamics for robots with loop closures (the five-bar paper's five-bar legs).

The tree obtained by cutting each loop obeys ``M a + h = tau − Jᵀ λ`` with the
closure forces ``λ``; the closure ``φ(q) = 0`` (``models.closure``) is enforced at
the acceleration level with Baumgarte stabilisation, ``φ̈ + 2 ω φ̇ + ω² φ = 0``,
i.e. ``J a = −J̇ v − 2 ω J v − ω² φ``. That is the KKT system::

    [ M  Jᵀ ] [ a ]   [ tau − h                 ]
    [ J  0  ] [ λ ] = [ −J̇ v − 2 ω J v − ω² φ  ]

``ClosedChainDynamics`` solves it with Pinocchio's ``constraintDynamics`` (one
``RigidConstraintModel`` CONTACT_3D between the two frames of each closure, its
Baumgarte corrector set to ``Kp = ω²``, ``Kd = 2 ω``; the proximal solver copes
with the out-of-plane row that the planar tree already satisfies).
:func:`kkt_acceleration` solves the same system densely from CRBA/RNEA and
``models.closure`` (the independent check used by the tests).

Baumgarte alone leaves an error of order ``dt² |v|² |∂²φ|`` per step (a few µm at a
foot impact with 12 rad/s at dt = 0.5 ms), so after every physics step whose gap
exceeds ``project_tol`` (1 nm) :meth:`ClosedChainDynamics.constrain` projects the
state back: one Newton step on the passive joints, ``q_p ← q_p − J_p⁻¹ φ``, and
``v_p ← v_p − J_p⁻¹ J v`` (``p`` the passive joints; the base and motors are left as
they are). Foot kinematics and the
contact-force mapping are those of the cut tree (:class:`sim.dynamics.TreeDynamics`):
the feet sit on tree bodies, so the tree's Jacobians are exact for them.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.models.closure import ClosureKinematics
from quadwbc.sim.dynamics import ForwardDynamics, TreeDynamics
from quadwbc.sim.errors import InvalidParameter

#: Default Baumgarte natural frequency [rad/s] (critically damped).
BAUMGARTE_OMEGA = 100.0


def kkt_acceleration(robot: Robot, data: pin.Data, closure: ClosureKinematics, q: np.ndarray,
                     v: np.ndarray, tau: np.ndarray, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Dense KKT solve of the module docstring: ``(a, λ)``.

    ``M`` is Pinocchio's CRBA, ``h`` its ``nonLinearEffects``; ``φ``, ``J``, ``J̇ v``
    come from ``closure.terms``.
    """
    m = robot.model
    nv, k = m.nv, closure.size
    M = pin.crba(m, data, q)
    K = np.zeros((nv + k, nv + k))
    K[:nv, :nv] = np.triu(M) + np.triu(M, 1).T
    phi, J, drift = closure.terms(q, v)
    K[nv:, :nv] = J
    K[:nv, nv:] = J.T
    rhs = np.concatenate([tau - pin.nonLinearEffects(m, data, q, v),
                          -drift - 2.0 * omega * (J @ v) - omega**2 * phi])
    sol = np.linalg.solve(K, rhs)
    return sol[:nv], sol[nv:]


class ClosedChainDynamics(ForwardDynamics):
    """Pinocchio constraint dynamics with Baumgarte-stabilised loop closures.

    Args:
        robot: A robot with ``loop_closures`` (each a point-on-point closure whose
            unconstrained directions the tree already fixes, e.g. a planar linkage).
        omega: Baumgarte natural frequency ``ω`` [rad/s] (> 0).
        project: Project ``(q, v)`` back onto the closures after a step whose closure
            gap exceeds ``project_tol`` (default on).
        project_tol: Gap that triggers the projection [m] (default 1e-9).

    Raises:
        InvalidParameter: ``omega`` not finite and positive, a robot without closures,
            or a closure that a 3-D point constraint would over-constrain.
    """

    def __init__(self, robot: Robot, omega: float = BAUMGARTE_OMEGA, project: bool = True,
                 project_tol: float = 1e-9):
        if not isinstance(omega, (int, float)) or not math.isfinite(omega) or omega <= 0:
            raise InvalidParameter("omega", omega, "a finite Baumgarte frequency > 0 rad/s")
        if not robot.loop_closures:
            raise InvalidParameter("robot", robot.name,
                                   "a robot with loop_closures (use TreeDynamics for trees)")
        self.robot = robot
        self.model = m = robot.model
        self._cdata = m.createData()  # constraint dynamics
        self.omega = float(omega)
        self.project = bool(project)
        if not (isinstance(project_tol, (int, float)) and math.isfinite(project_tol)
                and project_tol > 0):
            raise InvalidParameter("project_tol", project_tol, "a finite gap > 0 m")
        self.project_tol = float(project_tol)
        self.tree = TreeDynamics(replace(robot, loop_closures=()))
        self.closure = ClosureKinematics(robot)
        self._cms = pin.StdVec_RigidConstraintModel()
        for lc in robot.loop_closures:
            fa = m.frames[m.getFrameId(lc.frame_a)]
            fb = m.frames[m.getFrameId(lc.frame_b)]
            cm = pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, m, fa.parentJoint,
                                          fa.placement, fb.parentJoint, fb.placement,
                                          pin.ReferenceFrame.LOCAL)
            cm.setBaumgarteCorrectorParameters(
                pin.BaumgarteCorrectorParameters(self.omega**2, 2.0 * self.omega))
            self._cms.append(cm)
        self._cds = pin.StdVec_RigidConstraintData()
        for cm in self._cms:
            self._cds.append(cm.createData())
        pin.initConstraintDynamics(m, self._cdata, self._cms, self._cds)
        self.prox = pin.ProximalSettings(1e-12, 1e-10, 20)
        self._check_redundancy()
        self._pdata = m.createData()
        self._pcds = pin.StdVec_RigidConstraintData()
        for cm in self._cms:
            self._pcds.append(cm.createData())
        k3 = 3 * len(robot.loop_closures)
        #: Block-diagonal map from the 3-D constraint rows to the declared closure axes.
        self._axes = np.zeros((self.closure.size, k3))
        row = 0
        for i, lc in enumerate(robot.loop_closures):
            A = np.asarray(lc.axes, float)
            self._axes[row:row + A.shape[0], 3 * i:3 * i + 3] = A
            row += A.shape[0]
        self._dv = np.zeros(m.nv)

    def _check_redundancy(self) -> None:
        """The 3-D constraint rank must equal the declared axes' rank at ``q_nominal``."""
        q = self.robot.q_nominal
        J_axes = self.closure.jacobian(q)
        pin.computeJointJacobians(self.model, self._cdata, q)
        J3 = pin.getConstraintsJacobian(self.model, self._cdata, self._cms, self._cds)
        r_axes = np.linalg.matrix_rank(J_axes, 1e-9)
        r3 = np.linalg.matrix_rank(J3, 1e-9)
        if r3 != r_axes:
            raise InvalidParameter(
                "robot.loop_closures", self.robot.name,
                f"closures whose free directions the tree fixes (3-D rank {r3} != declared "
                f"rank {r_axes})")

    # -- the cut tree's foot kinematics (also what the simulator's compiled contact
    #    kernel reads: data, J, support, foot_views) ------------------------------------
    @property
    def data(self) -> pin.Data:
        """The cut tree's ``pin.Data`` (joint Jacobians and foot placements)."""
        return self.tree.data

    @property
    def J(self) -> np.ndarray:
        """World joint Jacobian ``data.J`` of the cut tree."""
        return self.tree.J

    @property
    def support(self) -> np.ndarray:
        """Per foot the velocity indices of its supporting joints (cut tree)."""
        return self.tree.support

    @property
    def foot_views(self) -> tuple:
        """Views of the foot placements in ``data`` (cut tree)."""
        return self.tree.foot_views

    @property
    def foot_views_ok(self) -> bool:
        """Whether ``foot_views`` alias ``data.oMf`` (cut tree)."""
        return self.tree.foot_views_ok

    def update(self, q: np.ndarray) -> np.ndarray:
        """Foot sphere centres ``(4, 3)`` (the cut tree's kinematics)."""
        return self.tree.update(q)

    def point_velocities(self, v: np.ndarray, points: np.ndarray) -> np.ndarray:
        """World velocities of the feet's material points (cut tree)."""
        return self.tree.point_velocities(v, points)

    def generalized_force(self, points: np.ndarray, forces: np.ndarray) -> np.ndarray:
        """Generalized force of the foot forces (cut tree)."""
        return self.tree.generalized_force(points, forces)

    def acceleration(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """``pin.constraintDynamics`` with the Baumgarte-corrected closures (a copy)."""
        return pin.constraintDynamics(self.model, self._cdata, q, v, tau, self._cms,
                                      self._cds, self.prox).copy()

    @property
    def closure_forces(self) -> np.ndarray:
        """Closure forces of the last evaluation, ``(n_closures, 3)`` [N] (frame_a's frame)."""
        return np.array([cd.contact_force.linear for cd in self._cds])

    def constrain(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project a state onto the closures (one Newton step; see the module docstring).

        ``φ`` and ``J`` come from Pinocchio's constraint models (``calc`` gives
        ``c1Mc2``, whose translation is ``−R_aᵀ (p_a − p_b)``; the 3-D constraint
        Jacobian rows are projected on each closure's axes). Skipped while
        ``|φ|_∞ < project_tol`` (one forward-kinematics pass decides).
        """
        if not self.project:
            return q, v
        m, d = self.model, self._pdata
        pin.forwardKinematics(m, d, q)
        for cm, cd in zip(self._cms, self._pcds):
            cm.calc(m, d, cd)
        phi = -self._axes @ np.concatenate([cd.c1Mc2.translation for cd in self._pcds])
        if np.max(np.abs(phi)) < self.project_tol:
            return q, v
        pin.computeJointJacobians(m, d, q)
        J = self._axes @ pin.getConstraintsJacobian(m, d, self._cms, self._pcds)
        p = self.closure.passive_v
        corr = np.linalg.solve(J[:, p], np.column_stack([phi, J @ v]))
        dv = self._dv
        dv[p] = -corr[:, 0]
        q = pin.integrate(m, q, dv)
        v = v.copy()
        v[p] -= corr[:, 1]
        return q, v

    def closure_error(self, q: np.ndarray) -> float:
        """Largest closure gap ``|φ(q)|_∞`` [m]."""
        return float(np.max(np.abs(self.closure.residual(q))))


def dynamics_for(robot: Robot) -> ForwardDynamics:
    """The forward dynamics a robot needs: ``TreeDynamics`` or ``ClosedChainDynamics``."""
    return ClosedChainDynamics(robot) if robot.loop_closures else TreeDynamics(robot)
