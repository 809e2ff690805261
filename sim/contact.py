"""Penalty contact between the foot spheres and the terrain (the five-bar paper, eqs. 7-8).

``ContactModel`` holds the per-foot contact state (terrain normal and height, law
parameters, tangential spring deflection, forces, flags) in two arenas and evaluates the
law of ``sim.contact_law`` (the ``@njit`` functions that define it, also called by the
fused evaluation ``sim.fused``): :meth:`geometry` (penetration and contact points),
:meth:`forces` (forces for given material-point velocities), :meth:`advance` (adopt the
committed tangential state). The force returned is the force ON the robot,
``F = F_n n + F_t``, in the world frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from quadwbc.sim.contact_law import (
    BA_ACT,
    BA_ACTS,
    BA_ANY,
    BA_COLS,
    BA_GEO,
    BA_IN,
    BA_INN,
    BA_SLIP,
    COMMIT,
    FA_C,
    FA_COLS,
    FA_D,
    FA_E,
    FA_EN,
    FA_F,
    FA_FS,
    FA_FSUM,
    FA_H,
    FA_N,
    FA_PAR,
    STAGE,
    forces_all,
    geometry_all,
)
from quadwbc.sim.surface import Surface
from quadwbc.sim.terrain.solid import GEOMETRY_HEIGHT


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
        # All per-foot arrays are column views of two arenas, so the compiled kernel takes
        # few arguments: ``fa`` (float) and ``ba`` (bool), one row per foot.
        self.fa = np.zeros((n, FA_COLS))
        self.ba = np.zeros((n, BA_COLS), dtype=bool)
        fa, ba = self.fa, self.ba
        #: Terrain normal under each foot and its height (set by ``geometry``).
        self.normal, self.h = fa[:, FA_N:FA_N + 3], fa[:, FA_H]
        fa[:, FA_N + 2] = 1.0
        #: Per-foot law parameters, columns K, B, m, K_t, B_t, mu.
        self.par = fa[:, FA_PAR:FA_PAR + 6]
        self.K, self.B, self.m = self.par[:, 0], self.par[:, 1], self.par[:, 2]
        self.K_t, self.B_t, self.mu = self.par[:, 3], self.par[:, 4], self.par[:, 5]
        #: Tangential spring deflection (state) and its value after the current step.
        self.e, self._e_next = fa[:, FA_E:FA_E + 3], fa[:, FA_EN:FA_EN + 3]
        #: Force on the robot from the last committed evaluation, and a scratch slot.
        self.force, self.force_scratch = fa[:, FA_F:FA_F + 3], fa[:, FA_FS:FA_FS + 3]
        #: Contact points (sphere bottoms along the normal) and penetrations.
        self.points, self.delta = fa[:, FA_C:FA_C + 3], fa[:, FA_D]
        self.in_contact, self._in_next = ba[:, BA_IN], ba[:, BA_INN]
        #: Penetrating at the last committed evaluation (``Simulator.contact_flags``).
        self.active_committed, self.active_scratch = ba[:, BA_ACT], ba[:, BA_ACTS]
        self.slipping = ba[:, BA_SLIP]
        #: Accumulators over committed evaluations (the kernel adds the force, ORs contact).
        self.force_sum, self.any_contact = fa[:, FA_FSUM:FA_FSUM + 3], ba[:, BA_ANY]
        #: Penetrating at the last :meth:`geometry` call.
        self.active = ba[:, BA_GEO]
        self._surface_index = np.full(n, -1, dtype=np.intp)
        self.set_surface_index(np.zeros(n, dtype=np.intp))
        self._xy = np.zeros((n, 2))

    def set_surface_index(self, idx: np.ndarray) -> None:
        """Select each foot's surface parameters (0 = default, ``i`` = patch ``i``)."""
        if np.array_equal(idx, self._surface_index):
            return
        self._surface_index[:] = idx
        self.par[:] = self._params[idx]

    def reset(self) -> None:
        """Forget every anchor (all feet in the air)."""
        self.e.fill(0.0)
        self.in_contact.fill(False)
        self._e_next.fill(0.0)
        self._in_next.fill(False)
        self.force.fill(0.0)
        self.force_scratch.fill(0.0)
        self.active_committed.fill(False)

    def geometry(self, p_centres: np.ndarray, terrain) -> None:
        """Penetration, normal and contact point of each sphere centred at ``p_centres``.

        On a height-function terrain from its height and normal under each centre; on a
        solid one (``terrain.contact_geometry``, e.g. the steps) from the signed distance
        of each centre to the solid (``sim.contact_law.sphere_geometry``).
        """
        self._xy[:] = p_centres[:, :2]
        self._query(terrain)
        geometry_all(self.fa, self.ba, p_centres, self.radius, terrain.contact_geometry)

    def clearing_lift(self, p_centres: np.ndarray, terrain) -> float:
        """The upward shift [m] (>= 0) of the centres after which no sphere penetrates.

        On a height function ``max_i delta_i / n_z,i`` (exact on planar pieces); on a
        solid, whose penetration never grows as a centre rises, the smallest such shift
        by doubling then bisection (to 1 nm; a riser's horizontal normal gives no
        ``delta / n_z``). Leaves the geometry of the last trial in the arenas.
        """
        self.geometry(p_centres, terrain)
        if terrain.contact_geometry[0] == GEOMETRY_HEIGHT:
            return max(float(np.max(self.delta / np.maximum(self.normal[:, 2], 1e-6))), 0.0)

        def clear(lift: float) -> bool:
            self.geometry(p_centres + np.array([0.0, 0.0, lift]), terrain)
            return bool(np.all(self.delta <= 0.0))

        lo, hi = 0.0, max(float(np.max(self.delta)), 0.0)
        if hi == 0.0:
            return 0.0
        for _ in range(64):  # doubling (a non-finite geometry never clears: give up)
            if clear(hi):
                break
            lo, hi = hi, 2.0 * hi
        while hi - lo > 1e-9:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if clear(mid) else (mid, hi)
        return hi

    def query_terrain(self, terrain, p0, p1, p2, p3) -> None:
        """Terrain height, normal and surface under the four foot centres ``p0..p3``."""
        xy = self._xy
        xy[0], xy[1], xy[2], xy[3] = p0[:2], p1[:2], p2[:2], p3[:2]
        self._query(terrain)

    def _query(self, terrain) -> None:
        xy = self._xy
        terrain.query(xy, self.h, self.normal)
        if not self.uniform:
            self.set_surface_index(terrain.surface_index(xy[:, 0], xy[:, 1]))

    def evaluate(self, v_points: np.ndarray, mode: int) -> np.ndarray:
        """The law at the last :meth:`geometry` for material-point velocities ``v_points``.

        Args:
            v_points: World velocity of each foot's material point at ``points`` [m/s].
            mode: ``sim.contact_law.STAGE`` (intermediate integrator stage: scratch slots),
                ``COMMIT`` (the step's evaluation: next tangential state, adopted by
                :meth:`advance`) or ``COMMIT_IN_PLACE``.

        Returns:
            The forces on the robot ``(n, 3)`` (a view of the committed or scratch slot).
        """
        forces_all(self.fa, self.ba, v_points, mode, self.dt)
        return self.force if mode != STAGE else self.force_scratch

    def forces(self, v_points: np.ndarray, commit: bool) -> np.ndarray:
        """:meth:`evaluate` with ``COMMIT`` (``commit``) or ``STAGE``."""
        return self.evaluate(v_points, COMMIT if commit else STAGE)

    def advance(self) -> None:
        """Adopt the tangential state computed by the last ``commit=True`` evaluation."""
        self.e[:] = self._e_next
        self.in_contact[:] = self._in_next

    @property
    def anchors(self) -> np.ndarray:
        """Equivalent anchor points ``c - e`` [m], ``(n, 3)`` (NaN for feet in the air)."""
        out = self.points - self.e
        out[~self.in_contact] = np.nan
        return out

    def potential_energy(self) -> float:
        """Spring energy stored in the contacts [J]: ``sum(K delta^2 / 2 + K_t |e|^2 / 2)``.

        Uses the last ``geometry`` call for ``delta`` and the committed deflection ``e``.
        """
        d = np.where(self.active, self.delta, 0.0)
        e2 = np.einsum("ij,ij->i", self.e, self.e) * self.in_contact
        return float(0.5 * np.dot(self.K, d * d) + 0.5 * np.dot(self.K_t, e2))
