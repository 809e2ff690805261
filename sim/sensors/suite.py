"""``SensorSuite``: the virtual sensors of one robot, the bionic-robot paper's Virtual Sensor.

Encoders, IMU, foot force sensors, contact switches and, when given, a depth sensor
(the Virtual Sensor Model).

``SensorSuite.read(simulator)`` returns ``models.SensorReadings`` with ``ground_truth``
filled. A sensor left as None reads exactly (``SensorSuite.ideal(robot)``, the same as
``SensorSuite(robot)``); ``SensorSuite.realistic(robot, seed)`` turns every model on with
its datasheet defaults (``sim.sensors.imu``, ``.encoder``, ``.foot``). Each sensor samples
at its own rate and holds its last sample in between. All randomness comes from
``numpy.random.default_rng`` streams spawned from one ``seed`` (one stream per sensor, so
switching one sensor off does not change the noise of the others); ``reset()`` restarts
them, so the same seed reproduces a run bit for bit.

What each reading means with a model on:

* ``q_joints``: quantised encoder positions; ``v_joints``: their filtered finite
  difference (not the true velocity);
* ``imu_angular_velocity_in_imu`` / ``imu_specific_force_in_imu``: gyro and accelerometer
  with white noise, random-walk bias, saturation;
* ``imu_orientation_xyzw``: the AHRS attitude (true attitude times a slowly varying error);
* ``foot_force_normal``: the foot force sensors; ``contact``: the switches on the true
  normal force;
* ``ground_truth``: always the true state (for logs and a truth-fed controller);
* ``height_scan``: the depth sensor's latest scan (``sim.sensors.height_scan``) from the
  true base pose against the simulator's terrain, or None without one (blind).
"""

from __future__ import annotations

from dataclasses import asdict

import numpy as np

from quadwbc.models import Robot, SensorReadings, State
from quadwbc.sim.sensors.encoder import EncoderModel, EncoderState
from quadwbc.sim.sensors.exact import (
    exact_readings,
    flat_size,
    normal_forces,
    reading_views,
    specific_force,
)
from quadwbc.sim.sensors.foot import ContactSwitch, FootForceSensor, FootForceState
from quadwbc.sim.sensors.height_scan import HeightScanModel, HeightScanner
from quadwbc.sim.sensors.imu import ImuModel, ImuState
from quadwbc.sim.sensors.sampling import Held
from quadwbc.sim.views import readonly_view


