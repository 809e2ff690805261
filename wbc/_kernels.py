"""Numba kernels behind the tasks and constraints (small fixed-size numerics).

From Python each numpy call on these 3- to 30-element arrays costs 1-2 µs; a kernel
call costs about as much as one of them, whatever it computes. The tasks and
constraints keep their Python interface (they own their rows); these functions only do
their arithmetic. Each is checked against its numpy twin or Pinocchio in tests/wbc.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_NJIT = {"cache": True, "nogil": True, "fastmath": False}


@numba.njit(**_NJIT)
def quat_to_rot(q: np.ndarray, R: np.ndarray) -> None:
    """Rotation matrix of the unit quaternion ``q = (x, y, z, w)`` into ``R``."""
    x, y, z, w = q[0], q[1], q[2], q[3]
    R[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    R[0, 1] = 2.0 * (x * y - z * w)
    R[0, 2] = 2.0 * (x * z + y * w)
    R[1, 0] = 2.0 * (x * y + z * w)
    R[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    R[1, 2] = 2.0 * (y * z - x * w)
    R[2, 0] = 2.0 * (x * z - y * w)
    R[2, 1] = 2.0 * (y * z + x * w)
    R[2, 2] = 1.0 - 2.0 * (x * x + y * y)


@numba.njit(**_NJIT)
def log3(R: np.ndarray, out: np.ndarray) -> None:
    """``out = log(R)^∨``, the rotation vector of ``R`` (as ``pinocchio.log3``)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    c = min(1.0, max(-1.0, 0.5 * (tr - 1.0)))
    theta = math.acos(c)
    if theta > math.pi - 1e-3:
        # near π: axis from the largest diagonal entry of (R + I) / 2
        k = 0
        if R[1, 1] > R[k, k]:
            k = 1
        if R[2, 2] > R[k, k]:
            k = 2
        s = math.sqrt(max(0.0, 2.0 * (1.0 + R[k, k])))
        ax = np.empty(3)
        for i in range(3):
            ax[i] = (R[i, k] + R[k, i]) / (2.0 * s) if i != k else 0.5 * s
        # the sign of the axis follows the antisymmetric part
        sgn = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
        dot = ax[0] * sgn[0] + ax[1] * sgn[1] + ax[2] * sgn[2]
        if dot < 0.0:
            for i in range(3):
                ax[i] = -ax[i]
        n = math.sqrt(ax[0] ** 2 + ax[1] ** 2 + ax[2] ** 2)
        for i in range(3):
            out[i] = theta * ax[i] / n
        return
    if theta < 1e-6:
        f = 0.5 + theta * theta / 12.0
    else:
        f = 0.5 * theta / math.sin(theta)
    out[0] = f * (R[2, 1] - R[1, 2])
    out[1] = f * (R[0, 2] - R[2, 0])
    out[2] = f * (R[1, 0] - R[0, 1])


