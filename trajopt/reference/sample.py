"""The reference at one instant: :class:`ReferenceSample` and its preallocated buffer."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ReferenceSample:
    """The reference at one instant (same meaning and frames as :class:`Reference`).

    Attributes:
        t: Time [s].
        q: Configuration ``(nq,)``.
        v: Velocity ``(nv,)`` (base part in the base frame).
        a: Acceleration ``(nv,)`` (Pinocchio's ``a``, base part in the base frame).
        p_feet: Foot-centre positions in the world [m], ``(4, 3)``.
        v_feet: Foot velocities in the world [m/s], ``(4, 3)``.
        a_feet: Classical foot accelerations in the world [m/s²], ``(4, 3)``.
        contact: Feet in stance, ``(4,)`` bool.
        f_feet: Ground reaction force on each foot, world frame [N], ``(4, 3)``.
        tau: Joint torques [N·m], ``(nj,)``.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    p_feet: np.ndarray
    v_feet: np.ndarray
    a_feet: np.ndarray
    contact: np.ndarray
    f_feet: np.ndarray
    tau: np.ndarray


def sample_views(flat: np.ndarray, nq: int, nv: int) -> tuple:
    """``q, v, a, p_feet, v_feet, a_feet, f_feet, tau`` as views into ``flat``."""
    o_v = nq
    o_a = o_v + nv
    o_p = o_a + nv
    o_vf, o_af, o_f, o_tau = o_p + 12, o_p + 24, o_p + 36, o_p + 48
    return (flat[:o_v], flat[o_v:o_a], flat[o_a:o_p], flat[o_p:o_vf].reshape(4, 3),
            flat[o_vf:o_af].reshape(4, 3), flat[o_af:o_f].reshape(4, 3),
            flat[o_f:o_tau].reshape(4, 3), flat[o_tau:])


class SampleBuffer:
    """A preallocated, mutable :class:`ReferenceSample` for :meth:`Reference.sample_into`.

    Same attributes, as views into one array that every ``sample_into`` overwrites
    (copy what you keep).

    Args:
        nq: Configuration size.
        nv: Velocity size.
    """

    def __init__(self, nq: int, nv: int):
        self.flat = np.zeros(nq + 2 * nv + 48 + nv - 6)
        self.nq, self.nv = nq, nv
        self.t = 0.0
        (self.q, self.v, self.a, self.p_feet, self.v_feet, self.a_feet, self.f_feet,
         self.tau) = sample_views(self.flat, nq, nv)
        self.contact = np.zeros(4, bool)


def frozen_sample(t: float, flat: np.ndarray, contact: np.ndarray, nq: int, nv: int
                  ) -> ReferenceSample:
    """A :class:`ReferenceSample` whose arrays are views into ``flat`` (not copied)."""
    q, v, a, p_feet, v_feet, a_feet, f_feet, tau = sample_views(flat, nq, nv)
    return ReferenceSample(t=t, q=q, v=v, a=a, p_feet=p_feet, v_feet=v_feet, a_feet=a_feet,
                           contact=contact, f_feet=f_feet, tau=tau)
