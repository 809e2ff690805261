"""The depth sensor's points in meshcat: their world positions and the live view's redraws."""

from __future__ import annotations

import numpy as np
import pytest

from quadwbc import models, sim
from quadwbc.sim.sensors import SensorSuite
from quadwbc.sim.viz.live import LiveViewController
from quadwbc.sim.viz.scan import SCAN_NODE, SCAN_POINT_SIZE, draw_scan, scan_geometry


class _Node:
    def __init__(self, log, path):
        self.log, self.path = log, path

    def set_object(self, geometry, material=None):
        self.log.append((self.path, geometry, material))


class _Vis:
    """What draw_scan uses of a meshcat Visualizer: ``vis[path].set_object``."""

    def __init__(self):
        self.log = []

    def __getitem__(self, path):
        return _Node(self.log, path)


class _Viewer:
    def __init__(self):
        self.vis = _Vis()

    def update(self, t, q, **overlays):
        return False


@pytest.fixture(scope="module")
def solo():
    return models.load("solo12")


def test_the_points_are_drawn_where_the_rays_hit_the_ground(solo):
    s = sim.Simulator(solo, terrain=sim.Stones(x_start=0.3))
    suite = SensorSuite(solo, height_scan=sim.HeightScanModel(range_noise_std_m=0.0))
    scan = suite.read(s).height_scan
    vis = _Vis()
    n = draw_scan(vis, scan, np.asarray(s.state.q))
    assert n == scan.hit.sum() > 0
    path, geometry, material = vis.log[0]
    assert path == SCAN_NODE and material.size == SCAN_POINT_SIZE
    p = geometry.position.T.astype(float)  # float32 in the scene
    phi = np.array([s.terrain.signed_distance(pi)[0] for pi in p])
    np.testing.assert_allclose(phi, 0.0, atol=1e-6)
    assert geometry.color.shape == geometry.position.shape
    assert scan_geometry(np.zeros((0, 3))).position.shape == (3, 0)


def test_the_live_view_redraws_only_a_new_scan(solo):
    class Still:
        def reset(self):
            pass

        def __call__(self, t, readings):
            return models.Command(tau=np.zeros(solo.nj))

    s = sim.Simulator(solo)
    viewer = _Viewer()
    ctrl = LiveViewController(Still(), s, viewer)
    suite = SensorSuite(solo, height_scan=sim.HeightScanModel(rate_hz=100.0))
    sim.run(s, ctrl, 0.05, 1e-3, sensors=suite, progress=False)
    assert ctrl.scans_drawn == 5  # 50 ms at 100 Hz
    assert len(viewer.vis.log) == 5 and {p for p, *_ in viewer.vis.log} == {SCAN_NODE}
    blind = LiveViewController(Still(), s, _Viewer())
    sim.run(s, blind, 0.01, 1e-3, progress=False)
    assert blind.scans_drawn == 0


def test_a_scan_goes_to_a_real_meshcat_scene(solo):
    from quadwbc.sim.viz import Viewer

    s = sim.Simulator(solo, terrain=sim.Stones(x_start=0.3))
    scan = SensorSuite(solo, height_scan=sim.HeightScanModel()).read(s).height_scan
    with Viewer.live(solo) as v:
        # serialised and sent to the server without error
        assert draw_scan(v.vis, scan, np.asarray(s.state.q)) == scan.hit.sum()


def test_the_stones_are_drawn_with_their_pits_and_walls():
    from quadwbc.sim.viz.terrain import terrain_items

    st = sim.Stones(x_start=0.5, stone_length=0.12, gap=0.1, depth=0.4, n_stones=3)
    (item,) = terrain_items(st, "hard", extent=(0.0, 2.0, -0.5, 0.5))
    z = np.unique(np.round(item.geometry.vertices[:, 2], 9))
    np.testing.assert_allclose(z, [-0.4, 0.0])  # tops and pit floors, joined by walls