@numba.njit(**_NJIT)
def base_task(R: np.ndarray, v: np.ndarray, p: np.ndarray, q_ref: np.ndarray,
              v_ref: np.ndarray, a_ref: np.ndarray, gains: np.ndarray, b: np.ndarray,
              err: np.ndarray) -> None:
    """Targets of :class:`wbc.tasks.BaseTask` (see its docstring for the equations).

    Args:
        R: Base orientation ``(3, 3)``.
        v: Robot velocity (its first six entries are used).
        p: Base position in the world.
        q_ref: Reference configuration (``q_ref[:7]`` used).
        v_ref: Reference velocity (``v_ref[:6]`` used).
        a_ref: Reference acceleration (``a_ref[:6]`` used).
        gains: ``kp_lin, kd_lin, kp_ang, kd_ang, max_position_error,
            max_horizontal_acceleration``.
        b: Output, the six targets.
        err: Output, ``|e_p|`` (before clipping its horizontal part) and ``|e_R|``.
    """
    Rr = np.empty((3, 3))
    quat_to_rot(q_ref[3:7], Rr)
    # world velocities and errors
    ep = np.empty(3)
    for i in range(3):
        ep[i] = q_ref[i] - p[i]
    n_ep = math.sqrt(ep[0] ** 2 + ep[1] ** 2 + ep[2] ** 2)
    err[0] = n_ep
    n_h = math.sqrt(ep[0] ** 2 + ep[1] ** 2)  # only the horizontal error is clipped
    if n_h > gains[4]:
        ep[0] *= gains[4] / n_h
        ep[1] *= gains[4] / n_h
    E = np.empty((3, 3))  # R_ref Rᵀ
    for i in range(3):
        for j in range(3):
            E[i, j] = Rr[i, 0] * R[j, 0] + Rr[i, 1] * R[j, 1] + Rr[i, 2] * R[j, 2]
    eR = np.empty(3)
    log3(E, eR)
    err[1] = math.sqrt(eR[0] ** 2 + eR[1] ** 2 + eR[2] ** 2)
    # reference classical acceleration in the base frame: a_lin + ω × v
    vr, wr = v_ref[0:3], v_ref[3:6]
    acc = np.empty(3)
    acc[0] = a_ref[0] + wr[1] * vr[2] - wr[2] * vr[1]
    acc[1] = a_ref[1] + wr[2] * vr[0] - wr[0] * vr[2]
    acc[2] = a_ref[2] + wr[0] * vr[1] - wr[1] * vr[0]
    a_des = np.empty(3)
    al_des = np.empty(3)
    for i in range(3):
        ref_lin = Rr[i, 0] * acc[0] + Rr[i, 1] * acc[1] + Rr[i, 2] * acc[2]
        ref_ang = Rr[i, 0] * a_ref[3] + Rr[i, 1] * a_ref[4] + Rr[i, 2] * a_ref[5]
        vrw = Rr[i, 0] * vr[0] + Rr[i, 1] * vr[1] + Rr[i, 2] * vr[2]
        wrw = Rr[i, 0] * wr[0] + Rr[i, 1] * wr[1] + Rr[i, 2] * wr[2]
        vw = R[i, 0] * v[0] + R[i, 1] * v[1] + R[i, 2] * v[2]
        ww = R[i, 0] * v[3] + R[i, 1] * v[4] + R[i, 2] * v[5]
        a_des[i] = ref_lin + gains[0] * ep[i] + gains[1] * (vrw - vw)
        al_des[i] = ref_ang + gains[2] * eR[i] + gains[3] * (wrw - ww)
    a_h = math.sqrt(a_des[0] ** 2 + a_des[1] ** 2)
    if a_h > gains[5]:
        a_des[0] *= gains[5] / a_h
        a_des[1] *= gains[5] / a_h
    # back to the base frame, minus ω_b × v_b
    wxv0 = v[4] * v[2] - v[5] * v[1]
    wxv1 = v[5] * v[0] - v[3] * v[2]
    wxv2 = v[3] * v[1] - v[4] * v[0]
    for i in range(3):
        b[i] = R[0, i] * a_des[0] + R[1, i] * a_des[1] + R[2, i] * a_des[2]
        b[3 + i] = R[0, i] * al_des[0] + R[1, i] * al_des[1] + R[2, i] * al_des[2]
    b[0] -= wxv0
    b[1] -= wxv1
    b[2] -= wxv2


@numba.njit(**_NJIT)
def foot_rows(J: np.ndarray, p_des: np.ndarray, v_des: np.ndarray, a_ref: np.ndarray,
              p: np.ndarray, v: np.ndarray, dJv: np.ndarray, stance: np.ndarray,
              kp: float, kd: float, A: np.ndarray, b: np.ndarray) -> float:
    """Swing-foot rows: ``A[:, :nv] = J``, ``b = a + kp e + kd ė - J̇v``; max swing error."""
    nv = J.shape[1]
    for r in range(12):
        for c in range(nv):
            A[r, c] = J[r, c]
    worst = 0.0
    for i in range(4):
        e2 = 0.0
        for k in range(3):
            e = p_des[i, k] - p[i, k]
            e2 += e * e
            b[3 * i + k] = a_ref[i, k] + kp * e + kd * (v_des[i, k] - v[i, k]) - dJv[i, k]
        if not stance[i] and e2 > worst:
            worst = e2
    return math.sqrt(worst)


