"""``check_reference``: the checks every controller makes on the reference it is given."""

from __future__ import annotations

from typing import Any

import numpy as np

from quadwbc.models import Robot
from quadwbc.trajopt.reference_source import ReferenceSource
from quadwbc.wbc.errors import WBCConfigError


def check_reference(robot: Robot, reference: Any) -> ReferenceSource:
    """``reference`` if it is a ``trajopt.ReferenceSource`` made for ``robot``.

    Checks: not None, the ``ReferenceSource`` protocol (``robot_name, t, contact,
    period, sample(t)``), ``robot_name == robot.name`` and a first sample of
    configuration width ``robot.nq``.

    Raises:
        WBCConfigError: The first check that fails (field ``reference``).
    """
    if reference is None:
        raise WBCConfigError("reference", "a trajopt.Reference is required (got None)")
    if not isinstance(reference, ReferenceSource):
        raise WBCConfigError(
            "reference", f"a {type(reference).__name__} is not a trajopt.ReferenceSource "
            "(robot_name, t, contact, period, sample(t)); pass a trajopt.Reference")
    if reference.robot_name != robot.name:
        raise WBCConfigError("reference",
                             f"made for robot {reference.robot_name!r}, not {robot.name!r}")
    nq = len(reference.sample(float(np.asarray(reference.t)[0])).q)
    if nq != robot.nq:
        raise WBCConfigError("reference", f"has nq = {nq}, {robot.name} has {robot.nq}")
    return reference
