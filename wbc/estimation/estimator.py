"""The estimator seam: the :class:`StateEstimator` protocol and the ground-truth estimator.

A controller asks its estimator for the :class:`models.State` once per tick, from the
:class:`models.SensorReadings` (and, when it has them, the planned stance and the last
joint torques). ``GroundTruthEstimator`` passes the simulator's true state through;
``KinematicKalmanEstimator`` (:mod:`wbc.estimation.kinematic_kf`) estimates it from the
sensors alone. A user's own estimator only has to satisfy the protocol.
"""

from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

import numpy as np

from quadwbc import models
from quadwbc.wbc.errors import MissingGroundTruth
from quadwbc.wbc.estimation.errors import NonFiniteEstimate


@runtime_checkable
class StateEstimator(Protocol):
    """What a controller needs from a state estimator."""

    def reset(self) -> None:
        """Forget everything: the next ``update`` starts from its readings."""

    def update(self, readings: models.SensorReadings, planned_stance: np.ndarray | None = None,
               tau_joints: np.ndarray | None = None) -> models.State:
        """The state at ``readings.t``.

        Args:
            readings: This tick's sensor readings.
            planned_stance: Per foot, the gait schedule's stance in [0, 1] (bool or a
                blended activation), ``(4,)`` in leg order; None if there is no schedule.
            tau_joints: The last commanded (or applied) joint torques [N·m], ``(nj,)``;
                None if unknown.

        Returns:
            ``State(t, q, v)`` in the project's convention (``q = [p_base_world,
            quat xyzw, q_joints]``, ``v = [v_base_in_base, ω_base_in_base, v_joints]``).
        """


def require_finite(state: models.State, source: str) -> models.State:
    """``state`` unchanged if every entry of ``q`` and ``v`` is finite.

    Raises:
        NonFiniteEstimate: Otherwise (naming the first bad entry), so the run stops with
            the reason and keeps its log.
    """
    for name, x in (("q", state.q), ("v", state.v)):
        if not np.all(np.isfinite(x)):
            k = int(np.flatnonzero(~np.isfinite(x))[0])
            raise NonFiniteEstimate(float(state.t), source, f"{name}[{k}] = {x[k]}")
    if not math.isfinite(state.t):
        raise NonFiniteEstimate(float("nan"), source, f"t = {state.t}")
    return state


class GroundTruthEstimator:
    """The simulator's true state (``readings.ground_truth``), passed through unchanged."""

    def reset(self) -> None:
        """Nothing to forget."""

    def update(self, readings: models.SensorReadings, planned_stance: np.ndarray | None = None,
               tau_joints: np.ndarray | None = None) -> models.State:
        """``readings.ground_truth``.

        Raises:
            MissingGroundTruth: The readings carry no ground truth.
        """
        if readings.ground_truth is None:
            raise MissingGroundTruth()
        return readings.ground_truth
