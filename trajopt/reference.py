"""The ``Reference``: time-sampled targets that a controller tracks.

Produced by the heuristic generator (:mod:`trajopt.heuristic`, seed 000's method)
and by the optimizer; consumed by the whole-body controller and the RNEA-PD
baseline. Knots are at times ``t`` (N,); between knots :meth:`Reference.sample`
interpolates:

- joint positions and base position by cubic Hermite splines that use the stored
  derivatives (the base position's world-frame derivative is ``R(q) v_lin``),
- base orientation by quaternion slerp (Pinocchio's ``Quaternion.slerp``, the
  rotation part of ``pin.interpolate`` on the free flyer),
- ``v`` by cubic Hermite with ``a`` as derivative, ``p_feet`` by Hermite with
  ``v_feet``, ``v_feet`` by Hermite with ``a_feet``,
- ``a``, ``a_feet``, ``f_feet`` and ``tau`` linearly, ``contact`` from the knot at
  or before ``t``.

A periodic reference (``period > 0``) repeats its last period beyond the horizon:
for ``t`` in ``[t[-1] − period, t[-1]]`` the state at ``t + k·period`` is the state
at ``t`` moved by the planar rigid motion ``G^k``. ``G`` is the rotation about z by
``dyaw`` and translation that moves the base's planar position at the first knot by
``stride = (dx, dy, dyaw)`` (world frame) — for a reference periodic over its whole
horizon, the base displacement over its first period. Positions are rotated about
the fixed point of ``G`` and translated, world-frame vectors (foot velocities,
accelerations, forces) are rotated, base-frame velocities and joint values are
unchanged. Before ``t[0]``, and after the horizon of a non-periodic reference, the
nearest end knot is held.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, fields

import numba
import numpy as np
import pinocchio as pin

from quadwbc.trajopt.errors import InvalidReference, ReferenceFileError

#: Version of the ``.npz`` layout written by :meth:`Reference.save`.
FILE_FORMAT_VERSION = 1

_ARRAYS = ("t", "q", "v", "a", "p_feet", "v_feet", "a_feet", "contact", "f_feet", "tau")


@dataclass(frozen=True)
class ReferenceSample:
    """The reference at one instant (same meaning and frames as :class:`Reference`).

    Attributes:
        t: Time [s].
        q: Configuration ``(nq,)``.
        v: Velocity ``(nv,)`` (base part in the base frame).
        a: Acceleration ``(nv,)`` (Pinocchio's ``a``, base part in the base frame).
        p_feet: Foot-centre positions in the world [m], ``(4, 3)``.
        v_feet: Foot velocities in the world [m/s], ``(4, 3)``.
        a_feet: Classical foot accelerations in the world [m/s²], ``(4, 3)``.
        contact: Feet in stance, ``(4,)`` bool.
        f_feet: Ground reaction force on each foot, world frame [N], ``(4, 3)``.
        tau: Joint torques [N·m], ``(nj,)``.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    p_feet: np.ndarray
    v_feet: np.ndarray
    a_feet: np.ndarray
    contact: np.ndarray
    f_feet: np.ndarray
    tau: np.ndarray


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@numba.njit(cache=True, nogil=True)
def _sample_kernel(t: float, T: np.ndarray, period: float, block: np.ndarray,
                   quats: np.ndarray, contact: np.ndarray, dyaw: float, c: np.ndarray,
                   last: np.ndarray, nq: int, nv: int, out: np.ndarray,
                   contact_out: np.ndarray) -> None:
    """:meth:`Reference.sample` in one call, into ``out`` (layout of :class:`SampleBuffer`).

    Same scheme and operations as the numpy version it replaced: Hermite/linear
    weights on the packed block of the interval, Eigen's quaternion slerp, and for
    ``k`` periods beyond the horizon the planar motion ``G^k`` (``dyaw = 0``: a
    translation by ``k c``; else a rotation by ``k dyaw`` about the point ``c``, and
    Eigen's rotation-matrix-to-quaternion conversion of ``R_z(k dyaw)``).
    """
    n = T.shape[0]
    t0, t1 = T[0], T[n - 1]
    # -- wrap into the horizon
    k = 0
    if t0 <= t <= t1:
        tw = t
    elif t < t0 or period <= 0:
        tw = t0 if t < t0 else t1
    else:
        k = math.ceil((t - t1) / period - 1e-12)
        tw = min(max(t - k * period, t0), t1)
    # -- interval
    i = last[0]
    if not (T[i] <= tw < T[i + 1]):
        i = np.searchsorted(T, tw, side="right") - 1
        i = min(max(i, 0), n - 2)
        last[0] = i
    h = T[i + 1] - T[i]
    s = (tw - T[i]) / h
    s = min(max(s, 0.0), 1.0)
    s2, s3 = s * s, s * s * s
    w0 = 2 * s3 - 3 * s2 + 1
    w1 = s3 - 2 * s2 + s
    w2 = -2 * s3 + 3 * s2
    w3 = s3 - s2
    w4 = 1.0 - s
    w5 = s
    B = block[i]
    nj = nv - 6
    kx = 3 + nj + nv + 24
    # out = [q (nq), v, a, p_feet (12), v_feet (12), a_feet (12), f_feet (12), tau (nj)]
    o_v = nq
    o_a = o_v + nv
    o_p = o_a + nv
    o_vf = o_p + 12
    o_af = o_vf + 12
    o_f = o_af + 12
    # packed columns: x = [p_base (3), q_j (nj), v (nv), p_feet (12), v_feet (12)],
    # lin = [a (nv), a_feet (12), f_feet (12), tau (nj)]
    dst = np.empty(B.shape[1], np.int64)
    for j in range(3):
        dst[j] = j
    for j in range(nj):
        dst[3 + j] = 7 + j
    for j in range(nv):
        dst[3 + nj + j] = o_v + j
    for j in range(24):
        dst[3 + nj + nv + j] = o_p + j
    for j in range(nv):
        dst[kx + j] = o_a + j
    for j in range(24 + nj):
        dst[kx + nv + j] = o_af + j
    for j in range(kx):
        out[dst[j]] = (w0 * B[0, j] + w1 * B[1, j] + w2 * B[2, j] + w3 * B[3, j]
                       + w4 * B[4, j] + w5 * B[5, j])
    for j in range(kx, B.shape[1]):
        out[dst[j]] = w4 * B[4, j] + w5 * B[5, j]
    # -- orientation: Eigen's slerp between the knots' quaternions (x, y, z, w)
    qa, qb = quats[i], quats[i + 1]
    d = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]
    abs_d = abs(d)
    if abs_d >= 1.0 - 2.220446049250313e-16:
        scale0, scale1 = 1.0 - s, s
    else:
        theta = math.acos(abs_d)
        sin_theta = math.sin(theta)
        scale0 = math.sin((1.0 - s) * theta) / sin_theta
        scale1 = math.sin(s * theta) / sin_theta
    if d < 0.0:
        scale1 = -scale1
    for j in range(4):
        out[3 + j] = scale0 * qa[j] + scale1 * qb[j]
    jc = i + 1 if s >= 1.0 else i
    for f in range(4):
        contact_out[f] = contact[jc, f]
    if k == 0:
        return
    # -- periodic extension by G^k
    if dyaw == 0.0:
        cx, cy = k * c[0], k * c[1]
        out[0] += cx
        out[1] += cy
        for f in range(4):
            out[o_p + 3 * f] += cx
            out[o_p + 3 * f + 1] += cy
        return
    ang = k * dyaw
    cr, sr = math.cos(ang), math.sin(ang)
    # positions about the fixed point c: R2 (p - c) + c
    for j in range(5):
        o = 0 if j == 0 else o_p + 3 * (j - 1)
        x, y = out[o] - c[0], out[o + 1] - c[1]
        out[o] = x * cr + y * -sr + c[0]
        out[o + 1] = x * sr + y * cr + c[1]
    # world-frame vectors (foot velocities, accelerations, forces): R_z
    for j in range(12):
        o = o_vf + 3 * j if j < 4 else (o_af + 3 * (j - 4) if j < 8 else o_f + 3 * (j - 8))
        x, y, z = out[o], out[o + 1], out[o + 2]
        out[o] = cr * x + -sr * y + 0.0 * z
        out[o + 1] = sr * x + cr * y + 0.0 * z
        out[o + 2] = 0.0 * x + 0.0 * y + 1.0 * z
    # quaternion of R_z (Eigen's matrix-to-quaternion), then qz * q
    trace = cr + cr + 1.0
    if trace > 0.0:
        r = math.sqrt(trace + 1.0)
        zw = 0.5 * r
        r = 0.5 / r
        zx = (0.0 - 0.0) * r
        zy = (0.0 - 0.0) * r
        zz = (sr - -sr) * r
    else:  # the largest diagonal entry is R_zz = 1
        r = math.sqrt(1.0 - cr - cr + 1.0)
        zz = 0.5 * r
        r = 0.5 / r
        zw = (sr - -sr) * r
        zx = (0.0 + 0.0) * r
        zy = (0.0 + 0.0) * r
    x, y, z, w = out[3], out[4], out[5], out[6]
    out[3] = zw * x + zx * w + zy * z - zz * y
    out[4] = zw * y + zy * w + zz * x - zx * z
    out[5] = zw * z + zz * w + zx * y - zy * x
    out[6] = zw * w - zx * x - zy * y - zz * z


