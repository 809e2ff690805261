"""The QP as plain arrays: what the builder produces and every backend reads."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from quadwbc.wbc.layout import VariableLayout


@dataclass(frozen=True)
class Problem:
    """``min ½ xᵀ H x + gᵀ x  s.t.  A x = b,  l <= C x <= u``.

    The builder owns the arrays and overwrites them every tick; call :meth:`copy` to
    keep a snapshot.

    Attributes:
        H: Hessian ``(n, n)``.
        g: Gradient ``(n,)``.
        A: Equality matrix ``(n_eq, n)``.
        b: Equality target ``(n_eq,)``.
        C: Inequality matrix ``(n_in, n)``.
        l: Lower bounds ``(n_in,)`` (``<= -1e20`` means none).
        u: Upper bounds ``(n_in,)`` (``>= 1e20`` means none).
        layout: Meaning of the entries of ``x``.
        eq_rows: Row slice of each equality constraint, by name.
        in_rows: Row slice of each inequality constraint, by name.
        task_rows: Row slice of each task in the stacked task matrix, by name.
        soft_eq: Per equality row, whether the fallback QP slackens it.
        soft_in: Per inequality row, whether the fallback QP slackens it.
    """

    H: np.ndarray
    g: np.ndarray
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    l: np.ndarray
    u: np.ndarray
    layout: VariableLayout
    eq_rows: dict[str, slice] = field(default_factory=dict)
    in_rows: dict[str, slice] = field(default_factory=dict)
    task_rows: dict[str, slice] = field(default_factory=dict)
    soft_eq: np.ndarray | None = None
    soft_in: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of variables."""
        return self.H.shape[0]

    @property
    def n_eq(self) -> int:
        """Number of equality rows."""
        return self.A.shape[0]

    @property
    def n_in(self) -> int:
        """Number of inequality rows."""
        return self.C.shape[0]

    def copy(self) -> Problem:
        """A deep copy of the arrays (the builder's are overwritten next tick)."""
        return replace(
            self, H=self.H.copy(), g=self.g.copy(), A=self.A.copy(), b=self.b.copy(),
            C=self.C.copy(), l=self.l.copy(), u=self.u.copy(),
        )

    def objective(self, x: np.ndarray) -> float:
        """``½ xᵀ H x + gᵀ x``."""
        return float(0.5 * x @ self.H @ x + self.g @ x)

    def violation(self, x: np.ndarray) -> float:
        """Largest constraint violation of ``x`` (∞-norm over all rows)."""
        eq = np.max(np.abs(self.A @ x - self.b)) if self.n_eq else 0.0
        if self.n_in:
            cx = self.C @ x
            ineq = max(float(np.max(self.l - cx)), float(np.max(cx - self.u)), 0.0)
        else:
            ineq = 0.0
        return float(max(eq, ineq))

    def active_inequalities(self, x: np.ndarray, tol: float = 1e-6) -> int:
        """Number of inequality rows at a bound (within ``tol``, absolute + relative)."""
        cx = self.C @ x
        scale = tol * (1.0 + np.abs(cx))
        at_l = (cx - self.l) <= scale
        at_u = (self.u - cx) <= scale
        return int(np.count_nonzero(at_l | at_u))
