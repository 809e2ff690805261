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
  ``-F_t / K_t`` so the spring alone carries the friction force (stick/slip). Each step
  the deflection then follows the slip motion, ``e <- e + v_t dt``.

The force returned is the force ON the robot, ``F = F_n n + F_t``, in the world frame.
Everything is vectorised over the feet with preallocated buffers. ``fused_kernel()``
returns the same law compiled with numba (if installed), fused with the joint-space
mapping of ``sim.dynamics`` and the ideal joint drive, for speed; the numpy methods here are
its reference implementation (the tests compare them).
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
        #: Per-foot law parameters, columns K, B, m, K_t, B_t, mu (the attributes are views).
        self.par = np.zeros((n, 6))
        self.K, self.B, self.m = self.par[:, 0], self.par[:, 1], self.par[:, 2]
        self.K_t, self.B_t, self.mu = self.par[:, 3], self.par[:, 4], self.par[:, 5]
        self._surface_index = np.full(n, -1, dtype=np.intp)
        self.set_surface_index(np.zeros(n, dtype=np.intp))
        # geometry
        #: Terrain under each foot, columns n_x, n_y, n_z, h (``normal``/``h`` are views).
        self.geo = np.zeros((n, 4))
        self.geo[:, 2] = 1.0
        self.normal, self.h = self.geo[:, :3], self.geo[:, 3]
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
        self.par[:] = self._params[idx]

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
        slip &= active
        scale = np.where(slip, limit / np.maximum(ft_norm, 1e-300), 1.0)
        scale *= active
        ft *= scale[:, None]
        F = self.force
        np.multiply(n, F_n[:, None], out=F)
        F += ft
        if commit:
            # e <- e' + v_t dt, e' = e_t (stick) or -F_t / K_t (slip: the anchor slides so
            # that the spring alone carries the clipped force)
            Kt = self.K_t
            slip_e = np.divide(-ft, Kt[:, None], out=np.zeros_like(ft), where=Kt[:, None] > 0)
            e1 = np.where(slip[:, None], slip_e, et) + vt * self.dt
            self._e_next[:] = e1 * active[:, None]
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


_KERNEL = None