def _views(flat: np.ndarray, nq: int, nv: int) -> tuple:
    """``q, v, a, p_feet, v_feet, a_feet, f_feet, tau`` as views into ``flat``."""
    o_v = nq
    o_a = o_v + nv
    o_p = o_a + nv
    o_vf, o_af, o_f, o_tau = o_p + 12, o_p + 24, o_p + 36, o_p + 48
    return (flat[:o_v], flat[o_v:o_a], flat[o_a:o_p], flat[o_p:o_vf].reshape(4, 3),
            flat[o_vf:o_af].reshape(4, 3), flat[o_af:o_f].reshape(4, 3),
            flat[o_f:o_tau].reshape(4, 3), flat[o_tau:])


class SampleBuffer:
    """A preallocated, mutable :class:`ReferenceSample` for :meth:`Reference.sample_into`.

    Same attributes, as views into one array that every ``sample_into`` overwrites
    (copy what you keep; :meth:`freeze` returns an independent sample).

    Args:
        nq: Configuration size.
        nv: Velocity size.
    """

    def __init__(self, nq: int, nv: int):
        self.flat = np.zeros(nq + 2 * nv + 48 + nv - 6)
        self.nq, self.nv = nq, nv
        self.t = 0.0
        (self.q, self.v, self.a, self.p_feet, self.v_feet, self.a_feet, self.f_feet,
         self.tau) = _views(self.flat, nq, nv)
        self.contact = np.zeros(4, bool)

    def freeze(self) -> ReferenceSample:
        """An independent :class:`ReferenceSample` with the current values."""
        return _frozen(self.t, self.flat.copy(), self.contact.copy(), self.nq, self.nv)