@numba.njit(**_NJIT)
def contact_rows(J: np.ndarray, dJv: np.ndarray, stance: np.ndarray, nv: int,
                 swing_forces_zero: bool, A: np.ndarray, b: np.ndarray) -> None:
    """``J_i v̇ = -J̇_i v`` rows for stance feet; ``f_i = 0`` or zero rows for swing feet.

    Without ``swing_forces_zero`` swing feet get zero rows and the force columns are
    not touched. ``A`` holds full rows (``n`` columns); foot ``i``'s force sits at columns
    ``nv + 3 i ... nv + 3 i + 2``.
    """
    for i in range(4):
        for k in range(3):
            r = 3 * i + k
            if stance[i]:
                for c in range(nv):
                    A[r, c] = J[r, c]
                b[r] = -dJv[i, k]
            else:
                for c in range(nv):
                    A[r, c] = 0.0
                b[r] = 0.0
            if swing_forces_zero:
                A[r, nv + r] = 0.0 if stance[i] else 1.0


@numba.njit(**_NJIT)
def normal_bounds(activation: np.ndarray, stance: np.ndarray, f_min: float, f_max: float,
                  free_in_swing: bool, l: np.ndarray, u: np.ndarray) -> None:
    """Normal-force bounds ``l_i = s_i f_min``, ``u_i = s_i f_max``.

    With ``free_in_swing`` a swing foot gets ``∓1e20`` (no bound): its force is then
    fixed to zero by ``contact_rows``.
    """
    for i in range(4):
        if free_in_swing and not stance[i]:
            l[i] = -1e20
            u[i] = 1e20
        else:
            l[i] = activation[i] * f_min
            u[i] = activation[i] * f_max


@numba.njit(**_NJIT)
def facet_bounds(stance: np.ndarray, facets: int, free_in_swing: bool, u: np.ndarray) -> None:
    """Upper bounds of the friction facets.

    0, or ``1e20`` (no bound) for a swing foot when ``free_in_swing``.
    """
    for i in range(4):
        ui = 1e20 if free_in_swing and not stance[i] else 0.0
        for k in range(facets):
            u[facets * i + k] = ui


@numba.njit(**_NJIT)
def dynamics_rows(M: np.ndarray, J: np.ndarray, h: np.ndarray, r0: int, r1: int,
                  A: np.ndarray, rhs: np.ndarray) -> None:
    """Rows ``r0:r1`` of ``[M, -Jᵀ]`` into ``A`` and of ``-h`` into ``rhs``."""
    nv = M.shape[0]
    for r in range(r0, r1):
        for c in range(nv):
            A[r - r0, c] = M[r, c]
        for c in range(12):
            A[r - r0, nv + c] = -J[c, r]
        rhs[r - r0] = -h[r]


@numba.njit(**_NJIT)
def hessian(T: np.ndarray, t: np.ndarray, w: np.ndarray, m_dense: int, cols: np.ndarray,
            coef: np.ndarray, H: np.ndarray, g: np.ndarray) -> None:
    """``H = T_dᵀ W T_d + diag``, ``g = -(T_dᵀ W t_d + diag)`` (see ProblemBuilder)."""
    n = H.shape[0]
    for i in range(n):
        g[i] = 0.0
        for j in range(n):
            H[i, j] = 0.0
    for k in range(m_dense):
        wk = w[k]
        if wk == 0.0:
            continue
        row = T[k]
        for i in range(n):
            ri = row[i]
            if ri == 0.0:
                continue
            wri = wk * ri
            g[i] -= wri * t[k]
            for j in range(n):
                H[i, j] += wri * row[j]
    m = T.shape[0]
    for k in range(m_dense, m):
        j = cols[k - m_dense]
        c = coef[k - m_dense]
        H[j, j] += w[k] * c * c
        g[j] -= w[k] * c * t[k]


