"""URDF → Pinocchio: the free-flyer model, its geometry, and the ``Robot`` built on them.

Used by every builder of the registry (the example-robot-data robots in
``models.loader`` and the generated robots ``bionic16`` / ``fivebar12``).
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pinocchio as pin

from quadwbc.models.erd import package_dirs
from quadwbc.models.errors import DescriptionFileError
from quadwbc.models.robot import LimitSources, LoopClosure, Robot
from quadwbc.models.spec import RobotSpec


def build_model(urdf: Path) -> pin.Model:
    """Parse a URDF into a model with a free-flyer root joint (no geometry).

    Raises:
        DescriptionFileError: The file is missing or Pinocchio cannot parse it.
    """
    if not urdf.is_file():
        raise DescriptionFileError(str(urdf), "URDF file not found")
    try:
        model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    except (RuntimeError, ValueError) as exc:
        raise DescriptionFileError(str(urdf), f"malformed URDF: {exc}") from exc
    if model.njoints < 2 or model.joints[1].shortname() != "JointModelFreeFlyer":
        raise DescriptionFileError(str(urdf), "no floating base could be attached")
    return model


def build_geometry(urdf: Path, model: pin.Model) -> tuple[pin.GeometryModel, pin.GeometryModel]:
    """Collision and visual geometry of ``model`` from its URDF.

    Mesh URIs (``package://example-robot-data/...``) resolve through the installed
    example-robot-data.

    Raises:
        DescriptionFileError: Pinocchio cannot read the geometry.
    """
    try:
        return tuple(  # type: ignore[return-value]
            pin.buildGeomFromUrdf(model, str(urdf), kind, package_dirs=package_dirs())
            for kind in (pin.GeometryType.COLLISION, pin.GeometryType.VISUAL)
        )
    except (RuntimeError, ValueError) as exc:
        raise DescriptionFileError(str(urdf), f"cannot load geometry: {exc}") from exc


def build_models(urdf: Path) -> tuple[pin.Model, pin.GeometryModel, pin.GeometryModel]:
    """Model, collision and visual geometry at once (see :func:`build_model`)."""
    model = build_model(urdf)
    return (model, *build_geometry(urdf, model))


def assemble_robot(spec: RobotSpec, urdf: Path, model: pin.Model, foot_ids, legs,
                   q_nominal: np.ndarray, q_min: np.ndarray, q_max: np.ndarray,
                   v_max: np.ndarray, tau_max: np.ndarray, actuated: np.ndarray,
                   loop_closures: tuple[LoopClosure, ...] = ()) -> Robot:
    """The ``Robot`` of a spec whose ``model`` was built from ``urdf``.

    The mass is the sum of the model's link masses; the geometry is loaded on first use.

    Args:
        spec: The registry spec (name, feet, limit sources, origin).
        urdf: The URDF the model was built from.
        model: The free-flyer model.
        foot_ids: The foot frame ids, LF, RF, LH, RH.
        legs: Per leg its joint ids, hip to foot.
        q_nominal: Standing configuration (nq,).
        q_min: Lower joint position limits (nv - 6,) [rad].
        q_max: Upper joint position limits (nv - 6,) [rad].
        v_max: Joint velocity limits (nv - 6,) [rad/s].
        tau_max: Joint torque limits (nv - 6,) [N·m] (0 for passive joints).
        actuated: Per joint, whether it carries a motor.
        loop_closures: The closed chains (empty for trees).
    """
    return Robot(
        name=spec.name,
        model=model,
        geometry=functools.partial(build_geometry, urdf, model),
        foot_frames=tuple(spec.foot_frames),  # type: ignore[arg-type]
        foot_frame_ids=tuple(int(i) for i in foot_ids),  # type: ignore[arg-type]
        foot_radius=float(spec.foot_radius),
        leg_joint_names=tuple(tuple(model.names[j] for j in c) for c in legs),
        leg_v_indices=tuple(tuple(int(model.joints[j].idx_v) for j in c) for c in legs),
        q_nominal=q_nominal,
        mass=float(sum(i.mass for i in model.inertias)),
        q_min=q_min,
        q_max=q_max,
        v_max=v_max,
        tau_max=tau_max,
        limit_sources=LimitSources(position=spec.position_source,
                                   velocity=spec.velocity.source, torque=spec.torque.source),
        source=f"{spec.origin}: {urdf}",
        loop_closures=loop_closures,
        actuated=actuated,
    )
