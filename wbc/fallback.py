"""The relaxed QP used when the nominal one fails: slacks on the soft rows."""

from __future__ import annotations

import numpy as np

from quadwbc.wbc.problem import Problem


def relaxed_problem(problem: Problem, l: np.ndarray, u: np.ndarray, rho: float) -> Problem:
    """Add slacks ``s`` to every soft row; minimize the cost plus ``ρ ‖s‖²``.

    Variables ``y = [x, s_eq, s_in]``: soft equality rows become ``A_k x - s_k = b_k``,
    soft inequality rows ``l_k <= C_k x + s_k <= u_k``. Hard rows (floating-base
    dynamics, friction pyramid, normal-force upper bound) stay hard; they are always
    jointly feasible (``f = 0`` and the base acceleration that gravity gives). The
    bounds ``l, u`` are the fallback bounds (see ``fallback_bounds`` of the
    constraints).

    Args:
        problem: The nominal problem.
        l: Fallback lower bounds ``(n_in,)``.
        u: Fallback upper bounds ``(n_in,)``.
        rho: Slack weight.

    Returns:
        A new problem whose first ``problem.n`` variables are ``x``.
    """
    p = problem
    ie = np.nonzero(p.soft_eq)[0]
    ii = np.nonzero(p.soft_in)[0]
    n, ke, ki = p.n, len(ie), len(ii)
    N = n + ke + ki
    H = np.zeros((N, N))
    H[:n, :n] = p.H
    H[n:, n:] = rho * np.eye(ke + ki)
    g = np.zeros(N)
    g[:n] = p.g
    A = np.zeros((p.n_eq, N))
    A[:, :n] = p.A
    A[ie, n + np.arange(ke)] = -1.0
    C = np.zeros((p.n_in, N))
    C[:, :n] = p.C
    C[ii, n + ke + np.arange(ki)] = 1.0
    return Problem(H=H, g=g, A=A, b=p.b.copy(), C=C, l=l, u=u, layout=p.layout,
                   eq_rows=p.eq_rows, in_rows=p.in_rows, task_rows=p.task_rows,
                   soft_eq=np.zeros(p.n_eq, bool), soft_in=np.zeros(p.n_in, bool))