@numba.njit(**_NJIT)
def blend(tau: float, td: np.ndarray, lo: np.ndarray, counts: np.ndarray, T: float,
          stance: np.ndarray, activation: np.ndarray, progress: np.ndarray,
          duration: np.ndarray) -> None:
    """Stance flags, activations and swing progress (see :class:`ContactBlender`)."""
    for i in range(4):
        n = counts[i]
        k = np.searchsorted(td[i, :n], tau, side="right") - 1
        if k >= 0 and tau < lo[i, k]:
            stance[i] = True
            if T > 0:
                x = min(tau - td[i, k], lo[i, k] - tau) / T
                x = min(1.0, max(0.0, x))
                activation[i] = x * x * (3.0 - 2.0 * x)
            else:
                activation[i] = 1.0
            progress[i] = 0.0
        else:
            stance[i] = False
            activation[i] = 0.0
            t_lo = lo[i, k] if k >= 0 else -np.inf
            t_td = td[i, k + 1] if k + 1 < n else np.inf
            span = t_td - t_lo
            if np.isfinite(span):
                progress[i] = (tau - t_lo) / span
                duration[i] = span
            else:
                progress[i] = 0.0
                duration[i] = np.inf


@numba.njit(**_NJIT)
def swing_weights(stance: np.ndarray, weight: float, w: np.ndarray) -> bool:
    """``w`` = ``weight`` on swing feet's rows, 0 on stance feet's; any foot in swing."""
    any_swing = False
    for i in range(4):
        wi = 0.0 if stance[i] else weight
        any_swing = any_swing or not stance[i]
        for k in range(3):
            w[3 * i + k] = wi
    return any_swing


@numba.njit(**_NJIT)
def posture_rows(q: np.ndarray, v: np.ndarray, q_ref: np.ndarray, v_ref: np.ndarray,
                 a_ref: np.ndarray, kp: float, kd: float, b: np.ndarray) -> float:
    """``b = a_ref + kp (q_ref - q) + kd (v_ref - v)`` on the joints; ``|q_ref - q|``."""
    nj = b.shape[0]
    e2 = 0.0
    for j in range(nj):
        e = q_ref[7 + j] - q[7 + j]
        e2 += e * e
        b[j] = a_ref[6 + j] + kp * e + kd * (v_ref[6 + j] - v[6 + j])
    return math.sqrt(e2)


@numba.njit(**_NJIT)
def state_terms(M_upper: np.ndarray, nle: np.ndarray, J_world: np.ndarray,
                p_feet: np.ndarray, chains: np.ndarray, v: np.ndarray, M: np.ndarray,
                h: np.ndarray, J_feet: np.ndarray, v_feet: np.ndarray) -> None:
    """Full ``M`` from crba's upper triangle, ``h``, the feet's LWA Jacobians and velocities.

    With ``J_world`` Pinocchio's joint Jacobians in the world frame at the world origin
    (``data.J`` after ``computeAllTerms``), the linear velocity of the point ``p`` of a
    body is ``v_o + ω × p``, so column ``c`` of a foot's ``LOCAL_WORLD_ALIGNED`` linear
    Jacobian is ``J_lin[:, c] + J_ang[:, c] × p`` on the columns of the joints that
    support the foot (``chains``), 0 elsewhere: what ``getFrameJacobian`` returns.
    """
    nv = M.shape[0]
    for i in range(nv):
        h[i] = nle[i]
        for j in range(i, nv):
            M[i, j] = M_upper[i, j]
            M[j, i] = M_upper[i, j]
    for f in range(4):
        px, py, pz = p_feet[f, 0], p_feet[f, 1], p_feet[f, 2]
        for c in range(nv):
            if chains[f, c]:
                wx, wy, wz = J_world[3, c], J_world[4, c], J_world[5, c]
                J_feet[f, 0, c] = J_world[0, c] + wy * pz - wz * py
                J_feet[f, 1, c] = J_world[1, c] + wz * px - wx * pz
                J_feet[f, 2, c] = J_world[2, c] + wx * py - wy * px
            else:
                J_feet[f, 0, c] = 0.0
                J_feet[f, 1, c] = 0.0
                J_feet[f, 2, c] = 0.0
        for k in range(3):
            s = 0.0
            for c in range(nv):
                s += J_feet[f, k, c] * v[c]
            v_feet[f, k] = s


@numba.njit(**_NJIT)
def complementarity(C: np.ndarray, x: np.ndarray, z: np.ndarray, l: np.ndarray,
                    u: np.ndarray) -> tuple:
    """``(max_k max(z_k (u_k - C_k x), -z_k (C_k x - l_k), 0), #{k: |z_k| > 1e-9})``."""
    worst = 0.0
    active = 0
    n = x.shape[0]
    for k in range(C.shape[0]):
        cx = 0.0
        for j in range(n):
            cx += C[k, j] * x[j]
        zk = z[k]
        if zk > 1e-9 or zk < -1e-9:
            active += 1
        a = zk * (u[k] - cx)
        b = -zk * (cx - l[k])
        if a > worst:
            worst = a
        if b > worst:
            worst = b
    return worst, active


