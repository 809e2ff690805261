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
