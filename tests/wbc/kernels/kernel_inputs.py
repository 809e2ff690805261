"""Seeded random inputs shared by the kernel oracle tests."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def rotation(rng: np.random.Generator) -> np.ndarray:
    """A random rotation matrix."""
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return pin.Quaternion(q[3], q[0], q[1], q[2]).toRotationMatrix()  # (w, x, y, z)


def quaternion_xyzw(R: np.ndarray) -> np.ndarray:
    """The unit quaternion ``(x, y, z, w)`` of ``R`` (Pinocchio's ``q[3:7]`` order)."""
    return pin.Quaternion(R).coeffs().copy()


def stance(rng: np.random.Generator) -> np.ndarray:
    """Random stance flags ``(4,)``."""
    return rng.uniform(size=4) < 0.5