@numba.njit(**_NJIT)
def force_rows(f_ref: np.ndarray, activation: np.ndarray, scale: float, weight: float,
               b: np.ndarray, w: np.ndarray) -> None:
    """``b = f_ref / scale`` and ``w = weight · activation`` (per foot, three rows each)."""
    for i in range(4):
        wi = weight * activation[i]
        for k in range(3):
            b[3 * i + k] = f_ref[i, k] / scale
            w[3 * i + k] = wi


@numba.njit(**_NJIT)
def _dead_zone(ex: float, ey: float, band: float) -> tuple[float, float]:
    n = math.hypot(ex, ey)
    if n <= band:
        return 0.0, 0.0
    k = 1.0 - band / n
    return ex * k, ey * k


@numba.njit(**_NJIT)
def foothold_targets(R: np.ndarray, v: np.ndarray, p: np.ndarray, q_ref: np.ndarray,
                     v_ref: np.ndarray, p_ref: np.ndarray, v_feet_ref: np.ndarray,
                     stance: np.ndarray, was_stance: np.ndarray, p_feet: np.ndarray,
                     d_lo: np.ndarray, progress: np.ndarray, duration: np.ndarray,
                     params: np.ndarray, d: np.ndarray, p_des: np.ndarray,
                     v_des: np.ndarray) -> None:
    """The swing task's foothold feedback (see ``SwingFootTask``), in place.

    ``params = [k_p, k_v, max_offset, deadband_position, deadband_velocity]``. Updates
    ``was_stance`` and ``d_lo`` (the lift-off offsets), writes the offset ``d`` (3,)
    and the shifted targets ``p_des, v_des`` (4, 3).
    """
    kp, kv, max_off, db_p, db_v = params[0], params[1], params[2], params[3], params[4]
    for i in range(4):
        if was_stance[i] and not stance[i]:
            d_lo[i, 0] = p_feet[i, 0] - p_ref[i, 0]
            d_lo[i, 1] = p_feet[i, 1] - p_ref[i, 1]
        was_stance[i] = stance[i]
    Rr = np.empty((3, 3))
    quat_to_rot(q_ref[3:7], Rr)
    ev = np.zeros(2)
    for r in range(2):
        acc = 0.0
        for c in range(3):
            acc += R[r, c] * v[c] - Rr[r, c] * v_ref[c]
        ev[r] = acc
    dx, dy = _dead_zone(ev[0], ev[1], db_v)
    dx *= kv
    dy *= kv
    n = math.hypot(dx, dy)
    if n > max_off:
        dx *= max_off / n
        dy *= max_off / n
    px, py = _dead_zone(p[0] - q_ref[0], p[1] - q_ref[1], db_p)
    d[0] = dx + kp * px
    d[1] = dy + kp * py
    d[2] = 0.0
    for i in range(4):
        x = min(max(progress[i], 0.0), 1.0)
        sig = x * x * (3.0 - 2.0 * x)
        dsig = 6.0 * x * (1.0 - x) / duration[i]
        for k in range(3):
            p_des[i, k] = p_ref[i, k] + (1.0 - sig) * d_lo[i, k] + sig * d[k]
            v_des[i, k] = v_feet_ref[i, k] + dsig * (d[k] - d_lo[i, k])


@numba.njit(**_NJIT)
def all_finite(q: np.ndarray, v: np.ndarray) -> bool:
    """Whether every entry of ``q`` and ``v`` is finite."""
    for x in q:
        if not math.isfinite(x):
            return False
    for x in v:
        if not math.isfinite(x):
            return False
    return True


