"""Virtual sensors (seed 000's Virtual Sensor Model): encoders, IMU, foot force, contact.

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
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from models import Robot, SensorReadings, State
from sim.errors import InvalidParameter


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
    """Foot force sensor after seed 001's FSR 406 (range 0.1-20 N, +-5-10 % error).

    It measures the normal contact force ``F_n``: ``y = clip(g_i F_n + n, 0, range_max)``,
    and 0 below ``range_min``; ``g_i`` is a per-sensor gain drawn at reset uniformly in
    ``[1 - gain_error, 1 + gain_error]`` (calibration error), ``n ~ N(0, (noise_rel F_n)^2)``.

    Attributes:
        range_min: Smallest force that registers [N].
        range_max: Saturation [N] (seed 001's FSR 406: 20 N; see :meth:`for_robot`).
        gain_error: Half-width of the relative gain error (0.075: the middle of +-5-10 %).
        noise_rel: Relative white noise.
        rate_hz: Sample rate [Hz] (None: every read; the seed's ADS1115 tops at 860 Hz).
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

        (Two feet carry the weight in a trot; the FSR 406's 20 N suits seed 001's ~2.7 kg
        robot but saturates under a 13 kg Go1.)
        """
        return cls(range_max=headroom * robot.mass * 9.81 / 2.0, **kw)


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
        self._g = np.asarray(robot.gravity, dtype=float)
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
        q, v = sim._q, sim._v
        a = sim._a_last
        R = pin.Quaternion(q[3:7]).toRotationMatrix()
        wx, wy, wz, ux, uy, uz = v[3], v[4], v[5], v[0], v[1], v[2]
        acc = np.array([a[0] + wy * uz - wz * uy, a[1] + wz * ux - wx * uz,
                        a[2] + wx * uy - wy * ux])
        return acc - R.T @ self._g

    @staticmethod
    def true_normal_forces(sim) -> np.ndarray:
        """Normal contact force per foot [N], ``F . n`` with the terrain normal."""
        F = sim.contact_forces
        n = sim.contact.normal
        return np.maximum(np.einsum("ij,ij->i", F, n), 0.0)

    # -- reading ---------------------------------------------------------------------------
    def _encoders(self, q_j, v_j):
        m = self.encoders
        if m is None:
            return q_j.copy(), v_j.copy()
        rng = self.rng_enc
        qm = q_j + (rng.normal(0.0, m.noise_std, q_j.shape) if m.noise_std else 0.0)
        if m.resolution:
            qm = m.resolution * np.round(qm / m.resolution)
        vm = v_j + (rng.normal(0.0, m.velocity_noise_std, v_j.shape)
                    if m.velocity_noise_std else 0.0)
        return qm, vm

    def _imu(self, sim):
        q, v = sim._q, sim._v
        gyro = v[3:6].copy()
        acc = self.true_specific_force(sim)
        quat = q[3:7].copy()
        m = self.imu
        if m is None:
            return gyro, acc, quat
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
        if m is None:
            return fn.copy()
        y = self.fsr_gain * fn
        if m.noise_rel:
            y = y + self.rng_fsr.normal(0.0, 1.0, 4) * m.noise_rel * fn
        y = np.clip(y, 0.0, m.range_max)
        y[fn < m.range_min] = 0.0
        return y

    def read(self, sim) -> SensorReadings:
        """Readings at the simulator's current state (each sensor at its own rate)."""
        t = sim.t
        q, v = sim._q, sim._v
        h = self._held
        if h["enc"].due(t) or h["enc"].value is None:
            h["enc"].value = self._encoders(q[7:], v[6:])
        if h["imu"].due(t) or h["imu"].value is None:
            h["imu"].value = self._imu(sim)
        fn = None
        if h["fsr"].due(t) or h["fsr"].value is None:
            fn = self.true_normal_forces(sim)
            h["fsr"].value = self._fsr(fn)
        if h["sw"].due(t) or h["sw"].value is None:
            if self.contact_switch is None:
                h["sw"].value = sim.contact_flags
            else:
                fn = self.true_normal_forces(sim) if fn is None else fn
                h["sw"].value = fn > self.contact_switch.threshold
        qj, vj = h["enc"].value
        gyro, acc, quat = h["imu"].value
        return SensorReadings(
            t=t,
            q_joints=qj.copy(),
            v_joints=vj.copy(),
            imu_angular_velocity_in_imu=gyro.copy(),
            imu_specific_force_in_imu=acc.copy(),
            imu_orientation_xyzw=quat.copy(),
            foot_force_normal=h["fsr"].value.copy(),
            contact=h["sw"].value.copy(),
            ground_truth=State(t, q.copy(), v.copy()),
        )

    def describe(self) -> dict:
        """JSON-able description."""
        from dataclasses import asdict

        def d(x):
            return None if x is None else asdict(x)

        return {"seed": self.seed, "encoders": d(self.encoders), "imu": d(self.imu),
                "foot_force": d(self.foot_force), "contact_switch": d(self.contact_switch)}
