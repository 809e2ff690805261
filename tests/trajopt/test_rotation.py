"""The one numeric z-rotation: bit-identical to the numpy-trigonometry oracle, equal to
the symbolic twin."""

from __future__ import annotations

import casadi as ca
import numpy as np

from quadwbc.trajopt.ocp.coordinates import rot_z
from quadwbc.trajopt.rotation import np_rot_z


def _oracle(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_np_rot_z_matches_the_oracle_and_the_symbolic_rotation():
    rng = np.random.default_rng(7)
    a_sym = ca.SX.sym("a")
    symbolic = ca.Function("rz", [a_sym], [rot_z(a_sym)])
    for a in rng.uniform(-4 * np.pi, 4 * np.pi, 200):
        R = np_rot_z(a)
        np.testing.assert_array_equal(R, _oracle(a))
        np.testing.assert_array_equal(np_rot_z(float(a)), R)
        np.testing.assert_allclose(R, symbolic(a).full(), rtol=0, atol=1e-15)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