def numba_available() -> bool:
    """Whether numba can be imported (the fast contact kernel needs it)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def fused_kernel():
    """The compiled per-evaluation kernel (numba ``njit``, cached on disk), built on first use.

    ``kernel(p0, p1, p2, p3, J, q, v, sup, geo, par, sc, e, in_contact, commit, F, pts,
    delta, active, slip, e_next, in_next, gen, tau_ff, q_des, v_des, kp, kd, tau_max,
    tau_j)`` with the foot centres ``p0..p3``, ``geo``/``par`` as in ``ContactModel`` and
    ``sc = [radius, dt, do_pd, saturate]``, writes the contact forces ``F`` (the law
    of :meth:`ContactModel.forces`), the generalized force
    ``gen = sum_i J_c,i^T F_i (+ [0, tau_j])`` and, if ``do_pd``, the ideal drive torque
    ``tau_j = clip(tau_ff + kp (q_des - q) + kd (v_des - v), -tau_max, tau_max)``.
    ``sup[i]`` lists the velocity indices of foot ``i``'s support (-1 padded); ``J`` is
    Pinocchio's world joint Jacobian ``data.J`` (see ``sim.dynamics``).
    """
    global _KERNEL
    if _KERNEL is None:
        from numba import njit

        _KERNEL = njit(cache=True, nogil=True)(_kernel_py)
    return _KERNEL


def _kernel_py(p0, p1, p2, p3, J, q, v, sup, geo, par, sc, e, in_contact, commit, F, pts,
               delta, active, slip, e_next, in_next, gen, tau_ff, q_des, v_des, kp, kd,
               tau_max, tau_j):  # pragma: no cover - compiled
    radius = sc[0]
    dt = sc[1]
    do_pd = sc[2] != 0.0
    saturate = sc[3] != 0.0
    nv = v.shape[0]
    for j in range(nv):
        gen[j] = 0.0
    ns = sup.shape[1]
    for i in range(4):
        if i == 0:
            p = p0
        elif i == 1:
            p = p1
        elif i == 2:
            p = p2
        else:
            p = p3
        nx = geo[i, 0]
        ny = geo[i, 1]
        nz = geo[i, 2]
        d = radius - (p[2] - geo[i, 3]) * nz
        delta[i] = d
        cx = p[0] - radius * nx
        cy = p[1] - radius * ny
        cz = p[2] - radius * nz
        pts[i, 0] = cx
        pts[i, 1] = cy
        pts[i, 2] = cz
        if d <= 0.0:
            active[i] = False
            slip[i] = False
            F[i, 0] = 0.0
            F[i, 1] = 0.0
            F[i, 2] = 0.0
            if commit:
                e_next[i, 0] = 0.0
                e_next[i, 1] = 0.0
                e_next[i, 2] = 0.0
                in_next[i] = False
            continue
        active[i] = True
        # material-point velocity v_c = J_lin v_i + (J_ang v_i) x c
        lx = ly = lz = ax = ay = az = 0.0
        for k in range(ns):
            j = sup[i, k]
            if j < 0:
                break
            vj = v[j]
            lx += J[0, j] * vj
            ly += J[1, j] * vj
            lz += J[2, j] * vj
            ax += J[3, j] * vj
            ay += J[4, j] * vj
            az += J[5, j] * vj
        vx = lx + ay * cz - az * cy
        vy = ly + az * cx - ax * cz
        vz = lz + ax * cy - ay * cx
        vn = vx * nx + vy * ny + vz * nz
        # normal: F_n = max(0, K d + B d^m d_dot), d_dot = -v_n
        if par[i, 2] != 0.0:
            damp = par[i, 1] * d ** par[i, 2] * vn
        else:
            damp = par[i, 1] * vn
        fn = par[i, 0] * d - damp
        if fn < 0.0:
            fn = 0.0
        # tangential: spring deflection e (tangent plane) and slip velocity v_t
        tvx = vx - vn * nx
        tvy = vy - vn * ny
        tvz = vz - vn * nz
        if in_contact[i]:
            en = e[i, 0] * nx + e[i, 1] * ny + e[i, 2] * nz
            ex = e[i, 0] - en * nx
            ey = e[i, 1] - en * ny
            ez = e[i, 2] - en * nz
        else:
            ex = ey = ez = 0.0
        fx = -par[i, 3] * ex - par[i, 4] * tvx
        fy = -par[i, 3] * ey - par[i, 4] * tvy
        fz = -par[i, 3] * ez - par[i, 4] * tvz
        fnorm = (fx * fx + fy * fy + fz * fz) ** 0.5
        lim = par[i, 5] * fn
        slipping = fnorm > lim
        slip[i] = slipping
        if slipping:
            sc = lim / fnorm
            fx *= sc
            fy *= sc
            fz *= sc
        Fx = fn * nx + fx
        Fy = fn * ny + fy
        Fz = fn * nz + fz
        F[i, 0] = Fx
        F[i, 1] = Fy
        F[i, 2] = Fz
        if commit:
            if slipping:
                if par[i, 3] > 0.0:
                    ex = -fx / par[i, 3]
                    ey = -fy / par[i, 3]
                    ez = -fz / par[i, 3]
                else:
                    ex = ey = ez = 0.0
            e_next[i, 0] = ex + tvx * dt
            e_next[i, 1] = ey + tvy * dt
            e_next[i, 2] = ez + tvz * dt
            in_next[i] = True
        # generalized force J_lin^T F + J_ang^T (c x F)
        wx = cy * Fz - cz * Fy
        wy = cz * Fx - cx * Fz
        wz = cx * Fy - cy * Fx
        for k in range(ns):
            j = sup[i, k]
            if j < 0:
                break
            gen[j] += (J[0, j] * Fx + J[1, j] * Fy + J[2, j] * Fz
                       + J[3, j] * wx + J[4, j] * wy + J[5, j] * wz)
    if do_pd:
        nj = tau_j.shape[0]
        for j in range(nj):
            t = tau_ff[j] + kp[j] * (q_des[j] - q[7 + j]) + kd[j] * (v_des[j] - v[6 + j])
            lim_j = tau_max[j]
            if saturate:
                if t > lim_j:
                    t = lim_j
                elif t < -lim_j:
                    t = -lim_j
            elif lim_j == 0.0:
                t = 0.0
            tau_j[j] = t
            gen[6 + j] += t
