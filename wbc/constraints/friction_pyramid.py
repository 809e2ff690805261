"""Linearized Coulomb friction: a pyramid inscribed in the cone."""

from __future__ import annotations

import math

import numpy as np

from quadwbc.wbc.constraints.constraint import INF, InequalityConstraint
from quadwbc.wbc.context import TickContext
from quadwbc.wbc.kernels.contact import facet_bounds
from quadwbc.wbc.layout import VariableLayout


def pyramid_rows(mu: float, facets: int, normal: np.ndarray | None = None) -> np.ndarray:
    """Facet rows ``G`` with ``G f <= 0`` ⇔ ``f`` inside the inscribed pyramid.

    For facet directions ``d_k`` (unit tangents at angles ``2πk/N``) the rows are
    ``d_kᵀ f - μ cos(π/N) nᵀ f <= 0``: the polygon of ``N`` sides inscribed in the
    circle of radius ``μ f_n``, so every admissible force is inside the true cone.

    Args:
        mu: Friction coefficient used (already including any margin).
        facets: Number of facets, 4 or 8.
        normal: Unit contact normal (world z by default).

    Returns:
        ``(facets, 3)`` array.
    """
    n = np.array([0.0, 0.0, 1.0]) if normal is None else np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    t1 = np.cross(n, [0.0, 1.0, 0.0]) if abs(n[1]) < 0.9 else np.cross(n, [1.0, 0.0, 0.0])
    t1 = -t1 / np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    rows = []
    for k in range(facets):
        a = 2.0 * math.pi * k / facets
        d = math.cos(a) * t1 + math.sin(a) * t2
        rows.append(d - mu * math.cos(math.pi / facets) * n)
    return np.array(rows)


class FrictionPyramid(InequalityConstraint):
    """``G f_i <= 0`` for every foot (``facets`` rows per foot, constant).

    About world z by default; when the tick context carries per-foot contact normals
    (``ctx.normals``, ``(4, 3)`` world, e.g. the ground a blind robot has felt), each
    foot's rows are rebuilt about its normal whenever that normal changes. A swing
    foot's force is bounded to zero by :class:`NormalForceBounds`, which makes its facet
    rows force the tangential part to zero too. Kept hard in the fallback QP (``f = 0``
    always satisfies it).

    Args:
        mu: Friction coefficient used (with any margin).
        facets: 4 or 8.
        swing_rows_free: A swing foot's rows get no bound (``u = ∞``): only valid when
            equality rows fix its force to zero
            (``StanceFootConstraint(swing_forces_zero=True)``). The fallback QP gets
            the bounds back.
    """

    soft_in_fallback = False

    def __init__(self, mu: float, facets: int, swing_rows_free: bool = False):
        super().__init__(4 * facets)
        self.mu, self.facets = mu, facets
        self.swing_rows_free = bool(swing_rows_free)
        self.G = pyramid_rows(mu, facets)
        self._layout: VariableLayout | None = None
        self._normals = np.tile([0.0, 0.0, 1.0], (4, 1))
        self._stale = False

    def setup(self, layout: VariableLayout, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """Constant rows and bounds."""
        k = self.facets
        for i in range(4):
            C[k * i:k * (i + 1), layout.force(i)] = self.G
        self._layout = layout
        self._normals[:] = (0.0, 0.0, 1.0)
        l[:] = -INF
        u[:] = 0.0

    def update(self, ctx: TickContext, C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
        """The rows of feet whose normal changed; with ``swing_rows_free``: swing bounds."""
        self.refresh_rows(ctx, C)
        if self.swing_rows_free:
            facet_bounds(ctx.stance, self.facets, True, u)

    def refresh_rows(self, ctx: TickContext, C: np.ndarray) -> None:
        """Rebuild every foot's rows after :meth:`set_mu`, else those whose normal changed."""
        normals = ctx.normals
        if self._stale:  # a new mu: every foot's rows, about the last (or new) normals
            self._stale = False
            keep = self._normals.copy() if normals is None else np.asarray(normals)
            self._normals[:] = np.nan
            self.set_normals(keep, C)
        elif normals is not None and not np.array_equal(normals, self._normals):
            self.set_normals(normals, C)

    def set_mu(self, mu: float) -> None:
        """Use ``mu`` (margin included) from the next :meth:`update` on, every foot's rows.

        For a friction estimate that changes online (a slipping foot); the rows are
        rebuilt about the last normals at the next update.
        """
        self.mu = float(mu)
        self.G = pyramid_rows(self.mu, self.facets)
        self._stale = True

    def set_normals(self, normals: np.ndarray, C: np.ndarray) -> None:
        """Rebuild each foot's facet rows about its unit normal (``(4, 3)``, world)."""
        k = self.facets
        for i in range(4):
            if not np.array_equal(normals[i], self._normals[i]):
                C[k * i:k * (i + 1), self._layout.force(i)] = pyramid_rows(
                    self.mu, k, normals[i])
        self._normals[:] = normals

    def fallback_bounds(self, l: np.ndarray, u: np.ndarray) -> None:
        """Every foot inside its pyramid (a swing foot's force is zero only through it)."""
        u[:] = 0.0