@numba.njit(**_NJIT)
def clip_torques(tau_full: np.ndarray, tau_max: np.ndarray, out: np.ndarray) -> float:
    """``out = clip(tau_full[6:], -tau_max, tau_max)``; returns ``|tau_full[:6]|``.

    NaN (instead of the norm) if any torque is not finite.
    """
    w = 0.0
    for i in range(6):
        w += tau_full[i] * tau_full[i]
    finite = math.isfinite(w)
    for j in range(out.shape[0]):
        x = tau_full[6 + j]
        finite = finite and math.isfinite(x)
        out[j] = max(min(x, tau_max[j]), -tau_max[j])
    return math.sqrt(w) if finite else math.nan


@numba.njit(**_NJIT)
def minus_jt_f(tau_rnea: np.ndarray, J: np.ndarray, f: np.ndarray, out: np.ndarray) -> None:
    """``out = tau_rnea - Jᵀ f`` (``J`` the stacked foot Jacobians ``(12, nv)``)."""
    for c in range(out.shape[0]):
        s = 0.0
        for r in range(J.shape[0]):
            s += J[r, c] * f[r]
        out[c] = tau_rnea[c] - s


@numba.njit(**_NJIT)
def foot_drift(J_world: np.ndarray, v: np.ndarray, p_feet: np.ndarray, chains: np.ndarray,
               joint_start: np.ndarray, dJv: np.ndarray) -> None:
    """``J̇_i v`` of each foot point: its classical acceleration at ``v̇ = 0``.

    What ``getFrameClassicalAcceleration(..., LOCAL_WORLD_ALIGNED).linear`` returns after
    ``computeAllTerms``, from the world joint Jacobians alone: along foot ``i``'s chain
    (joints in index order; ``joint_start[c]`` marks a joint's first column) the body
    velocity ``V`` (spatial, at the world origin) accumulates ``J_c v_c``, and the
    columns move as ``J̇_c = V ×ₘ J_c`` (Pinocchio's ``dJ``; joints whose motion
    subspace is constant in their own frame). The body's spatial acceleration is
    ``a = Σ_c J̇_c v_c``; at the foot point ``p``: ``a_p = a_lin + α × p`` and the
    classical acceleration ``a_p + ω × (v_lin + ω × p)``.
    """
    nv = v.shape[0]
    for f in range(4):
        vl0 = vl1 = vl2 = 0.0
        va0 = va1 = va2 = 0.0
        al0 = al1 = al2 = 0.0
        aa0 = aa1 = aa2 = 0.0
        c = 0
        while c < nv:
            if not chains[f, c]:
                c += 1
                continue
            e = c + 1
            while e < nv and not joint_start[e]:
                e += 1
            for k in range(c, e):
                vk = v[k]
                vl0 += J_world[0, k] * vk
                vl1 += J_world[1, k] * vk
                vl2 += J_world[2, k] * vk
                va0 += J_world[3, k] * vk
                va1 += J_world[4, k] * vk
                va2 += J_world[5, k] * vk
            for k in range(c, e):
                ml0, ml1, ml2 = J_world[0, k], J_world[1, k], J_world[2, k]
                ma0, ma1, ma2 = J_world[3, k], J_world[4, k], J_world[5, k]
                vk = v[k]
                # V x_m M = (ω × m_lin + v × m_ang, ω × m_ang)
                al0 += (va1 * ml2 - va2 * ml1 + vl1 * ma2 - vl2 * ma1) * vk
                al1 += (va2 * ml0 - va0 * ml2 + vl2 * ma0 - vl0 * ma2) * vk
                al2 += (va0 * ml1 - va1 * ml0 + vl0 * ma1 - vl1 * ma0) * vk
                aa0 += (va1 * ma2 - va2 * ma1) * vk
                aa1 += (va2 * ma0 - va0 * ma2) * vk
                aa2 += (va0 * ma1 - va1 * ma0) * vk
            c = e
        px, py, pz = p_feet[f, 0], p_feet[f, 1], p_feet[f, 2]
        # point velocity and spatial acceleration at p
        vp0 = vl0 + va1 * pz - va2 * py
        vp1 = vl1 + va2 * px - va0 * pz
        vp2 = vl2 + va0 * py - va1 * px
        ap0 = al0 + aa1 * pz - aa2 * py
        ap1 = al1 + aa2 * px - aa0 * pz
        ap2 = al2 + aa0 * py - aa1 * px
        dJv[f, 0] = ap0 + va1 * vp2 - va2 * vp1
        dJv[f, 1] = ap1 + va2 * vp0 - va0 * vp2
        dJv[f, 2] = ap2 + va0 * vp1 - va1 * vp0


