"""The ``SolverReport``: what IPOPT did and how long it took."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SolverReport:
    """Outcome of one :func:`trajopt.solve`.

    Attributes:
        mode: ``"kinodynamic"`` or ``"srbd"``.
        status: IPOPT's return status (``"Solve_Succeeded"``, ``"Infeasible_Problem_Detected"``...).
        success: IPOPT success and ``constraint_violation <= violation_tolerance``.
        iterations: IPOPT iterations.
        build_time: Wall time to build the problem (symbolic model, NLP, IPOPT) [s];
            0 when an already built problem was re-solved.
        solve_time: Wall time of the IPOPT call [s].
        solve_cpu_time: CPU time of the IPOPT call [s] (below the wall time when
            other processes share the cores).
        constraint_violation: Largest violation of any constraint row or bound at the
            returned point, in the row's units (m, m/s, N/(m g), N·m).
        worst_constraint: Name of the row with the largest violation.
        objective: Final cost.
        n_variables: Decision variables.
        n_constraints: Constraint rows.
        warm_start: Whether IPOPT started from a previous solution's primal-dual point.
        violation_tolerance: Threshold used for ``success``.
        solved_cycles: Gait cycles in the NLP; the reference repeats them to the
            requested horizon (``TrajectoryOptimizer``'s ``one_cycle``).
    """

    mode: str
    status: str
    success: bool
    iterations: int
    build_time: float
    solve_time: float
    solve_cpu_time: float
    constraint_violation: float
    worst_constraint: str
    objective: float
    n_variables: int
    n_constraints: int
    warm_start: bool
    violation_tolerance: float = 1e-6
    solved_cycles: int = 1

    def summary(self) -> str:
        """A few human-readable lines."""
        return "\n".join([
            f"mode        {self.mode} ({self.n_variables} variables, "
            f"{self.n_constraints} constraints over {self.solved_cycles} gait "
            f"cycle{'s' if self.solved_cycles > 1 else ''}"
            f"{', warm start' if self.warm_start else ''})",
            f"status      {self.status} ({'success' if self.success else 'FAILED'})",
            f"iterations  {self.iterations}",
            f"violation   {self.constraint_violation:.2e} (worst: {self.worst_constraint or '-'}; "
            f"tolerance {self.violation_tolerance:.0e})",
            f"objective   {self.objective:.6g}",
            f"time        build {self.build_time:.3f} s, solve {self.solve_time:.3f} s "
            f"(CPU {self.solve_cpu_time:.3f} s)",
        ])
