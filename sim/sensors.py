"""Virtual sensors (the bionic-robot paper's Virtual Sensor Model): encoders, IMU, feet.

``SensorSuite.read(simulator)`` returns ``models.SensorReadings`` with ``ground_truth``
filled. A sensor left as None reads exactly (``SensorSuite(robot)`` is the ideal suite);
``SensorSuite.realistic(robot, seed)`` turns every model on with the documented defaults.
Each sensor samples at its own rate (``rate_hz``; None: at every read) and holds its last
sample in between. All randomness comes from ``numpy.random.default_rng`` streams spawned
from one ``seed`` (one stream per sensor, so switching one sensor off does not change the
noise of the others); ``reset()`` restarts them, so the same seed reproduces a run.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numba
import numpy as np
import pinocchio as pin

from quadwbc.models import Robot, SensorReadings, State
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.views import readonly_view


@numba.njit(cache=True, nogil=True)
def specific_force(q, v, a, g):  # pragma: no cover - compiled
    """Specific force ``f = acc - R^T g`` of the base, in the base frame [m/s^2].

    ``acc = a_lin + ω × v_lin`` is the base's classical acceleration from the spatial
    ``a``, ``v``; ``R`` comes from the quaternion ``q[3:7]`` (xyzw) with the operations of
    Eigen's ``toRotationMatrix``.
    """
    x, y, z, w = q[3], q[4], q[5], q[6]
    tx, ty, tz = 2.0 * x, 2.0 * y, 2.0 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    R00, R01, R02 = 1.0 - (tyy + tzz), txy - twz, txz + twy
    R10, R11, R12 = txy + twz, 1.0 - (txx + tzz), tyz - twx
    R20, R21, R22 = txz - twy, tyz + twx, 1.0 - (txx + tyy)
    wx, wy, wz, ux, uy, uz = v[3], v[4], v[5], v[0], v[1], v[2]
    acc0 = a[0] + wy * uz - wz * uy
    acc1 = a[1] + wz * ux - wx * uz
    acc2 = a[2] + wx * uy - wy * ux
    return (acc0 - (R00 * g[0] + R10 * g[1] + R20 * g[2]),
            acc1 - (R01 * g[0] + R11 * g[1] + R21 * g[2]),
            acc2 - (R02 * g[0] + R12 * g[1] + R22 * g[2]))


@numba.njit(cache=True, nogil=True)
def normal_force_reading(F, normal, i):  # pragma: no cover - compiled
    """Normal contact force of foot ``i`` [N]: ``max(F_i . n_i, 0)``."""
    fn = F[i, 0] * normal[i, 0] + F[i, 1] * normal[i, 1] + F[i, 2] * normal[i, 2]
    return fn if fn > 0.0 else 0.0


@numba.njit(cache=True, nogil=True)
def _exact_readings(q: np.ndarray, v: np.ndarray, a: np.ndarray, F: np.ndarray,
                    normal: np.ndarray, g: np.ndarray, out: np.ndarray
                    ) -> None:  # pragma: no cover - compiled
    """The exact readings into ``out``, in the order of ``_reading_views``.

    Joint positions and velocities, gyro, :func:`specific_force`, orientation,
    :func:`normal_force_reading` per foot, then the true ``q`` and ``v``.
    """
    nq, nv = q.shape[0], v.shape[0]
    nj = nv - 6
    for j in range(nj):
        out[j] = q[7 + j]
        out[nj + j] = v[6 + j]
    o = 2 * nj
    out[o], out[o + 1], out[o + 2] = v[3], v[4], v[5]
    out[o + 3], out[o + 4], out[o + 5] = specific_force(q, v, a, g)
    for j in range(4):
        out[o + 6 + j] = q[3 + j]
    for i in range(4):
        out[o + 10 + i] = normal_force_reading(F, normal, i)
    o += 14
    for j in range(nq):
        out[o + j] = q[j]
    for j in range(nv):
        out[o + nq + j] = v[j]


@numba.njit(cache=True, nogil=True)
def _normal_forces(F, normal, out):  # pragma: no cover - compiled
    for i in range(out.shape[0]):
        out[i] = normal_force_reading(F, normal, i)


def _reading_views(flat: np.ndarray, nq: int, nv: int) -> tuple:
    nj = nv - 6
    o = 2 * nj
    return (flat[:nj], flat[nj:o], flat[o:o + 3], flat[o + 3:o + 6], flat[o + 6:o + 10],
            flat[o + 10:o + 14], flat[o + 14:o + 14 + nq], flat[o + 14 + nq:])


def _check_rate(name: str, rate_hz: float | None) -> None:
    if rate_hz is not None and not (math.isfinite(rate_hz) and rate_hz > 0):
        raise InvalidParameter(f"{name}.rate_hz", rate_hz, "> 0 Hz or None (every read)")


def _check_nonneg(name: str, value: float) -> None:
    if not (math.isfinite(value) and value >= 0):
        raise InvalidParameter(name, value, "a finite value >= 0")


@dataclass(frozen=True)
class EncoderModel:
    """Joint encoders: quantised positions, noisy drive velocities.

    ``q_meas = res * round((q + n_q) / res)``, ``v_meas = v + n_v`` with white Gaussian
    ``n_q ~ N(0, noise_std^2)``, ``n_v ~ N(0, velocity_noise_std^2)``.

    Attributes:
        resolution: Quantisation step [rad] (0: none). Default 2 pi / 2^16 (16-bit).
        noise_std: Position noise [rad].
        velocity_noise_std: Velocity noise [rad/s].
        rate_hz: Sample rate [Hz] (None: every read).
    """

    resolution: float = 2.0 * math.pi / 2**16
    noise_std: float = 0.0
    velocity_noise_std: float = 0.01
    rate_hz: float | None = None

    def __post_init__(self):
        _check_nonneg("EncoderModel.resolution", self.resolution)
        _check_nonneg("EncoderModel.noise_std", self.noise_std)
        _check_nonneg("EncoderModel.velocity_noise_std", self.velocity_noise_std)
        _check_rate("EncoderModel", self.rate_hz)


@dataclass(frozen=True)
class ImuModel:
    """IMU at the base origin, aligned with the base frame.

    Gyro ``omega_meas = omega_base_in_base + b_g + n_g``; accelerometer
    ``f_meas = R^T (a_base_world - g) + b_a + n_a`` (specific force in the IMU frame, with
    the classical base acceleration of the last physics step); orientation
    ``R_meas = R exp(n_R)``. Biases are constant per run, drawn at reset from
    ``N(0, bias_std^2)``; noises are white Gaussian.

    Attributes:
        gyro_noise_std: [rad/s].
        gyro_bias_std: [rad/s].
        accel_noise_std: [m/s^2].
        accel_bias_std: [m/s^2].
        orientation_noise_std: Attitude noise per axis [rad].
        rate_hz: Sample rate [Hz] (None: every read).
    """

    gyro_noise_std: float = 0.005
    gyro_bias_std: float = 0.002
    accel_noise_std: float = 0.05
    accel_bias_std: float = 0.05
    orientation_noise_std: float = 0.002
    rate_hz: float | None = None

    def __post_init__(self):
        for name in ("gyro_noise_std", "gyro_bias_std", "accel_noise_std", "accel_bias_std",
                     "orientation_noise_std"):
            _check_nonneg(f"ImuModel.{name}", getattr(self, name))
        _check_rate("ImuModel", self.rate_hz)


@dataclass(frozen=True)
class FootForceSensor:
    """Foot force sensor after the five-bar paper's FSR 406 (range 0.1-20 N, +-5-10 % error).

    It measures the normal contact force ``F_n``: ``y = clip(g_i F_n + n, 0, range_max)``,
    and 0 below ``range_min``; ``g_i`` is a per-sensor gain drawn at reset uniformly in
    ``[1 - gain_error, 1 + gain_error]`` (calibration error), ``n ~ N(0, (noise_rel F_n)^2)``.

    Attributes:
        range_min: Smallest force that registers [N].
        range_max: Saturation [N] (the five-bar paper's FSR 406: 20 N; see :meth:`for_robot`).
        gain_error: Half-width of the relative gain error (0.075: the middle of +-5-10 %).
        noise_rel: Relative white noise.
        rate_hz: Sample rate [Hz] (None: every read; the five-bar paper's ADS1115 tops at 860 Hz).
    """

    range_min: float = 0.1
    range_max: float = 20.0
    gain_error: float = 0.075
    noise_rel: float = 0.02
    rate_hz: float | None = None

    def __post_init__(self):
        _check_nonneg("FootForceSensor.range_min", self.range_min)
        if not (math.isfinite(self.range_max) and self.range_max > self.range_min):
            raise InvalidParameter("FootForceSensor.range_max", self.range_max,
                                   f"> range_min = {self.range_min} N")
        if not (0 <= self.gain_error < 1):
            raise InvalidParameter("FootForceSensor.gain_error", self.gain_error, "in [0, 1)")
        _check_nonneg("FootForceSensor.noise_rel", self.noise_rel)
        _check_rate("FootForceSensor", self.rate_hz)

    @classmethod
    def for_robot(cls, robot: Robot, headroom: float = 3.0, **kw) -> FootForceSensor:
        """A sensor whose range covers the robot: ``range_max = headroom * m g / 2``.

        (Two feet carry the weight in a trot; the FSR 406's 20 N suits the five-bar paper's ~2.7 kg
        robot but saturates under a 13 kg Go1.)
        """
        return cls(range_max=headroom * robot.weight / 2.0, **kw)


@dataclass(frozen=True)
class ContactSwitch:
    """Binary foot contact: ``F_n > threshold``.

    Attributes:
        threshold: Normal force that closes the switch [N].
        rate_hz: Sample rate [Hz] (None: every read).
    """

    threshold: float = 1.0
    rate_hz: float | None = None

    def __post_init__(self):
        _check_nonneg("ContactSwitch.threshold", self.threshold)
        _check_rate("ContactSwitch", self.rate_hz)


class _Held:
    """Sample-and-hold at ``rate_hz``."""

    def __init__(self, rate_hz: float | None):
        self.period = None if rate_hz is None else 1.0 / rate_hz
        self.reset()

    def reset(self) -> None:
        self.next_t = -math.inf
        self.value = None

    def due(self, t: float) -> bool:
        if self.period is None or t >= self.next_t - 1e-12:
            if self.period is not None:
                k = math.floor(t / self.period + 1e-9)
                self.next_t = (k + 1) * self.period
            return True
        return False


class SensorSuite:
    """All sensors of one robot.

    Args:
        robot: The robot.
        encoders: Encoder model (None: exact).
        imu: IMU model (None: exact).
        foot_force: Foot force sensor model (None: exact normal force).
        contact_switch: Contact switch model (None: the simulator's penetration flags).
        seed: Seed of the noise streams.
    """

    def __init__(self, robot: Robot, encoders: EncoderModel | None = None,
                 imu: ImuModel | None = None, foot_force: FootForceSensor | None = None,
                 contact_switch: ContactSwitch | None = None, seed: int = 0):
        self.robot = robot
        self.encoders = encoders
        self.imu = imu
        self.foot_force = foot_force
        self.contact_switch = contact_switch
        self.seed = int(seed)
        self._g = np.ascontiguousarray(robot.gravity, dtype=float)
        nq, nv = robot.nq, robot.nv
        self._n_flat = 2 * nv - 12 + 14 + nq + nv
        # load the compiled reader now (numba's cache), not in the first tick: with the
        # argument types of read() (read-only state views, per-foot arena column views)
        q0 = np.zeros(nq)
        q0[6] = 1.0
        arena = np.zeros((4, 6))
        q0, v0, a0, F0 = (readonly_view(x) for x in (q0, np.zeros(nv), np.zeros(nv), arena[:, :3]))
        _exact_readings(q0, v0, a0, F0, arena[:, 3:], self._g, np.empty(self._n_flat))
        self._held = {
            "enc": _Held(encoders.rate_hz if encoders else None),
            "imu": _Held(imu.rate_hz if imu else None),
            "fsr": _Held(foot_force.rate_hz if foot_force else None),
            "sw": _Held(contact_switch.rate_hz if contact_switch else None),
        }
        self.reset()

    @classmethod
    def realistic(cls, robot: Robot, seed: int = 0, foot_force_range: float | None = None
                  ) -> SensorSuite:
        """Every model on with its defaults.

        The FSR range comes from :meth:`FootForceSensor.for_robot` unless
        ``foot_force_range`` [N] is given.
        """
        fsr = FootForceSensor.for_robot(robot) if foot_force_range is None else \
            FootForceSensor(range_max=foot_force_range)
        return cls(robot, EncoderModel(), ImuModel(), fsr, ContactSwitch(), seed=seed)

    def reset(self) -> None:
        """Restart the noise streams, redraw the biases and gains, clear held samples."""
        streams = np.random.SeedSequence(self.seed).spawn(4)
        self.rng_enc, self.rng_imu, self.rng_fsr, self.rng_sw = (
            np.random.default_rng(s) for s in streams
        )
        if self.imu is not None:
            self.gyro_bias = self.rng_imu.normal(0.0, self.imu.gyro_bias_std, 3)
            self.accel_bias = self.rng_imu.normal(0.0, self.imu.accel_bias_std, 3)
        else:
            self.gyro_bias = np.zeros(3)
            self.accel_bias = np.zeros(3)
        if self.foot_force is not None:
            e = self.foot_force.gain_error
            self.fsr_gain = self.rng_fsr.uniform(1.0 - e, 1.0 + e, 4)
        else:
            self.fsr_gain = np.ones(4)
        for h in self._held.values():
            h.reset()

    # -- true quantities -----------------------------------------------------------------
    def true_specific_force(self, sim) -> np.ndarray:
        """``R^T (a_world - g)`` of the base [m/s^2] from the last physics step."""
        return np.array(specific_force(sim.q_view, sim.v_view, sim.acceleration_view, self._g))

    @staticmethod
    def true_normal_forces(sim) -> np.ndarray:
        """Normal contact force per foot [N], ``max(F . n, 0)`` with the terrain normal."""
        out = np.empty(len(sim.contact_flags_view))
        _normal_forces(sim.contact_forces_view, sim.contact.normal, out)
        return out

    # -- models ----------------------------------------------------------------------------
    def _encoders(self, q_j, v_j):
        m = self.encoders
        rng = self.rng_enc
        qm = q_j + (rng.normal(0.0, m.noise_std, q_j.shape) if m.noise_std else 0.0)
        if m.resolution:
            qm = m.resolution * np.round(qm / m.resolution)
        vm = v_j + (rng.normal(0.0, m.velocity_noise_std, v_j.shape)
                    if m.velocity_noise_std else 0.0)
        return qm, vm

    def _imu(self, gyro, acc, quat):
        m = self.imu
        rng = self.rng_imu
        gyro = gyro + self.gyro_bias + rng.normal(0.0, m.gyro_noise_std, 3)
        acc = acc + self.accel_bias + rng.normal(0.0, m.accel_noise_std, 3)
        if m.orientation_noise_std:
            dR = pin.exp3(rng.normal(0.0, m.orientation_noise_std, 3))
            R = pin.Quaternion(quat).toRotationMatrix() @ dR
            quat = pin.Quaternion(R).coeffs().copy()
        return gyro, acc, quat

    def _fsr(self, fn):
        m = self.foot_force
        y = self.fsr_gain * fn
        if m.noise_rel:
            y = y + self.rng_fsr.normal(0.0, 1.0, 4) * m.noise_rel * fn
        y = np.clip(y, 0.0, m.range_max)
        y[fn < m.range_min] = 0.0
        return y

    def _sample(self, key: str, t: float, measure):
        """The held sample of sensor ``key``, renewed by ``measure()`` when due."""
        h = self._held[key]
        if h.due(t) or h.value is None:
            h.value = measure()
        return h.value

    @property
    def ideal(self) -> bool:
        """Whether every sensor reads exactly (no model set)."""
        return (self.encoders is None and self.imu is None and self.foot_force is None
                and self.contact_switch is None)

    def read(self, sim) -> SensorReadings:
        """Readings at the simulator's current state (each sensor at its own rate).

        One path: the exact readings (one compiled call into one fresh array), then each
        sensor that has a model replaces its exact value by its held model sample.
        """
        t = sim.t
        q, v = sim.q_view, sim.v_view
        nq, nv = q.shape[0], v.shape[0]
        flat = np.empty(self._n_flat)
        _exact_readings(q, v, sim.acceleration_view, sim.contact_forces_view,
                        sim.contact.normal, self._g, flat)
        qj, vj, gyro, acc, quat, fn, q_gt, v_gt = _reading_views(flat, nq, nv)
        contact = sim.contact_flags
        if self.encoders is not None:
            qj, vj = (x.copy() for x in self._sample("enc", t, lambda: self._encoders(qj, vj)))
        if self.imu is not None:
            gyro, acc, quat = (x.copy() for x in
                               self._sample("imu", t, lambda: self._imu(gyro, acc, quat)))
        if self.contact_switch is not None:
            thr = self.contact_switch.threshold
            contact = self._sample("sw", t, lambda: fn > thr).copy()
        if self.foot_force is not None:
            fn = self._sample("fsr", t, lambda: self._fsr(fn)).copy()
        return SensorReadings(
            t=t, q_joints=qj, v_joints=vj, imu_angular_velocity_in_imu=gyro,
            imu_specific_force_in_imu=acc, imu_orientation_xyzw=quat, foot_force_normal=fn,
            contact=contact, ground_truth=State(t, q_gt, v_gt))

    def describe(self) -> dict:
        """JSON-able description."""

        def d(x):
            return None if x is None else asdict(x)

        return {"seed": self.seed, "encoders": d(self.encoders), "imu": d(self.imu),
                "foot_force": d(self.foot_force), "contact_switch": d(self.contact_switch)}
