"""The virtual depth sensor: a grid of rays from a frame on the base, cast at the terrain.

The bionic-robot paper's Virtual Sensor Model lists depth cameras next to the encoders,
the IMU and the foot sensors; this one measures the ground ahead as ray end points.

Sensor frame: ``x`` the optical axis, ``y`` left, ``z`` up; mounted at
``p_sensor_in_base`` with ``R_base_sensor = R_y(pitch_down)`` (a positive pitch looks
down). Ray ``(i, j)`` leaves along ``d = (cos e_j cos a_i, cos e_j sin a_i, sin e_j)``
with the azimuths ``a_i`` and elevations ``e_j`` spaced by ``resolution_deg`` over the
fields of view, centred on the axis. With the true base pose ``(p, R)`` the ray starts at
``o = p + R p_sensor_in_base`` along ``R R_base_sensor d``; ``r`` is its exact range to
the ground (``sim.sensors.raycast``). It reads

``r_m = r + n``, ``n ~ N(0, range_noise_std_m^2)``, point ``r_m d`` (sensor frame),

a miss (NaN row, ``hit = False``) when ``r`` is outside ``[min_range_m, max_range_m]`` or
the ray drops out (probability ``dropout_probability``). Defaults: a depth camera of the
RealSense D4xx class looking 45° down from the front of the base: 60° x 50° field of view
at 2.5°, 0.05–2 m, 5 mm range noise, 20 Hz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from quadwbc.models import HeightScan, Robot
from quadwbc.models.kinematics import hip_positions_in_base
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.sensors.raycast import cast_rays
from quadwbc.sim.sensors.sampling import check_nonneg, check_positive, check_rate

#: Most rays one scan may have (a resolution finer than this is refused).
MAX_RAYS = 100_000


@dataclass(frozen=True)
class HeightScanModel:
    """The depth sensor (module docstring).

    Attributes:
        fov_horizontal_deg: Horizontal field of view [deg], in (0, 180].
        fov_vertical_deg: Vertical field of view [deg], in (0, 180].
        resolution_deg: Angular spacing of the rays [deg] (> 0; at most ``MAX_RAYS``).
        min_range_m: Closest range measured [m] (>= 0).
        max_range_m: Farthest range measured [m] (> ``min_range_m``, finite).
        range_noise_std_m: 1-sigma range noise [m] (>= 0).
        dropout_probability: Chance a ray returns nothing, in [0, 1).
        rate_hz: Scan rate [Hz] (> 0); the scan is held in between.
        position_in_base_m: Mounting position in the base frame [m], or None: the front
            of the base (the front hips' x, on the centre line).
        pitch_down_deg: Tilt of the optical axis below the base's x axis [deg], in
            [-90, 90].
    """

    fov_horizontal_deg: float = 60.0
    fov_vertical_deg: float = 50.0
    resolution_deg: float = 2.5
    min_range_m: float = 0.05
    max_range_m: float = 2.0
    range_noise_std_m: float = 0.005
    dropout_probability: float = 0.0
    rate_hz: float = 20.0
    position_in_base_m: tuple[float, float, float] | None = None
    pitch_down_deg: float = 45.0

    def __post_init__(self):
        for name in ("fov_horizontal_deg", "fov_vertical_deg"):
            value = getattr(self, name)
            check_positive(f"HeightScanModel.{name}", value)
            if value > 180.0:
                raise InvalidParameter(f"HeightScanModel.{name}", value, "in (0, 180] deg")
        check_positive("HeightScanModel.resolution_deg", self.resolution_deg)
        if self.n_rays > MAX_RAYS:
            raise InvalidParameter("HeightScanModel.resolution_deg", self.resolution_deg,
                                   f"coarse enough for at most {MAX_RAYS} rays "
                                   f"(this field of view gives {self.n_rays})")
        check_nonneg("HeightScanModel.min_range_m", self.min_range_m)
        check_positive("HeightScanModel.max_range_m", self.max_range_m)
        if self.max_range_m <= self.min_range_m:
            raise InvalidParameter("HeightScanModel.max_range_m", self.max_range_m,
                                   f"> min_range_m = {self.min_range_m} m")
        check_nonneg("HeightScanModel.range_noise_std_m", self.range_noise_std_m)
        p = self.dropout_probability
        if isinstance(p, bool) or not (isinstance(p, (int, float)) and 0.0 <= p < 1.0):
            raise InvalidParameter("HeightScanModel.dropout_probability", p, "in [0, 1)")
        check_rate("HeightScanModel", self.rate_hz, optional=False)
        pos = self.position_in_base_m
        if pos is not None:
            try:
                arr = np.asarray(pos, dtype=float)
            except (TypeError, ValueError):
                arr = np.empty(0)
            if arr.shape != (3,) or not np.all(np.isfinite(arr)):
                raise InvalidParameter("HeightScanModel.position_in_base_m", pos,
                                       "three finite coordinates [m] or None (front of base)")
            object.__setattr__(self, "position_in_base_m", tuple(float(x) for x in arr))
        a = self.pitch_down_deg
        if isinstance(a, bool) or not (isinstance(a, (int, float)) and -90.0 <= a <= 90.0):
            raise InvalidParameter("HeightScanModel.pitch_down_deg", a, "in [-90, 90] deg")

    @property
    def shape(self) -> tuple[int, int]:
        """``(n_vertical, n_horizontal)``: rays per column and per row of the grid."""
        r = self.resolution_deg
        return (int(math.floor(self.fov_vertical_deg / r + 1e-9)) + 1,
                int(math.floor(self.fov_horizontal_deg / r + 1e-9)) + 1)

    @property
    def n_rays(self) -> int:
        """Rays per scan."""
        nv, nh = self.shape
        return nv * nh

    def directions_in_sensor(self) -> np.ndarray:
        """Unit ray directions in the sensor frame ``(N, 3)``, row-major (elevation, azimuth)."""
        nv, nh = self.shape
        r = math.radians(self.resolution_deg)
        a = (np.arange(nh) - 0.5 * (nh - 1)) * r
        e = (np.arange(nv) - 0.5 * (nv - 1)) * r
        ee, aa = np.meshgrid(e, a, indexing="ij")
        d = np.stack([np.cos(ee) * np.cos(aa), np.cos(ee) * np.sin(aa), np.sin(ee)], axis=-1)
        return d.reshape(-1, 3)

    def R_base_sensor(self) -> np.ndarray:
        """``R_y(pitch_down)``: sensor frame to base frame ``(3, 3)``."""
        c, s = math.cos(math.radians(self.pitch_down_deg)), math.sin(
            math.radians(self.pitch_down_deg))
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])

    def mounting(self, robot: Robot) -> np.ndarray:
        """``p_sensor_in_base`` [m]: the given position, or the front hips' x on the centre line."""
        if self.position_in_base_m is not None:
            return np.array(self.position_in_base_m)
        return np.array([float(np.max(hip_positions_in_base(robot)[:, 0])), 0.0, 0.0])


@njit(cache=True, nogil=True)
def _rotation(qx, qy, qz, qw, R):  # pragma: no cover - compiled
    """The rotation matrix of the unit quaternion ``(x, y, z, w)`` into ``R`` ``(3, 3)``."""
    R[0, 0] = 1 - 2 * (qy * qy + qz * qz)
    R[0, 1] = 2 * (qx * qy - qz * qw)
    R[0, 2] = 2 * (qx * qz + qy * qw)
    R[1, 0] = 2 * (qx * qy + qz * qw)
    R[1, 1] = 1 - 2 * (qx * qx + qz * qz)
    R[1, 2] = 2 * (qy * qz - qx * qw)
    R[2, 0] = 2 * (qx * qz - qy * qw)
    R[2, 1] = 2 * (qy * qz + qx * qw)
    R[2, 2] = 1 - 2 * (qx * qx + qy * qy)


def rotation_from_xyzw(quat: np.ndarray) -> np.ndarray:
    """The rotation matrix of the unit quaternion ``(x, y, z, w)`` ``(3, 3)``."""
    R = np.empty((3, 3))
    _rotation(float(quat[0]), float(quat[1]), float(quat[2]), float(quat[3]), R)
    return R


@njit(cache=True, nogil=True)
def rays_in_world(q, p_sensor_in_base, R_base_sensor, d_sensor, o, d_world
                  ):  # pragma: no cover - compiled
    """``o = p + R p_sensor_in_base`` and ``d_world = R R_base_sensor d`` per ray.

    ``(p, R)`` is the base pose ``q[:7]`` (position, quaternion xyzw); ``o`` ``(3,)`` and
    ``d_world`` ``(N, 3)`` are written in place.
    """
    R = np.empty((3, 3))
    _rotation(q[3], q[4], q[5], q[6], R)
    M = np.zeros((3, 3))
    for a in range(3):
        for b in range(3):
            for c in range(3):
                M[a, b] += R[a, c] * R_base_sensor[c, b]
    for a in range(3):
        o[a] = q[a] + R[a, 0] * p_sensor_in_base[0] + R[a, 1] * p_sensor_in_base[1] \
            + R[a, 2] * p_sensor_in_base[2]
    for i in range(d_sensor.shape[0]):
        for a in range(3):
            d_world[i, a] = M[a, 0] * d_sensor[i, 0] + M[a, 1] * d_sensor[i, 1] \
                + M[a, 2] * d_sensor[i, 2]


@njit(cache=True, nogil=True)
def scan_points(r, noise, keep, std, r_min, d_sensor, points, hit):  # pragma: no cover
    """The read-out of the module docstring: ``hit``, and ``points = (r + std n) d`` or NaN.

    ``hit_i = r_min <= r_i < inf`` and ``keep_i`` (not dropped out); ``r`` [m] the exact
    ranges, ``noise`` standard normal draws, ``std`` [m] the range noise.
    """
    for i in range(r.shape[0]):
        ok = keep[i] and r[i] >= r_min and r[i] < math.inf
        hit[i] = ok
        rm = r[i] + std * noise[i] if ok else math.nan
        for a in range(3):
            points[i, a] = rm * d_sensor[i, a]


class HeightScanner:
    """One mounted depth sensor: the fixed rays, and a scan from a base pose.

    Args:
        model: The sensor.
        robot: The robot carrying it (for the default mounting).
    """

    def __init__(self, model: HeightScanModel, robot: Robot):
        self.model = model
        self.d_sensor = model.directions_in_sensor()
        self.R_base_sensor = model.R_base_sensor()
        self.p_sensor_in_base = model.mounting(robot)
        for a in (self.d_sensor, self.R_base_sensor, self.p_sensor_in_base):
            a.flags.writeable = False
        n = len(self.d_sensor)
        self._ranges = np.empty(n)
        self._o = np.empty(3)
        self._d_world = np.empty((n, 3))
        self._keep = np.ones(n, dtype=bool)

    def true_ranges(self, q: np.ndarray, terrain, copy: bool = True) -> np.ndarray:
        """The exact range [m] of every ray from the base pose in ``q`` (``inf``: no ground).

        ``copy=False`` returns the scanner's own buffer (overwritten by the next call).
        """
        rays_in_world(np.ascontiguousarray(q[:7], dtype=float), self.p_sensor_in_base,
                      self.R_base_sensor, self.d_sensor, self._o, self._d_world)
        r = cast_rays(terrain, self._o, self._d_world, self.model.max_range_m,
                      out=self._ranges)
        return r.copy() if copy else r

    def measure(self, t: float, q: np.ndarray, terrain, rng: np.random.Generator
                ) -> HeightScan:
        """The scan at time ``t`` [s] from the true base pose ``q[:7]`` (module docstring)."""
        m = self.model
        r = self.true_ranges(q, terrain, copy=False)
        n = len(r)
        noise = rng.standard_normal(n)
        keep = rng.random(n) >= m.dropout_probability if m.dropout_probability > 0.0 \
            else self._keep
        points = np.empty((n, 3))
        hit = np.empty(n, dtype=bool)
        scan_points(r, noise, keep, float(m.range_noise_std_m), float(m.min_range_m),
                    self.d_sensor, points, hit)
        points.flags.writeable = False
        hit.flags.writeable = False
        return HeightScan(t=float(t), p_points_in_sensor=points, hit=hit,
                          range_noise_std_m=float(m.range_noise_std_m),
                          p_sensor_in_base=self.p_sensor_in_base,
                          R_base_sensor=self.R_base_sensor)


def scan_points_world(scan: HeightScan, q: np.ndarray) -> np.ndarray:
    """The hit points of ``scan`` in the world frame ``(n_hit, 3)`` [m] from the base pose ``q``.

    ``p_world = p + R (R_base_sensor p_sensor + p_sensor_in_base)`` with ``(p, R)`` the
    base pose ``q[:7]`` (the true one for a check, the estimated one on the robot).
    """
    R = rotation_from_xyzw(q[3:7])
    p_base = scan.p_points_in_sensor[scan.hit] @ scan.R_base_sensor.T + scan.p_sensor_in_base
    return p_base @ R.T + np.asarray(q[:3], dtype=float)
