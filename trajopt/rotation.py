"""The numeric rotation about the world z axis.

The symbolic twin (CasADi, for the NLP) is :func:`trajopt.ocp.coordinates.rot_z`.
"""

from __future__ import annotations

import math

import numpy as np


def np_rot_z(angle: float) -> np.ndarray:
    """``Rz(angle) = [[c, −s, 0], [s, c, 0], [0, 0, 1]]``, ``c, s = cos, sin(angle)`` [rad].

    ``math`` trigonometry on a scalar (bit-identical to ``np.cos``/``np.sin`` on a
    scalar float64, which call the same libm).
    """
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
