"""``PoseHistory``: the estimated base poses of the last ticks, to place a delayed scan.

A scan taken at ``t_scan`` reaches the controller with the readings of a later tick; its
points belong to the base pose *at* ``t_scan`` (at 0.3 m/s one 50 ms sensor period is
1.5 cm), so the map asks for the recorded pose nearest to ``t_scan``.
"""

from __future__ import annotations

import numpy as np

from quadwbc.trajopt.perception.errors import InvalidPerceptionParameter


class PoseHistory:
    """A ring of the last ``capacity`` ``(t, p_base, R_base)``.

    Args:
        capacity: Poses kept (≥ 1).

    Raises:
        InvalidPerceptionParameter: A capacity below 1.
    """

    def __init__(self, capacity: int = 256):
        if not (isinstance(capacity, int) and capacity >= 1):
            raise InvalidPerceptionParameter("capacity", f"{capacity!r}; expected an integer"
                                             " >= 1")
        self.t = np.full(capacity, -np.inf)
        self.p = np.zeros((capacity, 3))
        self.R = np.tile(np.eye(3), (capacity, 1, 1))
        self._k = 0

    def reset(self) -> None:
        """Forget every pose."""
        self.t[:] = -np.inf
        self._k = 0

    def push(self, t: float, p_base_world: np.ndarray, R_base_world: np.ndarray) -> None:
        """Record the pose at ``t`` [s]."""
        k = self._k % len(self.t)
        self.t[k] = t
        self.p[k] = p_base_world
        self.R[k] = R_base_world
        self._k += 1

    def nearest(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The recorded ``(p_base, R_base)`` nearest in time to ``t``.

        Raises:
            InvalidPerceptionParameter: Nothing recorded yet.
        """
        if self._k == 0:
            raise InvalidPerceptionParameter("t", f"{t!r}: no pose recorded yet")
        k = int(np.argmin(np.abs(self.t - t)))
        return self.p[k], self.R[k]
