"""What one MPC replan is given: the current state, the reference, contacts and feet."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from quadwbc.trajopt.errors import InvalidMPCInput


@dataclass
class MPCInput:
    """The data of one replan over ``N`` knots (interval ``k`` runs from knot ``k`` to ``k+1``).

    Attributes:
        x0: Current state ``[Θ, p_com_world, ω_world, v_com_world]`` ``(12,)``.
        x_ref: Reference states at knots ``1..N`` ``(N, 12)``.
        contact: ``(N, 4)`` bool, foot ``i`` in stance during interval ``k`` (LF, RF, LH, RH).
        r_feet_world: Foot position minus COM position during interval ``k``
            ``(N, 4, 3)`` [m] (a ``(4, 3)`` array is used for every interval).
        normals_world: Terrain normal under each foot ``(4, 3)`` (normalized here).
        mu: Friction coefficient (> 0).
        yaw_ref: Yaw about which interval ``k`` is linearized ``(N,)`` [rad]; by default
            the reference yaw at the interval's start, ``[x0[2], x_ref[:-1, 2]]``.
    """

    x0: np.ndarray
    x_ref: np.ndarray
    contact: np.ndarray
    r_feet_world: np.ndarray
    normals_world: np.ndarray
    mu: float
    yaw_ref: np.ndarray | None = None

    def __post_init__(self):
        self.x0 = _finite("x0", self.x0, (12,))
        self.x_ref = np.asarray(self.x_ref, dtype=float)
        if self.x_ref.ndim != 2 or self.x_ref.shape[1] != 12 or len(self.x_ref) < 1:
            raise InvalidMPCInput("x_ref", f"shape {self.x_ref.shape}; (N, 12) with N >= 1 "
                                  "is allowed")
        N = len(self.x_ref)
        self.x_ref = _finite("x_ref", self.x_ref, (N, 12))
        contact = np.asarray(self.contact)
        if contact.shape != (N, 4) or contact.dtype != bool:
            raise InvalidMPCInput("contact", f"shape {contact.shape}, dtype {contact.dtype}; "
                                  f"a bool ({N}, 4) array is allowed")
        self.contact = contact
        r = np.asarray(self.r_feet_world, dtype=float)
        if r.shape == (4, 3):
            r = np.broadcast_to(r, (N, 4, 3))
        self.r_feet_world = _finite("r_feet_world", r, (N, 4, 3))
        n = _finite("normals_world", self.normals_world, (4, 3))
        norm = np.linalg.norm(n, axis=1, keepdims=True)
        if (norm < 1e-9).any():
            raise InvalidMPCInput("normals_world", "a zero normal; nonzero vectors are allowed")
        self.normals_world = n / norm
        if not (isinstance(self.mu, numbers.Real) and not isinstance(self.mu, bool)
                and math.isfinite(self.mu) and self.mu > 0):
            raise InvalidMPCInput("mu", f"{self.mu!r}; a finite coefficient > 0 is allowed")
        self.mu = float(self.mu)
        if self.yaw_ref is None:
            self.yaw_ref = np.concatenate([self.x0[2:3], self.x_ref[:-1, 2]])
        else:
            self.yaw_ref = _finite("yaw_ref", self.yaw_ref, (N,))

    @property
    def horizon(self) -> int:
        """``N``, the number of knots after the current one."""
        return len(self.x_ref)


def _finite(name: str, value, shape: tuple[int, ...]) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != shape:
        raise InvalidMPCInput(name, f"shape {arr.shape}; {shape} is allowed")
    if not np.isfinite(arr).all():
        raise InvalidMPCInput(name, "non-finite entries; finite values are allowed")
    return arr
