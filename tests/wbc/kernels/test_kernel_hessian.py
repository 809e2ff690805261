"""wbc.kernels.hessian against ``H = Tᵀ S W T``, ``g = −Tᵀ S W t`` at seeded random inputs."""

import numpy as np

from quadwbc.wbc.kernels import hessian


def test_hessian_matches_numpy():
    rng = np.random.default_rng(9)
    n, m_dense, m_diag = 30, 15, 40
    for _ in range(10):
        T_dense = rng.normal(size=(m_dense, n)) * (rng.uniform(size=(m_dense, n)) < 0.6)
        cols = rng.integers(0, n, m_diag)
        coef = rng.uniform(0.1, 2.0, m_diag)
        T_diag = np.zeros((m_diag, n))
        T_diag[np.arange(m_diag), cols] = coef
        T = np.vstack([T_dense, T_diag])
        t = rng.normal(size=m_dense + m_diag)
        w = rng.uniform(size=m_dense + m_diag) * (rng.uniform(size=m_dense + m_diag) < 0.8)
        s = rng.uniform(0.01, 10.0, m_dense + m_diag)
        H, g = np.full((n, n), np.nan), np.full(n, np.nan)
        hessian(T, t, w, s, m_dense, cols, coef, H, g)
        sw = s * w
        np.testing.assert_allclose(H, T.T @ (sw[:, None] * T), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(g, -T.T @ (sw * t), rtol=1e-12, atol=1e-12)
