"""Validation of the command a controller hands to the simulator.

A command is joint torques ``(nj,)`` or a ``models.Command`` (feed-forward torque plus a
joint PD ``tau = tau_ff + kp (q_des - q) + kd (v_des - v)``, evaluated at physics rate by
the actuator). :func:`normalise_command` checks shapes and finiteness once and returns the
tuple ``(tau_ff, q_des, v_des, kp, kd)`` the actuator and the fused evaluation read, as
copies (a caller changing its arrays afterwards changes nothing the simulator holds).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from quadwbc.models import Command
from quadwbc.sim.errors import InvalidCommand

_PARTS = ("tau", "q_des", "v_des", "kp", "kd")


@njit(cache=True, nogil=True)
def all_finite(x: np.ndarray) -> bool:  # pragma: no cover - compiled
    """Whether every entry of the 1-D float array ``x`` is finite."""
    for value in x:
        if not math.isfinite(value):
            return False
    return True


def normalise_command(cmd, nj: int, robot_name: str, copy: bool = True) -> tuple:
    """``(tau_ff, q_des, v_des, kp, kd)``, each ``(nj,)`` floats or None (absent: 0).

    A scalar part of a ``Command`` is broadcast to every joint. ``copy`` False: a part that
    is already a float array of shape ``(nj,)`` is returned as it is (for a caller that
    copies the parts itself, e.g. into the simulator's held command).

    Raises:
        InvalidCommand: A wrong length, non-finite entries, or ``kp`` without ``q_des``.
    """
    if isinstance(cmd, Command):
        parts = []
        for name in _PARTS:
            x = getattr(cmd, name)
            if x is None:
                parts.append(None)
                continue
            # a copy: later changes by the caller do not leak in
            x = np.array(x, dtype=float) if copy else np.asarray(x, dtype=float)
            if x.shape != (nj,):
                if x.ndim != 0:
                    raise InvalidCommand(f"Command.{name} has shape {x.shape}; {robot_name} "
                                         f"needs ({nj},), one value per joint")
                x = np.full(nj, float(x))
            if not all_finite(x):
                raise InvalidCommand(f"Command.{name} has non-finite entries (NaN/Inf)")
            parts.append(x)
        if parts[3] is not None and parts[1] is None:
            raise InvalidCommand("Command.kp given without q_des")
        return tuple(parts)
    tau = np.array(cmd, dtype=float) if copy else np.asarray(cmd, dtype=float)
    if tau.shape != (nj,):
        raise InvalidCommand(f"tau has shape {tau.shape}; {robot_name} needs ({nj},), "
                             f"one torque per joint (or a models.Command)")
    if not all_finite(tau):
        raise InvalidCommand("tau has non-finite entries (NaN/Inf)")
    return tau, None, None, None, None
