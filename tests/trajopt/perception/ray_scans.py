"""A test helper: ``models.HeightScan`` objects cast against a terrain's height function.

Rays from the sensor's origin in a fan (``n_rows × n_cols`` directions between the given
pitch and yaw angles, sensor frame x forward), each marched in ``step_m`` steps until it
first passes below ``height(x, y)``, then bisected to 1e-6 m; range noise (seeded) is
added along the ray. The independent reference the map is tested against; and
:func:`exact_map`, a map holding a height function at its cell centres.
"""

from __future__ import annotations

import numpy as np

from quadwbc.models.height_scan import HeightScan
from quadwbc.trajopt.perception import ElevationMap, ElevationMapSettings


def ray_directions(n_rows=24, n_cols=24, pitch_deg=(20.0, 70.0), yaw_deg=(-40.0, 40.0)):
    """Unit ray directions in the sensor frame ``(k, 3)``: pitch down from x, yaw about z."""
    p = np.radians(np.linspace(*pitch_deg, n_rows))[:, None]
    y = np.radians(np.linspace(*yaw_deg, n_cols))[None, :]
    d = np.stack([np.cos(p) * np.cos(y), np.cos(p) * np.sin(y), -np.sin(p) + 0 * y], -1)
    return d.reshape(-1, 3)


def cast_scan(height, t, p_base_world, R_base_world, p_sensor_in_base=(0.15, 0.0, 0.05),
              R_base_sensor=None, noise_std=0.0, rng=None, directions=None, max_range=3.0,
              step_m=0.005) -> HeightScan:
    """The scan a sensor mounted on the base at the given pose sees of ``height(x, y)``."""
    R_bs = np.eye(3) if R_base_sensor is None else np.asarray(R_base_sensor, float)
    p_sb = np.asarray(p_sensor_in_base, float)
    d_s = ray_directions() if directions is None else directions
    R = np.asarray(R_base_world, float)
    o = np.asarray(p_base_world, float) + R @ p_sb
    d_w = d_s @ (R @ R_bs).T
    s = np.arange(1, int(max_range / step_m) + 1) * step_m
    P = o + s[None, :, None] * d_w[:, None, :]
    below = P[..., 2] < height(P[..., 0], P[..., 1])
    hit = below.any(axis=1)
    k = np.argmax(below, axis=1)
    lo = np.where(k > 0, s[np.maximum(k - 1, 0)], 0.0)
    hi = s[k]
    for _ in range(25):
        mid = 0.5 * (lo + hi)
        q = o + mid[:, None] * d_w
        under = q[:, 2] < height(q[:, 0], q[:, 1])
        hi, lo = np.where(under, mid, hi), np.where(under, lo, mid)
    r = 0.5 * (lo + hi)
    if noise_std > 0:
        r = r + rng.normal(0.0, noise_std, r.shape)
    pts = r[:, None] * d_s
    pts[~hit] = np.nan
    return HeightScan(t=float(t), p_points_in_sensor=pts, hit=hit,
                      range_noise_std_m=float(noise_std), p_sensor_in_base=p_sb,
                      R_base_sensor=R_bs)


def rot_y(angle):
    """Rotation about y by ``angle`` [rad] (positive: nose down for a forward x)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def exact_map(height, settings=None) -> ElevationMap:
    """A map holding ``height`` at every cell centre of its window (NaN heights: unknown)."""
    m = ElevationMap(ElevationMapSettings() if settings is None else settings)
    xs, ys = m.cell_centers()
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    Z = np.broadcast_to(height(X, Y), X.shape)
    pts = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    m.fuse(pts, np.full(len(pts), 1e-6), 0.0)
    return m
