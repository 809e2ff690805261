"""The pyramid is inscribed in the Coulomb cone and touches it at its vertices."""

import math

import numpy as np
import pytest

from quadwbc.wbc.constraints import pyramid_rows


@pytest.mark.parametrize("facets", [4, 8])
def test_pyramid_inside_cone_and_tight_at_vertices(facets):
    mu = 0.7
    G = pyramid_rows(mu, facets)
    rng = np.random.default_rng(1)
    f = rng.uniform(-1, 1, (20000, 3))
    f[:, 2] = rng.uniform(0, 1, 20000)
    inside = np.all(f @ G.T <= 0, axis=1)
    ft = np.linalg.norm(f[:, :2], axis=1)
    assert inside.sum() > 1000
    assert np.all(ft[inside] <= mu * f[inside, 2] + 1e-12)
    # vertices of the polygon lie on the cone
    for k in range(facets):
        a = 2 * math.pi * (k + 0.5) / facets
        v = np.array([mu * math.cos(a), mu * math.sin(a), 1.0])
        assert np.all(G @ v <= 1e-12)
        assert np.isclose(np.linalg.norm(v[:2]), mu * v[2])
        assert np.max(G @ v) > -1e-12  # on a facet boundary


@pytest.mark.parametrize("facets", [4, 8])
def test_pyramid_covers_the_polygon_share_of_the_cone(facets):
    """Share of the cone section inside the pyramid = N sin(2π/N) / (2π)."""
    mu = 0.5
    G = pyramid_rows(mu, facets)
    rng = np.random.default_rng(2)
    r = mu * np.sqrt(rng.uniform(0, 1, 200000))
    a = rng.uniform(0, 2 * math.pi, 200000)
    f = np.stack([r * np.cos(a), r * np.sin(a), np.ones_like(r)], axis=1)
    share = np.mean(np.all(f @ G.T <= 0, axis=1))
    expected = facets * math.sin(2 * math.pi / facets) / (2 * math.pi)
    assert abs(share - expected) < 0.005


def test_rows_follow_per_foot_normals_from_the_tick_context():
    """A 20° slope normal under two feet: their rows are the cone about it, others stay."""
    from quadwbc.wbc.constraints import FrictionPyramid
    from quadwbc.wbc.layout import VariableLayout

    mu, k = 0.6, 4
    layout = VariableLayout(18)
    c = FrictionPyramid(mu, k)
    C = np.zeros((4 * k, layout.n))
    l, u = np.zeros(4 * k), np.zeros(4 * k)
    c.setup(layout, C, l, u)
    a = math.radians(20.0)
    n_slope = np.array([-math.sin(a), 0.0, math.cos(a)])
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    normals[[0, 2]] = n_slope

    class Ctx:
        stance = np.ones(4, bool)

    ctx = Ctx()
    ctx.normals = normals
    c.update(ctx, C, l, u)
    for i in range(4):
        G = C[k * i:k * (i + 1), layout.force(i)]
        np.testing.assert_array_equal(G, pyramid_rows(mu, k, normals[i]))
    # a force along the slope normal with a tangential part of 0.9 μ·cos(π/4) of its
    # normal part (inside the pyramid about the slope) is admissible on foot 0 only
    t = np.cross(n_slope, [0.0, 1.0, 0.0])
    f = n_slope + 0.9 * mu * math.cos(math.pi / k) * t / np.linalg.norm(t)
    x = np.zeros(layout.n)
    x[layout.force(0)] = f
    x[layout.force(1)] = f
    rows = C @ x
    assert np.all(rows[:k] <= 1e-12)
    assert np.any(rows[k:2 * k] > 0)  # about world z the same force leaves the pyramid
