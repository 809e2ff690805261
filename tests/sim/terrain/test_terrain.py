"""Terrains: exact heights and normals, patches' surfaces, names."""

import numpy as np
import pytest

from quadwbc import sim
from quadwbc.sim import Flat, Heightfield, Patch, Patches, Slope, Steps, make_terrain


def _fd_normal(t, x, y, h=1e-6):
    hx = (t.height(x + h, y) - t.height(x - h, y)) / (2 * h)
    hy = (t.height(x, y + h) - t.height(x, y - h)) / (2 * h)
    n = np.array([-hx, -hy, 1.0])
    return n / np.linalg.norm(n)


def test_flat_and_slope_are_exact():
    f = Flat(0.1)
    assert f.height(3.0, -2.0) == 0.1
    np.testing.assert_array_equal(f.normal(np.zeros(5), np.zeros(5)), np.tile([0, 0, 1.0], (5, 1)))
    s = Slope(15.0, direction_deg=30.0, height=0.2)
    th, a = np.radians(15.0), np.radians(30.0)
    x, y = 1.3, -0.7
    assert s.height(x, y) == pytest.approx(0.2 + np.tan(th) * (x * np.cos(a) + y * np.sin(a)))
    n = s.normal(x, y)
    np.testing.assert_allclose(n, [-np.sin(th) * np.cos(a), -np.sin(th) * np.sin(a),
                                   np.cos(th)], atol=1e-15)
    np.testing.assert_allclose(n, _fd_normal(s, x, y), atol=1e-8)
    h, nn = np.zeros(4), np.zeros((4, 3))
    xy = np.array([[0, 0], [1, 0], [0, 1], [x, y]], dtype=float)
    s.query(xy, h, nn)
    np.testing.assert_allclose(h, s.height(xy[:, 0], xy[:, 1]))


def test_steps_heights():
    st = Steps(step_height=0.05, step_length=0.3, x_start=0.5, n_steps=3)
    xs = np.array([0.0, 0.49, 0.5, 0.79, 0.81, 1.11, 1.5, 5.0])
    np.testing.assert_allclose(st.height(xs, 0 * xs), [0, 0, 0.05, 0.05, 0.1, 0.15, 0.15, 0.15])
    down = Steps(step_height=-0.05, x_start=0.0, n_steps=2)
    assert down.height(1.0, 0.0) == pytest.approx(-0.1)


def test_heightfield_is_seeded_bilinear_with_exact_normals():
    a, b = Heightfield(amplitude=0.03, resolution=0.1, seed=4), Heightfield(amplitude=0.03,
                                                                            resolution=0.1,
                                                                            seed=4)
    np.testing.assert_array_equal(a.heights, b.heights)
    assert not np.array_equal(a.heights, Heightfield(amplitude=0.03, seed=5).heights)
    # grid nodes reproduce the samples, flat start area
    i, j = 40, 12
    x, y = a.x0 + i * a.resolution, a.y0 + j * a.resolution
    assert a.height(x, y) == pytest.approx(a.heights[i, j], abs=1e-15)
    assert a.height(0.0, 0.0) == 0.0
    assert np.abs(a.heights).max() <= 0.03 and np.abs(a.heights).max() > 0.02
    # inside a cell: the analytic normal of the bilinear patch = finite differences
    rng = np.random.default_rng(0)
    for x, y in rng.uniform(-2.5, 2.5, size=(20, 2)):
        np.testing.assert_allclose(a.normal(x, y), _fd_normal(a, x, y), atol=1e-6)
    # bilinear along a cell edge is linear
    x0 = a.x0 + 10 * a.resolution
    y0 = a.y0 + 3 * a.resolution
    mid = a.height(x0 + 0.5 * a.resolution, y0)
    assert mid == pytest.approx(0.5 * (a.heights[10, 3] + a.heights[11, 3]))


