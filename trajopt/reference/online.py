"""``OnlineReference``: a reference written by a planner while the robot runs.

An online planner (``trajopt.mpc``) writes the current targets into :attr:`current`
(a :class:`SampleBuffer`) every control tick; the whole-body controller samples it like
any :class:`trajopt.BufferedReferenceSource`. It has no future: ``sample(t)`` is the
last written sample whatever ``t`` (the planner writes before the controller reads).
"""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.reference.sample import ReferenceSample, SampleBuffer, frozen_sample


class OnlineReference:
    """The targets of the current tick, written by a planner (a ``BufferedReferenceSource``).

    Attributes:
        robot_name: Registry name of the robot.
        t: ``(1,)`` — the time the reference was started at [s].
        contact: ``(1, 4)`` — the stance flags it was started with (the contact schedule
            itself comes from the planner's ``ContactSource``).
        period: 0 (not periodic).
        current: The sample the planner writes (``q, v, a, p_feet, v_feet, a_feet,
            f_feet, tau, contact``; same frames as :class:`trajopt.ReferenceSample`).

    Args:
        robot_name: Registry name of the robot.
        q: Initial configuration ``(nq,)`` (the first sample: at rest, four feet down).
        p_feet_world: Initial foot positions ``(4, 3)`` [m].
        t0: Start time [s].
    """

    period = 0.0

    def __init__(self, robot_name: str, q: np.ndarray, p_feet_world: np.ndarray,
                 t0: float = 0.0):
        q = np.asarray(q, float)
        nq = len(q)
        nv = nq - 1
        self.robot_name = robot_name
        self.t = np.array([float(t0)])
        self.contact = np.ones((1, 4), bool)
        self.current = SampleBuffer(nq, nv)
        self.current.t = float(t0)
        self.current.q[:] = q
        self.current.p_feet[:] = p_feet_world
        self.current.contact[:] = True

    def sample(self, t: float) -> ReferenceSample:
        """A copy of the current sample (stamped ``t`` [s])."""
        c = self.current
        return frozen_sample(float(t), c.flat.copy(), c.contact.copy(), c.nq, c.nv)

    def new_sample_buffer(self) -> SampleBuffer:
        """A buffer for :meth:`sample_into`."""
        return SampleBuffer(self.current.nq, self.current.nv)

    def sample_into(self, t: float, out: SampleBuffer) -> SampleBuffer:
        """Copy the current sample into ``out`` (stamped ``t`` [s]) and return it."""
        out.flat[:] = self.current.flat
        out.contact[:] = self.current.contact
        out.t = float(t)
        return out
