"""Ray casts against the terrains: analytic ranges, faces and edges, misses, the oracles.

The heightfield and the generic march are checked against a dense numpy scan of the
ray (first sample with ``z <= h``), written independently of ``sim.sensors.raycast``.
"""

import math

import numpy as np
import pytest

from quadwbc import sim
from quadwbc.sim.sensors import cast_rays
from quadwbc.sim.terrain import Terrain


def unit(*v):
    v = np.array(v, dtype=float)
    return v / np.linalg.norm(v)


def fan(n, seed, down=True):
    """``n`` random unit directions in the lower (or any) half space."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    if down:
        d[:, 2] = -np.abs(d[:, 2])
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def dense_oracle(terrain, o, d, t_max, dt=2e-5):
    """First ``t`` on a fine grid with ``z(t) <= h(x(t), y(t))`` (inf if none)."""
    t = np.arange(0.0, t_max + dt, dt)
    out = np.full(len(d), np.inf)
    for i, di in enumerate(d):
        p = o + t[:, None] * di
        below = np.flatnonzero(p[:, 2] <= terrain.height(p[:, 0], p[:, 1]))
        if below.size:
            out[i] = t[below[0]]
    return out


def test_flat_range_is_height_over_cosine_and_misses_beyond_range():
    theta = np.radians([0.0, 10.0, 30.0, 60.0, 80.0])
    d = np.column_stack([np.sin(theta), np.zeros(5), -np.cos(theta)])
    r = cast_rays(sim.Flat(height=0.1), np.array([0.3, -0.2, 0.6]), d, 10.0)
    np.testing.assert_allclose(r, 0.5 / np.cos(theta), rtol=1e-15)
    short = cast_rays(sim.Flat(height=0.1), np.array([0.3, -0.2, 0.6]), d, 1.0)
    np.testing.assert_array_equal(np.isinf(short), 0.5 / np.cos(theta) > 1.0)
    up = cast_rays(sim.Flat(), np.zeros(3) + [0, 0, 1], np.array([unit(1, 0, 0.1),
                                                                  unit(1, 0, 0)]), 100.0)
    assert np.all(np.isinf(up))


def test_an_origin_in_the_ground_reads_zero():
    r = cast_rays(sim.Flat(height=0.5), np.array([0.0, 0.0, 0.2]), fan(5, 0), 2.0)
    np.testing.assert_array_equal(r, 0.0)


@pytest.mark.parametrize("slope_deg, direction_deg", [(10.0, 0.0), (-20.0, 45.0), (30, 200)])
def test_slope_range_is_the_plane_intersection(slope_deg, direction_deg):
    terrain = sim.Slope(slope_deg, direction_deg, height=0.05)
    o = np.array([0.4, 0.3, 0.8])
    d = fan(200, 1)
    r = cast_rays(terrain, o, d, 50.0)
    n = terrain.normal(0.0, 0.0)
    p0 = np.array([0.0, 0.0, 0.05])
    denom = d @ n
    t = ((p0 - o) @ n) / denom  # the plane through p0 with normal n
    expect = np.where((denom < 0) & (t <= 50.0), t, np.inf)
    hit = np.isfinite(expect)
    assert hit.sum() > 100
    np.testing.assert_array_equal(np.isfinite(r), hit)
    np.testing.assert_allclose(r[hit], expect[hit], rtol=1e-12)


def test_steps_tread_riser_face_and_edge():
    steps = sim.Steps(step_height=0.05, step_length=0.3, x_start=0.5, n_steps=3)
    o = np.array([0.0, 0.0, 0.02])
    # horizontal: the first riser's face at x = 0.5
    assert cast_rays(steps, o, np.array([[1.0, 0.0, 0.0]]), 5.0)[0] == pytest.approx(0.5)
    # down onto the second tread (top at 0.10) from above it
    o2 = np.array([0.9, 0.3, 0.5])
    assert cast_rays(steps, o2, np.array([[0.0, 0.0, -1.0]]), 5.0)[0] == pytest.approx(0.4)
    # exactly at the first edge (0.5, 0.05): range |edge - o|, a hair above: the tread
    o3 = np.array([0.0, 0.0, 0.3])
    edge = np.array([0.5, 0.0, 0.05])
    r = cast_rays(steps, o3, np.array([unit(*(edge - o3))]), 5.0)[0]
    assert r == pytest.approx(np.linalg.norm(edge - o3), rel=1e-12)
    over = unit(*(edge + [1e-4, 0.0, 0.0] - o3))
    r = cast_rays(steps, o3, np.array([over]), 5.0)[0]
    assert o3[2] + r * over[2] == pytest.approx(0.05, abs=1e-12)  # on the first tread
    under = unit(*(edge + [0.0, 0.0, -1e-3] - o3))
    r = cast_rays(steps, o3, np.array([under]), 5.0)[0]
    assert o3[0] + r * under[0] == pytest.approx(0.5, abs=1e-12)  # on the riser's face
    # stairs down: the ray passes over the lower treads' edges
    down = sim.Steps(step_height=-0.05, step_length=0.3, x_start=0.5, n_steps=3)
    d = unit(1.0, 0.0, -0.15)
    r = cast_rays(down, np.array([0.0, 0.0, 0.1]), np.array([d]), 5.0)[0]
    p = np.array([0.0, 0.0, 0.1]) + r * d
    assert p[0] > 1.1 + 0.5  # the bottom tread, past every edge
    assert p[2] == pytest.approx(-0.15, abs=1e-12)


def test_a_solid_and_a_height_function_staircase_cast_the_same():
    o, d = np.array([-0.2, 0.0, 0.4]), fan(300, 2)
    a = cast_rays(sim.Steps(0.04, 0.2, 0.1, 4), o, d, 3.0)
    b = cast_rays(sim.Steps(0.04, 0.2, 0.1, 4, solid=False), o, d, 3.0)
    np.testing.assert_array_equal(a, b)


def test_stones_pit_walls_floors_and_tops():
    st = sim.Stones(x_start=0.5, stone_length=0.12, gap=0.1, depth=0.4, n_stones=3)
    o = np.array([0.55, 0.0, 0.3])  # over the first pit
    r = cast_rays(st, o, np.array([[0.0, 0.0, -1.0], unit(1, 0, -1), unit(-1, 0, -1)]), 5.0)
    assert r[0] == pytest.approx(0.7)  # the pit floor
    # 45 deg forward: x = 0.6 (the stone's face) at z = 0.25 > 0: passes over, onto its top
    assert r[1] == pytest.approx(0.3 * math.sqrt(2))
    # 45 deg back: meets the platform's edge region at x = 0.5, z = 0.25: top of platform
    assert r[2] == pytest.approx(0.3 * math.sqrt(2))
    d = unit(1.0, 0.0, -8.0)  # steep: into the pit, then onto the stone's face x = 0.6
    r = cast_rays(st, o, np.array([d]), 5.0)[0]
    p = o + r * d
    assert p[0] == pytest.approx(0.6, abs=1e-12) and -0.4 < p[2] < 0.0


def test_patches_cast_on_their_base():
    base = sim.Slope(8.0)
    t = sim.terrain.Patches(base, (sim.Patch(0.0, 1.0, -1.0, 1.0),))
    o, d = np.array([0.0, 0.0, 0.5]), fan(50, 3)
    np.testing.assert_array_equal(cast_rays(t, o, d, 4.0), cast_rays(base, o, d, 4.0))


@pytest.mark.parametrize("seed", range(2))
def test_heightfield_matches_a_dense_scan_of_the_ray(seed):
    hf = sim.Heightfield(amplitude=0.05, resolution=0.1, size_x=2.0, size_y=2.0, seed=seed,
                         flat_radius=0.0)
    o = np.array([-0.3, 0.1, 0.4])
    d = fan(60, 10 + seed)
    r = cast_rays(hf, o, d, 1.5)
    ref = dense_oracle(hf, o, d, 1.5)
    assert np.isfinite(r).sum() > 30
    np.testing.assert_array_equal(np.isfinite(r), np.isfinite(ref))
    hit = np.isfinite(r)
    np.testing.assert_allclose(r[hit], ref[hit], atol=3e-5)  # the oracle's step
    p = o + r[hit, None] * d[hit]
    np.testing.assert_allclose(p[:, 2], hf.height(p[:, 0], p[:, 1]), atol=1e-12)


def test_a_planar_heightfield_casts_like_the_plane():
    x = -0.5 * 20 * 0.1 + 0.1 * np.arange(21)
    heights = 0.2 * x[:, None] + 0.0 * x[None, :]  # z = 0.2 x
    hf = sim.Heightfield(resolution=0.1, heights=heights)
    o, d = np.array([0.1, 0.0, 0.5]), fan(100, 4)
    r = cast_rays(hf, o, d, 0.9)
    ref = cast_rays(sim.Slope(math.degrees(math.atan(0.2))), o, d, 0.9)
    np.testing.assert_array_equal(np.isfinite(r), np.isfinite(ref))
    np.testing.assert_allclose(r[np.isfinite(r)], ref[np.isfinite(r)], rtol=1e-12)


class Waves(Terrain):
    """A terrain the ray caster knows nothing about (the generic march)."""

    def height(self, x, y):
        return 0.05 * np.sin(6.0 * np.asarray(x)) * np.cos(4.0 * np.asarray(y))

    def normal(self, x, y):  # pragma: no cover - unused by the ray cast
        raise NotImplementedError


class FlatAgain(Terrain):
    def height(self, x, y):
        return 0.1 + 0.0 * np.asarray(x) + 0.0 * np.asarray(y)


def test_the_generic_march_is_exact_on_a_plane_and_matches_a_dense_scan():
    o, d = np.array([0.0, 0.0, 0.6]), fan(40, 5)
    r = cast_rays(FlatAgain(), o, d, 2.0)
    np.testing.assert_allclose(r, cast_rays(sim.Flat(0.1), o, d, 2.0), rtol=1e-12)
    r = cast_rays(Waves(), o, d, 1.2, march_step=0.005)
    ref = dense_oracle(Waves(), o, d, 1.2)
    np.testing.assert_array_equal(np.isfinite(r), np.isfinite(ref))
    hit = np.isfinite(r)
    assert hit.sum() > 15
    np.testing.assert_allclose(r[hit], ref[hit], atol=3e-5)


def test_a_heightfield_ray_grazing_a_narrow_peak_hits_it_exactly():
    """A peak 2 cm wide at the ray's height: found by the cell walk (a quarter-cell march
    would step over it)."""
    H = np.zeros((11, 11))
    H[5, 5] = 0.1  # the node at the origin; bilinear: h = 0.1 s on the cell before it
    hf = sim.Heightfield(resolution=0.1, heights=H)
    o = np.array([-0.5, 0.0, 0.09])
    r = cast_rays(hf, o, np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]), 2.0)
    np.testing.assert_allclose(r, 0.49, rtol=1e-14)  # z = 0.1 s = 0.09 at x = -0.01
    above = cast_rays(hf, o + [0.0, 0.0, 0.0101], np.array([[1.0, 0.0, 0.0]]), 2.0)
    assert np.isinf(above[0])
    d = np.array([unit(1.0, 0.3, -0.05)])
    o2 = np.array([-0.4, -0.12, 0.1])
    np.testing.assert_allclose(cast_rays(hf, o2, d, 1.0), dense_oracle(hf, o2, d, 1.0),
                               atol=3e-5)
