"""``MappedGround``: the felt ground's interface answered from the elevation map.

A :class:`trajopt.mpc.FeltGround` (the plane through the touchdowns) whose answers come
from the map where it knows the terrain, so the planners that take a felt ground take
this one unchanged:

- foothold heights: the mapped ground under the foot plus the foot's radius (the foot
  frame is the sphere's centre), the felt ground's where the map knows nothing;
- the footholds themselves (:meth:`choose_foothold`, what ``FootholdPlanner`` asks when
  given a map): the best safe cell about the nominal foothold (:class:`FootholdScore`);
- the plane the base height and attitude follow (``coefficients``, ``normal``,
  ``pitch_roll_for_yaw``): in the heading frame ``(f, s)``, ``z = a + b_f f + c_s s``
  with ``a, b_f`` the least-squares fit through the plane heights of the *safe* cells
  under the robot's footprint and ``ahead_m`` ahead of it (a gap's floor or a riser does
  not pull the base down) and the lateral slope ``c_s`` the felt plane's (the sensor
  looks ahead: across the path its strip is too narrow for a slope), refitted after
  every scan; the felt plane until a scan has seen ``min_plane_cells`` safe cells there.
- before the first scan the map assumes what the robot stands on: the rectangle of its
  feet, ``support_margin_m`` wider, at the feet's height (variance ``support_std_m²``),
  so the first steps do not fall back to blind for want of seen cells under the robot.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.models.height_scan import HeightScan
from quadwbc.trajopt.mpc.felt_ground import FeltGround
from quadwbc.trajopt.perception.elevation_map import ElevationMap
from quadwbc.trajopt.perception.errors import InvalidPerceptionParameter
from quadwbc.trajopt.perception.foothold_score import FootholdScore
from quadwbc.trajopt.perception.settings import ElevationMapSettings, FootholdScoreSettings


class MappedGround(FeltGround):
    """The felt ground, answered from an elevation map where it knows (module docstring).

    Args:
        p_feet_world: The initial stance [m], ``(4, 3)`` (the felt ground's first plane).
        foot_radius_m: The foot sphere's radius [m].
        half_length_m: Half length of the footprint the base plane is fitted over [m].
        half_width_m: Its half width [m].
        ahead_m: How far ahead of the footprint the plane looks [m].
        map_settings: The elevation map's settings.
        score_settings: The foothold score's settings.
        min_plane_cells: Safe cells the map plane needs.
        support_margin_m: Margin of the assumed support about the first stance [m].
        support_std_m: Height uncertainty of the assumed support [m].
        **felt: :class:`FeltGround` settings.

    Raises:
        InvalidPerceptionParameter: A bad length or count.
    """

    def __init__(self, p_feet_world: np.ndarray, foot_radius_m: float, half_length_m: float,
                 half_width_m: float, ahead_m: float = 0.0,
                 map_settings: ElevationMapSettings | None = None,
                 score_settings: FootholdScoreSettings | None = None,
                 min_plane_cells: int = 20, support_margin_m: float = 0.05,
                 support_std_m: float = 0.01, **felt):
        for name, v in (("foot_radius_m", foot_radius_m), ("half_length_m", half_length_m),
                        ("half_width_m", half_width_m), ("ahead_m", ahead_m),
                        ("support_margin_m", support_margin_m),
                        ("support_std_m", support_std_m)):
            if not (math.isfinite(v) and v >= 0):
                raise InvalidPerceptionParameter(name, f"{v!r}; expected a finite length "
                                                 ">= 0 [m]")
        if not (isinstance(min_plane_cells, int) and min_plane_cells >= 3):
            raise InvalidPerceptionParameter("min_plane_cells", f"{min_plane_cells!r}; "
                                             "expected an integer >= 3")
        self.map = ElevationMap(map_settings)
        self.score = FootholdScore(self.map, score_settings)
        self.foot_radius = float(foot_radius_m)
        self.footprint = (float(half_length_m), float(half_width_m), float(ahead_m))
        self.min_plane_cells = min_plane_cells
        self.support = (float(support_margin_m), float(support_std_m))
        self.mapped_plane = False
        self._p_base: np.ndarray | None = None  # the base at the last scan
        self._yaw = 0.0
        super().__init__(p_feet_world, **felt)

    def reset_map(self) -> None:
        """Forget the map (the felt ground's touchdowns stay)."""
        self.map.reset()
        self.score.update()
        self._p_base = None
        self._fit()

    def integrate_scan(self, scan: HeightScan, p_base_world: np.ndarray,
                       R_base_world: np.ndarray, base_height_var: float = 0.0,
                       tilt_var: float = 0.0) -> int:
        """Fuse ``scan`` (:meth:`ElevationMap.integrate_scan`), rescore, refit the plane.

        Returns:
            The number of points fused.
        """
        if self.map.n_scans == 0:
            self._assume_support(p_base_world, float(scan.t))
        used = self.map.integrate_scan(scan, p_base_world, R_base_world, base_height_var,
                                       tilt_var)
        self.score.update()
        R = np.asarray(R_base_world, float)
        self.refit(p_base_world, math.atan2(R[1, 0], R[0, 0]))
        return used

    def _assume_support(self, p_base_world: np.ndarray, t: float) -> None:
        """Fuse the first stance's rectangle (module docstring) as a map measurement."""
        feet = np.array([h[0] for h in self._hist])
        margin, std = self.support
        self.map.move_to(float(p_base_world[0]), float(p_base_world[1]))
        res = self.map.resolution
        lo, hi = feet[:, :2].min(axis=0) - margin, feet[:, :2].max(axis=0) + margin
        gx = np.arange(lo[0], hi[0] + 1e-9, res)
        gy = np.arange(lo[1], hi[1] + 1e-9, res)
        X, Y = np.meshgrid(gx, gy, indexing="ij")
        z = feet[:, 2].mean() - self.foot_radius
        pts = np.c_[X.ravel(), Y.ravel(), np.full(X.size, z)]
        self.map.fuse(pts, np.full(len(pts), std * std), t)

    def refit(self, p_base_world: np.ndarray, yaw: float) -> None:
        """Refit the base plane over the footprint at ``p_base_world`` [m] (x, y) and ``yaw``."""
        self._p_base = np.asarray(p_base_world, float)[:2].copy()
        self._yaw = float(yaw)
        self._fit()

    def _fit(self) -> None:
        super()._fit()  # the felt plane, kept where the map cannot give one
        self.mapped_plane = False
        if self._p_base is None:  # before the first scan
            return
        xs, ys = self.map.cell_centers()
        L, W, ahead = self.footprint
        c, s = math.cos(self._yaw), math.sin(self._yaw)
        r = math.hypot(L + ahead, W)  # the footprint's rows and columns only
        ia = slice(*np.searchsorted(xs, [self._p_base[0] - r, self._p_base[0] + r]))
        jb = slice(*np.searchsorted(ys, [self._p_base[1] - r, self._p_base[1] + r]))
        dx = xs[ia, None] - self._p_base[0]
        dy = ys[None, jb] - self._p_base[1]
        fwd, side = c * dx + s * dy, -s * dx + c * dy
        m = self.score.safe[ia, jb] & (fwd >= -L) & (fwd <= L + ahead) & (np.abs(side) <= W)
        k = int(m.sum())
        if k < self.min_plane_cells:
            return
        F, S = fwd[m], side[m]
        _, bw, cw = self.coefficients  # the felt plane's slope, in the heading frame:
        c_side = -s * bw + c * cw
        Z = self.score.plane_height[ia, jb][m] + self.foot_radius - c_side * S
        fm, zm = F.mean(), Z.mean()
        Fc = F - fm
        b_fwd = (Fc @ (Z - zm)) / (Fc @ Fc + self.ridge)
        # back to the world: z = a0 + b_fwd f + c_side s about the base
        b, cy = c * b_fwd - s * c_side, s * b_fwd + c * c_side
        a0 = zm - b_fwd * fm
        self.coefficients = np.array([a0 - b * self._p_base[0] - cy * self._p_base[1], b, cy])
        n = np.array([-b, -cy, 1.0])
        self._normal = n / math.sqrt(n @ n)
        self.mapped_plane = True

    def foothold_height(self, x: float, y: float) -> float:
        """The mapped ground at ``(x, y)`` plus the foot radius [m]; felt where unknown."""
        z = self.score.ground_height(x, y)
        if math.isfinite(z):
            return z + self.foot_radius
        return super().foothold_height(x, y)

    def choose_foothold(self, x: float, y: float) -> np.ndarray | None:
        """The foot's position [m], ``(3,)``, on the best safe cell about ``(x, y)``.

        The cell of :meth:`FootholdScore.choose` about the nominal foothold; None if the
        map offers none there.
        """
        p = self.score.choose(x, y)
        if p is None:
            return None
        return np.array([p[0], p[1], p[2] + self.foot_radius])
