"""wbc.kernels.dynamics (the ``[M, −J_fᵀ, −J_cᵀ]`` rows) against numpy at seeded inputs."""

import numpy as np
import pytest

from quadwbc.wbc.kernels import eom_rows, torque_rows


def _inputs(rng, nv, n_c):
    M = rng.normal(size=(nv, nv))
    return M + M.T, rng.normal(size=(12, nv)), rng.normal(size=(n_c, nv)), rng.normal(size=nv)


@pytest.mark.parametrize(("nv", "n_c"), [(18, 0), (26, 8)])
def test_eom_rows_match_numpy(nv, n_c):
    rng = np.random.default_rng(7)
    for rows in (np.arange(6), 6 + np.arange(nv - 6), np.array([3, 9, 11])):
        M, J_f, J_c, h = _inputs(rng, nv, n_c)
        A, rhs = np.zeros((len(rows), nv + 12 + n_c)), np.zeros(len(rows))
        eom_rows(M, J_f, J_c, h, rows, A, rhs)
        np.testing.assert_array_equal(A, np.hstack([M, -J_f.T, -J_c.T])[rows])
        np.testing.assert_array_equal(rhs, -h[rows])


@pytest.mark.parametrize(("nv", "n_c"), [(18, 0), (26, 8)])
def test_torque_rows_match_numpy(nv, n_c):
    rng = np.random.default_rng(8)
    rows = 6 + np.arange(nv - 6)[::2]
    M, J_f, J_c, h = _inputs(rng, nv, n_c)
    tau_max = rng.uniform(1.0, 3.0, len(rows))
    C = np.zeros((len(rows), nv + 12 + n_c))
    l, u = np.zeros(len(rows)), np.zeros(len(rows))
    torque_rows(M, J_f, J_c, h, rows, tau_max, C, l, u)
    np.testing.assert_array_equal(C, np.hstack([M, -J_f.T, -J_c.T])[rows])
    np.testing.assert_array_equal(l, -h[rows] - tau_max)
    np.testing.assert_array_equal(u, -h[rows] + tau_max)
