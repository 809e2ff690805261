"""The single rigid body of the convex MPC, from the robot's Pinocchio model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from quadwbc.models.robot import Robot
from quadwbc.trajopt.errors import InvalidMPCInput


@dataclass(frozen=True)
class RigidBodyModel:
    """Mass, inertia and centre of mass of the robot locked in one pose.

    Attributes:
        mass_kg: Total mass ``m`` [kg].
        inertia_com_in_base: Composite rigid-body inertia about the centre of mass,
            axes of the base frame, ``(3, 3)`` [kg·m²].
        com_in_base: Centre of mass in the base frame, ``(3,)`` [m].
    """

    mass_kg: float
    inertia_com_in_base: np.ndarray
    com_in_base: np.ndarray

    def __post_init__(self):
        inertia = np.array(self.inertia_com_in_base, dtype=float)
        com = np.array(self.com_in_base, dtype=float).reshape(-1)
        if not (np.isfinite(self.mass_kg) and self.mass_kg > 0):
            raise InvalidMPCInput("mass_kg", f"{self.mass_kg!r}; a finite mass > 0 is allowed")
        if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)) \
                or not np.allclose(inertia, inertia.T) or np.linalg.eigvalsh(inertia)[0] <= 0:
            raise InvalidMPCInput("inertia_com_in_base",
                                  "a finite symmetric positive-definite (3, 3) matrix is allowed")
        if com.shape != (3,) or not np.all(np.isfinite(com)):
            raise InvalidMPCInput("com_in_base", "a finite (3,) vector is allowed")
        inertia.setflags(write=False)
        com.setflags(write=False)
        object.__setattr__(self, "mass_kg", float(self.mass_kg))
        object.__setattr__(self, "inertia_com_in_base", inertia)
        object.__setattr__(self, "com_in_base", com)


def rigid_body_model(robot: Robot, q: np.ndarray | None = None) -> RigidBodyModel:
    """The composite rigid body of ``robot`` locked at configuration ``q``.

    ``pin.ccrba`` gives the centroidal composite inertia ``I_G`` (about the centre of
    mass ``c``, world axes); with the base rotation ``R`` and position ``p_b``:
    ``I_body = Rᵀ I_G R`` and ``c_base = Rᵀ (c − p_b)``.

    Args:
        robot: The robot.
        q: Configuration ``(nq,)``; ``robot.q_nominal`` (the standing pose) by default.

    Returns:
        The rigid body (mass = the model's total mass).

    Raises:
        InvalidMPCInput: ``q`` has the wrong size or is not finite.
    """
    q = robot.q_nominal if q is None else np.asarray(q, dtype=float)
    if q.shape != (robot.nq,) or not np.all(np.isfinite(q)):
        raise InvalidMPCInput("q", f"shape {q.shape}; a finite ({robot.nq},) configuration "
                              "is allowed")
    data = robot.new_data()
    pin.ccrba(robot.model, data, q, np.zeros(robot.nv))
    R = pin.Quaternion(q[3:7]).normalized().toRotationMatrix()
    inertia_world = data.Ig.inertia
    return RigidBodyModel(
        mass_kg=float(data.Ig.mass),
        inertia_com_in_base=R.T @ inertia_world @ R,
        com_in_base=R.T @ (np.array(data.com[0]) - q[:3]),
    )