class SensorSuite:
    """All sensors of one robot.

    Args:
        robot: The robot.
        encoders: Encoder model (None: exact).
        imu: IMU model (None: exact).
        foot_force: Foot force sensor model (None: exact normal force).
        contact_switch: Contact switch model (None: the simulator's penetration flags).
        seed: Seed of the noise streams.
        height_scan: Depth sensor model (None: no depth sensor, ``height_scan`` is None).
    """

    def __init__(self, robot: Robot, encoders: EncoderModel | None = None,
                 imu: ImuModel | None = None, foot_force: FootForceSensor | None = None,
                 contact_switch: ContactSwitch | None = None, seed: int = 0,
                 height_scan: HeightScanModel | None = None):
        self.robot = robot
        self.encoders = encoders
        self.imu = imu
        self.foot_force = foot_force
        self.contact_switch = contact_switch
        self.height_scan = height_scan
        self.scanner = None if height_scan is None else HeightScanner(height_scan, robot)
        self.seed = int(seed)
        self._g = np.ascontiguousarray(robot.gravity, dtype=float)
        nq, nv = robot.nq, robot.nv
        self._n_flat = flat_size(nq, nv)
        self._o_imu = 2 * (nv - 6)  # where the gyro starts in the flat readings
        self._imu_last = np.empty(10)  # the last IMU and foot force samples (held)
        self._fsr_last = np.empty(4)
        self._sw_last = np.zeros(4, dtype=bool)
        # load the compiled reader now (numba's cache), not in the first tick: with the
        # argument types of read() (read-only state views, per-foot arena column views)
        q0 = np.zeros(nq)
        q0[6] = 1.0
        arena = np.zeros((4, 6))
        q0, v0, a0, F0 = (readonly_view(x) for x in (q0, np.zeros(nv), np.zeros(nv), arena[:, :3]))
        exact_readings(q0, v0, a0, F0, arena[:, 3:], self._g, np.empty(self._n_flat))
        self._held = {
            "enc": Held(encoders.rate_hz if encoders else None),
            "imu": Held(imu.rate_hz if imu else None),
            "fsr": Held(foot_force.rate_hz if foot_force else None),
            "sw": Held(contact_switch.rate_hz if contact_switch else None),
            "scan": Held(height_scan.rate_hz if height_scan else None),
        }
        self.reset()

    @classmethod
    def ideal(cls, robot: Robot, seed: int = 0) -> SensorSuite:
        """Every sensor exact (the readings are the simulator's state)."""
        return cls(robot, seed=seed)

    @classmethod
    def realistic(cls, robot: Robot, seed: int = 0, foot_force_range: float | None = None
                  ) -> SensorSuite:
        """Every model on with its defaults.

        The foot force range comes from :meth:`FootForceSensor.for_robot` unless
        ``foot_force_range`` [N] is given.
        """
        fsr = FootForceSensor.for_robot(robot) if foot_force_range is None else \
            FootForceSensor(range_max=foot_force_range)
        return cls(robot, EncoderModel(), ImuModel(), fsr, ContactSwitch(), seed=seed)

    def reset(self) -> None:
        """Restart the noise streams, redraw the biases and gains, clear held samples."""
        # the depth sensor's stream is the fifth child: the first four are unchanged by it
        streams = np.random.SeedSequence(self.seed).spawn(5)
        self.rng_enc, self.rng_imu, self.rng_fsr, self.rng_sw, self.rng_scan = (
            np.random.default_rng(s) for s in streams
        )
        nj = self.robot.nj
        self._enc = None if self.encoders is None else EncoderState(self.encoders,
                                                                    self.rng_enc, nj)
        self._imu = None if self.imu is None else ImuState(self.imu, self.rng_imu)
        self._fsr = None if self.foot_force is None else FootForceState(self.foot_force,
                                                                        self.rng_fsr)
        for h in self._held.values():
            h.reset()

    @property
    def gyro_bias(self) -> np.ndarray:
        """The gyro's current bias [rad/s] (zeros without an IMU model)."""
        return np.zeros(3) if self._imu is None else self._imu.gyro_bias.copy()

    @property
    def accel_bias(self) -> np.ndarray:
        """The accelerometer's current bias [m/s²] (zeros without an IMU model)."""
        return np.zeros(3) if self._imu is None else self._imu.accel_bias.copy()

    @property
    def fsr_gain(self) -> np.ndarray:
        """The foot force sensors' gains (ones without a model)."""
        return np.ones(4) if self._fsr is None else self._fsr.gain.copy()

    # -- true quantities -----------------------------------------------------------------
    def true_specific_force(self, sim) -> np.ndarray:
        """``R^T (a_world - g)`` of the base [m/s^2] from the last physics step."""
        return np.array(specific_force(sim.q_view, sim.v_view, sim.acceleration_view, self._g))

    @staticmethod
    def true_normal_forces(sim) -> np.ndarray:
        """Normal contact force per foot [N], ``max(F . n, 0)`` with the terrain normal."""
        out = np.empty(len(sim.contact_flags_view))
        normal_forces(sim.contact_forces_view, sim.contact.normal, out)
        return out

    def _sample(self, key: str, t: float, measure):
        """The held sample of sensor ``key``, renewed by ``measure()`` when due."""
        h = self._held[key]
        if h.due(t):
            h.value = measure()
            h.t_last = t
        return h.value

    def _due(self, key: str, t: float) -> bool:
        """Whether sensor ``key`` samples at ``t`` (else it holds its last sample)."""
        h = self._held[key]
        if h.due(t):
            h.value = True  # the sample itself is kept by the sensor's state
            h.t_last = t
            return True
        return False

    @property
    def is_ideal(self) -> bool:
        """Whether every sensor reads exactly (no model set)."""
        return (self.encoders is None and self.imu is None and self.foot_force is None
                and self.contact_switch is None)

    def read(self, sim) -> SensorReadings:
        """Readings at the simulator's current state (each sensor at its own rate).

        One path: the exact readings (one compiled call into one fresh array), then each
        sensor that has a model replaces its exact value, in place, by its sample (when
        due: its compiled sample of the exact value; else the last one, held).
        """
        t = sim.t
        q, v = sim.q_view, sim.v_view
        nq, nv = q.shape[0], v.shape[0]
        flat = np.empty(self._n_flat)
        exact_readings(q, v, sim.acceleration_view, sim.contact_forces_view,
                       sim.contact.normal, self._g, flat)
        qj, vj, gyro, acc, quat, fn, q_gt, v_gt = reading_views(flat, nq, nv)
        if self._enc is not None:
            enc = self._enc
            if self._due("enc", t):
                enc.sample_into(t, qj, qj, vj)
            else:
                qj[:] = enc.q_last
                vj[:] = enc.v_filtered
        if self._imu is not None:
            imu_out = flat[self._o_imu:self._o_imu + 10]  # gyro, specific force, quat
            if self._due("imu", t):
                self._imu.sample_into(t, imu_out, imu_out)
                self._imu_last[:] = imu_out
            else:
                imu_out[:] = self._imu_last
        if self.contact_switch is not None:  # on the true normal force (before the FSR's)
            if self._due("sw", t):
                self._sw_last = fn > self.contact_switch.threshold
            contact = self._sw_last.copy()
        else:
            contact = sim.contact_flags
        if self._fsr is not None:
            if self._due("fsr", t):
                self._fsr.sample_into(t, fn, fn)
                self._fsr_last[:] = fn
            else:
                fn[:] = self._fsr_last
        scan = None
        if self.scanner is not None:  # read-only arrays: the held scan is shared, not copied
            scan = self._sample("scan", t, lambda: self.scanner.measure(
                t, q_gt, sim.terrain, self.rng_scan))
        return SensorReadings(
            t=t, q_joints=qj, v_joints=vj, imu_angular_velocity_in_imu=gyro,
            imu_specific_force_in_imu=acc, imu_orientation_xyzw=quat, foot_force_normal=fn,
            contact=contact, ground_truth=State(t, q_gt, v_gt), height_scan=scan)

    def describe(self) -> dict:
        """JSON-able description."""

        def d(x):
            return None if x is None else asdict(x)

        out = {"seed": self.seed, "encoders": d(self.encoders), "imu": d(self.imu),
               "foot_force": d(self.foot_force), "contact_switch": d(self.contact_switch)}
        if self.height_scan is not None:  # absent when blind: older logs stay the same
            out["height_scan"] = d(self.height_scan)
        return out
