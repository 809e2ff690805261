"""The penalty contact law of the five-bar paper (eqs. 7-8), one foot at a time, compiled.

For foot ``i`` with sphere centre ``p``, radius ``r``, terrain height ``h`` and unit normal
``n`` at ``(p_x, p_y)``:

* penetration ``delta = r - (p_z - h) n_z``, contact point ``c = p - r n``
  (:func:`foot_geometry`); on a solid terrain (a staircase, stepping stones; ``sim.terrain.solid``)
  ``delta = r - phi(p)`` and ``n = grad phi`` from the signed distance ``phi`` of the
  centre to the solid, faces and edges included (:func:`solid_geometry`);
  :func:`sphere_geometry` chooses by the terrain's ``contact_geometry`` code;
* normal force (eq. 8), only while ``delta > 0`` and never pulling,
  ``F_n = max(0, K delta + B delta^m delta_dot)`` with ``delta_dot = -v_c . n``
  (:func:`normal_force`);
* tangential force (eq. 7), a spring-damper to the touchdown anchor,
  ``F_t = -K_t e - B_t v_t`` with ``v_t = v_c - (v_c . n) n`` and the deflection ``e``
  projected on the tangent plane, clipped to the Coulomb cone ``|F_t| <= mu F_n``
  (:func:`coulomb_clip`); while clipped the anchor slides, ``e <- -F_t / K_t``, and each
  committed step the deflection follows the slip motion, ``e <- e + v_t dt``
  (:func:`contact_force_at`).

The force on the robot is ``F = F_n n + F_t`` (world frame). These ``@njit`` functions are
the only definition of the law: ``ContactModel`` (the readable per-method path) and the
fused evaluation of ``sim.fused`` both call them. The state lives in two per-foot arenas,
``fa`` (float) and ``ba`` (bool), with the column layout below.
"""

from __future__ import annotations

from numba import njit

from quadwbc.sim.terrain.solid import GEOMETRY_HEIGHT, column_distance

# column layout of ContactModel.fa / .ba
FA_N, FA_H, FA_PAR, FA_E, FA_EN, FA_F, FA_FS, FA_C, FA_D = 0, 3, 4, 10, 13, 16, 19, 22, 25
FA_FSUM = 26
FA_COLS = 29
BA_IN, BA_INN, BA_ACT, BA_ACTS, BA_SLIP, BA_GEO, BA_ANY = 0, 1, 2, 3, 4, 5, 6
BA_COLS = 7

#: Evaluation modes: an intermediate integrator stage (scratch slots, state untouched);
#: the step's committed evaluation writing the next tangential state into ``e_next`` /
#: ``in_next`` (adopted by ``ContactModel.advance``); the same updating ``e`` /
#: ``in_contact`` in place (one evaluation per step, semi-implicit Euler).
STAGE, COMMIT, COMMIT_IN_PLACE = 0, 1, 2


@njit(cache=True, nogil=True)
def foot_geometry(fa, i, px, py, pz, radius):  # pragma: no cover - compiled
    """Penetration ``delta = r - (p_z - h) n_z`` and contact point ``c = p - r n``.

    Foot ``i``'s normal and height are already in ``fa``; both results are written to
    ``fa`` and returned as ``(delta, c_x, c_y, c_z)``.
    """
    nx = fa[i, FA_N]
    ny = fa[i, FA_N + 1]
    nz = fa[i, FA_N + 2]
    d = radius - (pz - fa[i, FA_H]) * nz
    return contact_point(fa, i, d, px, py, pz, nx, ny, nz, radius)


@njit(cache=True, nogil=True)
def contact_point(fa, i, d, px, py, pz, nx, ny, nz, radius):  # pragma: no cover - compiled
    """Write the penetration ``d`` and the contact point ``c = p - r n`` of foot ``i``.

    Returns ``(delta, c_x, c_y, c_z)``.
    """
    fa[i, FA_D] = d
    cx = px - radius * nx
    cy = py - radius * ny
    cz = pz - radius * nz
    fa[i, FA_C] = cx
    fa[i, FA_C + 1] = cy
    fa[i, FA_C + 2] = cz
    return d, cx, cy, cz


@njit(cache=True, nogil=True)
def solid_geometry(fa, i, px, py, pz, radius, tg):  # pragma: no cover - compiled
    """Penetration ``delta = r - phi(p)``, normal ``n = grad phi``, contact point ``p - r n``.

    ``phi`` is the signed distance of the centre to the solid column profile (a
    staircase, the stepping stones) described by ``tg``
    (``sim.terrain.solid.column_distance``); the normal is written to ``fa``.
    """
    phi, nx, nz = column_distance(px, pz, tg[0], tg[1], tg[2], tg[3], tg[4], tg[5])
    fa[i, FA_N] = nx
    fa[i, FA_N + 1] = 0.0
    fa[i, FA_N + 2] = nz
    return contact_point(fa, i, radius - phi, px, py, pz, nx, 0.0, nz, radius)


