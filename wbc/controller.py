"""``WholeBodyController``: readings + reference sample → QP → RNEA torques."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any

import numpy as np

from quadwbc.models import LEG_NAMES, Command, Robot, SensorReadings, State
from quadwbc.models.kinematics import leg_length
from quadwbc.wbc import _kernels
from quadwbc.wbc.builder import ProblemBuilder
from quadwbc.wbc.config import WBCConfig
from quadwbc.wbc.constraints import (
    ActuatedTorqueLimits,
    ClosedChainFloatingBase,
    FloatingBaseDynamics,
    FrictionPyramid,
    LoopClosureConstraint,
    NormalForceBounds,
    PassiveJointTorque,
    StanceFootConstraint,
    TorqueLimits,
)
from quadwbc.wbc.contact_schedule import ContactBlender, has_line_support
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.errors import MissingGroundTruth, WBCConfigError
from quadwbc.wbc.fallback import relaxed_problem
from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.robot_state import RobotState
from quadwbc.wbc.solvers import ProxSuiteBackend, QPSolution, make_backend
from quadwbc.wbc.tasks import (
    BaseTask,
    ContactAccelerationTask,
    ForceTask,
    PostureTask,
    RegularizationTask,
    SwingFootTask,
)
from quadwbc.wbc.torques import InverseDynamics

#: Outcome codes of a tick (the ``qp_status`` diagnostic).
SOLVED, RELAXED, HELD = 0, 1, 2

DIAGNOSTIC_KEYS: tuple[str, ...] = (
    "qp_status", "qp_iterations", "qp_cold_retries", "qp_solve_time_us", "tick_time_us",
    "qp_violation",
    "active_constraints", "fallback_count", "relaxed_count", "held_count",
    "err_base_position", "err_base_orientation", "err_swing", "err_posture",
    "base_wrench_residual",
    *(f"f_{leg}_{c}" for leg in LEG_NAMES for c in "xyz"),
    *(f"activation_{leg}" for leg in LEG_NAMES),
)
_I = {k: i for i, k in enumerate(DIAGNOSTIC_KEYS)}
(_STATUS, _ITER, _RETRIES, _SOLVE_US, _TICK_US, _VIOL, _ACTIVE, _FALLBACKS, _RELAXED, _HELD,
 _E_POS, _E_ORI, _E_SWING, _E_POST, _WRENCH) = (_I[k] for k in DIAGNOSTIC_KEYS[:15])
_F0 = _I[f"f_{LEG_NAMES[0]}_x"]
_A0 = _I[f"activation_{LEG_NAMES[0]}"]


def _given(value: float | None, default: float) -> float:
    return default if value is None else value


class WholeBodyController:
    """Torque-level whole-body QP controller (a ``sim.run`` controller).

    Every tick: read the state (``readings.ground_truth`` — the seam for an
    estimator), update Pinocchio terms once (:class:`RobotState`), sample the
    reference, let tasks and constraints write their blocks (:class:`ProblemBuilder`),
    solve (warm-started ProxQP by default), and compute torques by RNEA with the
    solved ``v̇`` and foot forces (:class:`InverseDynamics`). Decision vector
    ``x = [v̇ (nv), f_LF, f_RF, f_LH, f_RH]`` (world-frame forces on the robot).

    Fallback: if the QP is not solved (or its answer violates the constraints), a
    relaxed QP with slacks on the soft rows is solved; if that fails too, or the
    readings are not finite, the last good command is repeated (zero torques before
    any). Each case is counted (``fallback_count``, ``relaxed_count``,
    ``held_count``); torques are always finite and clipped to the limits.

    Args:
        robot: The robot.
        config: Gains, weights, contact and solver settings.
        reference: A ``trajopt.Reference`` (anything with ``sample(t)``, ``t``,
            ``contact``, ``period`` and ``robot_name``).

    Raises:
        WBCConfigError: Passive joints without loop closures, non-positive torque
            limits of actuated joints, a reference for
            another robot or with a flight phase when ``allow_flight_phase`` is off.
    """

    def __init__(self, robot: Robot, config: WBCConfig | None = None, reference: Any = None):
        config = WBCConfig() if config is None else config
        if reference is None:
            raise WBCConfigError("reference", "a trajopt.Reference is required (got None)")
        self.robot, self.config, self.reference = robot, config, reference
        self._validate()
        n_c = int(sum(np.asarray(lc.axes).reshape(-1, 3).shape[0]
                      for lc in robot.loop_closures))
        self.layout = VariableLayout(robot.nv, n_closure=n_c)
        self.weight = robot.weight
        self.tau_max = self._tau_max()
        self._neg_tau_max = -self.tau_max
        self.state = RobotState(robot)
        self.ctx = TickContext(state=self.state, layout=self.layout, weight=self.weight)
        c = config
        self.base_task = BaseTask(
            c.base_kp_lin, c.base_kd_lin, c.base_kp_ang, c.base_kd_ang, c.w_base_lin,
            c.w_base_ang,
            max_position_error=c.base_max_position_error_per_leg_length * leg_length(robot),
            max_horizontal_acceleration=float(np.linalg.norm(robot.gravity)) * (
                c.mu_effective * math.cos(math.pi / c.friction_facets)
                if c.base_max_horizontal_acceleration_per_g is None
                else c.base_max_horizontal_acceleration_per_g))
        g = float(np.linalg.norm(robot.gravity))
        # Foothold feedback defaults by support pattern (WBCConfig.foothold_kv).
        line = has_line_support(reference.contact)
        t_capture = math.sqrt(robot.base_height_nominal / g)
        self.swing_task = SwingFootTask(
            c.swing_kp, c.swing_kd, c.w_swing, foothold_kp=c.foothold_kp,
            foothold_kv=_given(c.foothold_kv, t_capture if line else 0.35),
            max_offset=c.foothold_max_offset_per_leg_length * leg_length(robot),
            deadband_position=_given(c.foothold_deadband_position, 0.0 if line else 0.03),
            deadband_velocity=_given(c.foothold_deadband_velocity, 0.0 if line else 0.3))
        self.posture_task = PostureTask(robot.nj, c.posture_kp, c.posture_kd, c.w_posture)
        tasks = [self.base_task, self.swing_task, self.posture_task,
                 ForceTask(c.w_force, self.weight),
                 RegularizationTask(self.layout.n, c.w_reg_dv, c.w_reg_f, self.weight)]
        equalities = [FloatingBaseDynamics() if not n_c else ClosedChainFloatingBase()]
        # Hard contacts: a swing foot's force is fixed by f_i = 0 equality rows and its
        # friction/normal-force rows are left unbounded (the same feasible set without
        # a degenerate active set, see StanceFootConstraint).
        hard = c.contact_mode == "hard"
        if hard:
            equalities.append(StanceFootConstraint(swing_forces_zero=True))
        else:
            tasks.append(ContactAccelerationTask(c.w_contact))
        inequalities = [
            FrictionPyramid(c.mu_effective, c.friction_facets, swing_rows_free=hard),
            NormalForceBounds(c.f_min_per_weight * self.weight, c.f_max_per_weight * self.weight,
                              swing_rows_free=hard),
            TorqueLimits(self.tau_max) if not n_c else ActuatedTorqueLimits(
                6 + np.flatnonzero(robot.actuated), self.tau_max[robot.actuated]),
        ]
        if n_c:  # closed chains: closure rows, zero torque on the passive joints
            equalities += [LoopClosureConstraint(n_c, c.closure_omega),
                           PassiveJointTorque(6 + np.flatnonzero(~robot.actuated))]
        self.builder = ProblemBuilder(self.layout, tasks, equalities, inequalities)
        self.backend = make_backend(c.solver, eps_abs=c.eps_abs, max_iter=c.max_iter)
        self._fallback_backend = ProxSuiteBackend(eps_abs=1e-6, max_iter=2000, warm_start=False)
        self.blender = ContactBlender(reference.t, reference.contact,
                                      float(getattr(reference, "period", 0.0)), c.blend_time)
        self.ctx.stance = self.blender.stance
        self.ctx.activation = self.blender.activation
        self.ctx.swing_progress = self.blender.swing_progress
        self.ctx.swing_duration = self.blender.swing_duration
        self.inverse_dynamics = InverseDynamics(robot)
        # the reference is sampled into one preallocated buffer (trajopt.Reference);
        # any other object with sample(t) is sampled the plain way
        self._ref_buffer = (reference.new_sample_buffer()
                            if hasattr(reference, "sample_into") else None)
        # diagnostics: one float array in DIAGNOSTIC_KEYS order, written in place
        self._dvals = np.zeros(len(DIAGNOSTIC_KEYS))
        self._x_dv = self.layout.dv
        self._x_forces = self.layout.forces
        self._x_closure = self.layout.closure if self.layout.n_closure else None
        # A "solved" answer must meet the constraints to this absolute accuracy
        # (equality rows are in N, N·m and m/s²).
        self._violation_tol = 1e-4
        self.last_solution: QPSolution | None = None
        self.reset()
        self._warm_up()
        self.reset()

    # -- validation -------------------------------------------------------------------
    def _validate(self) -> None:
        robot, ref, c = self.robot, self.reference, self.config
        if not np.all(robot.actuated) and not robot.loop_closures:
            raise WBCConfigError(
                "robot", f"{robot.name} has passive joints but no loop closures; the WBC "
                "supports fully actuated trees or closed chains (Robot.loop_closures)")
        name = getattr(ref, "robot_name", robot.name)
        if name != robot.name:
            raise WBCConfigError("reference", f"made for robot {name!r}, not {robot.name!r}")
        for attr in ("t", "contact", "sample"):
            if not hasattr(ref, attr):
                raise WBCConfigError("reference", f"has no {attr!r}; pass a trajopt.Reference")
        if c.tau_max is not None and len(c.tau_max) != robot.nj:
            raise WBCConfigError(
                "tau_max", f"needs {robot.nj} limits for {robot.name}, got {len(c.tau_max)}")
        tau = np.asarray(c.tau_max if c.tau_max is not None else robot.tau_max, float)
        bad = np.nonzero(~(tau > 0) & np.asarray(robot.actuated, bool))[0]
        if len(bad):
            j = int(bad[0])
            raise WBCConfigError(
                "tau_max", f"joint {robot.joint_names[j]!r} of {robot.name} has torque limit "
                f"{float(tau[j])!r} N·m; every limit must be > 0")
        contact = np.asarray(ref.contact, bool)
        flight = ~np.any(contact, axis=1)
        if np.any(flight) and not c.allow_flight_phase:
            t_f = float(np.asarray(ref.t)[np.argmax(flight)])
            raise WBCConfigError(
                "reference", f"all four feet are in swing at t = {t_f:.3f} s (a flight "
                "phase) but allow_flight_phase is False; use a gait with a foot on the "
                "ground at all times or set WBCConfig(allow_flight_phase=True)")

    def _warm_up(self) -> None:
        """One tick at the reference's first sample (the caller resets afterwards).

        Loads the numba kernels (from their on-disk cache: ~0.5 s for all of them in a
        fresh process) at construction instead of inside the first control tick, where
        it would count as control time (``sim.run``'s real-time factor).
        """
        t0 = float(np.asarray(self.reference.t)[0])
        s = self.reference.sample(t0)
        q, v = np.array(s.q, float), np.array(s.v, float)
        self(t0, SensorReadings(t0, q[7:].copy(), v[6:].copy(), v[3:6].copy(), np.zeros(3),
                                q[3:7].copy(), np.zeros(4), np.zeros(4, bool),
                                State(t0, q, v)))

    def _tau_max(self) -> np.ndarray:
        c = self.config
        tau = np.asarray(c.tau_max if c.tau_max is not None else self.robot.tau_max, float)
        return np.where(self.robot.actuated, tau, 0.0)  # passive joints: always 0

    # -- controller protocol ----------------------------------------------------------
    def reset(self) -> None:
        """Forget warm starts, the last command and the counters."""
        self.backend.reset()
        self.swing_task.reset()
        self._last_tau = np.zeros(self.robot.nj)
        self._has_last = False
        self._fallbacks = self._relaxed = self._held = self._cold_retries = 0
        self._dvals[:] = 0.0
        self.last_solution = None

    def __call__(self, t: float, readings: SensorReadings) -> Command:
        """One control tick: torques for the state in ``readings`` at time ``t`` [s]."""
        t0 = time.perf_counter()
        gt = readings.ground_truth
        if gt is None:
            raise MissingGroundTruth()
        d = self._dvals
        q, v = gt.q, gt.v
        if not _kernels.all_finite(q, v):
            tau = self._hold()
            self._finish(d, t0, HELD)
            return Command(tau=tau)
        self.state.update(q, v)
        ctx = self.ctx
        ctx.t = t
        buf = self._ref_buffer
        ctx.ref = (self.reference.sample(t) if buf is None
                   else self.reference.sample_into(t, buf))
        self.blender.update(t)
        problem = self.builder.build(ctx)
        sol = self.backend.solve(problem)
        status = SOLVED
        viol = sol.primal_residual if sol.found else math.inf
        if not viol <= self._violation_tol:
            sol, viol = self._solve_relaxed(problem)
            status = RELAXED if sol is not None else HELD
        if sol is None:
            tau = self._hold()
            self._finish(d, t0, HELD)
            return Command(tau=tau)
        x = sol.x
        forces = x[self._x_forces]
        tau_full = self.inverse_dynamics.compute(
            self.state, x[self._x_dv], forces,
            None if self._x_closure is None else x[self._x_closure])
        tau = np.empty(self.robot.nj)
        wrench = _kernels.clip_torques(tau_full, self.tau_max, tau)
        if not wrench >= 0.0:  # NaN: a non-finite torque
            tau = self._hold()
            self._finish(d, t0, HELD)
            return Command(tau=tau)
        self._last_tau[:] = tau
        self._has_last = True
        self.last_solution = sol
        if sol.cold_retry:
            self._cold_retries += 1
        d[_RETRIES] = self._cold_retries
        d[_ITER] = sol.iterations
        d[_SOLVE_US] = sol.solve_time * 1e6
        d[_VIOL] = viol
        d[_ACTIVE] = sol.n_active
        d[_WRENCH] = wrench
        d[_F0:_F0 + 12] = forces
        self._finish(d, t0, status)
        return Command(tau=tau)

    def diagnostics(self) -> Mapping[str, float]:
        """Per-tick scalars (same keys every tick, see ``DIAGNOSTIC_KEYS``)."""
        return dict(zip(DIAGNOSTIC_KEYS, self._dvals.tolist()))

    def diagnostics_into(self, row: np.ndarray) -> None:
        """Write :meth:`diagnostics` values, in ``DIAGNOSTIC_KEYS`` order, into ``row``.

        ``sim.run``'s fast path: no mapping is built per tick.
        """
        row[:] = self._dvals

    # -- helpers ------------------------------------------------------------------------
    def _solve_relaxed(self, problem: Problem) -> tuple[QPSolution | None, float]:
        l, u = self.builder.fallback_bounds()
        relaxed = relaxed_problem(problem, l, u, self.config.fallback_slack_weight)
        self._fallback_backend.reset()
        sol = self._fallback_backend.solve(relaxed)
        if not sol.found:
            return None, np.inf
        self._relaxed += 1
        return sol, relaxed.violation(sol.x)

    def _hold(self) -> np.ndarray:
        self._held += 1
        return self._last_tau.copy()

    def _finish(self, d: np.ndarray, t0: float, status: int) -> None:
        if status != SOLVED:
            self._fallbacks += 1
        d[_STATUS] = status
        d[_FALLBACKS] = self._fallbacks
        d[_RELAXED] = self._relaxed
        d[_HELD] = self._held
        d[_E_POS] = self.base_task.position_error
        d[_E_ORI] = self.base_task.orientation_error
        d[_E_SWING] = self.swing_task.error
        d[_E_POST] = self.posture_task.error
        d[_A0:_A0 + 4] = self.blender.activation
        d[_TICK_US] = (time.perf_counter() - t0) * 1e6
