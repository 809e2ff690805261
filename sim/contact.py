"""Penalty contact between the foot spheres and the terrain (seed 001, eqs. 7-8).

For each foot ``i`` with sphere centre ``p_i`` and radius ``r``, terrain height ``h`` and
unit normal ``n`` at ``(p_x, p_y)``:

* penetration ``delta = r - (p_z - h) n_z`` (sphere-plane distance), contact point
  ``c = p - r n`` (the sphere bottom along the normal), penetration rate
  ``delta_dot = -v_c . n`` with ``v_c`` the velocity of the foot's material point at ``c``;
* normal force (eq. 8), only while ``delta > 0`` and never pulling:
  ``F_n = max(0, K delta + B delta^m delta_dot)``;
* tangential force (eq. 7): a spring-damper to the anchor set at touchdown,
  ``F_t = -K_t e - B_t v_t``, where ``e = c_material - anchor`` is the tangential spring
  deflection (integrated from the slip velocity ``v_t`` of the material point, so a
  rolling foot does not stretch it) and ``v_t = v_c - (v_c . n) n``; clipped to the
  Coulomb cone ``|F_t| <= mu F_n``. While clipped the anchor slides: ``e`` is reset to
  ``-F_t / K_t`` so the spring alone carries the friction force (stick/slip).

The force returned is the force ON the robot, ``F = F_n n + F_t``, in the world frame.
Everything is vectorised over the feet with preallocated buffers.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sim.surface import Surface


class ContactModel:
    """Stateful penalty contact for ``n_feet`` spheres.

    Args:
        n_feet: Number of feet (4).
        radius: Foot sphere radius [m].
        surfaces: Surfaces by index; 0 is the default, ``i`` the terrain's patch ``i``.
        physics_dt: Step used to integrate the tangential spring deflection [s].
    """

    def __init__(self, n_feet: int, radius: float, surfaces: Sequence[Surface],
                 physics_dt: float):
        self.n = int(n_feet)
        self.radius = float(radius)
        self.surfaces = tuple(surfaces)
        self.dt = float(physics_dt)
        n = self.n
        self._params = np.array(
            [[s.K, s.B, s.m, s.K_t, s.B_t, s.mu] for s in self.surfaces], dtype=float
        )
        self.uniform = len(self.surfaces) == 1
        self.K = np.empty(n)
        self.B = np.empty(n)
        self.m = np.empty(n)
        self.K_t = np.empty(n)
        self.B_t = np.empty(n)
        self.mu = np.empty(n)
        self._surface_index = np.full(n, -1, dtype=np.intp)
        self.set_surface_index(np.zeros(n, dtype=np.intp))
        # geometry
        self.h = np.zeros(n)
        self.normal = np.tile([0.0, 0.0, 1.0], (n, 1))
        self.delta = np.zeros(n)
        self.points = np.zeros((n, 3))
        self.active = np.zeros(n, dtype=bool)
        # state
        self.e = np.zeros((n, 3))
        self.in_contact = np.zeros(n, dtype=bool)
        self._e_next = np.zeros((n, 3))
        self._in_next = np.zeros(n, dtype=bool)
        # outputs / scratch
        self.force = np.zeros((n, 3))
        self.F_n = np.zeros(n)
        self.slipping = np.zeros(n, dtype=bool)
        self._xy = np.zeros((n, 2))
        self._s = np.zeros(n)
        self._s2 = np.zeros(n)
        self._vt = np.zeros((n, 3))
        self._et = np.zeros((n, 3))
        self._ft = np.zeros((n, 3))
        self._any_exponent = bool(np.any(self._params[:, 2] != 0.0))

    def set_surface_index(self, idx: np.ndarray) -> None:
        """Select each foot's surface parameters (0 = default, ``i`` = patch ``i``)."""
        if np.array_equal(idx, self._surface_index):
            return
        self._surface_index[:] = idx
        p = self._params[idx]
        self.K[:], self.B[:], self.m[:] = p[:, 0], p[:, 1], p[:, 2]
        self.K_t[:], self.B_t[:], self.mu[:] = p[:, 3], p[:, 4], p[:, 5]

    def reset(self) -> None:
        """Forget every anchor (all feet in the air)."""
        self.e.fill(0.0)
        self.in_contact.fill(False)
        self._e_next.fill(0.0)
        self._in_next.fill(False)
        self.force.fill(0.0)
        self.F_n.fill(0.0)

    def geometry(self, p_centres: np.ndarray, terrain) -> None:
        """Penetration, normal and contact point of each sphere centred at ``p_centres``."""
        self._xy[:] = p_centres[:, :2]
        terrain.query(self._xy, self.h, self.normal)
        if not self.uniform:
            self.set_surface_index(terrain.surface_index(self._xy[:, 0], self._xy[:, 1]))
        # delta = r - (p_z - h) n_z
        np.subtract(p_centres[:, 2], self.h, out=self.delta)
        self.delta *= self.normal[:, 2]
        np.subtract(self.radius, self.delta, out=self.delta)
        np.greater(self.delta, 0.0, out=self.active)
        np.multiply(self.normal, -self.radius, out=self.points)
        self.points += p_centres

    def forces(self, v_points: np.ndarray, commit: bool) -> np.ndarray:
        """Contact forces on the robot ``(n, 3)`` for material-point velocities ``v_points``.

        Args:
            v_points: World velocity of each foot's material point at ``points`` [m/s].
            commit: Update the tangential spring state (touchdown anchors, slip); False for
                intermediate integrator stages.
        """
        n = self.normal
        active = self.active
        delta = np.maximum(self.delta, 0.0, out=self._s2)
        vn = np.einsum("ij,ij->i", v_points, n, out=self._s)
        # F_n = K delta + B delta^m delta_dot, delta_dot = -v_n
        if self._any_exponent:
            damp = self.B * np.power(delta, self.m) * vn
        else:
            damp = np.multiply(self.B, vn)
        F_n = np.multiply(self.K, delta, out=self.F_n)
        F_n -= damp
        F_n *= active
        np.maximum(F_n, 0.0, out=F_n)
        # tangential velocity and spring deflection (projected on the tangent plane)
        vt = self._vt
        np.multiply(n, vn[:, None], out=vt)
        np.subtract(v_points, vt, out=vt)
        et = self._et
        en = np.einsum("ij,ij->i", self.e, n)
        np.multiply(n, en[:, None], out=et)
        np.subtract(self.e, et, out=et)
        et *= self.in_contact[:, None]  # a fresh touchdown starts with e = 0
        ft = self._ft
        np.multiply(et, -self.K_t[:, None], out=ft)
        ft -= self.B_t[:, None] * vt
        ft_norm = np.sqrt(np.einsum("ij,ij->i", ft, ft))
        limit = self.mu * F_n
        slip = np.greater(ft_norm, limit, out=self.slipping)
        scale = np.where(slip, limit / np.maximum(ft_norm, 1e-300), 1.0)
        scale *= active
        ft *= scale[:, None]
        F = self.force
        np.multiply(n, F_n[:, None], out=F)
        F += ft
        if commit:
            # stick: e <- e_t + v_t dt ; slip: anchor slides so that -K_t e = F_t
            stick_e = et + vt * self.dt
            Kt = self.K_t
            slip_e = np.divide(-ft, Kt[:, None], out=np.zeros_like(ft), where=Kt[:, None] > 0)
            self._e_next[:] = np.where(slip[:, None], slip_e, stick_e) * active[:, None]
            self._in_next[:] = active
        return F

    def advance(self) -> None:
        """Adopt the tangential state computed by the last ``commit=True`` evaluation."""
        self.e[:] = self._e_next
        self.in_contact[:] = self._in_next

    def potential_energy(self) -> float:
        """Spring energy stored in the contacts [J]: ``sum(K delta^2 / 2 + K_t |e|^2 / 2)``.

        Uses the last ``geometry`` call for ``delta`` and the committed deflection ``e``.
        """
        d = np.where(self.active, self.delta, 0.0)
        e2 = np.einsum("ij,ij->i", self.e, self.e) * self.in_contact
        return float(0.5 * np.dot(self.K, d * d) + 0.5 * np.dot(self.K_t, e2))