@njit(cache=True, nogil=True)
def sphere_geometry(fa, i, px, py, pz, radius, tg):  # pragma: no cover - compiled
    """:func:`solid_geometry` for a solid ``tg``, else :func:`foot_geometry`."""
    if tg[0] != GEOMETRY_HEIGHT:
        return solid_geometry(fa, i, px, py, pz, radius, tg)
    return foot_geometry(fa, i, px, py, pz, radius)


@njit(cache=True, nogil=True)
def normal_force(d, vn, K, B, m):  # pragma: no cover - compiled
    """Eq. 8: ``F_n = max(0, K d + B d^m d_dot)`` with ``d_dot = -v_n`` (``d > 0``) [N]."""
    if m != 0.0:
        damp = B * d ** m * vn
    else:
        damp = B * vn
    fn = K * d - damp
    if fn < 0.0:
        fn = 0.0
    return fn


@njit(cache=True, nogil=True)
def coulomb_clip(fx, fy, fz, lim):  # pragma: no cover - compiled
    """Scale the trial tangential force onto ``|F_t| <= lim``; returns ``(F_t, slipping)``."""
    fnorm = (fx * fx + fy * fy + fz * fz) ** 0.5
    slipping = fnorm > lim
    if slipping:
        s = lim / fnorm
        fx *= s
        fy *= s
        fz *= s
    return fx, fy, fz, slipping


@njit(cache=True, nogil=True)
def contact_force_at(fa, ba, i, vx, vy, vz, mode, dt):  # pragma: no cover - compiled
    """The law of the module docstring for foot ``i``; returns the force on the robot.

    Reads the geometry (``FA_N``, ``FA_D``), the parameters (``FA_PAR``: K, B, m, K_t, B_t,
    mu) and the tangential state from the arenas; ``(vx, vy, vz)`` is the world velocity of
    the foot's material point at the contact point (unused while ``delta <= 0``). Writes
    the force (committed or scratch slot), the penetration and slip flags and, unless
    ``mode == STAGE``, the next tangential state and the per-tick sums.
    """
    commit = mode != STAGE
    fcol = FA_F if commit else FA_FS
    acol = BA_ACT if commit else BA_ACTS
    ecol = FA_E if mode == COMMIT_IN_PLACE else FA_EN
    icol = BA_IN if mode == COMMIT_IN_PLACE else BA_INN
    d = fa[i, FA_D]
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
        return 0.0, 0.0, 0.0
    ba[i, acol] = True
    nx = fa[i, FA_N]
    ny = fa[i, FA_N + 1]
    nz = fa[i, FA_N + 2]
    Kt = fa[i, FA_PAR + 3]
    Bt = fa[i, FA_PAR + 4]
    vn = vx * nx + vy * ny + vz * nz
    fn = normal_force(d, vn, fa[i, FA_PAR], fa[i, FA_PAR + 1], fa[i, FA_PAR + 2])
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
    else:  # a fresh touchdown starts with e = 0
        ex = ey = ez = 0.0
    fx, fy, fz, slipping = coulomb_clip(-Kt * ex - Bt * tvx, -Kt * ey - Bt * tvy,
                                        -Kt * ez - Bt * tvz, fa[i, FA_PAR + 5] * fn)
    ba[i, BA_SLIP] = slipping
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
        if slipping:  # the anchor slides: the spring alone carries the clipped force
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
    return Fx, Fy, Fz


@njit(cache=True, nogil=True)
def geometry_all(fa, ba, P, radius, tg):  # pragma: no cover - compiled
    """:func:`sphere_geometry` for every foot centre ``P`` ``(n, 3)``; sets ``BA_GEO``.

    ``tg`` is the terrain's ``contact_geometry``.
    """
    for i in range(P.shape[0]):
        d, _, _, _ = sphere_geometry(fa, i, P[i, 0], P[i, 1], P[i, 2], radius, tg)
        ba[i, BA_GEO] = d > 0.0


@njit(cache=True, nogil=True)
def forces_all(fa, ba, V, mode, dt):  # pragma: no cover - compiled
    """:func:`contact_force_at` for every foot, material-point velocities ``V`` ``(n, 3)``."""
    for i in range(V.shape[0]):
        contact_force_at(fa, ba, i, V[i, 0], V[i, 1], V[i, 2], mode, dt)
