"""The depth sensor's scan in the meshcat scene: its hit points as a point cloud.

The points are drawn in the world frame from the base pose at the scan
(``sim.sensors.height_scan.scan_points_world``), one meshcat points object at
:data:`SCAN_NODE` replaced at each new scan.
"""

from __future__ import annotations

import numpy as np

from quadwbc.models import HeightScan
from quadwbc.sim.sensors.height_scan import scan_points_world
from quadwbc.sim.viz._meshcat import mg

#: meshcat path of the scan points.
SCAN_NODE = "overlay/height_scan"
#: Point colour (0xRRGGBB) and size [m].
SCAN_COLOR = 0x1F9E89
SCAN_POINT_SIZE = 0.01


def scan_geometry(points_world: np.ndarray) -> mg.PointsGeometry:
    """A meshcat points geometry of ``points_world`` ``(n, 3)`` [m] (one colour)."""
    p = np.asarray(points_world, dtype=np.float32).reshape(-1, 3).T
    return mg.PointsGeometry(p, color=np.tile(np.array([[(SCAN_COLOR >> 16) & 255],
                                                        [(SCAN_COLOR >> 8) & 255],
                                                        [SCAN_COLOR & 255]],
                                                       dtype=np.float32) / 255.0,
                                              (1, p.shape[1])))


def draw_scan(vis, scan: HeightScan, q: np.ndarray) -> int:
    """Replace the scan points under :data:`SCAN_NODE` of ``vis``; returns how many."""
    pts = scan_points_world(scan, q)
    vis[SCAN_NODE].set_object(scan_geometry(pts),
                              mg.PointsMaterial(size=SCAN_POINT_SIZE))
    return len(pts)
