"""The IMU: gyro and accelerometer in datasheet units, and the unit's attitude output.

Continuous-time noise model of a MEMS IMU (the Kalibr IMU noise model, Rehder et al. 2016;
IEEE Std 952-1997): per axis

``y = x + b + n``, ``n`` white with density ``N`` [unit/√Hz], ``db/dt = w``, ``w`` white with
density ``K`` [unit/s/√Hz] (bias random walk), ``b(0) ~ N(0, b0^2)``.

Sampled at ``rate_hz`` (period ``dt``): ``n_k ~ N(0, N^2 / dt)``, ``b_{k+1} = b_k + K sqrt(dt)
w_k`` with ``dt`` the time since the previous sample; the reading saturates at the range.

Defaults: Bosch BMI088 datasheet (BST-BMI088-DS001, rev. 1.9, 2024): gyro noise density
0.014 °/s/√Hz, zero-rate offset ±1 °/s, range ±2000 °/s; accelerometer noise density
175 µg/√Hz, zero-g offset ±20 mg, range ±24 g. The datasheet gives no bias random walk; the
defaults (2e-5 rad/s²/√Hz, 4e-4 m/s³/√Hz) are of the order Kalibr's noise model reports for
MEMS IMUs of this class. Rate 1000 Hz (a gyro ODR of the BMI088, and the control rate).

The attitude ``imu_orientation_xyzw`` is what an AHRS unit reports (the VectorNav VN-100 of
solo12, the onboard attitude filter of Unitree's IMU): the true attitude times a slowly
varying error, ``R_meas = R exp(e)``, ``e`` a first-order Gauss-Markov process per axis with
stationary std ``orientation_noise_std`` (VN-100 datasheet: 0.5° pitch/roll static
accuracy; we take that for all three axes) and correlation time
``orientation_correlation_time``. A bare BMI088 has no such output: an estimator that wants
the raw sensor should integrate the gyro and ignore this field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from quadwbc.sim.sensors.sampling import check_nonneg, check_positive, check_rate

DEG = math.pi / 180.0
G0 = 9.80665


@dataclass(frozen=True)
class ImuModel:
    """IMU at the base origin, aligned with the base frame (module docstring).

    Attributes:
        gyro_noise_density: ``N_g`` [rad/s/√Hz].
        gyro_bias_random_walk: ``K_g`` [rad/s²/√Hz].
        gyro_bias_initial: Std of the initial gyro bias ``b_g(0)`` [rad/s].
        gyro_range: Saturation [rad/s] (inf: none).
        accel_noise_density: ``N_a`` [m/s²/√Hz].
        accel_bias_random_walk: ``K_a`` [m/s³/√Hz].
        accel_bias_initial: Std of the initial accelerometer bias [m/s²].
        accel_range: Saturation [m/s²] (inf: none).
        orientation_noise_std: Stationary std of the attitude error per axis [rad].
        orientation_correlation_time: Its correlation time [s] (> 0).
        rate_hz: Sample rate [Hz] (> 0).
    """

    gyro_noise_density: float = 0.014 * DEG
    gyro_bias_random_walk: float = 2e-5
    gyro_bias_initial: float = 1.0 * DEG
    gyro_range: float = 2000.0 * DEG
    accel_noise_density: float = 175e-6 * G0
    accel_bias_random_walk: float = 4e-4
    accel_bias_initial: float = 20e-3 * G0
    accel_range: float = 24.0 * G0
    orientation_noise_std: float = 0.5 * DEG
    orientation_correlation_time: float = 1.0
    rate_hz: float = 1000.0

    def __post_init__(self):
        for name in ("gyro_noise_density", "gyro_bias_random_walk", "gyro_bias_initial",
                     "accel_noise_density", "accel_bias_random_walk", "accel_bias_initial",
                     "orientation_noise_std"):
            check_nonneg(f"ImuModel.{name}", getattr(self, name))
        check_positive("ImuModel.gyro_range", self.gyro_range, inf_ok=True)
        check_positive("ImuModel.accel_range", self.accel_range, inf_ok=True)
        check_positive("ImuModel.orientation_correlation_time",
                       self.orientation_correlation_time)
        check_rate("ImuModel", self.rate_hz, optional=False)


@njit(cache=True, nogil=True)
def imu_sample(state, x, w, c, out):  # pragma: no cover - compiled
    """One IMU sample (module docstring) into ``out = [gyro, specific force, quat xyzw]``.

    ``state = [b_g, b_a, e]`` (9,) is advanced in place first (when ``c[0]``, the elapsed
    time, is > 0): ``b += K sqrt(elapsed) w``, ``e <- phi e + sigma_e sqrt(1 - phi^2) w``;
    ``x = [omega, f, quat xyzw]`` (10,) the true values, ``w`` (15,) standard normal draws,
    ``c = [elapsed, K_g, K_a, phi, sigma_e, N_g / sqrt(dt), N_a / sqrt(dt), range_g,
    range_a]``. The attitude is ``quat ⊗ exp(e)`` (the error in the IMU frame).
    """
    elapsed = c[0]
    if elapsed > 0.0:
        r = math.sqrt(elapsed)
        phi = c[3]
        s_e = c[4] * math.sqrt(1.0 - phi * phi)
        for i in range(3):
            state[i] += c[1] * r * w[i]
            state[3 + i] += c[2] * r * w[3 + i]
            state[6 + i] = phi * state[6 + i] + s_e * w[6 + i]
    for i in range(3):
        g = x[i] + state[i] + c[5] * w[9 + i]
        a = x[3 + i] + state[3 + i] + c[6] * w[12 + i]
        out[i] = min(max(g, -c[7]), c[7])
        out[3 + i] = min(max(a, -c[8]), c[8])
    ex, ey, ez = state[6], state[7], state[8]
    angle = math.sqrt(ex * ex + ey * ey + ez * ez)
    if angle > 0.0:
        k = math.sin(0.5 * angle) / angle
        bx, by, bz, bw = k * ex, k * ey, k * ez, math.cos(0.5 * angle)
    else:
        bx = by = bz = 0.0
        bw = 1.0
    ax, ay, az, aw = x[6], x[7], x[8], x[9]
    out[6] = aw * bx + ax * bw + ay * bz - az * by
    out[7] = aw * by - ax * bz + ay * bw + az * bx
    out[8] = aw * bz + ax * by - ay * bx + az * bw
    out[9] = aw * bw - ax * bx - ay * by - az * bz


class ImuState:
    """The biases and the attitude error of one IMU, driven by one generator.

    Args:
        model: The IMU model.
        rng: Its noise stream (``numpy.random.Generator``).
    """

    def __init__(self, model: ImuModel, rng: np.random.Generator):
        m = self.model = model
        self.rng = rng
        #: ``[b_g, b_a, e]``: gyro bias, accelerometer bias, attitude error.
        self.state = np.concatenate([rng.normal(0.0, m.gyro_bias_initial, 3),
                                     rng.normal(0.0, m.accel_bias_initial, 3),
                                     rng.normal(0.0, m.orientation_noise_std, 3)])
        sq = math.sqrt(m.rate_hz)
        self._c = np.array([0.0, m.gyro_bias_random_walk, m.accel_bias_random_walk, 1.0,
                            m.orientation_noise_std, m.gyro_noise_density * sq,
                            m.accel_noise_density * sq, m.gyro_range, m.accel_range])
        self._x = np.empty(10)
        self._w = np.empty(15)  # the sample's standard normal draws
        self.t_last = -math.inf

    @property
    def gyro_bias(self) -> np.ndarray:
        """Current gyro bias [rad/s] (a view)."""
        return self.state[:3]

    @property
    def accel_bias(self) -> np.ndarray:
        """Current accelerometer bias [m/s²] (a view)."""
        return self.state[3:6]

    @property
    def attitude_error(self) -> np.ndarray:
        """Current attitude error [rad] (a view)."""
        return self.state[6:]

    def measure(self, t: float, gyro: np.ndarray, acc: np.ndarray, quat: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(gyro, specific force, quat xyzw)`` readings at ``t`` [s] from the true values."""
        x = np.empty(10)
        x[:3], x[3:6], x[6:] = gyro, acc, quat
        out = np.empty(10)
        self.sample_into(t, x, out)
        return out[:3], out[3:6], out[6:]

    def sample_into(self, t: float, x: np.ndarray, out: np.ndarray) -> None:
        """:meth:`measure` of ``x = [gyro, specific force, quat xyzw]`` (10,) into ``out``.

        ``out`` may be ``x`` (the true values are copied first).
        """
        c = self._c
        elapsed = t - self.t_last
        c[0] = elapsed if math.isfinite(elapsed) and elapsed > 0 else 0.0
        c[3] = math.exp(-c[0] / self.model.orientation_correlation_time)
        self.t_last = t
        self._x[:] = x
        imu_sample(self.state, self._x, self.rng.standard_normal(out=self._w), c, out)