def test_patches_carry_their_surface(solo):
    ice = sim.Surface.named("ice", solo)
    t = Patches(Flat(), (Patch(0.5, 1.5, -1, 1, ice), Patch(2.0, 3.0, -1, 1, "soft")))
    assert t.surface_at(1.0, 0.0) is ice
    assert t.surface_at(2.5, 0.0) == "soft"
    assert t.surface_at(0.0, 0.0) is None
    np.testing.assert_array_equal(t.surface_index(np.array([0.0, 1.0, 2.5]), np.zeros(3)),
                                  [0, 1, 2])
    s = sim.Simulator(solo, terrain=t, surface="hard")
    assert [x.name for x in s.surfaces] == ["hard", "ice", "soft"]
    assert s.surfaces[1].mu == 0.05


def test_ice_patch_changes_friction_under_the_feet(solo):
    """A foot sliding at 0.5 m/s: full Coulomb force on hard ground, ~1/16 of it on ice."""
    from quadwbc.sim.contact import ContactModel

    t = make_terrain("ice_patch", x_min=0.5, x_max=1.5)
    surfaces = (sim.Surface.named("hard", solo), sim.Surface.named("ice", solo))
    c = ContactModel(4, 0.02, surfaces, 5e-4)
    P = np.array([[0.0, 0, 0.019], [1.0, 0, 0.019], [0.2, 0, 0.019], [1.2, 0, 0.019]])
    c.geometry(P, t)
    V = np.tile([0.5, 0.0, 0.0], (4, 1))
    F = c.forces(V, commit=True)
    ratio = F[:, 0] / F[:, 2]
    np.testing.assert_allclose(ratio, [-0.8, -0.05, -0.8, -0.05])


def test_make_terrain_builds_every_name():
    for name in sim.TERRAIN_NAMES:
        t = make_terrain(name)
        assert np.isfinite(t.height(0.3, 0.2))
        assert t.describe()["kind"] in ("flat", "slope", "steps", "heightfield", "patches",
                                        "stones")


@pytest.mark.parametrize("terrain", [Slope(10.0), Steps(step_height=0.03, x_start=0.1),
                                     Heightfield(amplitude=0.02, seed=1)])
def test_robot_stands_on_each_terrain(solo, terrain):
    from sim_helpers import pd_hold

    s = sim.Simulator(solo, terrain=terrain)
    cmd = pd_hold(solo, 5.0, 0.1)
    fz = []
    for k in range(1200):
        s.step(cmd)
        if k > 600:
            fz.append(s.contact_forces.sum(axis=0))
    # the contact forces carry the weight (vertical) and hold it (horizontal ~ 0 on average)
    mean = np.mean(fz, axis=0)
    assert abs(mean[2] - solo.mass * 9.81) < 0.03 * solo.mass * 9.81


def test_terrain_names_come_from_the_registry():
    from quadwbc.sim.terrain import registry

    assert sim.TERRAIN_NAMES == registry.terrain_names()
    assert sim.TERRAIN_NAMES == ("flat", "slope", "steps", "stairs", "heightfield", "rough",
                                 "ice_patch", "friction_patch", "stones")


def test_a_terrain_registers_itself():
    from quadwbc.sim.terrain import registry

    @registry.register_terrain("test_wedge")
    class Wedge(Flat):
        pass

    try:
        assert isinstance(make_terrain("test_wedge", height=0.1), Wedge)
        assert "test_wedge" in registry.terrain_names()
        # the registered name is its kind: the log records it and the viewer rebuilds it
        assert Wedge.kind == "test_wedge" and Flat.kind == "flat"
        assert make_terrain("test_wedge", height=0.1).describe()["kind"] == "test_wedge"
        with pytest.raises(sim.InvalidParameter, match="test_wedge"):
            registry.register_terrain("test_wedge")(Slope)
        with pytest.raises(sim.InvalidParameter, match="its first registered name 'test_cone'"):

            @registry.register_terrain("test_cone")
            class Cone(Flat):
                kind = "cone"
    finally:
        registry._FACTORIES.pop("test_wedge")
