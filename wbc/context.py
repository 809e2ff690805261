"""What every task and constraint reads at one tick."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from quadwbc.wbc.layout import VariableLayout
from quadwbc.wbc.robot_state import RobotState


@dataclass
class TickContext:
    """The inputs of one QP build (mutable, reused every tick: no allocation).

    Attributes:
        state: Robot state with Pinocchio terms up to date.
        ref: The reference sample at this tick (``trajopt.ReferenceSample``: ``q, v, a,
            p_feet, v_feet, a_feet, contact, f_feet``).
        stance: Per foot, whether the reference has it in stance, ``(4,)`` bool.
        activation: Per foot, the blended stance activation in [0, 1], ``(4,)``: 0 in
            swing, ramping to 1 over the blend time after touchdown and back to 0
            before lift-off.
        swing_progress: Per foot in swing, the elapsed fraction of its swing, ``(4,)``.
        swing_duration: Per foot in swing, the duration of its swing [s], ``(4,)``.
        layout: The decision-vector layout.
        weight: Robot weight ``m g`` [N], the scale of force residuals.
        t: Time of the tick [s].
        normals: Per-foot unit contact normals in the world, ``(4, 3)``, or None (world
            z): the friction cones are built about them.
    """

    state: RobotState
    layout: VariableLayout
    weight: float
    ref: Any = None
    stance: np.ndarray | None = None
    activation: np.ndarray | None = None
    swing_progress: np.ndarray | None = None
    swing_duration: np.ndarray | None = None
    t: float = 0.0
    normals: np.ndarray | None = None
