"""``WholeBodyController``: readings + reference sample → QP of a stack → torques `Mv̇ + h − Jᵀf`."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

from quadwbc.models import Command, Robot, SensorReadings, State
from quadwbc.trajopt.reference_source import (
    BufferedReferenceSource,
    ContactSource,
    ReferenceSource,
)
from quadwbc.wbc.builder import ProblemBuilder
from quadwbc.wbc.config import WBCConfig
from quadwbc.wbc.contact_schedule import ContactBlender
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.controllers.reference_check import check_reference
from quadwbc.wbc.controllers.wbc_diagnostics import (
    SOLVER_KEYS,
    diagnostic_names,
    task_error_names,
)
from quadwbc.wbc.default_stack import default_stack, joint_torque_limits, robot_layout
from quadwbc.wbc.errors import MissingGroundTruth, WBCConfigError
from quadwbc.wbc.estimation.estimator import require_finite
from quadwbc.wbc.fallback import relaxed_problem
from quadwbc.wbc.friction_compensation import FrictionCompensation
from quadwbc.wbc.kernels.solution import all_finite, clip_torques
from quadwbc.wbc.problem import Problem
from quadwbc.wbc.robot_state import RobotState
from quadwbc.wbc.solvers import ProxSuiteBackend, QPSolution, make_backend
from quadwbc.wbc.stack import Stack
from quadwbc.wbc.torques import InverseDynamics

#: Outcome codes of a tick (the ``qp_status`` diagnostic).
SOLVED, RELAXED, HELD = 0, 1, 2

(_STATUS, _ITER, _RETRIES, _SOLVE_US, _TICK_US, _VIOL, _ACTIVE, _FALLBACKS, _RELAXED,
 _HELD) = range(len(SOLVER_KEYS))


class WholeBodyController:
    """Torque-level whole-body QP controller (a ``models.RowDiagnosedController``).

    Every tick (``__call__``, its phases public so that benchmarks time them):
    :meth:`update_state` reads the state (``readings.ground_truth`` — the seam for an
    estimator) and updates Pinocchio terms once (:class:`RobotState`);
    :meth:`sample_reference` samples the reference; :meth:`update_contacts` blends the
    contact schedule; :meth:`build` lets the registered tasks and constraints write
    their blocks (:class:`ProblemBuilder`); :meth:`solve` solves (DAQP on the reduced QP by
    default, with the relaxed fallback); :meth:`torques` computes ``τ = Mv̇ + h − Jᵀf`` (= RNEA) with
    the solved ``v̇`` and foot forces (:class:`InverseDynamics`). Decision vector
    ``x = [v̇ (nv), f_LF, f_RF, f_LH, f_RH, λ]`` (world-frame forces on the robot).

    Fallback: if the QP is not solved (or its answer violates the constraints), a
    relaxed QP with slacks on the soft rows is solved; if that fails too, or the
    readings are not finite, the last good command is repeated (zero torques before
    any). Each case is counted (``fallback_count``, ``relaxed_count``,
    ``held_count``); torques are always finite and clipped to the limits.

    Config and stack: the controller's own settings (torque clip, contact blending,
    solver, fallback) come from one ``WBCConfig``, the one the stack was built from.
    Without ``stack`` it builds ``default_stack(robot, config, reference)``. With a
    stack from :func:`wbc.default_stack` (``stack.config`` recorded), ``config`` must
    be None or equal to ``stack.config`` — a different config would silently not reach
    the stack's tasks and constraints (mu, weights, contact mode, torque limits), so it
    raises. A stack composed from scratch (``stack.config`` None) runs with ``config``
    (defaults when None); its ``TorqueLimits``, if any, are the caller's to match.

    Args:
        robot: The robot.
        config: Settings of the default stack, torque limits, contacts and solver (None:
            ``stack.config`` or the defaults).
        reference: A :class:`trajopt.ReferenceSource` made for ``robot`` (e.g. a
            ``trajopt.Reference``).
        stack: The tasks and constraints to solve (default:
            ``default_stack(robot, config, reference)``). It belongs to this controller:
            the controller locks it (a later change raises, build a new controller) and
            each task's ``errors`` becomes a view of the diagnostics row.
        contacts: Where stance flags and activations come from (a
            :class:`trajopt.ContactSource`, e.g. an online gait scheduler); default: a
            :class:`ContactBlender` over the reference's contact table.
        estimator: The state the controller acts on: an object with ``update(readings,
            planned_stance, tau_joints) -> models.State`` (``wbc.estimation``); None:
            ``readings.ground_truth``.

    Attributes:
        diagnostic_names: Names of :meth:`diagnostics`, from the stack
            (:func:`wbc.controllers.wbc_diagnostics.diagnostic_names`).

    Raises:
        WBCConfigError: Passive joints without loop closures, non-positive torque
            limits of actuated joints, a reference that is not a ``ReferenceSource``, is
            for another robot or has a flight phase when ``allow_flight_phase`` is off; a
            ``config`` different from ``stack.config``; a stack already in use by a
            controller (or holding a task object that is).
    """

    def __init__(self, robot: Robot, config: WBCConfig | None = None,
                 reference: ReferenceSource | None = None, stack: Stack | None = None,
                 contacts: ContactSource | None = None, estimator=None):
        if stack is not None and stack.config is not None:
            if config is not None and config != stack.config:
                raise WBCConfigError(
                    "config", "differs from the config the stack was built from "
                    "(stack.config); pass config=None or the same config, or build the "
                    "stack with default_stack(robot, config, reference)")
            config = stack.config
        config = WBCConfig() if config is None else config
        self.robot, self.config, self.reference = robot, config, reference
        self._validate()
        self.layout = robot_layout(robot)
        self.weight = robot.weight
        self.tau_max = joint_torque_limits(robot, config)
        self.state = RobotState(robot)
        self.ctx = TickContext(state=self.state, layout=self.layout, weight=self.weight)
        self.stack = default_stack(robot, config, reference) if stack is None else stack
        self.stack.lock()
        self.builder = ProblemBuilder(self.layout, self.stack)
        qp = config.qp
        self.backend = make_backend(qp.name, eps_abs=qp.eps_abs, max_iter=qp.max_iter)
        self._fallback_backend = ProxSuiteBackend(eps_abs=1e-6, max_iter=2000, warm_start=False)
        if contacts is not None and not isinstance(contacts, ContactSource):
            raise WBCConfigError(
                "contacts", f"a {type(contacts).__name__} is not a trajopt.ContactSource "
                "(update(t), stance, activation, swing_progress, swing_duration)")
        self.blender = (ContactBlender(reference.t, reference.contact, float(reference.period),
                                       config.contact.blend_time)
                        if contacts is None else contacts)
        self.estimator = estimator
        self._bind_contacts()
        self.inverse_dynamics = InverseDynamics(robot)
        self.friction_compensation = FrictionCompensation.for_robot(robot, config.joint_friction)
        # a BufferedReferenceSource is sampled into one preallocated buffer
        self._ref_buffer = (reference.new_sample_buffer()
                            if isinstance(reference, BufferedReferenceSource) else None)
        # diagnostics: one float array in diagnostic_names order, written in place; the
        # tasks write their error norms straight into their slice of it
        self.diagnostic_names = diagnostic_names(self.stack)
        self._dvals = np.zeros(len(self.diagnostic_names))
        for e in self.stack.tasks:
            names = task_error_names(e.name, e.task.error_names)
            if names:
                i = self.diagnostic_names.index(names[0])
                e.task.errors = self._dvals[i:i + len(names)]
        self._i_wrench = self.diagnostic_names.index("base_wrench_residual")
        self._i_forces = self._i_wrench + 1
        self._i_activation = self._i_forces + 12
        self._x_dv = self.layout.dv
        self._x_forces = self.layout.forces
        self._x_closure = self.layout.closure if self.layout.n_closure else None
        self._forces = np.zeros(12)
        self._wrench = 0.0
        # A "solved" answer must meet the constraints to this absolute accuracy
        # (equality rows are in N, N·m and m/s²).
        self._violation_tol = 1e-4
        self.last_solution: QPSolution | None = None
        self.reset()
        self._warm_up()
        self.reset()

    # -- validation -------------------------------------------------------------------
    def _validate(self) -> None:
        robot, c = self.robot, self.config
        ref = check_reference(robot, self.reference)
        if not np.all(robot.actuated) and not robot.loop_closures:
            raise WBCConfigError(
                "robot", f"{robot.name} has passive joints but no loop closures; the WBC "
                "supports fully actuated trees or closed chains (Robot.loop_closures)")
        joint_torque_limits(robot, c)  # raises on bad limits
        contact = np.asarray(ref.contact, bool)
        flight = ~np.any(contact, axis=1)
        if np.any(flight) and not c.contact.allow_flight_phase:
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

    # -- controller protocol ----------------------------------------------------------
    def reset(self) -> None:
        """Forget warm starts, the last command, the tasks' state and the counters."""
        self.backend.reset()
        self.stack.reset()
        if self.estimator is not None:
            self.estimator.reset()
        self._last_tau = np.zeros(self.robot.nj)
        self._has_last = False
        self._fallbacks = self._relaxed = self._held = self._cold_retries = 0
        self._dvals[:] = 0.0
        self.last_solution = None

    def __call__(self, t: float, readings: SensorReadings) -> Command:
        """One control tick: torques for the state in ``readings`` at time ``t`` [s]."""
        t0 = time.perf_counter()
        if not self.update_state(readings):
            return self.hold(t0)
        return self.tick(t, t0)

    def control(self, t: float, q: np.ndarray, v: np.ndarray) -> Command:
        """One control tick on a state the caller already has: :meth:`set_state`, :meth:`tick`.

        Args:
            t: Time [s].
            q: Configuration ``(nq,)``.
            v: Velocity ``(nv,)`` (base twist in the base frame).
        """
        t0 = time.perf_counter()
        if not self.set_state(q, v):
            return self.hold(t0)
        return self.tick(t, t0)

    def set_state(self, q: np.ndarray, v: np.ndarray) -> bool:
        """Update the Pinocchio terms at ``(q, v)``; False (nothing updated) if not finite.

        A composing controller (e.g. an MPC writing this controller's reference) reads
        :attr:`state` (foot positions, base pose) between this and :meth:`tick`.
        """
        if not all_finite(q, v):
            return False
        self.state.update(q, v)
        return True

    def tick(self, t: float, t0: float | None = None) -> Command:
        """The phases after the state: reference, contacts, build, solve, torques.

        Args:
            t: Time [s].
            t0: ``time.perf_counter()`` at the start of the caller's tick (for the
                ``tick_time_us`` diagnostic; default now).
        """
        t0 = time.perf_counter() if t0 is None else t0
        self.sample_reference(t)
        self.update_contacts(t)
        problem = self.build()
        sol, status, viol = self.solve(problem)
        if sol is None:
            return self.hold(t0)
        tau = self.torques(sol)
        if tau is None:
            return self.hold(t0)
        self._last_tau[:] = tau
        self._has_last = True
        self.last_solution = sol
        if sol.cold_retry:
            self._cold_retries += 1
        d = self._dvals
        d[_RETRIES] = self._cold_retries
        d[_ITER] = sol.iterations
        d[_SOLVE_US] = sol.solve_time * 1e6
        d[_VIOL] = viol
        d[_ACTIVE] = sol.n_active
        d[self._i_wrench] = self._wrench
        d[self._i_forces:self._i_activation] = self._forces
        self._finish(t0, status)
        return Command(tau=tau)

    # -- the phases of a tick, in order -------------------------------------------------
    def update_state(self, readings: SensorReadings) -> bool:
        """Update the robot state from the readings; False if they are not finite.

        The state is the estimator's (``estimator.update(readings, planned_stance,
        tau_joints)``, given the last tick's planned stance and torques) or, without
        one, ``readings.ground_truth``.

        Raises:
            MissingGroundTruth: No estimator and ``readings.ground_truth`` is None.
            wbc.estimation.NonFiniteEstimate: The estimator returned a non-finite state
                (named, with the first bad entry; ``sim.run`` stops and keeps the log).
        """
        if self.estimator is not None:
            gt = self.estimator.update(readings, self.blender.stance, self._last_tau)
            if all_finite(gt.q, gt.v) and math.isfinite(gt.t):  # require_finite's test
                self.state.update(gt.q, gt.v)
                return True
            require_finite(gt, type(self.estimator).__name__)  # raises, naming the entry
        else:
            gt = readings.ground_truth
            if gt is None:
                raise MissingGroundTruth()
        return self.set_state(gt.q, gt.v)

    def sample_reference(self, t: float) -> None:
        """Sample the reference at ``t`` [s] into the tick context."""
        ctx = self.ctx
        ctx.t = t
        buf = self._ref_buffer
        ctx.ref = (self.reference.sample(t) if buf is None
                   else self.reference.sample_into(t, buf))

    def update_contacts(self, t: float) -> None:
        """Stance flags, activations and swing progress at ``t`` [s]."""
        self.blender.update(t)
        self._bind_contacts()

    def _bind_contacts(self) -> None:
        # a ContactSource may replace its arrays instead of writing into them
        b, ctx = self.blender, self.ctx
        ctx.stance, ctx.activation = b.stance, b.activation
        ctx.swing_progress, ctx.swing_duration = b.swing_progress, b.swing_duration

    def build(self) -> Problem:
        """Let every registered task and constraint write its rows; form ``H`` and ``g``."""
        return self.builder.build(self.ctx)

    def solve(self, problem: Problem) -> tuple[QPSolution | None, int, float]:
        """Solve, falling back to the relaxed QP; ``(solution or None, status, violation)``."""
        sol = self.backend.solve(problem)
        viol = sol.primal_residual if sol.found else math.inf
        if viol <= self._violation_tol:
            return sol, SOLVED, viol
        sol, viol = self._solve_relaxed(problem)
        return sol, (RELAXED if sol is not None else HELD), viol

    def torques(self, sol: QPSolution) -> np.ndarray | None:
        """Torques ``M v̇ + h − Jᵀ f`` (= RNEA) + friction compensation, clipped; None if not finite.

        Also keeps the solved foot forces and the base wrench residual ``|τ_base|``.
        """
        x = sol.x
        forces = x[self._x_forces]
        tau_full = self.inverse_dynamics.compute(
            self.state, x[self._x_dv], forces,
            None if self._x_closure is None else x[self._x_closure])
        if self.friction_compensation is not None:  # + d v + f_c tanh(...), before the clip
            tau_full[6:] += self.friction_compensation.torque(self.state.v[6:], x[self._x_dv][6:])
        tau = np.empty(self.robot.nj)
        wrench = clip_torques(tau_full, self.tau_max, tau)
        if not wrench >= 0.0:  # NaN: a non-finite torque
            return None
        self._forces = forces
        self._wrench = wrench
        return tau

    # -- diagnostics --------------------------------------------------------------------
    def diagnostics(self) -> Mapping[str, float]:
        """Per-tick scalars (same keys every tick, ``diagnostic_names``)."""
        return dict(zip(self.diagnostic_names, self._dvals.tolist()))

    def diagnostics_into(self, row: np.ndarray) -> None:
        """Write :meth:`diagnostics` values, in ``diagnostic_names`` order, into ``row``.

        ``sim.run``'s fast path: no mapping is built per tick.
        """
        row[:] = self._dvals

    # -- helpers ------------------------------------------------------------------------
    def _solve_relaxed(self, problem: Problem) -> tuple[QPSolution | None, float]:
        l, u = self.builder.fallback_bounds()
        relaxed = relaxed_problem(problem, l, u, self.config.qp.fallback_slack_weight)
        self._fallback_backend.reset()
        sol = self._fallback_backend.solve(relaxed)
        if not sol.found:
            return None, np.inf
        self._relaxed += 1
        return sol, relaxed.violation(sol.x)

    def hold(self, t0: float | None = None) -> Command:
        """Repeat the last good command (zero torques before any), counted as held."""
        t0 = time.perf_counter() if t0 is None else t0
        self._held += 1
        tau = self._last_tau.copy()
        self._finish(t0, HELD)
        return Command(tau=tau)

    def _finish(self, t0: float, status: int) -> None:
        d = self._dvals
        if status != SOLVED:
            self._fallbacks += 1
        d[_STATUS] = status
        d[_FALLBACKS] = self._fallbacks
        d[_RELAXED] = self._relaxed
        d[_HELD] = self._held
        d[self._i_activation:self._i_activation + 4] = self.blender.activation
        d[_TICK_US] = (time.perf_counter() - t0) * 1e6
