"""A payload carried by the simulated robot only: a point mass fixed to the base link.

The simulator is given :func:`with_payload`'s robot while the controllers keep the
original one, so the payload is unknown to them (a model error in mass and centre of
mass, as when a robot carries a load it was not told about).

The payload is a point mass ``m_p`` at ``c_p`` in the base frame: its spatial inertia
``pin.Inertia(m_p, c_p, 0)`` is added to the base link's (the free-flyer joint's body),
``I_base <- I_base + I_p``; the total mass becomes ``M + m_p`` and the centre of mass
``(M com + m_p c_p) / (M + m_p)`` (with ``c_p`` mapped to the world frame).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.sim.errors import InvalidParameter

#: Largest payload, as a multiple of the robot's own mass.
MAX_PAYLOAD_PER_ROBOT_MASS = 3.0
#: Largest payload offset from the base origin [m].
MAX_OFFSET_M = 1.0


@dataclass(frozen=True)
class Payload:
    """A point mass on the base link.

    Attributes:
        mass_kg: Payload mass [kg] (finite, >= 0; at most 3 robot masses, checked by
            :func:`with_payload`).
        offset_in_base_m: Its position in the base frame [m] (3 finite values, each
            within +-1 m).
    """

    mass_kg: float
    offset_in_base_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        m = self.mass_kg
        if isinstance(m, bool) or not isinstance(m, (int, float)) or not math.isfinite(m) \
                or m < 0:
            raise InvalidParameter("Payload.mass_kg", m, "a finite mass >= 0 kg")
        try:
            off = tuple(float(x) for x in self.offset_in_base_m)
        except (TypeError, ValueError):
            off = ()
        if len(off) != 3 or not all(math.isfinite(x) and abs(x) <= MAX_OFFSET_M for x in off):
            raise InvalidParameter("Payload.offset_in_base_m", self.offset_in_base_m,
                                   f"3 finite values (x, y, z) [m] within +-{MAX_OFFSET_M:g} m")
        object.__setattr__(self, "mass_kg", float(m))
        object.__setattr__(self, "offset_in_base_m", off)

    def describe(self) -> dict:
        """JSON-able description."""
        return {"mass_kg": self.mass_kg, "offset_in_base_m": list(self.offset_in_base_m)}


def base_joint_id(model: pin.Model) -> int:
    """The free-flyer root joint (the base link's body)."""
    for j in range(1, model.njoints):
        if model.parents[j] == 0 and model.joints[j].nq == 7:
            return j
    raise InvalidParameter("robot model", model.name, "a model with a free-flyer root joint")


def with_payload(robot: Robot, payload: Payload) -> Robot:
    """A copy of ``robot`` whose base link carries ``payload`` (the original is unchanged).

    The Pinocchio model is copied and the base inertia becomes
    ``I_base + pin.Inertia(m_p, c_p, 0)``; ``mass`` becomes ``M + m_p``. Names, frames,
    limits, the nominal configuration and the geometry are those of ``robot``.

    Raises:
        InvalidParameter: ``payload.mass_kg`` above 3 times the robot mass.
    """
    limit = MAX_PAYLOAD_PER_ROBOT_MASS * robot.mass
    if payload.mass_kg > limit:
        raise InvalidParameter("payload mass [kg]", payload.mass_kg,
                               f"0 .. {limit:.3g} kg (3 x the {robot.name} mass)")
    model = pin.Model(robot.model)
    j = base_joint_id(model)
    point = pin.Inertia(payload.mass_kg, np.array(payload.offset_in_base_m), np.zeros((3, 3)))
    model.inertias[j] = model.inertias[j] + point
    return dataclasses.replace(robot, model=model, mass=robot.mass + payload.mass_kg)
