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

from quadwbc.sim.surface import Surface

# column layout of ContactModel.fa / .ba (shared with the compiled kernel)
FA_N, FA_H, FA_PAR, FA_E, FA_EN, FA_F, FA_FS, FA_C, FA_D = 0, 3, 4, 10, 13, 16, 19, 22, 25
FA_FSUM = 26
FA_COLS = 29
BA_IN, BA_INN, BA_ACT, BA_ACTS, BA_SLIP, BA_GEO, BA_ANY = 0, 1, 2, 3, 4, 5, 6
BA_COLS = 7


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
        #: Penetrating at the last ``geometry`` call (numpy path).
        self.active = ba[:, BA_GEO]
        self._surface_index = np.full(n, -1, dtype=np.intp)
        self.set_surface_index(np.zeros(n, dtype=np.intp))
        self.F_n = np.zeros(n)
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
        self.force_scratch.fill(0.0)
        self.active_committed.fill(False)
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
        F = self.force if commit else self.force_scratch
        np.multiply(n, F_n[:, None], out=F)
        F += ft
        (self.active_committed if commit else self.active_scratch)[:] = active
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

    ``kernel(p0, p1, p2, p3, J, q, v, sup, fa, ba, sc, ta, gen, tau_ff, q_des, v_des, kp,
    kd, mode)`` with the foot centres ``p0..p3``, the arenas ``fa``/``ba`` of
    ``ContactModel``, ``sc = [radius, dt, do_pd, saturate]`` and ``ta = [tau_j (committed),
    tau_j (scratch), tau_max, sum of committed tau_j]`` ``(4, nj)``, writes the contact
    forces ``F`` (the law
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


def _kernel_py(p0, p1, p2, p3, J, q, v, sup, fa, ba, sc, ta, gen, tau_ff, q_des, v_des, kp,
               kd, mode):  # pragma: no cover - compiled
    # mode 0: intermediate stage (scratch slots, state untouched); 1: commit, next state into
    # e_next/in_next; 2: commit and update e/in_contact in place (one evaluation per step)
    radius = sc[0]
    dt = sc[1]
    do_pd = sc[2] != 0.0
    saturate = sc[3] != 0.0
    commit = mode != 0
    fcol = FA_F if commit else FA_FS
    acol = BA_ACT if commit else BA_ACTS
    ecol = FA_E if mode == 2 else FA_EN
    icol = BA_IN if mode == 2 else BA_INN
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
        nx = fa[i, FA_N]
        ny = fa[i, FA_N + 1]
        nz = fa[i, FA_N + 2]
        d = radius - (p[2] - fa[i, FA_H]) * nz
        fa[i, FA_D] = d
        cx = p[0] - radius * nx
        cy = p[1] - radius * ny
        cz = p[2] - radius * nz
        fa[i, FA_C] = cx
        fa[i, FA_C + 1] = cy
        fa[i, FA_C + 2] = cz
        if d <= 0.0:
            ba[i, acol] = False  # (the force sum and any-contact flag are unchanged)
            ba[i, BA_SLIP] = False
            fa[i, fcol] = 0.0
            fa[i, fcol + 1] = 0.0
            fa[i, fcol + 2] = 0.0
            if commit:
                fa[i, ecol] = 0.0
                fa[i, ecol + 1] = 0.0
                fa[i, ecol + 2] = 0.0
                ba[i, icol] = False
            continue
        ba[i, acol] = True
        K = fa[i, FA_PAR]
        B = fa[i, FA_PAR + 1]
        m = fa[i, FA_PAR + 2]
        Kt = fa[i, FA_PAR + 3]
        Bt = fa[i, FA_PAR + 4]
        mu = fa[i, FA_PAR + 5]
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
        if m != 0.0:
            damp = B * d ** m * vn
        else:
            damp = B * vn
        fn = K * d - damp
        if fn < 0.0:
            fn = 0.0
        # tangential: spring deflection e (tangent plane) and slip velocity v_t
        tvx = vx - vn * nx
        tvy = vy - vn * ny
        tvz = vz - vn * nz
        if ba[i, BA_IN]:
            e0 = fa[i, FA_E]
            e1 = fa[i, FA_E + 1]
            e2 = fa[i, FA_E + 2]
            en = e0 * nx + e1 * ny + e2 * nz
            ex = e0 - en * nx
            ey = e1 - en * ny
            ez = e2 - en * nz
        else:
            ex = ey = ez = 0.0
        fx = -Kt * ex - Bt * tvx
        fy = -Kt * ey - Bt * tvy
        fz = -Kt * ez - Bt * tvz
        fnorm = (fx * fx + fy * fy + fz * fz) ** 0.5
        lim = mu * fn
        slipping = fnorm > lim
        ba[i, BA_SLIP] = slipping
        if slipping:
            sc_ = lim / fnorm
            fx *= sc_
            fy *= sc_
            fz *= sc_
        Fx = fn * nx + fx
        Fy = fn * ny + fy
        Fz = fn * nz + fz
        fa[i, fcol] = Fx
        fa[i, fcol + 1] = Fy
        fa[i, fcol + 2] = Fz
        if commit:
            fa[i, FA_FSUM] += Fx
            fa[i, FA_FSUM + 1] += Fy
            fa[i, FA_FSUM + 2] += Fz
            ba[i, BA_ANY] = True
            if slipping:
                if Kt > 0.0:
                    ex = -fx / Kt
                    ey = -fy / Kt
                    ez = -fz / Kt
                else:
                    ex = ey = ez = 0.0
            fa[i, ecol] = ex + tvx * dt
            fa[i, ecol + 1] = ey + tvy * dt
            fa[i, ecol + 2] = ez + tvz * dt
            ba[i, icol] = True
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
        row = 0 if commit else 1
        nj = ta.shape[1]
        for j in range(nj):
            t = tau_ff[j] + kp[j] * (q_des[j] - q[7 + j]) + kd[j] * (v_des[j] - v[6 + j])
            lim_j = ta[2, j]
            if saturate:
                if t > lim_j:
                    t = lim_j
                elif t < -lim_j:
                    t = -lim_j
            elif lim_j == 0.0:
                t = 0.0
            ta[row, j] = t
            if commit:
                ta[3, j] += t
            gen[6 + j] += t
