"""Link parameter tables in the bionic-robot paper's terms, their validation and URDF generation.

Each link is described by the joint that connects it to its parent: axis ``a``
(unit vector in the parent link frame), offset ``b`` (parent frame origin → joint
frame, in the parent frame), mass ``m``, CoM ``c`` and inertia ``I`` about the CoM,
both in the link frame (the bionic-robot paper's table gives them in the world frame at the
reference pose; the link frame is the same thing for a frame aligned with the
world at q = 0, which is how we build every table).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quadwbc.models.errors import ParameterTableError


@dataclass(frozen=True)
class LinkParams:
    """One row of a parameter table.

    Attributes:
        name: Link name.
        parent: Parent link name.
        a: Joint axis, unit vector in the parent frame.
        b: Joint frame origin in the parent frame [m].
        m: Link mass [kg].
        c: Link CoM in the link frame [m].
        I: Inertia about the CoM in the link frame [kg·m²], 3×3.
        q_min: Lower position limit [rad].
        q_max: Upper position limit [rad].
        v_max: Velocity limit [rad/s].
        tau_max: Torque limit [N·m].
        joint: Joint name (default ``<name>_joint``). Pinocchio orders sibling
            subtrees by joint name, so a table fixes its joint order through it.
    """

    name: str
    parent: str
    a: tuple[float, float, float]
    b: tuple[float, float, float]
    m: float
    c: tuple[float, float, float]
    I: tuple[tuple[float, float, float], ...]
    q_min: float
    q_max: float
    v_max: float
    tau_max: float
    joint: str = ""

    @property
    def joint_name(self) -> str:
        """The joint's name in the URDF."""
        return self.joint or f"{self.name}_joint"


@dataclass(frozen=True)
class BodyParams:
    """The root body (torso): mass, CoM and inertia in its own frame."""

    name: str
    m: float
    c: tuple[float, float, float]
    I: tuple[tuple[float, float, float], ...]


def validate_inertia(link: str, m: float, I) -> None:
    """Check a mass and an inertia matrix about the CoM.

    Conditions: ``m > 0``; ``I`` 3×3, symmetric, positive definite, with principal
    moments obeying the triangle inequality ``I_i <= I_j + I_k``.

    Raises:
        ParameterTableError: naming the link and the field.
    """
    if not np.isfinite(m) or m <= 0:
        raise ParameterTableError(link, "m", f"mass must be positive and finite, got {m}")
    I = np.asarray(I, float)
    if I.shape != (3, 3) or not np.all(np.isfinite(I)):
        raise ParameterTableError(link, "I", "inertia must be a finite 3×3 matrix")
    if not np.allclose(I, I.T, atol=1e-12):
        raise ParameterTableError(link, "I", "inertia must be symmetric")
    eig = np.linalg.eigvalsh(I)
    if eig[0] <= 0:
        raise ParameterTableError(link, "I", f"inertia must be positive definite (eig {eig})")
    if eig[2] > eig[0] + eig[1] + 1e-12 * eig[2]:
        raise ParameterTableError(
            link, "I", f"principal moments {eig} violate the triangle inequality"
        )


def validate(body: BodyParams, links: list[LinkParams]) -> None:
    """Validate a whole table (see :func:`validate_inertia`; unit axes; known parents).

    Raises:
        ParameterTableError: naming the first offending link and field.
    """
    validate_inertia(body.name, body.m, body.I)
    known = {body.name}
    for L in links:
        if L.parent not in known:
            raise ParameterTableError(L.name, "parent", f"unknown parent {L.parent!r}")
        a = np.asarray(L.a, float)
        if a.shape != (3,) or abs(np.linalg.norm(a) - 1.0) > 1e-9:
            raise ParameterTableError(L.name, "a", f"joint axis must be a unit 3-vector, got {L.a}")
        for fname in ("b", "c"):
            v = np.asarray(getattr(L, fname), float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ParameterTableError(L.name, fname, "must be a finite 3-vector [m]")
        validate_inertia(L.name, L.m, L.I)
        if not L.q_min < L.q_max:
            raise ParameterTableError(L.name, "q_min", "q_min must be below q_max")
        if L.tau_max <= 0 or L.v_max <= 0:
            raise ParameterTableError(L.name, "tau_max", "limits must be positive")
        known.add(L.name)


def _vec(v) -> str:
    return " ".join(f"{float(x):.9g}" for x in v)


def _inertial(m, c, I) -> str:
    I = np.asarray(I, float)
    return (
        f'    <inertial>\n      <origin xyz="{_vec(c)}" rpy="0 0 0"/>\n'
        f'      <mass value="{m:.9g}"/>\n'
        f'      <inertia ixx="{I[0, 0]:.9g}" ixy="{I[0, 1]:.9g}" ixz="{I[0, 2]:.9g}" '
        f'iyy="{I[1, 1]:.9g}" iyz="{I[1, 2]:.9g}" izz="{I[2, 2]:.9g}"/>\n    </inertial>\n'
    )


def to_urdf(
    robot_name: str,
    body: BodyParams,
    links: list[LinkParams],
    feet: dict[str, tuple[str, tuple[float, float, float]]],
    visuals: dict[str, str] | None = None,
) -> str:
    """Generate a URDF from a validated table.

    Args:
        robot_name: ``<robot name>``.
        body: The torso.
        links: Rows in parent-before-child order.
        feet: Foot frame name → (parent link, offset in that link [m]); emitted as
            fixed joints to massless links (Pinocchio turns them into frames).
        visuals: Link name → URDF ``<geometry>`` inner XML for a simple visual.
    """
    visuals = visuals or {}

    def visual(name):
        g = visuals.get(name)
        return f"    <visual>\n      <geometry>{g}</geometry>\n    </visual>\n" if g else ""

    out = [f'<?xml version="1.0"?>\n<!-- generated by models/bionic16.py; do not edit -->\n'
           f'<robot name="{robot_name}">\n']
    out.append(f'  <link name="{body.name}">\n{_inertial(body.m, body.c, body.I)}'
               f'{visual(body.name)}  </link>\n')
    for L in links:
        out.append(f'  <link name="{L.name}">\n{_inertial(L.m, L.c, L.I)}{visual(L.name)}'
                   f'  </link>\n')
        out.append(
            f'  <joint name="{L.joint_name}" type="revolute">\n'
            f'    <parent link="{L.parent}"/>\n    <child link="{L.name}"/>\n'
            f'    <origin xyz="{_vec(L.b)}" rpy="0 0 0"/>\n    <axis xyz="{_vec(L.a)}"/>\n'
            f'    <limit lower="{L.q_min:.9g}" upper="{L.q_max:.9g}" effort="{L.tau_max:.9g}" '
            f'velocity="{L.v_max:.9g}"/>\n  </joint>\n'
        )
    for foot, (parent, offset) in feet.items():
        out.append(f'  <link name="{foot}"/>\n')
        out.append(
            f'  <joint name="{foot}_fixed" type="fixed">\n    <parent link="{parent}"/>\n'
            f'    <child link="{foot}"/>\n    <origin xyz="{_vec(offset)}" rpy="0 0 0"/>\n'
            f'  </joint>\n'
        )
    out.append("</robot>\n")
    return "".join(out)
