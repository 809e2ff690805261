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
import pinocchio as pin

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


class ImuState:
    """The biases and the attitude error of one IMU, driven by one generator.

    Args:
        model: The IMU model.
        rng: Its noise stream (``numpy.random.Generator``).
    """

    def __init__(self, model: ImuModel, rng: np.random.Generator):
        m = self.model = model
        self.rng = rng
        self.gyro_bias = rng.normal(0.0, m.gyro_bias_initial, 3)
        self.accel_bias = rng.normal(0.0, m.accel_bias_initial, 3)
        self.attitude_error = rng.normal(0.0, m.orientation_noise_std, 3)
        self.t_last = -math.inf

    def measure(self, t: float, gyro: np.ndarray, acc: np.ndarray, quat: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(gyro, specific force, quat xyzw)`` readings at ``t`` [s] from the true values."""
        m, rng = self.model, self.rng
        dt = 1.0 / m.rate_hz
        elapsed = t - self.t_last
        if math.isfinite(elapsed) and elapsed > 0:  # the biases and the error move on
            self.gyro_bias += m.gyro_bias_random_walk * math.sqrt(elapsed) * rng.normal(size=3)
            self.accel_bias += m.accel_bias_random_walk * math.sqrt(elapsed) * rng.normal(size=3)
            phi = math.exp(-elapsed / m.orientation_correlation_time)
            self.attitude_error *= phi
            self.attitude_error += (m.orientation_noise_std * math.sqrt(1.0 - phi * phi)
                                    * rng.normal(size=3))
        self.t_last = t
        sq = 1.0 / math.sqrt(dt)
        g = np.clip(gyro + self.gyro_bias + m.gyro_noise_density * sq * rng.normal(size=3),
                    -m.gyro_range, m.gyro_range)
        a = np.clip(acc + self.accel_bias + m.accel_noise_density * sq * rng.normal(size=3),
                    -m.accel_range, m.accel_range)
        if m.orientation_noise_std:
            R = pin.Quaternion(np.asarray(quat)).toRotationMatrix() @ pin.exp3(self.attitude_error)
            quat = pin.Quaternion(R).coeffs().copy()
        else:
            quat = np.array(quat)
        return g, a, quat
