"""Where a run starts: the robot's standing pose put down on the terrain under its feet.

A blind controller starts from what its feet feel, so the start pose matters on
uneven ground. The nominal stance (or a reference's first configuration) is tilted as
a rigid body onto the plane through the terrain under its four feet — the base pitches
and rolls with the ground, the joint angles stay — and lowered until the lowest foot
sphere touches. On level ground the tilt is the identity and only the height changes.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.kinematics import foot_positions


def place_on_terrain(robot, q: np.ndarray, terrain) -> np.ndarray:
    """``q`` tilted onto the terrain's plane under the feet and resting on it.

    The plane ``z = a + b x + c y`` is the least-squares fit through the terrain heights
    under the four feet; the configuration is rotated about the feet's centroid by the
    rotation taking world ``z`` to the plane's normal, then moved vertically so that
    ``min_i (z_foot,i − r − h(x_i, y_i)) = 0``.

    Args:
        robot: The robot (foot frames and radius).
        q: Configuration ``(nq,)`` (its feet at any height).
        terrain: A ``sim`` terrain (``height(x, y)``).

    Returns:
        The new configuration (a copy).
    """
    q = np.array(q, float)
    p = foot_positions(robot, q)
    h = np.array([float(terrain.height(x, y)) for x, y in p[:, :2]])
    if np.ptp(h) > 1e-9:
        A = np.column_stack([np.ones(4), p[:, 0], p[:, 1]])
        _, b, c = np.linalg.lstsq(A, h, rcond=None)[0]
        n = np.array([-b, -c, 1.0]) / np.sqrt(1.0 + b * b + c * c)
        R_tilt = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), n).matrix()
        centre = p.mean(axis=0)
        R = pin.Quaternion(q[3:7]).matrix()
        q[:3] = centre + R_tilt @ (q[:3] - centre)
        q[3:7] = pin.Quaternion(R_tilt @ R).coeffs()
        p = foot_positions(robot, q)
        h = np.array([float(terrain.height(x, y)) for x, y in p[:, :2]])
    q[2] += float(np.max(h - (p[:, 2] - robot.foot_radius)))
    return q
