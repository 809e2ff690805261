"""wbc.kernels.contact against numpy twins at seeded random inputs."""

import numpy as np
import pytest
from kernel_inputs import stance

from quadwbc.wbc.kernels import contact_rows, facet_bounds, normal_bounds


@pytest.mark.parametrize("swing_forces_zero", [False, True])
def test_contact_rows_match_numpy(swing_forces_zero):
    rng = np.random.default_rng(5)
    nv, n = 18, 30
    for _ in range(20):
        st = stance(rng)
        J, dJv = rng.normal(size=(12, nv)), rng.normal(size=(4, 3))
        A0 = rng.normal(size=(12, n))
        A, b = A0.copy(), np.full(12, np.nan)
        contact_rows(J, dJv, st, nv, swing_forces_zero, A, b)
        rows_st = np.repeat(st, 3)
        A_np = A0.copy()
        A_np[:, :nv] = np.where(rows_st[:, None], J, 0.0)
        if swing_forces_zero:
            A_np[np.arange(12), nv + np.arange(12)] = np.where(rows_st, 0.0, 1.0)
        np.testing.assert_array_equal(A, A_np)
        np.testing.assert_array_equal(b, np.where(rows_st, -dJv.ravel(), 0.0))


@pytest.mark.parametrize("free", [False, True])
def test_normal_and_facet_bounds_match_numpy(free):
    rng = np.random.default_rng(6)
    for facets in (4, 8):
        for _ in range(10):
            st = stance(rng)
            act = rng.uniform(size=4) * st
            l, u = np.zeros(4), np.zeros(4)
            normal_bounds(act, st, 1.5, 300.0, free, l, u)
            none = free & ~st
            np.testing.assert_array_equal(l, np.where(none, -1e20, act * 1.5))
            np.testing.assert_array_equal(u, np.where(none, 1e20, act * 300.0))
            uf = np.full(4 * facets, np.nan)
            facet_bounds(st, facets, free, uf)
            np.testing.assert_array_equal(uf, np.repeat(np.where(none, 1e20, 0.0), facets))
