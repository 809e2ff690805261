"""``ReferenceSource``: what a controller reads of a reference, as structural protocols.

:class:`trajopt.Reference` conforms without naming them; so does any user object with
these attributes (e.g. a reference streamed from a planner). The controllers in ``wbc``
accept a ``ReferenceSource``; a :class:`BufferedReferenceSource` is sampled into one
preallocated buffer per tick (no allocation), any other by ``sample(t)``.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class ReferenceSource(Protocol):
    """A time-indexed reference for one robot.

    Attributes:
        robot_name: Registry name of the robot it was made for.
        t: Knot times [s], ``(N,)`` increasing.
        contact: Feet in stance at each knot, ``(N, 4)`` bool (leg order LF, RF, LH, RH).
        period: Repetition period [s] of the contact pattern beyond ``t[-1]``; 0 if not
            periodic.
    """

    robot_name: str
    t: np.ndarray
    contact: np.ndarray
    period: float

    def sample(self, t: float) -> Any:
        """The reference at time ``t`` [s] (as :class:`trajopt.ReferenceSample`).

        An object with ``q, v, a`` (``(nq,)``, ``(nv,)``, ``(nv,)``, base twist in the
        base frame), ``p_feet, v_feet, a_feet`` and ``f_feet`` (``(4, 3)``, world frame)
        and ``contact`` (``(4,)`` bool).
        """


@runtime_checkable
class BufferedReferenceSource(ReferenceSource, Protocol):
    """A :class:`ReferenceSource` that can sample into a preallocated buffer (fast path)."""

    def new_sample_buffer(self) -> Any:
        """A buffer for :meth:`sample_into` (same attributes as a sample)."""

    def sample_into(self, t: float, out: Any) -> Any:
        """Write the sample at ``t`` [s] into ``out`` and return it."""


@runtime_checkable
class ContactSource(Protocol):
    """Per-foot stance flags and blended activations, updated once per control tick.

    The whole-body controller builds one from its reference's contact table
    (``wbc.ContactBlender``) unless it is given one, e.g. an online gait scheduler that
    changes gait during a run (``trajopt.mpc.PhaseScheduler``).

    Attributes (``(4,)`` arrays in leg order, valid after :meth:`update`):
        stance: Feet in stance (bool).
        activation: Stance activation in [0, 1]: 0 in swing, ramping to 1 after touchdown
            and back to 0 before lift-off.
        swing_progress: Per foot in swing, the elapsed fraction of its swing in [0, 1)
            (0 in stance).
        swing_duration: Per foot in swing, the duration of its current swing [s].
    """

    stance: np.ndarray
    activation: np.ndarray
    swing_progress: np.ndarray
    swing_duration: np.ndarray

    def update(self, t: float) -> None:
        """Set the attributes for time ``t`` [s]."""
