"""``Simulator``: a floating-base quadruped on penalty-contact terrain.

One physics step (semi-implicit Euler by default, RK4 on request; ``sim.integrators``)
evaluates ``a = ABA(q, v, S^T tau_joints + sum_i J_c,i^T F_i)``, with ``F_i`` the contact
force of the five-bar paper (eqs. 7-8, ``sim.contact_law``) at foot ``i``'s contact point
and ``tau_joints`` from the actuator (the joint PD of the bionic-robot paper's actuator
layer, evaluated at physics rate, saturation at ``robot.tau_max``) minus the URDF's joint
damping and friction (``sim.joint_friction``, on by default as in MuJoCo).

``contact="rigid"``: rigid contact with the exact Coulomb cone instead (``sim.rigid``).

The contact's tangential state (touchdown anchors, slip) is updated once per step from the
evaluation at the state at the start of the step; RK4's intermediate stages see it frozen.
An evaluation is composed in one of two ways, chosen at construction (``kernel``), both
calling the same ``@njit`` functions for each equation: ``"numba"``, the fused evaluation
``sim.fused.evaluate`` (one compiled call per evaluation; needs the tree foot kinematics
of ``TreeDynamics`` or ``ClosedChainDynamics``), or ``"numpy"``, the readable composition
of the ``ForwardDynamics``, ``ContactModel`` and ``Actuator`` methods (any
``ForwardDynamics``). With Euler on a tree robot and the ideal drive a step (penalty or
rigid) is ``sim.fused_step.FusedEulerStep``: the same kernels, called by address.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pinocchio as pin

from quadwbc.models import Command, Robot, State
from quadwbc.sim.actuators import Actuator
from quadwbc.sim.closure import ClosedChainDynamics, dynamics_for
from quadwbc.sim.command_input import normalise_command
from quadwbc.sim.contact import ContactModel
from quadwbc.sim.contact_law import COMMIT_IN_PLACE, STAGE
from quadwbc.sim.dynamics import ForwardDynamics, TreeDynamics
from quadwbc.sim.errors import (
    InvalidParameter,
    InvalidState,
    RobotInTerrain,
    TimestepTooLarge,
    UnknownName,
)
from quadwbc.sim.fused import evaluate as fused_evaluate
from quadwbc.sim.fused_step import FusedEulerStep
from quadwbc.sim.integrators import INTEGRATORS, STEPPERS
from quadwbc.sim.joint_friction import JointFriction
from quadwbc.sim.rigid import RigidContact, RigidContactSettings, check_contact_model
from quadwbc.sim.stability import (
    STABILITY_SAFETY,
    SimWarning,
    contact_stability,
    foot_effective_masses,
)
from quadwbc.sim.surface import Surface, resolve_surface
from quadwbc.sim.terrain import Flat, Terrain, resolve_terrain
from quadwbc.sim.views import SimulatorViews, readonly_view

KERNELS: tuple[str, ...] = ("auto", "numba", "numpy")


class Simulator(SimulatorViews):
    """Penalty-contact floating-base simulator.

    Args:
        robot: The robot (``models.load(name)``).
        terrain: A ``sim`` terrain or its name (``sim.terrain.TERRAIN_NAMES``).
        surface: The default ``Surface`` or a name (``sim.SURFACE_NAMES``); terrain patches
            may carry their own.
        physics_dt: Physics step [s] (> 0 and below the contact stability bound).
        integrator: ``"euler"`` (semi-implicit, default) or ``"rk4"``.
        actuator: An ``Actuator`` (default: ideal drive with saturation at ``tau_max``).
        seed: Seed of ``self.rng`` (recorded in logs; pushes and noise draw from their own
            generators seeded from it).
        dynamics: A ``ForwardDynamics`` (default ``TreeDynamics``; closed-chain robots get
            ``ClosedChainDynamics``).
        check_timestep: Raise ``TimestepTooLarge`` above the stability bound (default True).
        kernel: How an evaluation is composed (module docstring): ``"auto"`` (``"numba"``
            when the dynamics has tree foot kinematics, else ``"numpy"``), ``"numba"``
            (the fused evaluation) or ``"numpy"`` (the per-method composition). Both call
            the same compiled equations and agree to rounding.
        joint_friction: Apply the URDF's joint ``damping`` and ``friction``
            (``sim.joint_friction``; default True; robots without them are unaffected).
        contact: ``"penalty"`` (the five-bar paper's law, default) or ``"rigid"``
            (``sim.rigid``; Euler only; loop closures join the solve; no stability bound on
            ``physics_dt``).
        rigid: The ``RigidContactSettings`` of ``contact="rigid"`` (default settings).

    Raises:
        InvalidParameter: A bad physics_dt, integrator, kernel or argument type; rigid
            contact with RK4, another robot's dynamics or settings without ``contact="rigid"``.
        UnknownName: An unknown surface, terrain, integrator, kernel or contact name.
        TimestepTooLarge: physics_dt above the stability bound of the stiffest surface.
    """

    def __init__(self, robot: Robot, terrain: Terrain | str | None = None,
                 surface: Surface | str = "hard", physics_dt: float = 5e-4,
                 integrator: str = "euler", actuator: Actuator | None = None, seed: int = 0,
                 dynamics: ForwardDynamics | None = None, check_timestep: bool = True,
                 kernel: str = "auto", joint_friction: bool = True, contact: str = "penalty",
                 rigid: RigidContactSettings | None = None):
        if not isinstance(robot, Robot):
            raise InvalidParameter("robot", type(robot).__name__, "a models.Robot")
        if not isinstance(physics_dt, (int, float)) or not math.isfinite(physics_dt) \
                or physics_dt <= 0:
            raise InvalidParameter("physics_dt", physics_dt, "a finite step > 0 s")
        if integrator not in INTEGRATORS:
            raise UnknownName("integrator", integrator, INTEGRATORS)
        if kernel not in KERNELS:
            raise UnknownName("kernel", kernel, KERNELS)
        check_contact_model(robot, contact, rigid, integrator, dynamics)
        self.robot = robot
        self.model = robot.model
        self.physics_dt = float(physics_dt)
        self.integrator = integrator
        self.terrain = resolve_terrain(Flat() if terrain is None else terrain)
        self.surface = resolve_surface(surface, robot)
        self.surfaces = (self.surface,) + tuple(
            resolve_surface(s, robot) for s in self.terrain.patch_surfaces
        )
        self.seed = int(seed)
        self.rng = np.random.default_rng(self.seed)
        self.actuator = Actuator(robot) if actuator is None else actuator
        self.joint_friction = JointFriction(robot, self.physics_dt)
        self._friction = bool(joint_friction) and self.joint_friction.active
        # closed chains (robot.loop_closures) need the constrained solve
        self.dynamics = dynamics_for(robot) if dynamics is None else dynamics
        self.contact = ContactModel(len(robot.foot_frame_ids), robot.foot_radius,
                                    self.surfaces, self.physics_dt)
        self._energy_data = robot.new_data()
        self.m_eff = foot_effective_masses(robot)
        self.stability_dt, self._bound_detail = contact_stability(robot, self.surfaces,
                                                                  self.m_eff)
        self.rigid = None if contact == "penalty" else RigidContact(
            robot, self.dynamics.data, self.physics_dt, rigid)
        check_timestep = check_timestep and self.rigid is None  # no penalty bound
        if check_timestep and self.physics_dt > self.stability_dt:
            raise TimestepTooLarge(self.physics_dt, self.stability_dt, self._bound_detail)
        if check_timestep and self.physics_dt > STABILITY_SAFETY * self.stability_dt:
            warnings.warn(
                f"physics_dt = {self.physics_dt:g} s is above {STABILITY_SAFETY:g} x the "
                f"stability bound {self.stability_dt:.3g} s ({self._bound_detail})",
                SimWarning, stacklevel=2,
            )
        nv, nj, k = robot.nv, robot.nj, len(robot.foot_frame_ids)
        self._q, self._v = np.zeros(robot.nq), np.zeros(nv)  # the state buffers (fixed)
        self._zero_j = np.zeros(nj)
        #: The held command ``(tau_ff, q_des, v_des, kp, kd)``, zeros for absent parts: the
        #: rows of one fixed buffer (the kernels hold their addresses), written in place.
        self._cmd_buf = np.zeros((5, nj))
        self._cmd = tuple(self._cmd_buf)
        self._cmd_present = [False] * 5
        self._last_cmd = None
        #: Joint torque rows: applied at the committed evaluation, stage, tau_max, sum.
        self._ta = np.zeros((4, nj))
        self._ta[2] = self.actuator.tau_max
        self._tau_applied = self._ta[0]
        self._gen = np.zeros(nv)
        self._a_last = np.zeros(nv)
        self._views = tuple(readonly_view(x) for x in (self._q, self._v, self.contact.force,
                                                     self.contact.active_committed))
        #: Extra generalized force ``(nv,)`` added at every evaluation (pushes), or None.
        self.external_force: np.ndarray | None = None
        self.tick_force = np.zeros((k, 3))
        self.tick_tau = np.zeros(nj)
        self.tick_contact = np.zeros(k, dtype=bool)
        self.n_steps = 0
        self._compose(kernel)
        self.reset()

    def _compose(self, kernel: str) -> None:
        """Choose the evaluation (fused or per-method) and the stepper, once."""
        dyn = self.dynamics
        tree_feet = type(dyn) in (TreeDynamics, ClosedChainDynamics) and dyn.foot_views_ok
        if kernel == "numba" and not tree_feet:
            raise InvalidParameter("kernel", kernel, "'numba' needs the tree foot kinematics "
                                   "of TreeDynamics or ClosedChainDynamics; use 'auto' or "
                                   "'numpy'")
        fused = self.rigid is None and (kernel == "numba" or (kernel == "auto" and tree_feet))
        self.kernel = "numba" if fused else "numpy"
        self._tree = type(dyn) is TreeDynamics
        self._tg = self.terrain.contact_geometry  # flat (a subclass may vary) or one-surface
        self._flat = type(self.terrain) is Flat or (self._tg[0] != 0 and self.contact.uniform)
        self._ideal_drive = type(self.actuator) is Actuator
        self._drive_in_kernel = fused and self._ideal_drive
        self._post_step = not (self._tree and self._ideal_drive)
        self._sc = np.array([self.contact.radius, self.physics_dt,
                             float(self._drive_in_kernel), float(self.actuator.saturate)])
        evaluate = self._evaluate_fused if fused else self._evaluate_methods
        if self.rigid is not None:
            evaluate = self._evaluate_rigid
        self._stepper = STEPPERS[self.integrator](self.model, self.physics_dt, evaluate,
                                                  self.contact.advance)
        self._kargs = self._kernel_args(self._q, self._v, COMMIT_IN_PLACE) if fused else None
        self._fused_step = None  # Euler on a tree with the ideal drive: sim.fused_step
        if (fused or self.rigid is not None and tree_feet) and self.integrator == "euler" \
                and self._tree and self._ideal_drive:
            dyn, con = self.dynamics, self.contact
            self._fused_step = FusedEulerStep(
                self.model, dyn.data, dyn.foot_views, self.robot.foot_frame_ids,
                (self._q, self._v, dyn.support, con.fa, con.ba, self._sc, self._tg, self._ta,
                 self._gen, self.joint_friction.arena),
                self._friction, self.physics_dt,
                None if self._flat else lambda: con.query_terrain(self.terrain, *dyn.foot_views),
                self.rigid, con)
            self._fused_step.set_command(self._cmd)
            self._step_once = self._step_fused
        if self._flat:  # queried once: the same everywhere, or unused by a solid
            self.terrain.query(np.zeros((len(self.tick_contact), 2)), self.contact.h,
                               self.contact.normal)

    # -- state -----------------------------------------------------------------------
    def reset(self, q: np.ndarray | None = None, v: np.ndarray | None = None,
              t: float = 0.0) -> None:
        """Set the state and clear contact anchors.

        Default ``q``: ``robot.q_nominal`` raised until no foot penetrates the terrain;
        default ``v``: at rest.

        Raises:
            InvalidState: Wrong shape, non-finite or zero quaternion, or a non-finite ``t``.
            RobotInTerrain: The base is below the terrain or a foot penetrates by more
                than half the foot radius.
        """
        try:
            finite = not isinstance(t, (str, bytes)) and math.isfinite(float(t))
        except (TypeError, ValueError):
            finite = False
        if not finite:
            raise InvalidState(f"t = {t!r} is not a finite time [s]")
        r = self.robot
        q = self.default_configuration() if q is None else np.array(q, dtype=float)
        v = np.zeros(r.nv) if v is None else np.array(v, dtype=float)
        if q.shape != (r.nq,):
            raise InvalidState(f"q has shape {q.shape}; {r.name} needs ({r.nq},) = "
                               f"[p (3), quat xyzw (4), {r.nj} joints]")
        if v.shape != (r.nv,):
            raise InvalidState(f"v has shape {v.shape}; {r.name} needs ({r.nv},)")
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            raise InvalidState("q or v has non-finite entries (NaN/Inf)")
        nquat = np.linalg.norm(q[3:7])
        if nquat < 1e-9:
            raise InvalidState("the base quaternion q[3:7] is zero; use xyzw, e.g. [0, 0, 0, 1]")
        q[3:7] /= nquat
        h = float(self.terrain.height(q[0], q[1]))
        if q[2] < h:
            raise RobotInTerrain("base", h - q[2], 0.0)
        con = self.contact
        con.reset()
        con.geometry(self.dynamics.update(q), self.terrain)
        limit = 0.5 * r.foot_radius
        worst = int(np.argmax(con.delta))
        if con.delta[worst] > limit:
            raise RobotInTerrain(f"foot {r.leg_names[worst]}", float(con.delta[worst]), limit)
        # feet already touching start stuck where they are
        con.in_contact[:] = con.active
        self._q[:] = q
        self._v[:] = v
        self._t, self._t0 = float(t), float(t)
        con.force.fill(0.0)
        con.active_committed[:] = con.active
        self._tau_applied.fill(0.0)
        self._a_last = np.zeros(r.nv)
        self.actuator.reset()
        self.joint_friction.reset(q[7:])
        if self.rigid is not None:
            self.rigid.reset()
        self.n_steps = 0

    def default_configuration(self) -> np.ndarray:
        """``robot.q_nominal`` raised so that no foot sphere penetrates the terrain."""
        q = np.array(self.robot.q_nominal, dtype=float)
        q[2] += self.contact.clearing_lift(self.dynamics.update(q), self.terrain)
        return q

    @property
    def t(self) -> float:
        """Simulation time [s]."""
        return self._t

    @property
    def q(self) -> np.ndarray:
        """Configuration (a copy)."""
        return self._q.copy()

    @property
    def v(self) -> np.ndarray:
        """Velocity (a copy)."""
        return self._v.copy()

    @property
    def state(self) -> State:
        """The true state (copies)."""
        return State(self._t, self._q.copy(), self._v.copy())

    # -- stepping ----------------------------------------------------------------------
    def _kernel_args(self, q: np.ndarray, v: np.ndarray, mode: int) -> tuple:
        dyn, con = self.dynamics, self.contact
        return (*dyn.foot_views, dyn.J, q, v, dyn.support, con.fa, con.ba, self._sc, self._tg,
                self._ta, self._gen, *self._cmd, mode)

    def _evaluate_fused(self, q: np.ndarray, v: np.ndarray, mode: int) -> np.ndarray:
        """``dv/dt`` at ``(q, v)`` by the fused evaluation (``COMMIT_IN_PLACE``: the buffers)."""
        dyn = self.dynamics
        data = dyn.data
        pin.computeJointJacobians(self.model, data, q)
        pin.updateFramePlacements(self.model, data)
        if not self._flat:
            self.contact.query_terrain(self.terrain, *dyn.foot_views)
        fused_evaluate(*(self._kargs if mode == COMMIT_IN_PLACE else
                         self._kernel_args(q, v, mode)))
        return self._finish(q, v, mode, self._gen)

    def _evaluate_methods(self, q: np.ndarray, v: np.ndarray, mode: int) -> np.ndarray:
        """``dv/dt`` at ``(q, v)`` from the ``ForwardDynamics`` / ``ContactModel`` methods."""
        dyn, con = self.dynamics, self.contact
        con.geometry(dyn.update(q), self.terrain)
        F = con.evaluate(dyn.point_velocities(v, con.points), mode)
        gen = self._gen
        gen[:] = dyn.generalized_force(con.points, F)
        return self._finish(q, v, mode, gen)

    def _evaluate_rigid(self, q: np.ndarray, v: np.ndarray, mode: int) -> np.ndarray:
        """``dv/dt`` of one rigid-contact step at ``(q, v)`` (``sim.rigid``; committed)."""
        con = self.contact
        con.geometry(self.dynamics.update(q), self.terrain)
        self._gen.fill(0.0)
        self._add_forces(q, v, mode, self._gen)
        self._a_last = a = self.rigid.step(q, v, self._gen, con)
        return a

    def _finish(self, q: np.ndarray, v: np.ndarray, mode: int, gen: np.ndarray) -> np.ndarray:
        """Joint torques (unless the fused evaluation applied them), pushes, then ABA."""
        self._add_forces(q, v, mode, gen)
        a = pin.aba(self.model, self.dynamics.data, q, v, gen) if self._tree else \
            self.dynamics.acceleration(q, v, gen)
        if mode != STAGE:
            self._a_last = a  # a new array from ABA: kept, not copied
        return a

    def _add_forces(self, q: np.ndarray, v: np.ndarray, mode: int, gen: np.ndarray) -> None:
        """Add joint torques (unless the fused evaluation applied them), pushes, friction."""
        if not self._drive_in_kernel:
            commit = mode != STAGE
            tau_j = self._ta[0 if commit else 1]
            tau_j[:] = self.actuator.torque(self._cmd, q[7:], v[6:], commit)
            if commit:
                self._ta[3] += tau_j
            gen[6:] += tau_j
        if self.external_force is not None:
            gen += self.external_force
        if self._friction:
            self.joint_friction.add_to(q, v, mode, gen)

    def step(self, cmd=None) -> None:
        """Advance one physics step under ``cmd``.

        Args:
            cmd: Joint torques ``(nj,)`` or a ``models.Command`` (feed-forward + joint PD,
                evaluated at physics rate). None: zero torque. The same ``Command`` object
                passed again is not re-validated.

        Raises:
            InvalidCommand: Wrong length or non-finite entries.
        """
        if cmd is not self._last_cmd or cmd is None:
            self.set_command(cmd)
        self._step_once()
        self._t = self._t0 + self.n_steps * self.physics_dt

    def _step_fused(self) -> None:
        """:meth:`_step_once` by ``sim.fused_step`` (the same equations; none for pushes)."""
        if self.external_force is None:
            self._a_last = self._fused_step.step()
            self.n_steps += 1
        else:
            Simulator._step_once(self)

    def _step_once(self) -> None:
        q, v = self._q, self._v
        self._stepper.step(q, v)
        if self._post_step:
            if not self._tree:
                q1, v1 = self.dynamics.constrain(q, v)
                q[:] = q1
                v[:] = v1
            if not self._ideal_drive:
                self.actuator.advance(self.physics_dt, q[7:], v[6:])
        self.n_steps += 1

    def set_command(self, cmd) -> None:
        """Validate and hold ``cmd`` for the following :meth:`step` / :meth:`advance` calls."""
        parts = (None,) * 5 if cmd is None else normalise_command(
            cmd, self.robot.nj, self.robot.name, copy=False)  # copied into the rows below
        present = self._cmd_present
        for i, x in enumerate(parts):  # the kernels read these rows (fixed addresses)
            if x is not None:
                self._cmd[i][:] = x
                present[i] = True
            elif present[i]:
                self._cmd[i].fill(0.0)
                present[i] = False
        # a Command object is validated once (it is frozen); arrays are re-validated
        self._last_cmd = cmd if isinstance(cmd, Command) else None

    def advance(self, n: int = 1) -> None:
        """``n`` physics steps under the held command (no re-validation).

        Fills ``tick_force`` / ``tick_tau`` (means over the ``n`` steps) and
        ``tick_contact`` (any contact during them); the committed evaluations accumulate
        the sums.
        """
        con = self.contact
        con.force_sum.fill(0.0)
        self._ta[3].fill(0.0)
        con.any_contact.fill(False)
        step = self._step_once
        for _ in range(n):
            step()
        self._t = self._t0 + self.n_steps * self.physics_dt
        if n:
            np.divide(con.force_sum, n, out=self.tick_force)
            np.divide(self._ta[3], n, out=self.tick_tau)
            self.tick_contact[:] = con.any_contact

    # -- energy ------------------------------------------------------------------------
    def energy(self) -> float:
        """Kinetic + gravity potential + contact spring potential [J] at the current state.

        ``E = v^T M v / 2 + sum_b m_b g z_b + sum_i (K delta_i^2 + K_t |e_i|^2) / 2`` (rigid
        contact stores none: the first two terms).
        """
        m, d = self.model, self._energy_data
        ke = pin.computeKineticEnergy(m, d, self._q, self._v)
        pe = pin.computePotentialEnergy(m, d, self._q)
        if self.rigid is not None:  # no stored contact energy
            return float(ke + pe)
        P = self.dynamics.update(self._q)
        self.contact.geometry(P, self.terrain)
        return float(ke + pe + self.contact.potential_energy())
