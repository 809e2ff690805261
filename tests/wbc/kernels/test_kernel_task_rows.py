"""wbc.kernels.posture and wbc.kernels.force against numpy twins at seeded random inputs."""

import numpy as np

from quadwbc.wbc.kernels import force_rows, posture_rows


def test_posture_rows_match_numpy():
    rng = np.random.default_rng(3)
    for nj in (12, 20):
        for _ in range(10):
            q, q_ref = rng.normal(size=7 + nj), rng.normal(size=7 + nj)
            v, v_ref, a_ref = (rng.normal(size=6 + nj) for _ in range(3))
            b = np.zeros(nj)
            err = posture_rows(q, v, q_ref, v_ref, a_ref, 50.0, 14.0, b)
            e = q_ref[7:] - q[7:]
            np.testing.assert_allclose(b, a_ref[6:] + 50.0 * e + 14.0 * (v_ref[6:] - v[6:]),
                                       rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(err, np.linalg.norm(e), rtol=1e-12)


def test_force_rows_match_numpy():
    rng = np.random.default_rng(4)
    for _ in range(10):
        f_ref = rng.normal(0.0, 20.0, (4, 3))
        activation = rng.uniform(size=4)
        b, w = np.zeros(12), np.zeros(12)
        force_rows(f_ref, activation, 24.5, b, w)
        np.testing.assert_allclose(b, f_ref.ravel() / 24.5, rtol=1e-15)
        np.testing.assert_allclose(w, np.repeat(activation, 3), rtol=1e-15)
