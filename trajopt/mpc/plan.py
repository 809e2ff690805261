"""What one MPC replan returns: the foot forces and the predicted states."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MPCPlan:
    """The result of :meth:`trajopt.mpc.ConvexMPC.solve`.

    Attributes:
        forces_world: Foot forces on the robot per interval ``(N, 4, 3)`` [N]; swing feet
            exactly zero. ``forces_world[0]`` is the force to apply now.
        states: Predicted states at knots ``0..N`` ``(N+1, 12)`` (``states[0] = x0``).
        solved: The QP solver found an optimum.
        fallback: The QP failed and this is the last plan shifted by one knot (or, with
            no last plan, the weight shared among the stance feet).
        iterations: QP solver iterations (0 when the backend does not say).
        solve_time_s: Wall time of the whole replan [s] (building and solving the QP).
        status: The QP solver's status.
        qp_time_s: Wall time of the QP solver call alone [s].
    """

    forces_world: np.ndarray
    states: np.ndarray
    solved: bool
    fallback: bool
    iterations: int
    solve_time_s: float
    status: str
    qp_time_s: float = 0.0

    def shifted(self) -> tuple[np.ndarray, np.ndarray]:
        """Forces and states moved one knot earlier, the last one repeated."""
        f = np.concatenate([self.forces_world[1:], self.forces_world[-1:]])
        x = np.concatenate([self.states[1:], self.states[-1:]])
        return f, x
