"""URDF → Pinocchio: the free-flyer model and its collision and visual geometry.

Used by every builder of the registry (the example-robot-data robots in
``models.loader`` and the generated robots ``bionic16`` / ``fivebar12``).
"""

from __future__ import annotations

from pathlib import Path

import pinocchio as pin

from quadwbc.models.erd import package_dirs
from quadwbc.models.errors import DescriptionFileError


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
