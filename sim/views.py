"""Read-only views of the simulator's buffers (run loop, sensors) and its description."""

from __future__ import annotations

from typing import Any

import numpy as np


def readonly_view(x: np.ndarray) -> np.ndarray:
    """A view of ``x`` that cannot be written through (no copy).

    ``as_strided(..., writeable=False)`` makes a view whose flag cannot be set back to
    writeable (``x.view()`` with ``flags.writeable = False`` can be).
    """
    return np.lib.stride_tricks.as_strided(x, writeable=False)


class SimulatorViews:
    """``Simulator``'s copies and read-only views of its contact and drive buffers.

    The views (no copy, they follow the state) are for the run loop and the sensors;
    ``_views`` holds ``(q, v, contact force, contact flags)`` made by
    :func:`readonly_view`, ``_a_last`` the last acceleration; :meth:`describe` is the
    JSON-able description the logs record.
    """

    _views: tuple
    _a_last: np.ndarray
    _tau_applied: np.ndarray
    contact: Any  # the ContactModel (its force and flag arrays)
    rigid: Any  # the RigidContact, or None (penalty contact)

    @property
    def contact_forces(self) -> np.ndarray:
        """Force ON the robot at each foot [N], world frame, ``(4, 3)``, leg order (a copy).

        The forces applied during the last step (evaluated at the state before it).
        """
        return self.contact.force.copy()

    @property
    def contact_flags(self) -> np.ndarray:
        """Whether each foot touched the terrain during the last step (a copy).

        Penalty contact: its sphere penetrated; rigid contact: it carried a normal impulse.
        """
        return self.contact.active_committed.copy()

    @property
    def last_acceleration(self) -> np.ndarray:
        """``dv/dt`` used by the last step (at the state before it), ``(nv,)`` (a copy)."""
        return self._a_last.copy()

    @property
    def applied_torque(self) -> np.ndarray:
        """Joint torques the actuator applied during the last step [N·m], ``(nj,)``."""
        return self._tau_applied.copy()

    @property
    def q_view(self) -> np.ndarray:
        """:attr:`q` as a read-only view of the state buffer (changes with every step)."""
        return self._views[0]

    @property
    def v_view(self) -> np.ndarray:
        """:attr:`v` as a read-only view of the state buffer."""
        return self._views[1]

    @property
    def contact_forces_view(self) -> np.ndarray:
        """:attr:`contact_forces` as a read-only view."""
        return self._views[2]

    @property
    def contact_flags_view(self) -> np.ndarray:
        """:attr:`contact_flags` as a read-only view."""
        return self._views[3]

    @property
    def acceleration_view(self) -> np.ndarray:
        """:attr:`last_acceleration` as a read-only view, without a copy.

        Unlike the state views it does not follow later steps (ABA returns a new array each
        step, kept rather than copied: ~0.35 µs a step); read it again after stepping.
        """
        view = self._a_last.view()
        view.flags.writeable = False
        return view

    def contact_statistics(self) -> dict | None:
        """The rigid contact's solver totals (``sim.rigid.SolverStatistics``); None: penalty."""
        return None if self.rigid is None else self.rigid.statistics.describe()

    def describe(self) -> dict:
        """JSON-able description (for log metadata; rigid contact adds its settings)."""
        out = {
            "robot": self.robot.name,
            "terrain": self.terrain.describe(),
            "surfaces": [
                {"name": s.name, "K": s.K, "B": s.B, "m": s.m, "K_t": s.K_t, "B_t": s.B_t,
                 "mu": s.mu} for s in self.surfaces
            ],
            "physics_dt": self.physics_dt,
            "integrator": self.integrator,
            "actuator": self.actuator.describe(),
            "joint_friction": self.joint_friction.describe() if self._friction else None,
            "seed": self.seed,
            "stability_dt": self.stability_dt,
        }
        if self.rigid is not None:
            out["contact"] = "rigid"
            out["rigid_contact"] = self.rigid.settings.describe()
        return out
