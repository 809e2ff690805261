"""``models.load(name) -> Robot``, ``models.available()`` and the URDF + SRDF builder.

Every name is a spec of ``models.registry.SPECS``; a spec's ``builder`` builds it, or
:func:`build` (a URDF with an SRDF standing pose or standing angles, a tree of actuated
joints: the example-robot-data robots and ``bionic16``) when it has none.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pinocchio as pin

from quadwbc.models.description import assemble_robot, build_model
from quadwbc.models.erd import robots_dir
from quadwbc.models.errors import DescriptionFileError, FrameNotFound, ModelError, UnknownRobot
from quadwbc.models.registry import SPECS
from quadwbc.models.robot import Robot
from quadwbc.models.spec import RobotSpec
from quadwbc.models.srdf import read_group_state

#: Largest height difference allowed between the four feet of a standing pose [m].
STANDING_TOLERANCE = 1e-3


def available() -> tuple[str, ...]:
    """Names accepted by :func:`load`, in registry order."""
    return tuple(SPECS)


def load(name: str) -> Robot:
    """Load a robot of the registry.

    The returned ``Robot`` is cached and shared: do not mutate its model; create
    your own ``pin.Data`` with ``robot.new_data()``.

    Args:
        name: One of :func:`available`.

    Raises:
        UnknownRobot: ``name`` is not in the registry (the error lists the names).
        DescriptionFileError: A description file is missing or malformed.
    """
    if name not in SPECS:
        raise UnknownRobot(name, tuple(SPECS))
    return _load_cached(name)


@functools.cache
def _load_cached(name: str) -> Robot:
    spec = SPECS[name]
    return (spec.builder or build)(spec)


def _urdf_path(spec: RobotSpec) -> Path:
    p = Path(spec.urdf)
    return p if p.is_absolute() else robots_dir() / p


def _leg_joints(model: pin.Model, foot_id: int) -> list[int]:
    """Joint ids from the root's child down to the foot's parent joint."""
    chain = []
    j = model.frames[foot_id].parentJoint
    while j > 1:
        chain.append(j)
        j = model.parents[j]
    return chain[::-1]


def _standing_joints(spec: RobotSpec, model: pin.Model, legs: list[list[int]]) -> np.ndarray:
    q = pin.neutral(model)
    if spec.srdf is not None:
        path = Path(spec.srdf)
        path = path if path.is_absolute() else robots_dir() / path
        values = read_group_state(path, spec.srdf_state or "standing")
        for jid in range(2, model.njoints):
            name = model.names[jid]
            if name not in values:
                raise DescriptionFileError(str(path), f"standing pose lacks joint {name!r}")
            q[model.joints[jid].idx_q] = values[name][0]
    else:
        if spec.q_joints_standing is None:
            raise ModelError(f"{spec.name}: neither an SRDF nor standing joint angles")
        for chain, pattern in zip(legs, spec.q_joints_standing):
            for k, jid in enumerate(chain):
                q[model.joints[jid].idx_q] = pattern[k]
    return q


def _place_on_ground(model: pin.Model, q: np.ndarray, foot_ids, radius: float, urdf: Path):
    """Set the base height so the lowest foot sphere touches z = 0."""
    q = q.copy()
    q[:3] = 0.0
    q[3:7] = [0.0, 0.0, 0.0, 1.0]
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    z = np.array([data.oMf[f].translation[2] for f in foot_ids]) - radius
    if z.max() - z.min() > STANDING_TOLERANCE:
        raise DescriptionFileError(
            str(urdf),
            f"standing pose does not put the four feet at one height (spread "
            f"{1e3 * (z.max() - z.min()):.2f} mm > {1e3 * STANDING_TOLERANCE:.0f} mm)",
        )
    q[2] = -z.min()
    return q


def _limits(model, legs, override_values, urdf_values_v):
    out = np.empty(model.nv - 6)
    for chain in legs:
        for k, jid in enumerate(chain):
            i = model.joints[jid].idx_v - 6
            out[i] = urdf_values_v[i] if override_values is None else override_values[k]
    return out


def build(spec: RobotSpec) -> Robot:
    """Build a ``Robot`` from a spec (see :mod:`models.registry`).

    Raises:
        DescriptionFileError: Missing or malformed description files.
        FrameNotFound: A foot frame of the spec is not in the model.
    """
    urdf = _urdf_path(spec)
    model = build_model(urdf)
    frame_names = [f.name for f in model.frames]
    foot_ids = []
    for f in spec.foot_frames:
        if not model.existFrame(f):
            raise FrameNotFound(f, frame_names)
        foot_ids.append(model.getFrameId(f))
    legs = [_leg_joints(model, fid) for fid in foot_ids]
    if sum(len(c) for c in legs) != model.nv - 6:
        raise ModelError(f"{spec.name}: the legs do not cover all {model.nv - 6} joints")
    q_nom = _place_on_ground(model, _standing_joints(spec, model, legs), foot_ids,
                             spec.foot_radius, urdf)

    lo = model.lowerPositionLimit[7:].copy()
    hi = model.upperPositionLimit[7:].copy()
    if spec.position_limits is not None:
        lo = _limits(model, legs, spec.position_limits[0], None)
        hi = _limits(model, legs, spec.position_limits[1], None)
    v_max = _limits(model, legs, spec.velocity.values, model.velocityLimit[6:])
    tau_max = _limits(model, legs, spec.torque.values, model.effortLimit[6:])
    if np.any(q_nom[7:] < lo - 1e-9) or np.any(q_nom[7:] > hi + 1e-9):
        raise ModelError(f"{spec.name}: standing pose violates the joint position limits")

    return assemble_robot(spec, urdf, model, foot_ids, legs, q_nom, lo, hi, v_max, tau_max,
                          np.ones(model.nv - 6, dtype=bool))