@numba.njit(**_NJIT)
def state_terms_drift(M_upper: np.ndarray, nle: np.ndarray, J_world: np.ndarray,
                      p0: np.ndarray, p1: np.ndarray, p2: np.ndarray, p3: np.ndarray,
                      chains: np.ndarray, joint_start: np.ndarray, q_in: np.ndarray,
                      v_in: np.ndarray, q: np.ndarray, v: np.ndarray, p_feet: np.ndarray,
                      M: np.ndarray, h: np.ndarray, J_feet: np.ndarray, v_feet: np.ndarray,
                      dJv: np.ndarray) -> None:
    """The robot state's per-tick arithmetic in one call.

    Copies ``q_in, v_in`` into ``q, v`` and the foot positions ``p0..p3`` into
    ``p_feet``, then :func:`state_terms` and :func:`foot_drift`.
    """
    for i in range(q.shape[0]):
        q[i] = q_in[i]
    for i in range(v.shape[0]):
        v[i] = v_in[i]
    for k in range(3):
        p_feet[0, k] = p0[k]
        p_feet[1, k] = p1[k]
        p_feet[2, k] = p2[k]
        p_feet[3, k] = p3[k]
    state_terms(M_upper, nle, J_world, p_feet, chains, v, M, h, J_feet, v_feet)
    foot_drift(J_world, v, p_feet, chains, joint_start, dJv)


@numba.njit(**_NJIT)
def torque_rows(M: np.ndarray, J: np.ndarray, h: np.ndarray, tau_max: np.ndarray,
                C: np.ndarray, l: np.ndarray, u: np.ndarray) -> None:
    """Joint rows ``[M_a, -J_aᵀ]`` of the dynamics into ``C``, bounds ``-h_a ∓ τ_max``."""
    nv = M.shape[0]
    for r in range(6, nv):
        for c in range(nv):
            C[r - 6, c] = M[r, c]
        for c in range(12):
            C[r - 6, nv + c] = -J[c, r]
        hr = -h[r]
        u[r - 6] = hr + tau_max[r - 6]
        l[r - 6] = hr - tau_max[r - 6]


@numba.njit(**_NJIT)
def line_weights(R: np.ndarray, P: np.ndarray, Pr: np.ndarray, a: np.ndarray, w_lin: float,
                 line_weight: float, w: np.ndarray) -> None:
    """Horizontal base-position row weights across a line of stance feet, in place.

    With the feet in the heading frame (yaw of ``R``), ``σ²`` the activation-weighted
    variance of the stance feet's x (y) and ``σ²_ref`` the plain variance of the four
    reference feet's: ``w[0] (w[1]) = w_lin · clip(σ² / (0.25 σ²_ref), line_weight, 1)``
    (``w_lin`` on both when no foot is active). The scalar arithmetic of
    ``BaseTask``'s line weights, in one call.
    """
    c, sn = R[0, 0], R[1, 0]
    sa = sx = sy = sxx = syy = rx = ry = rxx = ryy = 0.0
    for i in range(4):
        px, py = P[i, 0], P[i, 1]
        x, y = c * px + sn * py, -sn * px + c * py
        qx, qy = Pr[i, 0], Pr[i, 1]
        xr, yr = c * qx + sn * qy, -sn * qx + c * qy
        ai = a[i]
        sa += ai
        sx += ai * x
        sy += ai * y
        sxx += ai * x * x
        syy += ai * y * y
        rx += xr
        ry += yr
        rxx += xr * xr
        ryy += yr * yr
    if sa <= 1e-9:
        w[0] = w_lin
        w[1] = w_lin
        return
    var_x = sxx / sa - (sx / sa) ** 2
    var_y = syy / sa - (sy / sa) ** 2
    ref_x = max(rxx / 4 - (rx / 4) ** 2, 1e-12)
    ref_y = max(ryy / 4 - (ry / 4) ** 2, 1e-12)
    w[0] = w_lin * min(1.0, max(line_weight, var_x / (0.25 * ref_x)))
    w[1] = w_lin * min(1.0, max(line_weight, var_y / (0.25 * ref_y)))
