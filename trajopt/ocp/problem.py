"""Stack costs and constraints into one IPOPT problem, built once, solved many times.

The problem builder composes the terms (:func:`trajopt.ocp.kinodynamic.build_kinodynamic`,
:func:`trajopt.srbd.problem.build_srbd`): constraint families in a list, cost terms with
their weights in a :class:`trajopt.ocp.costs.cost_sum.CostSum`. Each constraint
family's ``name`` is unique in its problem (a family registered twice is an error).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from quadwbc.trajopt import codegen as native  # (the ``codegen`` argument shadows the name)
from quadwbc.trajopt.errors import InvalidProblemTerm
from quadwbc.trajopt.ocp.constraints.base import Constraint
from quadwbc.trajopt.ocp.costs.cost_sum import CostSum
from quadwbc.trajopt.ocp.derivatives import ComposedNLP
from quadwbc.trajopt.ocp.parameters import PARAMETER_NAMES
from quadwbc.trajopt.ocp.term_context import TermContext


@dataclass(frozen=True)
class OCPResult:
    """One IPOPT run.

    Attributes:
        w: Primal solution (the decision vector).
        lam_w: Bound multipliers.
        lam_g: Constraint multipliers.
        status: IPOPT's return status (``"Solve_Succeeded"``, ...).
        success: Whether IPOPT reports success.
        iterations: IPOPT iterations.
        solve_time: Wall time of the solve [s].
        solve_cpu_time: CPU time of this process during the solve [s] (IPOPT is
            single-threaded here; on a loaded machine it is below the wall time).
        constraint_violation: ``max`` over rows and bounds of the violation, in the
            constraints' own units (m, m/s, N/(m g), N·m; torque limits in units of
            ``τ_max``).
        worst_constraint: Name of the row with that violation (``"variable bounds"``
            when a bound is the worst).
        objective: Final objective value.
    """

    w: np.ndarray
    lam_w: np.ndarray
    lam_g: np.ndarray
    status: str
    success: bool
    iterations: int
    solve_time: float
    solve_cpu_time: float
    constraint_violation: float
    worst_constraint: str
    objective: float


#: IPOPT/MUMPS options that made the kinodynamic solo12 trot faster (same optimum,
#: benchmarks/README.md): no MC64 weighted matching before the ordering
#: (MUMPS's analysis 130 -> 7 ms per solve), AMD ordering (6.5e7 flops per
#: factorization against 7.2e7 for the automatic AMF/MC64 choice, METIS 6.2e7 but a
#: 50 ms analysis), and zero initial equality multipliers instead of IPOPT's
#: least-squares estimate (one factorization less).
FAST_LINEAR_ALGEBRA = {
    "ipopt.mumps_permuting_scaling": 0,
    "ipopt.mumps_pivot_order": 0,
    "ipopt.constr_mult_init_max": 0.0,
}


class OCPProblem:
    """The NLP ``min Σ w_c cost_c  s.t.  lbg ≤ g ≤ ubg, lbw ≤ w ≤ ubw`` over one context.

    Args:
        ctx: Variables, parameters and kinematic expressions.
        constraints: Constraint families (rows stacked in this order), with distinct
            ``name`` s.
        costs: The cost terms with their weights (``J = Σ w_c J_c``).
        ipopt_options: Extra IPOPT options (merged over the defaults).
        codegen: Compile the derivatives to native code (:mod:`trajopt.codegen`,
            gcc, cached on disk): True for the default flags, or a tuple of compiler
            flags; False keeps CasADi's virtual machine. With per-knot functions
            (:mod:`trajopt.ocp.knots`) the knot functions are compiled, otherwise the
            NLP's gradient, Jacobian and Hessian.
        fast_linear_algebra: Add :data:`FAST_LINEAR_ALGEBRA` to the IPOPT options
            (under ``ipopt_options``, which win).

    Attributes:
        compile_report: :class:`trajopt.codegen.CompileReport` (None without codegen).
        composed: The :class:`trajopt.ocp.derivatives.ComposedNLP` (per-knot contexts
            only, else None).
        build_time, build_cpu_time: Wall and CPU time of the constructor [s].

    Raises:
        InvalidProblemTerm: Two constraint families share a name.
    """

    def __init__(self, ctx: TermContext, constraints: Sequence[Constraint],
                 costs: CostSum, ipopt_options: dict | None = None,
                 codegen: bool | Sequence[str] = False, fast_linear_algebra: bool = False):
        t0, c0 = time.perf_counter(), time.process_time()
        self.ctx = ctx
        self.constraints = tuple(constraints)
        seen = set()
        for c in self.constraints:
            if c.name in seen:
                raise InvalidProblemTerm(c.name, "constraint registered twice")
            seen.add(c.name)
        self.costs = costs
        # The context's own bounds first, then each family's (in registration order).
        self.lbw, self.ubw = ctx.variable_bounds()
        rows = []
        for c in self.constraints:
            rows += c.rows(ctx)
            c.bounds(ctx, self.lbw, self.ubw)
        self.row_names = tuple(r.name for r in rows for _ in range(r.expr.numel()))
        g = ca.vertcat(*[r.expr for r in rows])
        self.lbg = np.concatenate([np.broadcast_to(r.lower, (r.expr.numel(),)) for r in rows])
        self.ubg = np.concatenate([np.broadcast_to(r.upper, (r.expr.numel(),)) for r in rows])
        f = sum(t.weight * t.cost.value(ctx) for t in costs)
        cost_values = ca.vertcat(*[t.cost.value(ctx) for t in costs])
        # Common-subexpression elimination over objective and constraints together
        # (the effort cost reuses the torque rows' RNEA; inlined knots share the
        # forward sweep of feet, CoM, momentum and RNEA).
        fg = ca.cse(ca.vertcat(f, g))
        w, p = ctx.var.w, ctx.p
        knots = getattr(ctx, "knots", None)
        derivatives = {}
        flags = None if codegen is True else tuple(codegen) if codegen else None
        self.compile_report = None
        self.composed = None
        if knots is None:
            x, par, f, g = w, p, fg[0], fg[1:]
            self._g_function = ca.Function("g", [x, par], [g])
            self.cost_terms = ca.Function("cost_terms", [x, par], [cost_values])
        else:
            # The costs and constraints read placeholders of the per-knot outputs:
            # compose the per-knot functions' derivatives (trajopt.ocp.derivatives).
            if codegen:
                knots.compile(flags)
                self.compile_report = knots.compile_report
            else:
                knots.simplify()
            nlp = ComposedNLP(w, p, fg[0], fg[1:], knots, ctx.knot_inputs(), ctx.param("dt"),
                              extra=cost_values)
            x, par, f, g = nlp.x, nlp.p, nlp.f, nlp.g
            fns = nlp.functions
            self.composed = nlp
            self._g_function = fns["nlp_g"]
            self.cost_terms = fns["nlp_extra"]
            derivatives = {"hess_lag": fns["nlp_hess_l"], "jac_g": fns["nlp_jac_g"],
                           "grad_f": fns["nlp_grad_f"]}
        self.objective, self.g = f, g
        options = {
            "ipopt.linear_solver": "mumps",
            "ipopt.print_level": 0,
            "ipopt.tol": 1e-6,
            "ipopt.constr_viol_tol": 1e-8,
            "ipopt.max_iter": 300,
            "ipopt.mu_strategy": "adaptive",
            "print_time": False,
            "ipopt.sb": "yes",
        }
        if fast_linear_algebra:
            options.update(FAST_LINEAR_ALGEBRA)
        options.update(ipopt_options or {})
        options.update(derivatives)
        nlp = {"x": x, "p": par, "f": f, "g": g}
        self.solver = ca.nlpsol("trajopt", "ipopt", nlp, options)
        # Derivatives generated once, shared by the solvers of with_options().
        keys = {"nlp_hess_l": "hess_lag", "nlp_jac_g": "jac_g", "nlp_grad_f": "grad_f"}
        for fn, key in keys.items():
            options[key] = self.solver.get_function(fn)
        if codegen and knots is None:
            fns, self.compile_report = native.compile_functions(
                [options[k] for k in keys.values()], flags or native.DEFAULT_FLAGS)
            options.update(zip(keys.values(), fns, strict=True))
            self.solver = ca.nlpsol("trajopt", "ipopt", nlp, options)
        self._options = options
        self._nlp = nlp
        self.build_time = time.perf_counter() - t0
        self.build_cpu_time = time.process_time() - c0

    @property
    def constraint_names(self) -> tuple[str, ...]:
        """The constraint families' names, in registration (row) order."""
        return tuple(c.name for c in self.constraints)

    @property
    def n_variables(self) -> int:
        """Size of the decision vector."""
        return self.ctx.var.size

    @property
    def n_constraints(self) -> int:
        """Number of constraint rows."""
        return self.g.numel()

    def with_options(self, ipopt_options: dict) -> ca.Function:
        """A solver for the same NLP with other IPOPT options (e.g. progress printing).

        The derivative functions of the first solver are reused, so this is cheap.
        """
        options = dict(self._options)
        options.update(ipopt_options)
        return ca.nlpsol("trajopt", "ipopt", self._nlp, options)

    def parameters(self, **values: float) -> np.ndarray:
        """The parameter vector from keyword values (every name in ``PARAMETER_NAMES``)."""
        missing = [n for n in PARAMETER_NAMES if n not in values]
        if missing:
            raise KeyError(f"missing parameters: {', '.join(missing)}")
        return np.array([float(values[n]) for n in PARAMETER_NAMES])

    def violation(self, w: np.ndarray, p: np.ndarray) -> tuple[float, str]:
        """Largest constraint/bound violation at ``w`` and the name of the worst row."""
        g = self._g_function(w, p).full().ravel()
        vg = np.maximum(self.lbg - g, g - self.ubg)
        vw = np.maximum(self.lbw - w, w - self.ubw)
        i = int(np.argmax(vg)) if vg.size else 0
        worst_g = float(vg[i]) if vg.size else 0.0
        worst_w = float(np.max(vw)) if vw.size else 0.0
        if worst_w > worst_g:
            return max(worst_w, 0.0), "variable bounds"
        return max(worst_g, 0.0), self.row_names[i] if vg.size else ""

    def solve(self, p: np.ndarray, w0: np.ndarray, lam_w0: np.ndarray | None = None,
              lam_g0: np.ndarray | None = None, solver: ca.Function | None = None) -> OCPResult:
        """Run IPOPT from ``w0`` (and multipliers, for a warm start)."""
        solver = solver or self.solver
        args = {"x0": np.clip(w0, self.lbw, self.ubw), "p": p, "lbx": self.lbw,
                "ubx": self.ubw, "lbg": self.lbg, "ubg": self.ubg}
        if lam_w0 is not None and lam_g0 is not None:
            args["lam_x0"] = lam_w0
            args["lam_g0"] = lam_g0
        t0, c0 = time.perf_counter(), time.process_time()
        sol = solver(**args)
        solve_time, cpu_time = time.perf_counter() - t0, time.process_time() - c0
        stats = solver.stats()
        w = sol["x"].full().ravel()
        viol, worst = self.violation(w, p)
        return OCPResult(
            w=w, lam_w=sol["lam_x"].full().ravel(), lam_g=sol["lam_g"].full().ravel(),
            status=str(stats.get("return_status", "unknown")),
            success=bool(stats.get("success", False)),
            iterations=int(stats.get("iter_count", -1)), solve_time=solve_time,
            solve_cpu_time=cpu_time,
            constraint_violation=viol, worst_constraint=worst, objective=float(sol["f"]),
        )
