"""``RigidContact``: rigid point contacts with the exact Coulomb cone, Pinocchio's solvers.

A velocity-level time-stepping scheme (Moreau 1988, Anitescu 2006; the problem of the
"Simple" simulator, Le Lidec et al. 2024). With the free velocity
``v_f = v + dt ABA(q, v, tau)`` and the contact Jacobian ``J`` (``3k x nv``, rows
``t1, t2, n`` per foot, ``sim.rigid.frames``), the post-step velocity is
``v+ = v_f + M^-1 J^T lambda`` with the impulses ``lambda`` [N s] solving the cone
complementarity problem

    sigma = (D + R) lambda + g,   K_mu  ∋ lambda  ⊥  sigma + Γ(sigma) ∈ K_mu^*,

``D = J M^-1 J^T`` the Delassus operator (Pinocchio's ``ContactCholeskyDecomposition`` of
the KKT matrix), ``R`` the compliance (``RigidContactSettings``), ``K_mu`` the product of
the second-order cones ``|lambda_t| <= mu lambda_n`` and ``Γ`` the De Saxcé correction
``(0, 0, mu |sigma_t|)`` (``formulation="ncp"``; ``"ccp"`` drops it: Anitescu's
relaxation). ``g = J v_f + b``, with ``b_n = phi / dt`` for a gap ``phi > 0`` (a
speculative contact) and ``b_n = -erp delta / dt`` for a penetration ``delta = -phi``
(Baumgarte's stabilisation). The problem goes to ``pin.ADMMConstraintSolver`` or
``pin.PGSConstraintSolver``, warm-started with the last step's impulses of each foot (and
ADMM with the last solve's proximal parameter rho: ``warmstart_rho_with_previous_result``,
so that the Lanczos estimate of the Delassus's largest eigenvalue, which only sets the
first solve's rho by the spectral rule, runs once; the tolerances and the convergence
test are unchanged, only the starting rho of each solve differs). The post-impulse
acceleration is ``a_f + M^-1 J^T lambda / dt`` with ``M^-1 J^T lambda`` from Pinocchio's
sparse Cholesky of ``M`` (``pin.cholesky``, Featherstone 2005), not a second ABA.
A closed-chain robot's loop closures are bilateral rows after the feet's in the same
problem (``sim.rigid.closures``: ``g_c = J_c v_f + erp e / dt`` on the closure gap ``e``).

The contact force reported is the step's mean force on the robot, ``F = R_c lambda / dt``
[N] (world), the acceleration ``a = (v+ - v) / dt`` (``Simulator`` integrates it with
semi-implicit Euler, which is this scheme). A solve that stops at its iteration limit is
counted in :attr:`statistics` (``run`` copies them into the log's metadata).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.sim.rigid.closures import add_closure_drift, closure_constraint_models, closure_gaps
from quadwbc.sim.rigid.frames import frames_table, write_frames_table
from quadwbc.sim.rigid.kernels import (
    add_impulse_acceleration,
    contact_outputs,
    free_velocity_rhs,
    impulse_step,
)
from quadwbc.sim.rigid.settings import RigidContactSettings
from quadwbc.sim.rigid.statistics import SolverStatistics

#: Regularisation of the KKT factorisation where the compliance is 0 [m/(N s)]: a
#: resting foot sinks ``1e-12 dt^2 F_n`` more (1e-19 m at 1 ms and 100 N).
KKT_REGULARISATION = 1e-12


class RigidContact:
    """The rigid-contact step of the four foot spheres (module docstring).

    Args:
        robot: The robot (its ``model`` is shared and never mutated); its
            ``loop_closures`` become bilateral rows after the feet's
            (``sim.rigid.closures``), with Baumgarte's ``erp`` of the settings.
        data: The ``pin.Data`` the caller's kinematics fill (``computeJointJacobians``
            at ``q`` before :meth:`acceleration`; CRBA and ABA then write into it).
        physics_dt: Time step [s].
        settings: Solver and stabilisation settings.
    """

    def __init__(self, robot: Robot, data: pin.Data, physics_dt: float,
                 settings: RigidContactSettings | None = None):
        self.settings = RigidContactSettings() if settings is None else settings
        s = self.settings
        self.model, self.data = robot.model, data
        self.dt = float(physics_dt)
        m = self.model
        self.n = n = len(robot.foot_frame_ids)
        joints = [m.frames[f].parentJoint for f in robot.foot_frame_ids]
        self.constraint_models = pin.StdVec_ConstraintModel()
        for j in joints:
            pc = pin.PointContactConstraintModel(m, 0, pin.SE3.Identity(), j, pin.SE3.Identity())
            self.constraint_models.append(pin.ConstraintModel(pc))
        self.n_closures = len(robot.loop_closures)
        for cm in closure_constraint_models(robot):
            self.constraint_models.append(cm)
        rows = 3 * n + 3 * self.n_closures
        self.constraint_datas = pin.StdVec_ConstraintData()
        for cm in self.constraint_models:
            self.constraint_datas.append(cm.createData())
        # references into the vector's models (valid while it is not resized) and numpy
        # views of their placements, written by frames.write_frames_table
        self._points = [self.constraint_models[i].extract() for i in range(n)]
        pl1 = [p.joint1_placement for p in self._points]
        pl2 = [p.joint2_placement for p in self._points]
        self._views = (tuple(p.rotation for p in pl1), tuple(p.translation for p in pl1),
                       tuple(p.rotation for p in pl2), tuple(p.translation for p in pl2))
        self._joint_views = (tuple(data.oMi[j].rotation for j in joints),
                             tuple(data.oMi[j].translation for j in joints))
        #: Contact rotations ``R_c = [t1 t2 n]`` of the last step, ``(4, 3, 3)``.
        self.rotations = np.zeros((n, 3, 3))
        self._frames = frames_table(*self._joint_views, *self._views, self.rotations)
        self._pairs = [(self.constraint_models[i], self.constraint_datas[i])
                       for i in range(len(self.constraint_models))]
        self._closure_datas = [self.constraint_datas[i] for i in range(n, n + self.n_closures)]
        #: Closure gaps ``e`` at the start of the last step [m], ``(3 k,)`` (closures).
        self.closure_gaps = np.zeros(3 * self.n_closures)
        self._mu = np.full(n, np.nan)
        self.chol = pin.ContactCholeskyDecomposition(m, data, self.constraint_models,
                                                     self.constraint_datas)
        self._reg = np.full(rows, KKT_REGULARISATION)
        #: The compliance ``R`` on the normal rows [m/(N s)] (module docstring).
        self._compliance = np.zeros(rows)
        self._compliance[2::3] = s.compliance_m_per_n / self.dt ** 2
        self._compliant = s.compliance_m_per_n > 0.0
        if s.solver == "admm":
            self.solver = pin.ADMMConstraintSolver(rows)
            self._solver_settings = pin.ADMMSolverSettings()
            self.result = pin.ADMMSolverResult()
        else:
            self.solver = pin.PGSConstraintSolver(rows)
            self._solver_settings = pin.PGSSolverSettings()
            self.result = pin.PGSSolverResult()
        ss = self._solver_settings
        ss.max_iterations = s.max_iterations
        ss.absolute_feasibility_tol = ss.absolute_complementarity_tol = s.tolerance_m_per_s
        ss.relative_feasibility_tol = ss.relative_complementarity_tol = s.relative_tolerance
        ss.solve_ncp = s.formulation == "ncp"
        if s.solver == "admm":
            # rho starts from the last solve's instead of the spectral rule's, which needs
            # a Lanczos estimate of the Delassus's largest eigenvalue every solve
            ss.warmstart_rho_with_previous_result = True
        #: Contact-frame impulses of the last step [N s], ``(4, 3)`` (t1, t2, n).
        self._flat = np.zeros(rows)
        self.impulses = self._flat[:3 * n].reshape(n, 3)
        self._g = np.zeros(rows)
        self._v_free = np.zeros(m.nv)
        self._jtl = np.zeros(m.nv)
        self._ddq = data.ddq  # the free acceleration, then the post-impulse one
        self.statistics = SolverStatistics()

    def reset(self) -> None:
        """Forget the warm start (impulses, ADMM's rho) and the statistics."""
        self._flat.fill(0.0)
        self.result = type(self.result)()
        self.statistics = SolverStatistics()

    def set_friction(self, mu: np.ndarray) -> None:
        """Each foot's Coulomb coefficient (the surface under it); unchanged ones skipped."""
        if np.array_equal(mu, self._mu):
            return
        for i in range(self.n):
            if mu[i] != self._mu[i]:
                self._points[i].setFriction(float(mu[i]))
                self._mu[i] = mu[i]

    def acceleration(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray,
                     normals: np.ndarray, points: np.ndarray, delta: np.ndarray,
                     mu: np.ndarray) -> np.ndarray:
        """``a = (v+ - v) / dt`` of one rigid-contact step (module docstring).

        Args:
            q: Configuration at the start of the step.
            v: Velocity at the start of the step.
            tau: The generalized force without contact ``(nv,)`` (drives, friction,
                pushes).
            normals: Unit terrain normal under each foot ``(4, 3)`` (world).
            points: Contact points ``(4, 3)`` [m] (world).
            delta: Penetrations [m] (``> 0`` in the terrain, ``< 0`` a gap).
            mu: Friction coefficient under each foot.

        Returns:
            The acceleration ``(nv,)``; :attr:`impulses` and :attr:`rotations` hold the
            step's contact impulses and frames.
        """
        m, d, dt, s = self.model, self.data, self.dt, self.settings
        if write_frames_table(normals, points, self._frames.table, mu, self._mu):
            self.set_friction(mu)
        pin.aba(m, d, q, v, tau)  # the free acceleration, in data.ddq
        pin.crba(m, d, q, pin.Convention.WORLD)  # also the joint placements data.oMi
        cms, cds = self.constraint_models, self.constraint_datas
        for cm, cd in self._pairs:  # the constraint frames in the world (data.oMc1/2)
            cm.calc(m, d, cd)
        self.chol.compute(m, d, cms, cds, self._reg)
        J = pin.getConstraintsJacobian(m, d, cms, cds)
        g = self._g
        free_velocity_rhs(J, v, d.ddq, delta, s.erp, dt, self._v_free, g)
        if self.n_closures:
            gap = closure_gaps(self._closure_datas, self.closure_gaps)
            add_closure_drift(g, self.closure_gaps, s.erp, dt, 3 * self.n)
            self.statistics.record_closure(gap)
        res = self.result
        if s.warm_start:
            res.setConstraintImpulseGuess(self._flat)
        delassus = self.chol.getDelassusOperatorCholeskyExpression()
        if self._compliant:
            delassus.updateCompliance(self._compliance)
        self.solver.solve(delassus, g, cms, cds, self._solver_settings, res)
        violation = impulse_step(res.retrieveConstraintImpulses(), J, self._flat, self._mu,
                                 self._jtl)  # also self.impulses (a view)
        self.statistics.record(bool(res.converged), int(res.iterations), violation)
        pin.cholesky.decompose(m, d)  # M = U D U^T from crba's M (Featherstone 2005)
        add_impulse_acceleration(self._ddq, pin.cholesky.solve(m, d, self._jtl), dt)
        return self._ddq.copy()

    def step(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, contact) -> np.ndarray:
        """:meth:`acceleration` on a ``ContactModel``'s geometry; its forces and flags set.

        Writes ``contact.force`` (the step's mean force on the robot ``R_c lambda / dt``
        [N], world), ``active_committed`` (a normal impulse > 0) and adds them to the tick
        accumulators ``force_sum`` / ``any_contact``, as the penalty evaluation does.
        """
        con = contact
        a = self.acceleration(q, v, tau, con.normal, con.points, con.delta, con.mu)
        contact_outputs(self.rotations, self.impulses, self.dt, con.force, con.force_sum,
                        con.active_committed, con.any_contact)
        return a
