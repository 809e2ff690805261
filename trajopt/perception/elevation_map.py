"""``ElevationMap``: a robot-centric 2.5-D height grid with per-cell variance (Kalman fusion).

After Fankhauser et al. 2014 / 2018 (ETH's elevation_mapping): the map lives in the
estimator's odometry frame and its window (``size_m``, ``resolution_m``) moves with the
robot; every scan point is brought into that frame with the *estimated* base pose and the
known mounting,

    p_map = p_base + R_base (R_base_sensor p_sensor + p_sensor_in_base),

and fused into its cell (:mod:`trajopt.perception.map_kernels`) with the height variance
of the range noise along the ray plus the pose's,

    σ_z² = σ_r² u_z² + σ_{p,z}² + σ_θ² ‖p_map,xy − p_sensor,xy‖²,

(``u`` the ray's unit direction in the map frame, ``σ_r`` the range noise, ``σ_{p,z}²``
the base height variance and ``σ_θ²`` the roll/pitch variance if the estimator gives them,
to first order). Every update adds the process variance of the elapsed time.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.models.height_scan import HeightScan
from quadwbc.trajopt.perception.errors import InvalidPerceptionParameter
from quadwbc.trajopt.perception.map_kernels import (
    fuse_points,
    grow_variance,
    trace_rays,
    window_heights,
)
from quadwbc.trajopt.perception.settings import ElevationMapSettings


class ElevationMap:
    """Heights [m], variances [m²] and update times [s] of the cells about the robot.

    Args:
        settings: Grid and fusion settings.
    """

    def __init__(self, settings: ElevationMapSettings | None = None):
        self.settings = s = ElevationMapSettings() if settings is None else settings
        if not isinstance(s, ElevationMapSettings):
            raise InvalidPerceptionParameter("settings", f"a {type(s).__name__}; expected "
                                             "an ElevationMapSettings")
        self.resolution = float(s.resolution_m)
        self.n = n = s.cells
        self._height = np.zeros((n, n))
        self._var = np.full((n, n), np.nan)
        self._t_update = np.full((n, n), -np.inf)
        self._owner = np.zeros((n, n, 2), np.int64)
        self._last_scan = np.full((n, n), -1, np.int64)
        self._upper = np.full((n, n), np.inf)
        #: Dense window in global order (``window_heights``), refreshed by each update.
        self.heights = np.full((n, n), np.nan)
        self.variances = np.full((n, n), np.nan)
        #: The rays' upper bound of the ground per dense cell [m] (inf: none).
        self.upper_bounds = np.full((n, n), np.inf)
        self.reset()

    def reset(self) -> None:
        """Forget every cell; the window returns to the origin."""
        self._var[:] = np.nan
        self._t_update[:] = -np.inf
        self._last_scan[:] = -1
        self._upper[:] = np.inf
        self._owner[:] = np.iinfo(np.int64).min
        self.center = (0, 0)
        self.n_scans = 0
        self.t_last: float | None = None
        self.heights[:] = np.nan
        self.variances[:] = np.nan
        self.upper_bounds[:] = np.inf

    # -- geometry -----------------------------------------------------------------
    @property
    def origin_index(self) -> tuple[int, int]:
        """Global index of the dense window's first cell ``(i0, j0)``."""
        h = self.n // 2
        return self.center[0] - h, self.center[1] - h

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """Global index ``(⌊x / res⌋, ⌊y / res⌋)`` of the cell holding ``(x, y)`` [m]."""
        return math.floor(x / self.resolution), math.floor(y / self.resolution)

    def cell_centers(self) -> tuple[np.ndarray, np.ndarray]:
        """The x and y [m] of the dense window's cell centres, ``(n,)`` each."""
        i0, j0 = self.origin_index
        k = np.arange(self.n) + 0.5
        return (i0 + k) * self.resolution, (j0 + k) * self.resolution

    def move_to(self, x: float, y: float) -> None:
        """Centre the window on the cell of ``(x, y)`` [m] (the robot's position)."""
        self.center = self.cell_of(x, y)

    # -- fusion -------------------------------------------------------------------
    def fuse(self, points_map: np.ndarray, var_z: np.ndarray, t: float,
             sensor_world: np.ndarray | None = None) -> int:
        """Fuse measured points ``(k, 3)`` [m] of height variance ``var_z`` ``(k,)`` [m²].

        One call is one scan (the higher-point rule acts within it). With the sensor's
        position ``sensor_world`` [m] the rays also bound the ground they passed over
        (``trace_rays``). Returns the number of points fused.

        Raises:
            InvalidPerceptionParameter: Mismatched shapes, a non-finite or past time.
        """
        p = np.ascontiguousarray(points_map, float)
        vz = np.ascontiguousarray(var_z, float)
        if p.ndim != 2 or p.shape[1] != 3 or vz.shape != (p.shape[0],):
            raise InvalidPerceptionParameter("points", f"shapes {p.shape} and {vz.shape}; "
                                             "expected (k, 3) points and (k,) variances")
        if not math.isfinite(t) or (self.t_last is not None and t < self.t_last):
            raise InvalidPerceptionParameter("t", f"{t!r}; expected a finite time >= the "
                                             f"last update's {self.t_last}")
        s = self.settings
        if self.t_last is not None and s.process_var_per_s > 0 and t > self.t_last:
            grow_variance(self._var, s.process_var_per_s * (t - self.t_last))
        self.n_scans += 1
        used = fuse_points(p, vz, self.resolution, self.center[0], self.center[1],
                           self.n_scans, float(t), s.mahalanobis_gate, s.multi_height_var,
                           s.min_var, self._height, self._var, self._t_update, self._owner,
                           self._last_scan, self._upper)
        if sensor_world is not None:
            trace_rays(p, np.asarray(sensor_world, float), self.resolution, self.center[0],
                       self.center[1], s.trace_rise_m, self._var, self._owner, self._upper)
        self.t_last = float(t)
        window_heights(self._height, self._var, self._owner, self._upper, self.center[0],
                       self.center[1], self.heights, self.variances, self.upper_bounds)
        return int(used)

    def integrate_scan(self, scan: HeightScan, p_base_world: np.ndarray,
                       R_base_world: np.ndarray, base_height_var: float = 0.0,
                       tilt_var: float = 0.0) -> int:
        """Move the window to the base and fuse ``scan`` seen from the given base pose.

        Args:
            scan: The depth sensor's scan (points in its frame, its mounting).
            p_base_world: Estimated base position, odometry frame [m].
            R_base_world: Estimated base orientation, base to odometry frame.
            base_height_var: Variance of the base height estimate [m²].
            tilt_var: Variance of the roll/pitch estimate [rad²].

        Returns:
            The number of points fused.
        """
        p_base = np.asarray(p_base_world, float)
        R = np.asarray(R_base_world, float)
        self.move_to(float(p_base[0]), float(p_base[1]))
        hit = np.asarray(scan.hit, bool)
        ps = np.asarray(scan.p_points_in_sensor, float)[hit]
        R_ws = R @ np.asarray(scan.R_base_sensor, float)
        p_sensor = p_base + R @ np.asarray(scan.p_sensor_in_base, float)
        ray = ps @ R_ws.T
        pts = ray + p_sensor
        rng = np.sqrt(np.einsum("ij,ij->i", ray, ray))
        keep = rng <= self.settings.max_range_m
        pts, ray, rng = pts[keep], ray[keep], rng[keep]
        uz = ray[:, 2] / np.maximum(rng, 1e-9)
        lever2 = ray[:, 0] ** 2 + ray[:, 1] ** 2
        var_z = (scan.range_noise_std_m ** 2) * uz * uz + base_height_var + tilt_var * lever2
        return self.fuse(pts, var_z, float(scan.t), p_sensor)

    # -- queries ------------------------------------------------------------------
    def dense_index(self, x: float, y: float) -> tuple[int, int] | None:
        """Index ``(a, b)`` into the dense window of the cell holding ``(x, y)``, or None."""
        gi, gj = self.cell_of(x, y)
        i0, j0 = self.origin_index
        a, b = gi - i0, gj - j0
        if 0 <= a < self.n and 0 <= b < self.n:
            return a, b
        return None

    def height_at(self, x: float, y: float) -> float:
        """Fused height of the cell holding ``(x, y)`` [m]; NaN if unknown or outside."""
        ab = self.dense_index(x, y)
        return math.nan if ab is None else float(self.heights[ab])

    def variance_at(self, x: float, y: float) -> float:
        """Variance of the cell holding ``(x, y)`` [m²]; NaN if unknown or outside."""
        ab = self.dense_index(x, y)
        return math.nan if ab is None else float(self.variances[ab])

    def update_times(self) -> np.ndarray:
        """Time of each dense cell's last update [s] (``-inf``: unknown), ``(n, n)``."""
        n = self.n
        i0, j0 = self.origin_index
        gi = (i0 + np.arange(n))[:, None]
        gj = (j0 + np.arange(n))[None, :]
        si, sj = gi % n, gj % n
        own = (self._owner[si, sj, 0] == gi) & (self._owner[si, sj, 1] == gj)
        return np.where(own & np.isfinite(self._var[si, sj]), self._t_update[si, sj], -np.inf)
