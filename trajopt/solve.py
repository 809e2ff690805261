"""``trajopt.solve``: optimal periodic gait references with CasADi + IPOPT (MUMPS).

Two problem modes:

- ``"kinodynamic"`` (default): whole-body centroidal dynamics coupled to the full
  kinematics generated from the robot's ``pin.Model`` (:mod:`trajopt.ocp`);
- ``"srbd"``: a single rigid body with point-foot forces and footholds
  (:mod:`trajopt.srbd`), joints by inverse kinematics afterwards — for speed.

:class:`TrajectoryOptimizer` builds a problem once and re-solves it with new
parameters (frequency, speed, clearance, friction), warm-starting IPOPT from its
previous primal-dual solution. :func:`solve` is the one-shot form.

A request for ``n`` cycles is solved as the one-cycle problem and repeated
(``Reference.repeated``): on flat ground with the costs and constraints used here
(heading-frame velocities and friction pyramid, per-cycle normalized costs) every
cycle of the ``n``-cycle NLP is the previous one moved by the stride motion ``G``.
When ``G`` is a translation (no yaw rate), ``n`` copies of the one-cycle optimum,
multipliers included, satisfy the ``n``-cycle NLP's KKT conditions: the same answer
(tests solve both and compare them). With a yawing stride the ``n``-cycle NLP fixes
only its end pose and may let its cycles differ (0.2–0.3 % lower cost on solo12); the
one-cycle answer is then the stationary gait, every cycle alike. ``one_cycle=False``
solves the ``n``-cycle NLP itself, at ``n`` times the cost. The first
kinodynamic build for a robot compiles its per-knot functions with gcc (~20 s,
cached on disk by :mod:`trajopt.codegen`); later builds take about a second.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from quadwbc.models.errors import ModelError
from quadwbc.models.robot import Robot
from quadwbc.trajopt import heuristic
from quadwbc.trajopt.errors import InvalidSolveParameter, TrajoptError, TrajoptFailed
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.ocp.initial_guess import guess_from_reference, simple_guess
from quadwbc.trajopt.ocp.kinodynamic import build_kinodynamic
from quadwbc.trajopt.ocp.output import build_reference
from quadwbc.trajopt.ocp.settings import KinodynamicSettings
from quadwbc.trajopt.reference import Reference
from quadwbc.trajopt.report import SolverReport
from quadwbc.trajopt.request import (
    MODES,
    check_problem,
    check_request,
    check_request_values,
    check_schedule,
    stride_of,
)
from quadwbc.trajopt.request_limits import RequestLimits
from quadwbc.trajopt.srbd.problem import build_srbd
from quadwbc.trajopt.swing import default_clearance

__all__ = ["MODES", "TrajectoryOptimizer", "check_request", "solve", "stride_of"]

log = logging.getLogger(__name__)

#: Constraint violation above which a solve counts as failed.
VIOLATION_TOLERANCE = 1e-6

#: IPOPT options of a warm re-solve from the previous primal-dual solution. The
#: adaptive barrier is capped at μ ≤ 1e-6 (``mu_max``; IPOPT's default cap is 1000 ×
#: the initial average complementarity): from the previous optimum the Newton steps are
#: nearly the tangential (sensitivity) predictor and need little centring, whereas
#: the uncapped oracle raised μ to ~2e-6 in the first iteration and then spent
#: iterations driving it back down (solo12 trot 0.3 → 0.35 m/s: 4 → 3 iterations;
#: over 20 measured warm transitions 106 → 102 iterations in total: no systematic gain
#: elsewhere). A fixed (monotone) μ = 1e-9 did as well on that case but needed up to
#: 19 iterations on others. Bound pushes of 1e-6 keep the old active set's slacks
#: interior.
_WARM_OPTIONS = {
    "ipopt.warm_start_init_point": "yes",
    "ipopt.mu_init": 1e-6,
    "ipopt.mu_max": 1e-6,
    "ipopt.warm_start_bound_push": 1e-6,
    "ipopt.warm_start_slack_bound_push": 1e-6,
    "ipopt.warm_start_mult_bound_push": 1e-6,
}


class TrajectoryOptimizer:
    """A gait problem built once for one robot, gait pattern and number of cycles.

    Args:
        robot: A :class:`models.Robot` or a registry name.
        gait: Gait name (``trot``, ``pace``, ``walk``, ``bound``, ``stand``).
        cycles: Gait cycles in the horizon (the reference's period), integer >= 1.
        mode: ``"kinodynamic"`` or ``"srbd"``.
        duty_factor: Stance fraction; the gait's default when None.
        settings: Structure and weights of the problem.
        one_cycle: Optimize one cycle and repeat it ``cycles`` times (module
            docstring); False builds and solves the ``cycles``-cycle NLP.

    Attributes:
        solved_cycles: Gait cycles in the NLP (1, or ``cycles`` without ``one_cycle``).

    Raises:
        InvalidSolveParameter: A bad argument (message says what is allowed).
        UnknownGait: ``gait`` is not a named gait.
    """

    def __init__(self, robot: Robot | str, gait: str = "trot", cycles: int = 2,
                 mode: str = "kinodynamic", duty_factor: float | None = None,
                 settings: KinodynamicSettings | None = None, one_cycle: bool = True):
        robot = check_problem(robot, mode, cycles)
        self.robot = robot
        self.mode = mode
        self.cycles = int(cycles)
        self.solved_cycles = 1 if one_cycle else self.cycles
        self.settings = settings or KinodynamicSettings()
        self._pattern = GaitSchedule.named(gait, 1.0, duty_factor)
        check_schedule(self._pattern, self.settings.knots_per_cycle)
        self._limits = RequestLimits(robot)
        t0 = time.perf_counter()
        if mode == "kinodynamic":
            self.problem = build_kinodynamic(robot, self._pattern, self.solved_cycles,
                                             self.settings)
        else:
            self.problem = build_srbd(robot, self._pattern, self.solved_cycles, self.settings)
        self.build_time = time.perf_counter() - t0
        self._last = None
        self._warm_solver = None
        self._verbose_solver = None

    @property
    def schedule(self):
        """The knot schedule (contact pattern) of the NLP (``solved_cycles`` cycles)."""
        return self.problem.ctx.schedule

    def default_clearance(self) -> float:
        """Swing apex above the ground when none is given: 15 % of the leg length [m]."""
        return default_clearance(self._limits.leg_length)

    def solve(self, frequency: float = 1.5, speed: Sequence[float] = (0.3, 0.0, 0.0), *,
              clearance: float | None = None, mu: float = 0.6,
              initial_guess: Reference | None = None, warm: bool = True,
              verbose: bool = False) -> tuple[Reference, SolverReport]:
        """Solve for one frequency and commanded velocity.

        Args:
            frequency: Gait frequency [Hz].
            speed: Commanded ``(vx, vy, yaw_rate)`` in the heading frame.
            clearance: Swing apex above the terrain [m] (default :meth:`default_clearance`).
            mu: Coulomb friction coefficient; forces are kept in the inscribed pyramid
                ``|f_x|, |f_y| ≤ μ/√2 f_z``, hence inside the cone.
            initial_guess: A reference to start from (e.g. the heuristic one); the
                previous solution of this optimizer (primal-dual) when None and
                ``warm``, else the heuristic generator (or a standing guess).
            warm: Warm-start IPOPT from the previous solution when there is one. If
                that warm solve fails, IPOPT runs again from the default guess (the
                report then has ``warm_start`` False and counts both runs' iterations
                and times).
            verbose: Print IPOPT's iteration log (iterations, objective, violation).

        Returns:
            ``(reference, report)``.

        Raises:
            InvalidSolveParameter: Bad frequency, speed, clearance or mu.
            TrajoptFailed: IPOPT did not converge to a point within the violation
                tolerance (the exception carries the report).
        """
        speed = check_request_values(frequency, speed, clearance, mu)
        clearance = self.default_clearance() if clearance is None else float(clearance)
        gait = replace(self._pattern, frequency=float(frequency))
        self._limits.check_reach(gait, speed)
        self._limits.check_swing(gait, clearance)
        schedule = replace(self.schedule, gait=gait)
        N = schedule.n_intervals
        T = self.solved_cycles / float(frequency)
        dt = T / N
        stride = stride_of(speed, T)
        p = self.problem.parameters(
            dt=dt, vx=speed[0], vy=speed[1], yaw_rate=speed[2], dx=stride[0], dy=stride[1],
            dyaw=stride[2], clearance=clearance, mu=mu / math.sqrt(2.0),
            height=self.robot.q_nominal[2])
        var = self.problem.ctx.var
        lam_w = lam_g = None
        solver = None
        use_warm = False
        if initial_guess is not None and self.mode == "srbd":
            raise InvalidSolveParameter(
                "warm_start", "a Reference initial guess is only used by the kinodynamic "
                "mode; the srbd mode warm-starts from its own previous solution")
        if initial_guess is not None:
            w0 = var.pack(**guess_from_reference(self.robot, initial_guess, schedule, dt))
        elif warm and self._last is not None:
            w0, lam_w, lam_g = self._last.w, self._last.lam_w, self._last.lam_g
            use_warm = True
            if self._warm_solver is None:
                self._warm_solver = self.problem.with_options(_WARM_OPTIONS)
            solver = self._warm_solver
        else:
            w0 = var.pack(**self._default_guess(schedule, dt, speed, gait))
        if verbose:
            opts = {"ipopt.print_level": 5, "ipopt.print_frequency_iter": 1}
            if use_warm:
                opts.update(_WARM_OPTIONS)
            solver = self.problem.with_options(opts)
        result = self.problem.solve(p, w0, lam_w, lam_g, solver=solver)
        viol, worst = result.constraint_violation, result.worst_constraint
        ok = result.success and viol <= VIOLATION_TOLERANCE
        if use_warm and not ok:
            # The previous solution was no usable start (e.g. a large parameter jump
            # that the small fixed barrier cannot follow): solve cold from the default
            # guess; the report counts both IPOPT runs (iterations and times).
            log.info("warm re-solve ended with %s (violation %.1e) after %d iterations; "
                     "solving again from the default guess", result.status, viol,
                     result.iterations)
            first = result
            w0 = var.pack(**self._default_guess(schedule, dt, speed, gait))
            solver = self.problem.with_options(
                {"ipopt.print_level": 5, "ipopt.print_frequency_iter": 1}) if verbose else None
            result = self.problem.solve(p, w0, solver=solver)
            result = replace(result, iterations=first.iterations + result.iterations,
                             solve_time=first.solve_time + result.solve_time,
                             solve_cpu_time=first.solve_cpu_time + result.solve_cpu_time)
            use_warm = False
            viol, worst = result.constraint_violation, result.worst_constraint
            ok = result.success and viol <= VIOLATION_TOLERANCE
        report = SolverReport(
            mode=self.mode, status=result.status, success=ok, iterations=result.iterations,
            build_time=self.build_time if self._last is None else 0.0,
            solve_time=result.solve_time, solve_cpu_time=result.solve_cpu_time,
            constraint_violation=viol, worst_constraint=worst,
            objective=result.objective, n_variables=self.problem.n_variables,
            n_constraints=self.problem.n_constraints, warm_start=use_warm,
            violation_tolerance=VIOLATION_TOLERANCE, solved_cycles=self.solved_cycles,
        )
        if not ok:
            raise TrajoptFailed(report, self._hint(frequency, speed))
        sol = var.unpack(result.w)
        ref = self.problem.to_reference(sol, schedule, dt, stride, speed, p) if hasattr(
            self.problem, "to_reference") else build_reference(
            self.robot, schedule, sol["x"], sol["u"], sol["f"], dt, stride, speed,
            source=f"trajopt.{self.mode}", data=self._limits.data)
        ref = ref.repeated(self.cycles // self.solved_cycles)
        lim = np.asarray(self.robot.tau_max, dtype=float)
        ratio = np.abs(ref.tau) / np.where(lim > 0, lim, np.inf)  # passive joints: tau = 0
        if ratio.max() > 1.0 + 1e-9:
            k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
            report = replace(report, success=False)
            raise TrajoptFailed(
                report, f"the reference's RNEA torques reach {ratio.max():.2f} x tau_max "
                f"({self.robot.joint_names[j]} at t = {ref.t[k]:.3f} s): knots every "
                f"{dt * 1e3:.1f} ms do not resolve this motion; lower the frequency or speed",
                reason="optimized motion exceeds the torque limits once labelled")
        self._last = result
        return ref, report

    def _default_guess(self, schedule, dt, speed, gait) -> dict:
        """The bionic-robot paper's heuristic reference when available, else standing."""
        if self.mode == "kinodynamic":
            try:
                ref = heuristic.generate(self.robot, gait, speed=speed,
                                         duration=schedule.n_intervals * dt, dt=dt)
                return guess_from_reference(self.robot, ref, schedule, dt)
            except (TrajoptError, ModelError) as exc:  # e.g. a foot target out of reach
                log.info("heuristic initial guess unavailable (%s); starting from a "
                         "standing guess", exc)
            return simple_guess(self.robot, schedule, dt, speed)
        return self.problem.guess(schedule, dt, speed)

    def _hint(self, frequency: float, speed) -> str:
        v = math.hypot(speed[0], speed[1])
        return (f"no feasible {self._pattern.name} found for {self.robot.name} at "
                f"{frequency:g} Hz and {v:g} m/s within its joint, torque and friction "
                "limits; try a lower frequency or speed")


def solve(robot: Robot | str, gait: str = "trot", frequency: float = 1.5, cycles: int = 2,
          speed: Sequence[float] = (0.3, 0.0, 0.0), *, mode: str = "kinodynamic",
          duty_factor: float | None = None, clearance: float | None = None, mu: float = 0.6,
          warm_start: Reference | None = None, settings: KinodynamicSettings | None = None,
          one_cycle: bool = True, verbose: bool = False) -> tuple[Reference, SolverReport]:
    """Optimize a periodic gait reference (builds the problem, then solves it once).

    Args:
        robot: A :class:`models.Robot` or a registry name.
        gait: ``trot``, ``pace``, ``walk``, ``bound`` (or ``stand``).
        frequency: Gait frequency [Hz].
        cycles: Gait cycles in the horizon, >= 1; the reference's period.
        speed: Commanded ``(vx, vy, yaw_rate)`` [m/s, m/s, rad/s], heading frame.
        mode: ``"kinodynamic"`` or ``"srbd"``.
        duty_factor: Stance fraction (the gait's default when None).
        clearance: Swing apex height above the terrain [m].
        mu: Friction coefficient of the cone.
        warm_start: A previous solution (or any reference) to start IPOPT from;
            default: the heuristic reference generator.
        settings: Structure and weights of the problem.
        one_cycle: Optimize one cycle and repeat it (module docstring); False solves
            the ``cycles``-cycle NLP.
        verbose: Print IPOPT's iteration log.

    Returns:
        ``(Reference, SolverReport)``; the reference is periodic (``period`` = the
        horizon, ``stride`` = the commanded displacement over it).

    Raises:
        InvalidSolveParameter, UnknownGait: Bad input (before any work).
        TrajoptFailed: No feasible optimum (the message has the IPOPT status).
    """
    check_request(robot, gait, frequency, cycles, speed, duty_factor, clearance, mu, mode)
    opt = TrajectoryOptimizer(robot, gait, cycles, mode=mode, duty_factor=duty_factor,
                              settings=settings, one_cycle=one_cycle)
    return opt.solve(frequency, speed, clearance=clearance, mu=mu, initial_guess=warm_start,
                     verbose=verbose)
