"""The stability bound of the penalty contact under semi-implicit Euler.

A foot of operational-space mass ``m_eff`` on a contact spring-damper ``(K, B)`` obeys
``m_eff x'' + B x' + K x = 0``; semi-implicit Euler is stable for steps below
:func:`stability_bound`. :func:`contact_stability` takes the smallest bound over the
normal and tangential laws of every surface (normal damping evaluated at the static
sinkage under a quarter of the robot weight).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.sim.surface import Surface

#: Fraction of the stability bound above which a SimWarning is issued.
STABILITY_SAFETY = 0.5


class SimWarning(UserWarning):
    """A setting that works but is close to a limit (e.g. physics_dt near the bound)."""


def stability_bound(K: float, B: float, m_eff: float) -> float:
    """Largest stable semi-implicit Euler step [s] for ``m_eff x'' + B x' + K x = 0``.

    With ``w^2 = K / m_eff`` and ``c = B / m_eff``, the step matrix has trace
    ``2 - h^2 w^2 - h c`` and determinant ``1 - h c``; it is stable iff
    ``h < (sqrt(c^2 + 4 w^2) - c) / w^2`` (= ``2 / w`` without damping).
    """
    w2 = K / m_eff
    c = B / m_eff
    if w2 <= 0:
        return 2.0 / c if c > 0 else math.inf
    return (math.sqrt(c * c + 4.0 * w2) - c) / w2


def foot_effective_masses(robot: Robot) -> np.ndarray:
    """Operational-space mass of each foot at ``q_nominal`` along x, y, z: ``(4, 3)`` [kg].

    ``m_eff,d = 1 / (d^T J M^-1 J^T d)`` with ``J`` the foot's linear Jacobian.
    """
    m, d = robot.model, robot.new_data()
    q = robot.q_nominal
    pin.computeJointJacobians(m, d, q)
    pin.framesForwardKinematics(m, d, q)
    Minv = pin.computeMinverse(m, d, q)
    Minv = np.triu(Minv) + np.triu(Minv, 1).T
    out = np.zeros((len(robot.foot_frame_ids), 3))
    for i, f in enumerate(robot.foot_frame_ids):
        J = pin.getFrameJacobian(m, d, f, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3]
        G = J @ Minv @ J.T
        out[i] = 1.0 / np.diag(G)
    return out


def contact_stability(robot: Robot, surfaces: Sequence[Surface], m_eff: np.ndarray
                      ) -> tuple[float, str]:
    """The smallest :func:`stability_bound` over ``surfaces`` [s] and a one-line account."""
    m_n = float(m_eff[:, 2].min())
    m_t = float(m_eff[:, :2].min())
    best, detail = math.inf, ""
    for s in surfaces:
        load = robot.weight / 4.0
        B_n = s.B * (load / s.K) ** s.m if s.m else s.B
        for K, B, m_e, which in ((s.K, B_n, m_n, "normal"), (s.K_t, s.B_t, m_t, "tangential")):
            h = stability_bound(K, B, m_e)
            if h < best:
                best = h
                detail = (f"semi-implicit Euler bound (sqrt(c^2+4w^2)-c)/w^2 with "
                          f"w^2 = K/m_eff, c = B/m_eff; {which} K = {K:.4g} N/m, "
                          f"B = {B:.4g} N·s/m of surface {s.name!r}, foot "
                          f"m_eff = {m_e:.4g} kg")
    return best, detail
