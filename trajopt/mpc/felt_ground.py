"""The ground the robot has felt: a plane through its recent touchdowns (blind walking).

Nothing reads the terrain: the only ground information is where the feet touched down.
The plane ``z = a + b x + c y`` minimizes

    Σ_k w_k (a + b (x_k − x̄) + c (y_k − ȳ) − z_k)² + ρ (b² + c²),

over the last ``memory`` touchdowns (per leg the newest first), ``w_k = λ^age_k`` with
``age_k`` the number of newer touchdowns of the same leg, and ``x̄, ȳ`` their weighted
mean (so the ridge ``ρ`` [m²] acts on the slope only). ``ρ`` keeps the fit defined when
the touchdowns are (nearly) collinear, e.g. only the two feet of a pace; a noise-free
tilted plane is recovered with a relative slope error of ``ρ / (ρ + λ_min(Σ w (x − x̄)
(x − x̄)ᵀ))``.

A single step is a local change that the plane through four feet averages. The height
under a *foothold* is therefore the plane's plus the residual of the nearest felt contact,
faded with distance: ``z(x, y) = plane(x, y) + r_n exp(−(d_n / ℓ)²)`` (``r_n`` the residual
of the newest touchdown nearest to ``(x, y)``, ``d_n`` its distance, ``ℓ`` =
``local_radius``), so a foot that lands next to a foot standing on a step aims for the
step, while the base attitude follows the plane.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from quadwbc.trajopt.errors import InvalidPlannerParameter


class FeltGround:
    """A plane fitted to the feet's touchdowns.

    Args:
        p_feet_world: The initial stance, ``(4, 3)`` [m]: the first four touchdowns.
        memory: Touchdowns kept per leg, ≥ 1.
        decay: ``λ`` in (0, 1], weight factor per newer touchdown of the same leg.
        ridge: ``ρ`` ≥ 0 [m²], slope regularization.
        local_radius: ``ℓ`` > 0 [m] of the nearest-contact correction (0 disables it).

    Raises:
        InvalidPlannerParameter: A setting out of range or a bad foot array.
    """

    def __init__(self, p_feet_world: np.ndarray, memory: int = 2, decay: float = 0.5,
                 ridge: float = 1e-4, local_radius: float = 0.1):
        p = np.asarray(p_feet_world, float)
        if p.shape != (4, 3) or not np.all(np.isfinite(p)):
            raise InvalidPlannerParameter("p_feet_world", f"expected 4x3 finite foot positions"
                                          f" [m], got shape {p.shape}")
        if not (isinstance(memory, int) and memory >= 1):
            raise InvalidPlannerParameter("memory", f"{memory!r}; expected an integer >= 1")
        if not 0.0 < decay <= 1.0:
            raise InvalidPlannerParameter("decay", f"{decay!r}; expected a factor in (0, 1]")
        if not (math.isfinite(ridge) and ridge >= 0):
            raise InvalidPlannerParameter("ridge", f"{ridge!r}; expected a finite value >= 0")
        if not (math.isfinite(local_radius) and local_radius >= 0):
            raise InvalidPlannerParameter("local_radius", f"{local_radius!r}; expected a "
                                          "finite distance >= 0 [m]")
        self.decay = float(decay)
        self.ridge = float(ridge)
        self.local_radius = float(local_radius)
        self._hist = [deque(maxlen=memory) for _ in range(4)]
        self.coefficients = np.zeros(3)  #: ``(a, b, c)`` of ``z = a + b x + c y``
        self.n_touchdowns = 0
        for leg in range(4):
            self._hist[leg].appendleft(p[leg].copy())
        self._in_contact = np.ones(4, bool)
        self._flags = [True] * 4  # _in_contact as a list
        self._fit()

    def observe(self, contact: np.ndarray, p_feet_world: np.ndarray) -> None:
        """Record a touchdown for every leg whose ``contact`` flag rose since the last call.

        Args:
            contact: ``(4,)`` contact flags (sensed contact, or the schedule's stance).
            p_feet_world: Measured foot positions [m], ``(4, 3)``.
        """
        flags = contact.tolist() if isinstance(contact, np.ndarray) else list(contact)
        if flags == self._flags:  # most ticks: no change, one list comparison
            return
        c = np.asarray(flags, bool)
        rose = c > self._in_contact
        if rose.any():
            for leg in np.nonzero(rose)[0]:
                self.update_touchdown(int(leg), p_feet_world[leg])
        self._in_contact[:] = c
        self._flags = flags

    def update_touchdown(self, leg: int, p_foot_world: np.ndarray) -> None:
        """Add a touchdown of ``leg`` at ``p_foot_world`` [m] and refit the plane."""
        p = np.asarray(p_foot_world, float).reshape(3)
        if not np.all(np.isfinite(p)):
            raise InvalidPlannerParameter("p_foot_world", f"{p} is not finite")
        self._hist[int(leg)].appendleft(p.copy())
        self.n_touchdowns += 1
        self._fit()

    def _points(self) -> tuple[np.ndarray, np.ndarray]:
        pts, w = [], []
        for h in self._hist:
            for age, p in enumerate(h):
                pts.append(p)
                w.append(self.decay ** age)
        return np.array(pts), np.array(w)

    def _fit(self) -> None:
        P, w = self._points()
        W = w.sum()
        xm, ym = (w @ P[:, 0]) / W, (w @ P[:, 1]) / W
        dx, dy = P[:, 0] - xm, P[:, 1] - ym
        A = np.array([[w @ (dx * dx) + self.ridge, w @ (dx * dy)],
                      [w @ (dx * dy), w @ (dy * dy) + self.ridge]])
        rhs = np.array([w @ (dx * P[:, 2]), w @ (dy * P[:, 2])])
        if np.linalg.cond(A) > 1e12:  # collinear touchdowns and no ridge: keep level
            b, c = 0.0, 0.0
        else:
            b, c = np.linalg.solve(A, rhs)
        zm = (w @ P[:, 2]) / W
        self.coefficients = np.array([zm - b * xm - c * ym, b, c])
        n = np.array([-b, -c, 1.0])
        self._normal = n / math.sqrt(n @ n)

    def plane_height(self, x: float, y: float) -> float:
        """``a + b x + c y`` [m]."""
        a, b, c = self.coefficients
        return float(a + b * x + c * y)

    def height(self, x: float, y: float) -> float:
        """The felt ground's height [m] under ``(x, y)``: the plane (module docstring)."""
        return self.plane_height(x, y)

    def foothold_height(self, x: float, y: float) -> float:
        """Height [m] for a foothold at ``(x, y)``: plane plus nearest-contact residual."""
        z = self.plane_height(x, y)
        if self.local_radius <= 0:
            return z
        best, best_d2 = None, math.inf
        for h in self._hist:
            p = h[0]
            d2 = (p[0] - x) ** 2 + (p[1] - y) ** 2
            if d2 < best_d2:
                best, best_d2 = p, d2
        r = best[2] - self.plane_height(best[0], best[1])
        return z + r * math.exp(-best_d2 / self.local_radius ** 2)

    def normal(self) -> np.ndarray:
        """Unit normal of the plane, world frame, pointing up: ``(−b, −c, 1)/‖·‖``."""
        return self._normal.copy()

    def pitch_roll_for_yaw(self, yaw):
        """ZYX ``(pitch, roll)`` [rad] that put the base z axis on the normal at ``yaw``.

        With ``R = Rz(ψ) Ry(θ) Rx(φ)``, ``R e_z = n`` gives ``m = Rz(ψ)ᵀ n = (cos φ sin θ,
        −sin φ, cos φ cos θ)``: ``φ = −asin(m_y)``, ``θ = atan2(m_x, m_z)`` (uphill along
        the heading gives a negative, nose-up pitch).
        """
        n = self._normal
        c, s = np.cos(yaw), np.sin(yaw)  # yaw may be an array: then so are the angles
        mx, my, mz = c * n[0] + s * n[1], -s * n[0] + c * n[1], n[2]
        pitch, roll = np.arctan2(mx, mz), -np.arcsin(np.clip(my, -1.0, 1.0))
        if np.ndim(yaw) == 0:
            return float(pitch), float(roll)
        return pitch, roll

    def project(self, p_world: np.ndarray) -> np.ndarray:
        """``p_world`` with its z replaced by :meth:`foothold_height` [m]."""
        q = np.array(p_world, float)
        q[2] = self.foothold_height(q[0], q[1])
        return q
