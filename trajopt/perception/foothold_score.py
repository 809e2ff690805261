"""``FootholdScore``: every cell of the map's window scored as a foothold, and the choice.

The terms (:mod:`trajopt.perception.score_kernels`, Wermelinger et al. 2016; Fankhauser
et al. 2018 use the same slope/roughness/edge traversability for footholds): the slope
``θ`` and roughness ``ρ`` of the plane fitted about the cell, the distance ``d_edge`` to
the nearest height discontinuity, one cost (:class:`FootholdScoreSettings`) and a hard
reject of unknown or unsafe cells. The choice (Jenelten et al. 2020 search the same way
about the nominal foothold) is the safe cell within the search radius of the nominal
foothold minimizing ``cost + w_d (d / r)²``, with hysteresis: the planner asks again every
cycle while the nominal foothold moves with the measured velocity, and where it lies
between two stones the two sides' objectives cross; a swinging foot re-targeted across a
gap late in its swing cannot get there and lands short (into the gap or back on the stone
it left). So the cell chosen last for (nearly) the same nominal foothold is kept while it
is still safe, within the radius and within ``keep_margin`` of the best objective (the
hysteresis band of any switching decision).
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.perception.elevation_map import ElevationMap
from quadwbc.trajopt.perception.errors import InvalidPerceptionParameter
from quadwbc.trajopt.perception.score_kernels import best_cell, score_cells
from quadwbc.trajopt.perception.settings import FootholdScoreSettings

#: How many of the last choices are remembered (a planning cycle asks for about three
#: footholds per leg: the coming touchdown and those of the horizon).
_RECENT = 32


class FootholdScore:
    """The score arrays of the map's dense window, refreshed by :meth:`update`.

    Args:
        elevation_map: The map it scores (its window's size and resolution).
        settings: Score and choice settings.

    Attributes:
        slope: Slope ``θ`` [rad] per cell (NaN: unknown).
        roughness: ``ρ`` [m].
        edge_distance: ``d_edge`` [m] (capped at the search window).
        cost: The combined cost (``inf``: unsafe).
        safe: Safe cells.
        known: Known cells.
        plane_height: The fitted plane's height at the cell centre [m].
        gradient: ``(n, n, 2)`` the plane's ``(∂z/∂x, ∂z/∂y)``.
    """

    def __init__(self, elevation_map: ElevationMap, settings: FootholdScoreSettings | None = None):
        self.settings = s = FootholdScoreSettings() if settings is None else settings
        if not isinstance(s, FootholdScoreSettings):
            raise InvalidPerceptionParameter("settings", f"a {type(s).__name__}; expected "
                                             "a FootholdScoreSettings")
        self.map = elevation_map
        n, res = elevation_map.n, elevation_map.resolution
        self.k_plane = max(1, int(round(s.plane_radius_m / res)))
        self.k_edge = int(math.ceil(s.safe_edge_m / res))
        self.slope = np.full((n, n), np.nan)
        self.roughness = np.full((n, n), np.nan)
        self.edge_distance = np.zeros((n, n))
        self.cost = np.full((n, n), np.inf)
        self.safe = np.zeros((n, n), bool)
        self.known = np.zeros((n, n), bool)
        self.plane_height = np.full((n, n), np.nan)
        self.gradient = np.zeros((n, n, 2))
        self.origin_index = elevation_map.origin_index
        #: The last choices: nominal ``(x, y)`` and chosen ``(x, y)`` [m], newest at
        #: ``_recent_stamp.argmax()`` (NaN: none).
        self._recent = np.full((_RECENT, 4), np.nan)
        self._recent_stamp = np.zeros(_RECENT, np.int64)
        self._n_chosen = 0

    def update(self) -> None:
        """Score the map's current window."""
        s, m = self.settings, self.map
        score_cells(m.heights, m.upper_bounds, m.resolution, self.k_plane, s.min_known_fraction,
                    s.edge_height_m, self.k_edge, math.radians(s.max_slope_deg),
                    s.max_roughness_m, s.min_edge_m, s.safe_edge_m, s.w_slope, s.w_rough,
                    s.w_edge, self.slope, self.roughness, self.edge_distance, self.cost,
                    self.safe, self.plane_height, self.gradient)
        np.isfinite(m.heights, out=self.known)
        self.origin_index = m.origin_index

    def choose(self, x: float, y: float) -> tuple[float, float, float] | None:
        """The chosen foothold ``(x, y, z_ground)`` [m] about the nominal ``(x, y)``.

        ``(x, y)`` itself if its own cell wins (so on even ground the nominal foothold is
        kept exactly), else the winning cell's centre; ``z`` is that cell's plane at the
        point. None where no safe cell lies within the radius (the caller plans blind).
        The cell chosen last for a nominal foothold within ``keep_radius_m`` of ``(x, y)``
        wins instead while its objective is within ``keep_margin`` of the best (module
        docstring).
        """
        s, res = self.settings, self.map.resolution
        i0, j0 = self.origin_index
        x, y = float(x), float(y)
        a, b, best, _ = best_cell(self.cost, self.safe, self.known, res, i0, j0, x, y,
                                  s.search_radius_m, s.w_distance)
        if a < 0:
            return None
        own = (math.floor(x / res) - i0, math.floor(y / res) - j0)
        xn, yn = x, y  # the nominal this choice is remembered for
        if own != (a, b):
            kept = self._kept_cell(x, y, own, best)
            if kept is not None:
                a, b, xn, yn = kept
        if own != (a, b):
            x, y = (i0 + a + 0.5) * res, (j0 + b + 0.5) * res
        self._remember(xn, yn, x, y)
        return x, y, self._plane_at(a, b, x, y)

    def _kept_cell(self, x: float, y: float, own: tuple[int, int],
                   best: float) -> tuple[int, int, float, float] | None:
        """The cell chosen last for a nominal within ``keep_radius_m`` of ``(x, y)``, or None.

        ``(a, b, x_n, y_n)``: the cell and the nominal it was first chosen for (a kept
        choice stays tied to that nominal, so it is kept only while the nominal stays
        within ``keep_radius_m`` of it, not dragged along by a nominal that moves on).
        None unless it is safe, within the search radius and its ``cost + w_d (d / r)²``
        is at most ``best + keep_margin``.
        """
        s, r = self.settings, self.settings.search_radius_m
        near = np.hypot(self._recent[:, 0] - x, self._recent[:, 1] - y) <= s.keep_radius_m
        if not near.any():
            return None
        k = int(np.argmax(np.where(near, self._recent_stamp, -1)))
        ab = self.map.dense_index(self._recent[k, 2], self._recent[k, 3])
        if ab is None or not (self.safe[ab] and self.known[ab]):
            return None
        res = self.map.resolution
        i0, j0 = self.origin_index
        d2 = 0.0 if ab == own else ((i0 + ab[0] + 0.5) * res - x) ** 2 + (
            (j0 + ab[1] + 0.5) * res - y) ** 2
        if d2 > r * r or self.cost[ab] + s.w_distance * d2 / (r * r) > best + s.keep_margin:
            return None
        return ab[0], ab[1], float(self._recent[k, 0]), float(self._recent[k, 1])

    def _remember(self, x_nominal: float, y_nominal: float, x: float, y: float) -> None:
        """Record a choice over the oldest of the last :data:`_RECENT`."""
        k = self._n_chosen % _RECENT  # a ring: the oldest slot
        self._n_chosen += 1
        r = self._recent[k]
        r[0], r[1], r[2], r[3] = x_nominal, y_nominal, x, y
        self._recent_stamp[k] = self._n_chosen

    def ground_height(self, x: float, y: float) -> float:
        """The mapped ground at ``(x, y)`` [m]: the cell's plane; NaN where unknown."""
        ab = self.map.dense_index(x, y)
        if ab is None:
            return math.nan
        return self._plane_at(ab[0], ab[1], x, y)

    def _plane_at(self, a: int, b: int, x: float, y: float) -> float:
        res = self.map.resolution
        i0, j0 = self.origin_index
        g = self.gradient[a, b]
        return float(self.plane_height[a, b] + g[0] * (x - (i0 + a + 0.5) * res)
                     + g[1] * (y - (j0 + b + 0.5) * res))
