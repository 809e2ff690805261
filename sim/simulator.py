"""``Simulator``: a floating-base quadruped on penalty-contact terrain (seed 000 + 001).

One physics step (semi-implicit Euler by default, RK4 on request) evaluates
``a = ABA(q, v, S^T tau_joints + sum_i J_c,i^T F_i)``, with ``F_i`` the seed-001 contact
force at foot ``i``'s contact point (``sim.contact``) and ``tau_joints`` from the actuator
(joint PD evaluated at physics rate, saturation at ``robot.tau_max``).

The contact's tangential state (touchdown anchors, slip) is updated once per step from the
evaluation at the state at the start of the step (``commit``); RK4's intermediate stages
see it frozen, so RK4 is fourth order in the smooth dynamics and first order in the
stick/slip bookkeeping. With ``TreeDynamics`` and numba installed the contact law runs as
one compiled kernel (``sim.contact.fused_kernel``); ``kernel="numpy"`` selects the
reference implementation of the same equations.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pinocchio as pin

from quadwbc.models import Command, Robot, State
from quadwbc.sim.actuators import Actuator
from quadwbc.sim.closure import ClosedChainDynamics
from quadwbc.sim.contact import ContactModel
from quadwbc.sim.dynamics import ForwardDynamics, TreeDynamics
from quadwbc.sim.errors import (
    InvalidCommand,
    InvalidParameter,
    InvalidState,
    RobotInTerrain,
    TimestepTooLarge,
    UnknownName,
)
from quadwbc.sim.integrators import INTEGRATORS, euler_step, rk4_step
from quadwbc.sim.surface import Surface, resolve_surface
from quadwbc.sim.terrain import Flat, Terrain, resolve_terrain


class SimWarning(UserWarning):
    """A setting that works but is close to a limit (e.g. physics_dt near the bound)."""


#: Fraction of the stability bound above which a SimWarning is issued.
STABILITY_SAFETY = 0.5


def stability_bound(K: float, B: float, m_eff: float) -> float:
    """Largest stable semi-implicit Euler step [s] for ``m_eff x'' + B x' + K x = 0``.

    With ``w^2 = K / m_eff`` and ``c = B / m_eff``, the step matrix has trace
    ``2 - h^2 w^2 - h c`` and determinant ``1 - h c``; it is stable iff
    ``h < (sqrt(c^2 + 4 w^2) - c) / w^2`` (= ``2 / w`` without damping).
    """
    w2 = K / m_eff
    c = B / m_eff
    if w2 <= 0:
        return 2.0 / c if c > 0 else math.inf
    return (math.sqrt(c * c + 4.0 * w2) - c) / w2


class Simulator:
    """Penalty-contact floating-base simulator.

    Args:
        robot: The robot (``models.load(name)``).
        terrain: A ``sim`` terrain or its name (``sim.terrain.TERRAIN_NAMES``).
        surface: The default ``Surface`` or a name (``"seed001"``, ``"hard"``, ``"soft"``,
            ``"ice"``); terrain patches may carry their own.
        physics_dt: Physics step [s] (> 0 and below the contact stability bound).
        integrator: ``"euler"`` (semi-implicit, default) or ``"rk4"``.
        actuator: An ``Actuator`` (default: ideal drive with saturation at ``tau_max``).
        seed: Seed of ``self.rng`` (recorded in logs; pushes and noise draw from their own
            generators seeded from it).
        dynamics: A ``ForwardDynamics`` (default ``TreeDynamics``; closed-chain robots need
            their own).
        check_timestep: Raise ``TimestepTooLarge`` above the stability bound (default True).
        kernel: ``"auto"`` (the compiled numba contact kernel when numba is installed and the
            dynamics is ``TreeDynamics``), ``"numba"`` or ``"numpy"`` (the reference
            implementation, same equations).

    Raises:
        InvalidParameter: A bad physics_dt, integrator or argument type.
        UnknownName: An unknown surface, terrain or integrator name.
        TimestepTooLarge: physics_dt above the stability bound of the stiffest surface.
    """

    def __init__(self, robot: Robot, terrain: Terrain | str | None = None,
                 surface: Surface | str = "hard", physics_dt: float = 5e-4,
                 integrator: str = "euler", actuator: Actuator | None = None, seed: int = 0,
                 dynamics: ForwardDynamics | None = None, check_timestep: bool = True,
                 kernel: str = "auto"):
        if not isinstance(robot, Robot):
            raise InvalidParameter("robot", type(robot).__name__, "a models.Robot")
        if not isinstance(physics_dt, (int, float)) or not math.isfinite(physics_dt) \
                or physics_dt <= 0:
            raise InvalidParameter("physics_dt", physics_dt, "a finite step > 0 s")
        if integrator not in INTEGRATORS:
            raise UnknownName("integrator", integrator, INTEGRATORS)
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
        if dynamics is None:  # closed chains (robot.loop_closures) need the constrained solve
            dynamics = ClosedChainDynamics(robot) if robot.loop_closures else TreeDynamics(robot)
        self.dynamics = dynamics
        self.contact = ContactModel(len(robot.foot_frame_ids), robot.foot_radius,
                                    self.surfaces, self.physics_dt)
        self._energy_data = robot.new_data()
        self.m_eff = self._foot_effective_masses()
        self.stability_dt = self._stability_bound()
        if check_timestep and self.physics_dt > self.stability_dt:
            raise TimestepTooLarge(self.physics_dt, self.stability_dt, self._bound_detail)
        if check_timestep and self.physics_dt > STABILITY_SAFETY * self.stability_dt:
            warnings.warn(
                f"physics_dt = {self.physics_dt:g} s is above {STABILITY_SAFETY:g} x the "
                f"stability bound {self.stability_dt:.3g} s ({self._bound_detail})",
                SimWarning, stacklevel=2,
            )
        nv, nj = robot.nv, robot.nj
        self._tau_full = np.zeros(nv)
        self._zero_j = np.zeros(nj)
        self._cmd = (self._zero_j, None, None, None, None)
        # views into the contact arenas (written by the committed evaluation of each step)
        self._F = self.contact.force
        self._flags = self.contact.active_committed
        #: Joint torque rows: applied at the committed evaluation, scratch, tau_max, sum.
        self._ta = np.zeros((4, nj))
        self._tau_applied = self._ta[0]
        self._a_last = np.zeros(nv)
        #: Extra generalized force ``(nv,)`` added at every evaluation (pushes), or None.
        self.external_force: np.ndarray | None = None
        self.tick_force = np.zeros((len(robot.foot_frame_ids), 3))
        self.tick_tau = np.zeros(nj)
        self.tick_contact = np.zeros(len(robot.foot_frame_ids), dtype=bool)
        self.n_steps = 0
        self._init_kernel(kernel)
        self.reset()

    # -- setup -----------------------------------------------------------------------
    def _init_kernel(self, kernel: str) -> None:
        from quadwbc.sim.contact import fused_kernel, numba_available

        kernels = ("auto", "numba", "numpy")
        if kernel not in kernels:
            raise UnknownName("kernel", kernel, kernels)
        tree = type(self.dynamics) in (TreeDynamics, ClosedChainDynamics)  # tree foot kinematics
        self._tree = type(self.dynamics) is TreeDynamics
        if kernel == "numba" and not (numba_available() and tree):
            raise InvalidParameter("kernel", kernel, "'numba' needs numba installed and "
                                   "TreeDynamics; use 'auto' or 'numpy'")
        use = kernel == "numba" or (kernel == "auto" and tree and numba_available())
        self.kernel = "numba" if use else "numpy"
        self._kernel = fused_kernel() if use else None
        self._views_ok = bool(getattr(self.dynamics, "_views_ok", False))
        self._ideal_drive = type(self.actuator) is Actuator
        nj, nv = self.robot.nj, self.robot.nv
        self._flat = isinstance(self.terrain, Flat)
        self._gen = np.zeros(nv)
        self._dv = np.zeros(nv)
        self._ta[2] = self.actuator.tau_max
        self._kargs = None
        self._pd_zero = np.zeros(nj)
        self._cmd_full = (self._pd_zero, self._pd_zero, self._pd_zero, self._pd_zero,
                          self._pd_zero)
        self._last_cmd = None
        self._sc = np.array([self.contact.radius, self.physics_dt, float(self._ideal_drive),
                             float(self.actuator.saturate)])
        if self._flat:
            self.terrain.query(np.zeros((len(self._flags), 2)), self.contact.h,
                               self.contact.normal)

    def _foot_effective_masses(self) -> np.ndarray:
        """Operational-space mass of each foot at ``q_nominal`` along z and x, y: ``(4, 3)``.

        ``m_eff,d = 1 / (d^T J M^-1 J^T d)`` with ``J`` the foot's linear Jacobian.
        """
        m, d = self.model, self.robot.new_data()
        q = self.robot.q_nominal
        pin.computeJointJacobians(m, d, q)
        pin.framesForwardKinematics(m, d, q)
        Minv = pin.computeMinverse(m, d, q)
        Minv = np.triu(Minv) + np.triu(Minv, 1).T
        out = np.zeros((len(self.robot.foot_frame_ids), 3))
        for i, f in enumerate(self.robot.foot_frame_ids):
            J = pin.getFrameJacobian(m, d, f, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3]
            G = J @ Minv @ J.T
            out[i] = 1.0 / np.diag(G)
        return out

    def _stability_bound(self) -> float:
        m_n = float(self.m_eff[:, 2].min())
        m_t = float(self.m_eff[:, :2].min())
        best, detail = math.inf, ""
        for s in self.surfaces:
            load = self.robot.mass * 9.81 / 4.0
            B_n = s.B * (load / s.K) ** s.m if s.m else s.B
            for K, B, m_e, which in ((s.K, B_n, m_n, "normal"), (s.K_t, s.B_t, m_t, "tangential")):
                h = stability_bound(K, B, m_e)
                if h < best:
                    best = h
                    detail = (f"semi-implicit Euler bound (sqrt(c^2+4w^2)-c)/w^2 with "
                              f"w^2 = K/m_eff, c = B/m_eff; {which} K = {K:.4g} N/m, "
                              f"B = {B:.4g} N·s/m of surface {s.name!r}, foot "
                              f"m_eff = {m_e:.4g} kg")
        self._bound_detail = detail
        return best

    # -- state -----------------------------------------------------------------------
    def reset(self, q: np.ndarray | None = None, v: np.ndarray | None = None,
              t: float = 0.0) -> None:
        """Set the state and clear contact anchors.

        Default ``q``: ``robot.q_nominal`` raised until no foot penetrates the terrain;
        default ``v``: at rest.

        Raises:
            InvalidState: Wrong shape, non-finite or zero quaternion.
            RobotInTerrain: The base is below the terrain or a foot penetrates by more
                than half the foot radius.
        """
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
        self.contact.reset()
        P = self.dynamics.update(q)
        self.contact.geometry(P, self.terrain)
        limit = 0.5 * r.foot_radius
        worst = int(np.argmax(self.contact.delta))
        if self.contact.delta[worst] > limit:
            raise RobotInTerrain(f"foot {r.leg_names[worst]}", float(self.contact.delta[worst]),
                                 limit)
        # feet already touching start stuck where they are
        self.contact.in_contact[:] = self.contact.active
        self._q, self._v, self._t, self._t0 = q, v, float(t), float(t)
        self._rebuild()
        self._F.fill(0.0)
        self._flags[:] = self.contact.active
        self._tau_applied.fill(0.0)
        self._a_last = np.zeros(r.nv)
        self.actuator.reset()
        self.n_steps = 0

    def default_configuration(self) -> np.ndarray:
        """``robot.q_nominal`` raised so that no foot sphere penetrates the terrain."""
        q = np.array(self.robot.q_nominal, dtype=float)
        P = self.dynamics.update(q)
        self.contact.geometry(P, self.terrain)
        lift = float(np.max(self.contact.delta / np.maximum(self.contact.normal[:, 2], 1e-6)))
        q[2] += max(lift, 0.0)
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

    @property
    def contact_forces(self) -> np.ndarray:
        """Force ON the robot at each foot [N], world frame, ``(4, 3)``, leg order.

        The forces applied during the last step (evaluated at the state before it).
        """
        return self._F.copy()

    @property
    def contact_flags(self) -> np.ndarray:
        """Whether each foot sphere penetrated the terrain during the last step, ``(4,)``."""
        return self._flags.copy()

    @property
    def last_acceleration(self) -> np.ndarray:
        """``dv/dt`` used by the last step (at the state before it), ``(nv,)``."""
        return self._a_last.copy()

    @property
    def applied_torque(self) -> np.ndarray:
        """Joint torques the actuator applied during the last step [N·m], ``(nj,)``."""
        return self._tau_applied.copy()

    # -- stepping ----------------------------------------------------------------------
    def _normalise(self, cmd) -> tuple:
        nj = self.robot.nj
        if isinstance(cmd, Command):
            parts = []
            for name in ("tau", "q_des", "v_des", "kp", "kd"):
                x = getattr(cmd, name)
                if x is None:
                    parts.append(None)
                    continue
                x = np.asarray(x, dtype=float)
                if x.shape != (nj,):
                    if x.ndim != 0:
                        raise InvalidCommand(f"Command.{name} has shape {x.shape}; "
                                             f"{self.robot.name} needs ({nj},), one value per "
                                             f"joint")
                    x = np.full(nj, float(x))
                if not np.isfinite(x).all():
                    raise InvalidCommand(f"Command.{name} has non-finite entries (NaN/Inf)")
                parts.append(x)
            tau, q_des, v_des, kp, kd = parts
            if tau is None:
                tau = self._zero_j
            if kp is not None and q_des is None:
                raise InvalidCommand("Command.kp given without q_des")
            return tau, q_des, v_des, kp, kd
        tau = np.asarray(cmd, dtype=float)
        if tau.shape != (nj,):
            raise InvalidCommand(f"tau has shape {tau.shape}; {self.robot.name} needs ({nj},), "
                                 f"one torque per joint (or a models.Command)")
        if not np.isfinite(tau).all():
            raise InvalidCommand("tau has non-finite entries (NaN/Inf)")
        return tau, None, None, None, None

    def _kernel_args(self, q: np.ndarray, v: np.ndarray, mode: int) -> tuple:
        dyn, con = self.dynamics, self.contact
        return (*dyn.foot_views, dyn.J, q, v, dyn.support, con.fa, con.ba, self._sc, self._ta,
                self._gen, *self._cmd_full, mode)

    def _terrain_query(self, con, P) -> None:
        xy = con._xy
        xy[0], xy[1], xy[2], xy[3] = P[0][:2], P[1][:2], P[2][:2], P[3][:2]
        self.terrain.query(xy, con.h, con.normal)
        if not con.uniform:
            con.set_surface_index(self.terrain.surface_index(xy[:, 0], xy[:, 1]))

    def _accel(self, q: np.ndarray, v: np.ndarray, commit: bool, mode: int | None = None
               ) -> np.ndarray:
        """``dv/dt`` at ``(q, v)``; ``commit`` marks the evaluation at the step start."""
        if self._kernel is None or not self._views_ok:
            return self._accel_numpy(q, v, commit)
        dyn, con = self.dynamics, self.contact
        P = dyn.update_kinematics(q)
        if not self._flat:
            self._terrain_query(con, P)
        if mode is None:
            mode = 1 if commit else 0
        self._kernel(*self._kernel_args(q, v, mode))
        return self._finish(q, v, commit)

    def _finish(self, q, v, commit) -> np.ndarray:
        gen = self._gen
        if not self._ideal_drive:
            tau_j = self._ta[0 if commit else 1]
            tau_j[:] = self.actuator.torque(self._cmd, q[7:], v[6:], commit)
            gen[6:] += tau_j
        if self.external_force is not None:
            gen += self.external_force
        a = pin.aba(self.model, self.dynamics.data, q, v, gen) if self._tree else \
            self.dynamics.acceleration(q, v, gen)
        if commit:
            self._a_last = a
        return a

    def _accel_numpy(self, q: np.ndarray, v: np.ndarray, commit: bool) -> np.ndarray:
        """The reference evaluation (numpy contact law, ``ForwardDynamics`` interface)."""
        dyn, con = self.dynamics, self.contact
        P = dyn.update(q)
        con.geometry(P, self.terrain)
        V = dyn.point_velocities(v, con.points)
        F = con.forces(V, commit)
        tau_j = self.actuator.torque(self._cmd, q[7:], v[6:], commit)
        tau = self._tau_full
        tau[:] = dyn.generalized_force(con.points, F)
        tau[6:] += tau_j
        if self.external_force is not None:
            tau += self.external_force
        a = dyn.acceleration(q, v, tau)
        if commit:
            self._tau_applied[:] = tau_j
            self._a_last = a.copy()
        return a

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

    def _step_once(self) -> None:
        dt = self.physics_dt
        con = self.contact
        if self.integrator == "euler":
            q, v = self._q, self._v
            if self._kargs is not None:  # compiled path, one evaluation updating in place
                dyn = self.dynamics
                pin.computeJointJacobians(self.model, dyn.data, q)
                pin.updateFramePlacements(self.model, dyn.data)
                if not self._flat:
                    self._terrain_query(con, dyn.foot_views)
                self._kernel(*self._kargs)
                a = self._finish(q, v, True)
                dv = np.multiply(a, dt, out=self._dv)
                v += dv
                q[:] = pin.integrate(self.model, q, dt * v)
            else:  # reference path (numpy contact or another ForwardDynamics)
                q1, v1 = euler_step(self.model, self._accel, q, v, dt)
                q[:] = q1
                v[:] = v1
                con.e[:] = con._e_next
                con.in_contact[:] = con._in_next
        else:
            q1, v1 = rk4_step(self.model, self._accel, self._q, self._v, dt)
            self._q[:] = q1
            self._v[:] = v1
            con.e[:] = con._e_next
            con.in_contact[:] = con._in_next
        if not self._tree:
            q1, v1 = self.dynamics.constrain(self._q, self._v)
            self._q[:] = q1
            self._v[:] = v1
        if not self._ideal_drive:
            self.actuator.advance(dt, self._q[7:], self._v[6:])
        self.n_steps += 1

    def _rebuild(self) -> None:
        """Precompute the kernel arguments of the Euler fast path (state buffers are fixed)."""
        fast = (self._kernel is not None and self._views_ok and self.integrator == "euler")
        self._kargs = self._kernel_args(self._q, self._v, 2) if fast else None

    def set_command(self, cmd) -> None:
        """Validate and hold ``cmd`` for the following :meth:`step` / :meth:`advance` calls."""
        if cmd is None:
            self._cmd = (self._zero_j, None, None, None, None)
        else:
            self._cmd = self._normalise(cmd)
        z = self._pd_zero
        self._cmd_full = tuple(z if x is None else x for x in self._cmd)
        # a Command object is validated once (it is frozen); arrays are re-validated
        self._last_cmd = cmd if isinstance(cmd, Command) else None
        self._rebuild()

    def advance(self, n: int = 1) -> None:
        """``n`` physics steps under the held command (no re-validation).

        Fills ``tick_force`` / ``tick_tau`` (means over the ``n`` steps) and
        ``tick_contact`` (any contact during them).
        """
        con = self.contact
        fsum, tsum, csum = con.force_sum, self._ta[3], con.any_contact
        fsum.fill(0.0)
        tsum.fill(0.0)
        csum.fill(False)
        step = self._step_once
        compiled = self._kernel is not None and self._views_ok
        if compiled and self._ideal_drive:
            for _ in range(n):  # the compiled kernel accumulates the sums
                step()
        elif compiled:
            for _ in range(n):
                step()
                tsum += self._tau_applied
        else:
            for _ in range(n):
                step()
                fsum += self._F
                tsum += self._tau_applied
                csum |= self._flags
        self._t = self._t0 + self.n_steps * self.physics_dt
        if n:
            np.divide(fsum, n, out=self.tick_force)
            np.divide(tsum, n, out=self.tick_tau)
            self.tick_contact[:] = csum

    # -- energy ------------------------------------------------------------------------
    def energy(self) -> float:
        """Kinetic + gravity potential + contact spring potential [J] at the current state.

        ``E = v^T M v / 2 + sum_b m_b g z_b + sum_i (K delta_i^2 + K_t |e_i|^2) / 2``.
        """
        m, d = self.model, self._energy_data
        ke = pin.computeKineticEnergy(m, d, self._q, self._v)
        pe = pin.computePotentialEnergy(m, d, self._q)
        P = self.dynamics.update(self._q)
        self.contact.geometry(P, self.terrain)
        return float(ke + pe + self.contact.potential_energy())

    def describe(self) -> dict:
        """JSON-able description (for log metadata)."""
        return {
            "robot": self.robot.name,
            "terrain": self.terrain.describe(),
            "surfaces": [
                {"name": s.name, "K": s.K, "B": s.B, "m": s.m, "K_t": s.K_t, "B_t": s.B_t,
                 "mu": s.mu} for s in self.surfaces
            ],
            "physics_dt": self.physics_dt,
            "integrator": self.integrator,
            "actuator": self.actuator.describe(),
            "seed": self.seed,
            "stability_dt": self.stability_dt,
        }