def _frozen(t: float, flat: np.ndarray, contact: np.ndarray, nq: int, nv: int
            ) -> ReferenceSample:
    q, v, a, p_feet, v_feet, a_feet, f_feet, tau = _views(flat, nq, nv)
    return ReferenceSample(t=t, q=q, v=v, a=a, p_feet=p_feet, v_feet=v_feet, a_feet=a_feet,
                           contact=contact, f_feet=f_feet, tau=tau)


@dataclass(frozen=True, eq=False)
class Reference:
    """Time-sampled motion targets for one robot.

    Attributes:
        robot_name: Registry name of the robot.
        gait: Gait name (``"trot"``, ...).
        frequency: Gait frequency [Hz].
        t: Knot times [s], ``(N,)`` strictly increasing.
        q: Configurations ``[p_base_world, quat xyzw, joints]``, ``(N, nq)``.
        v: Velocities ``[v_base_in_base, omega_base_in_base, joints]``, ``(N, nv)``.
        a: Accelerations (Pinocchio's ``a = dv/dt``), ``(N, nv)``.
        p_feet: Foot-centre positions in the world [m], ``(N, 4, 3)``.
        v_feet: Foot velocities in the world [m/s], ``(N, 4, 3)``.
        a_feet: Classical foot accelerations in the world [m/s²], ``(N, 4, 3)``.
        contact: Feet in stance, ``(N, 4)`` bool.
        f_feet: Ground reaction force on each foot (on the robot), world [N], ``(N, 4, 3)``.
        tau: Joint torques from Pinocchio RNEA with ``f_feet`` as external forces
            [N·m], ``(N, nj)``.
        period: Repetition period [s]; 0 if the reference is not periodic.
        stride: Planar motion per period ``(dx, dy, dyaw)`` [m, m, rad], world frame,
            as applied to the first knot's base pose (module docstring); zeros if
            not periodic.
        duty_factor: Duty factor of the gait (NaN if unknown).
        phase_offsets: Phase offsets of the gait (LF, RF, LH, RH), empty if unknown.
        speed: Commanded ``(vx, vy, yaw_rate)`` in the heading frame [m/s, m/s, rad/s].
        source: Who produced it (``"heuristic"``, ``"trajopt"``, ...).

    Raises:
        InvalidReference: Inconsistent shapes, non-increasing or non-finite times,
            a negative period, or a periodic reference shorter than one period.
    """

    robot_name: str
    gait: str
    frequency: float
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    p_feet: np.ndarray
    v_feet: np.ndarray
    a_feet: np.ndarray
    contact: np.ndarray
    f_feet: np.ndarray
    tau: np.ndarray
    period: float = 0.0
    stride: tuple[float, float, float] = (0.0, 0.0, 0.0)
    duty_factor: float = float("nan")
    phase_offsets: tuple[float, ...] = ()
    speed: tuple[float, float, float] = (0.0, 0.0, 0.0)
    source: str = ""

    def __post_init__(self):
        for name in _ARRAYS:
            dtype = bool if name == "contact" else float
            arr = np.array(getattr(self, name), dtype=dtype)  # a private copy
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        t = self.t
        if t.ndim != 1 or len(t) < 2:
            raise InvalidReference("t", f"need a 1-D array of >= 2 times, got shape {t.shape}")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise InvalidReference("t", "times must be finite and strictly increasing")
        n = len(t)
        if self.q.ndim != 2 or self.q.shape[0] != n or self.q.shape[1] < 7:
            raise InvalidReference("q", f"expected shape ({n}, nq >= 7), got {self.q.shape}")
        nq = self.q.shape[1]
        nv = nq - 1
        shapes = {
            "v": (n, nv), "a": (n, nv), "p_feet": (n, 4, 3), "v_feet": (n, 4, 3),
            "a_feet": (n, 4, 3), "contact": (n, 4), "f_feet": (n, 4, 3), "tau": (n, nv - 6),
        }
        for name, shape in shapes.items():
            if getattr(self, name).shape != shape:
                raise InvalidReference(
                    name, f"expected shape {shape} (N = {n}, nq = {nq}), "
                    f"got {getattr(self, name).shape}"
                )
        for name in _ARRAYS:
            if name != "contact" and not np.all(np.isfinite(getattr(self, name))):
                raise InvalidReference(name, "contains NaN or infinite values")
        quat_norm = np.linalg.norm(self.q[:, 3:7], axis=1)
        if np.any(np.abs(quat_norm - 1.0) > 1e-6):
            raise InvalidReference("q", "base quaternions (q[:, 3:7]) must have unit norm")
        if not (math.isfinite(self.frequency) and self.frequency > 0):
            raise InvalidReference("frequency", f"must be > 0 [Hz], got {self.frequency}")
        if not (math.isfinite(self.period) and self.period >= 0):
            raise InvalidReference("period", f"must be >= 0 [s] (0: not periodic), "
                                   f"got {self.period}")
        stride = tuple(float(s) for s in self.stride)
        if len(stride) != 3 or not all(math.isfinite(s) for s in stride):
            raise InvalidReference("stride", f"expected 3 finite values (dx, dy, dyaw), "
                                   f"got {self.stride}")
        if self.period > 0 and t[-1] - t[0] < self.period * (1 - 1e-9):
            raise InvalidReference(
                "period", f"a periodic reference must span at least one period "
                f"({self.period:g} s); it spans {t[-1] - t[0]:g} s"
            )
        object.__setattr__(self, "stride", stride)
        object.__setattr__(self, "speed", tuple(float(s) for s in self.speed))
        object.__setattr__(self, "phase_offsets", tuple(float(s) for s in self.phase_offsets))
        object.__setattr__(self, "frequency", float(self.frequency))
        object.__setattr__(self, "period", float(self.period))
        object.__setattr__(self, "duty_factor", float(self.duty_factor))
        # Base velocity in the world frame at every knot (for the position Hermite).
        R = np.array([pin.Quaternion(*qq[[3, 0, 1, 2]]).matrix() for qq in self.q[:, 3:7]])
        object.__setattr__(self, "_v_base_world", np.einsum("nij,nj->ni", R, self.v[:, :3]))
        object.__setattr__(self, "_G", self._stride_motion())
        # Packed columns for sample(): Hermite values / derivatives, and linear ones.
        n_ = len(t)
        vbw = self._v_base_world
        object.__setattr__(self, "_herm_x", np.hstack([
            self.q[:, :3], self.q[:, 7:], self.v, self.p_feet.reshape(n_, 12),
            self.v_feet.reshape(n_, 12)]))
        object.__setattr__(self, "_herm_dx", np.hstack([
            vbw, self.v[:, 6:], self.a, self.v_feet.reshape(n_, 12),
            self.a_feet.reshape(n_, 12)]))
        L = np.hstack([self.a, self.a_feet.reshape(n_, 12), self.f_feet.reshape(n_, 12),
                       self.tau])
        X, DX = self._herm_x, self._herm_dx
        hs = np.diff(t)[:, None]
        kx, kl = X.shape[1], L.shape[1]
        block = np.zeros((n_ - 1, 6, kx + kl))
        block[:, 0, :kx] = X[:-1]
        block[:, 1, :kx] = hs * DX[:-1]
        block[:, 2, :kx] = X[1:]
        block[:, 3, :kx] = hs * DX[1:]
        block[:, 4, kx:] = L[:-1]
        block[:, 5, kx:] = L[1:]
        object.__setattr__(self, "_block", block)
        object.__setattr__(self, "_kx", kx)
        object.__setattr__(self, "_quats", np.ascontiguousarray(self.q[:, 3:7]))
        object.__setattr__(self, "_last_i", np.zeros(1, np.int64))
        dyaw, c_or_d, _ = self._G
        object.__setattr__(self, "_g_dyaw", float(dyaw))
        object.__setattr__(self, "_g_c", np.array(c_or_d, float))

    # ------------------------------------------------------------------ basics
    @property
    def n(self) -> int:
        """Number of knots."""
        return len(self.t)

    @property
    def nq(self) -> int:
        """Configuration size."""
        return self.q.shape[1]

    @property
    def nv(self) -> int:
        """Velocity size."""
        return self.v.shape[1]

    @property
    def duration(self) -> float:
        """Horizon length ``t[-1] − t[0]`` [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def periodic(self) -> bool:
        """Whether :meth:`sample` extends the reference periodically."""
        return self.period > 0

    def gait_schedule(self):
        """The :class:`trajopt.GaitSchedule` this reference was made with.

        Raises:
            InvalidReference: The duty factor or phase offsets were not recorded.
        """
        from quadwbc.trajopt.gait import GaitSchedule

        if not math.isfinite(self.duty_factor) or len(self.phase_offsets) != 4:
            raise InvalidReference("duty_factor", "this reference carries no gait parameters")
        return GaitSchedule(self.gait, self.frequency, self.duty_factor, self.phase_offsets)

    # ------------------------------------------------------------- periodicity
    def _stride_motion(self) -> tuple[float, np.ndarray, np.ndarray]:
        """``G``: rotation angle, 2-D fixed point (or translation), per period."""
        dx, dy, dyaw = self.stride
        p0 = self.q[0, :2]
        d = np.array([dx, dy])
        if abs(dyaw) < 1e-12:
            return 0.0, d, p0
        # p' = R (p − p0) + p0 + d = R (p − c) + c  with (I − R) c = p0 + d − R p0.
        R2 = _rot_z(dyaw)[:2, :2]
        c = np.linalg.solve(np.eye(2) - R2, p0 + d - R2 @ p0)
        return dyaw, c, p0

    def repeated(self, periods: int) -> Reference:
        """This periodic reference over ``periods`` periods, as knots.

        The knots of the last period (``t > t[-1] − period``) are appended ``k = 1 …
        periods − 1`` times, at ``t + k·period`` and moved by ``G^k`` (module
        docstring): the result samples like this reference's periodic extension and
        is periodic itself with period ``periods · period`` and the stride ``G^periods``
        of the first base pose.

        Raises:
            InvalidReference: Not periodic, or ``periods`` not an integer >= 1.
        """
        if isinstance(periods, bool) or not isinstance(periods, (int, np.integer)) \
                or periods < 1:
            raise InvalidReference("periods", f"must be an integer >= 1, got {periods!r}")
        if not self.periodic:
            raise InvalidReference("period", "only a periodic reference can be repeated")
        if periods == 1:
            return self
        tail = np.flatnonzero(self.t > self.t[-1] - self.period * (1 - 1e-9))
        dyaw, c, p0 = self._G
        parts = {name: [getattr(self, name)] for name in _ARRAYS}
        for k in range(1, periods):
            q = self.q[tail].copy()
            p_feet = self.p_feet[tail].copy()
            vectors = {n: getattr(self, n)[tail].copy() for n in ("v_feet", "a_feet", "f_feet")}
            if dyaw == 0.0:
                q[:, :2] += k * c
                p_feet[..., :2] += k * c
            else:
                R = _rot_z(k * dyaw)
                q[:, :2] = (q[:, :2] - c) @ R[:2, :2].T + c
                p_feet[..., :2] = (p_feet[..., :2] - c) @ R[:2, :2].T + c
                for arr in vectors.values():
                    arr[...] = arr @ R.T
                sz, cz = math.sin(k * dyaw / 2), math.cos(k * dyaw / 2)
                x, y, z, w = q[:, 3].copy(), q[:, 4].copy(), q[:, 5].copy(), q[:, 6].copy()
                q[:, 3], q[:, 4] = cz * x - sz * y, cz * y + sz * x  # R_z(k dyaw) ⊗ q
                q[:, 5], q[:, 6] = cz * z + sz * w, cz * w - sz * z
            moved = {"t": self.t[tail] + k * self.period, "q": q, "p_feet": p_feet, **vectors}
            for name in _ARRAYS:
                parts[name].append(moved[name] if name in moved else getattr(self, name)[tail])
        arrays = {name: np.concatenate(v) for name, v in parts.items()}
        if dyaw == 0.0:
            d = periods * c
        else:  # G^periods moves the first base position by R_n (p0 − c) + c − p0
            d = _rot_z(periods * dyaw)[:2, :2] @ (p0 - c) + c - p0
        meta = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in _ARRAYS}
        meta.update(period=periods * self.period,
                    stride=(float(d[0]), float(d[1]), periods * float(self.stride[2])))
        return Reference(**meta, **arrays)

    # ----------------------------------------------------------------- sample
    def sample(self, t: float) -> ReferenceSample:
        """The reference at time ``t`` (see the module docstring for the scheme).

        Args:
            t: Time [s]; any real value (periodic extension or hold outside the horizon).
        """
        t = float(t)
        nq, nv = self.q.shape[1], self.v.shape[1]
        flat = np.empty(nq + 2 * nv + 48 + nv - 6)
        contact = np.empty(4, bool)
        _sample_kernel(t, self.t, self.period, self._block, self._quats, self.contact,
                       self._g_dyaw, self._g_c, self._last_i, nq, nv, flat, contact)
        return _frozen(t, flat, contact, nq, nv)

    def new_sample_buffer(self) -> SampleBuffer:
        """A :class:`SampleBuffer` sized for this reference (for :meth:`sample_into`)."""
        return SampleBuffer(self.nq, self.nv)

    def sample_into(self, t: float, out: SampleBuffer) -> SampleBuffer:
        """:meth:`sample` written into a preallocated buffer (no allocation; one kernel).

        The controllers' per-tick path: about 2 µs against 20 µs for building a new
        :class:`ReferenceSample` from numpy pieces. ``out`` is overwritten.

        Args:
            t: Time [s].
            out: A buffer from :meth:`new_sample_buffer`.

        Returns:
            ``out``.
        """
        t = float(t)
        _sample_kernel(t, self.t, self.period, self._block, self._quats, self.contact,
                       self._g_dyaw, self._g_c, self._last_i, self.q.shape[1],
                       self.v.shape[1], out.flat, out.contact)
        out.t = t
        return out

    # ------------------------------------------------------------------ files
    def metadata(self) -> dict:
        """The scalar fields as a JSON-serializable dict (floats round-trip exactly)."""
        return {
            "format": "quadwbc.Reference",
            "version": FILE_FORMAT_VERSION,
            "robot_name": self.robot_name,
            "gait": self.gait,
            "frequency": self.frequency,
            "period": self.period,
            "stride": list(self.stride),
            "duty_factor": None if math.isnan(self.duty_factor) else self.duty_factor,
            "phase_offsets": list(self.phase_offsets),
            "speed": list(self.speed),
            "source": self.source,
        }

    def save(self, path: str | os.PathLike) -> None:
        """Write an ``.npz`` (no pickle): the arrays plus JSON metadata.

        Raises:
            ReferenceFileError: The file cannot be written.
        """
        arrays = {name: getattr(self, name) for name in _ARRAYS}
        arrays["metadata"] = np.array(json.dumps(self.metadata()))
        try:
            with open(path, "wb") as fh:
                np.savez(fh, **arrays)
        except OSError as exc:
            raise ReferenceFileError(str(path), f"cannot write: {exc.strerror or exc}") from exc

    @classmethod
    def load(cls, path: str | os.PathLike) -> Reference:
        """Read a file written by :meth:`save` (with ``allow_pickle=False``).

        Raises:
            ReferenceFileError: Missing, unreadable or not a reference file.
        """
        path = str(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                if "metadata" not in z.files:
                    raise ReferenceFileError(path, "not a quadwbc reference (no metadata)")
                meta = json.loads(str(z["metadata"]))
                missing = [k for k in _ARRAYS if k not in z.files]
                if missing:
                    raise ReferenceFileError(path, f"missing arrays: {', '.join(missing)}")
                arrays = {k: z[k] for k in _ARRAYS}
        except FileNotFoundError as exc:
            raise ReferenceFileError(path, "no such file") from exc
        except (OSError, ValueError) as exc:
            raise ReferenceFileError(path, f"cannot read as .npz: {exc}") from exc
        if meta.get("format") != "quadwbc.Reference":
            raise ReferenceFileError(path, "not a quadwbc reference (wrong format tag)")
        if meta.get("version") != FILE_FORMAT_VERSION:
            raise ReferenceFileError(
                path, f"file format version {meta.get('version')} is not supported "
                f"(this code reads {FILE_FORMAT_VERSION})"
            )
        try:
            duty = meta["duty_factor"]
            kwargs = dict(
                robot_name=meta["robot_name"], gait=meta["gait"], frequency=meta["frequency"],
                period=meta["period"], stride=tuple(meta["stride"]),
                duty_factor=float("nan") if duty is None else duty,
                phase_offsets=tuple(meta["phase_offsets"]), speed=tuple(meta["speed"]),
                source=meta["source"],
            )
        except KeyError as exc:
            raise ReferenceFileError(path, f"metadata lacks the key {exc}") from exc
        return cls(**kwargs, **arrays)

    def equals(self, other: Reference) -> bool:
        """Exact equality of every field (arrays bit for bit)."""
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray):
                if a.shape != b.shape or a.dtype != b.dtype or not np.array_equal(a, b):
                    return False
            elif isinstance(a, float) and math.isnan(a):
                if not (isinstance(b, float) and math.isnan(b)):
                    return False
            elif a != b:
                return False
        return True
