"""``Log``: the time series of one run, saved as ``.npz`` (no pickle) with JSON metadata.

Row ``k`` describes control tick ``k``: the state ``q, v`` at ``t[k]``, the sensor readings
the controller saw then, and over the tick ``[t[k], t[k] + control_dt)`` the mean applied
joint torque ``tau``, the mean contact force ``f_contact`` (force on the robot, world frame,
so ``sum_k f_contact[k] control_dt`` is the contact impulse), and ``contact`` (the foot
touched the ground at some physics step of the tick); controller diagnostics are named
float columns.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from quadwbc.sim.errors import SimError
from quadwbc.sim.log_schema import read_log_file

LEG_NAMES = ("LF", "RF", "LH", "RH")
_ARRAYS = ("t", "q", "v", "tau", "f_contact", "contact", "sensor_q_joints", "sensor_v_joints",
           "imu_angular_velocity", "imu_specific_force", "imu_orientation_xyzw",
           "foot_force_normal", "contact_switch", "diagnostics")

#: Metadata keys that describe the conditions of one execution, not the run's settings or
#: outcome (:meth:`Log.equals` ignores them).
RUN_CONDITIONS = ("wall_time_s", "versions")


def run_defining(metadata: dict) -> dict:
    """``metadata`` without the :data:`RUN_CONDITIONS` keys."""
    return {k: v for k, v in metadata.items() if k not in RUN_CONDITIONS}


@dataclass(frozen=True, eq=False)
class Log:
    """One run, per control tick (N rows).

    Attributes:
        t: Tick times [s], ``(N,)``.
        q: Configurations, ``(N, nq)``.
        v: Velocities, ``(N, nv)``.
        tau: Mean applied joint torques over the tick [N·m], ``(N, nj)``.
        f_contact: Mean contact force on the robot per foot [N], world, ``(N, 4, 3)``.
        contact: Foot in contact during the tick, ``(N, 4)`` bool.
        sensor_q_joints: Encoder positions [rad], ``(N, nj)``.
        sensor_v_joints: Encoder velocities [rad/s], ``(N, nj)``.
        imu_angular_velocity: Gyroscope [rad/s], IMU frame, ``(N, 3)``.
        imu_specific_force: Accelerometer [m/s^2], IMU frame, ``(N, 3)``.
        imu_orientation_xyzw: Attitude estimate, ``(N, 4)``.
        foot_force_normal: Foot force sensors [N], ``(N, 4)``.
        contact_switch: Contact switches, ``(N, 4)`` bool.
        diagnostics: Controller diagnostics, ``(N, k)`` (columns ``diagnostic_names``).
        diagnostic_names: Names of the diagnostic columns.
        metadata: Robot, surface, terrain, dts, seed, versions, stop reason (JSON-able).
        path: Where the log was saved (None if not saved; not part of the data).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    f_contact: np.ndarray
    contact: np.ndarray
    sensor_q_joints: np.ndarray
    sensor_v_joints: np.ndarray
    imu_angular_velocity: np.ndarray
    imu_specific_force: np.ndarray
    imu_orientation_xyzw: np.ndarray
    foot_force_normal: np.ndarray
    contact_switch: np.ndarray
    diagnostics: np.ndarray
    diagnostic_names: tuple[str, ...] = ()
    metadata: dict[str, Any] = field(default_factory=dict)
    path: str | None = None

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def stop_reason(self) -> str:
        """Why the run ended (``"completed"``, ``"diverged: ..."``, ``"interrupted"``, ...)."""
        return str(self.metadata.get("stop_reason", "unknown"))

    @property
    def interrupted(self) -> bool:
        """True when the run was stopped by Ctrl-C."""
        return self.stop_reason == "interrupted"

    def diagnostic(self, name: str) -> np.ndarray:
        """One diagnostics column ``(N,)``."""
        if name not in self.diagnostic_names:
            raise SimError(f"no diagnostic {name!r} in the log; available: "
                           f"{', '.join(self.diagnostic_names) or '(none)'}")
        return self.diagnostics[:, self.diagnostic_names.index(name)]

    def equals(self, other: Log) -> bool:
        """Bit-for-bit equality of every array, the names and the run-defining metadata.

        The metadata of how the run went on this machine (:data:`RUN_CONDITIONS`: wall
        time, package versions) is not compared: two runs of the same settings are equal.
        """
        if self.diagnostic_names != other.diagnostic_names or \
                run_defining(self.metadata) != run_defining(other.metadata):
            return False
        return all(
            np.array_equal(getattr(self, a), getattr(other, a)) for a in _ARRAYS
        )

    def save(self, path: str | Path) -> Log:
        """Write an ``.npz`` (arrays + ``metadata_json``); returns the log with ``path`` set."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(path.suffix + ".npz") if path.suffix else \
                path.with_suffix(".npz")
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {a: getattr(self, a) for a in _ARRAYS}
        arrays["diagnostic_names"] = np.array(self.diagnostic_names, dtype=np.str_)
        arrays["metadata_json"] = np.array(json.dumps(self.metadata, sort_keys=True))
        tmp = path.with_name(path.name + ".tmp.npz")
        try:  # an existing file at ``path`` survives a failed write (a full disk)
            np.savez(tmp, **arrays)
            tmp.replace(path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        return _with_path(self, str(path))

    @classmethod
    def load(cls, path: str | Path) -> Log:
        """Read a log written by :meth:`save` (``allow_pickle=False``).

        Raises:
            SimError: The file does not exist.
            sim.log_schema.LogFileError: It is not a usable log (empty, truncated or another
                format, a missing key, metadata not a JSON object, wrong dtypes or shapes,
                non-finite or non-increasing times): one line naming the field.
        """
        arrays, names, meta = read_log_file(path)
        return cls(**arrays, diagnostic_names=names, metadata=meta, path=str(path))

    def to_csv(self, path: str | Path) -> Path:
        """Ground contact force per leg as CSV.

        Columns: ``t``, then per leg ``<leg>_fx, <leg>_fy, <leg>_fz`` [N] (force on the
        robot, world frame) and ``<leg>_contact`` (0/1).
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        cols = ["t"]
        data = [self.t[:, None]]
        for i, leg in enumerate(LEG_NAMES):
            cols += [f"{leg}_fx", f"{leg}_fy", f"{leg}_fz", f"{leg}_contact"]
            data += [self.f_contact[:, i, :], self.contact[:, i, None].astype(float)]
        table = np.hstack(data) if len(self) else np.zeros((0, len(cols)))
        fmt = ["%.6f"] + ["%.9g", "%.9g", "%.9g", "%d"] * 4
        np.savetxt(path, table, delimiter=",", header=",".join(cols), comments="", fmt=fmt)
        return path


def _with_path(log: Log, path: str) -> Log:
    kw = {f.name: getattr(log, f.name) for f in fields(log)}
    kw["path"] = path
    return Log(**kw)


#: Diagnostics columns assumed by :func:`log_bytes` before a controller names them.
DIAGNOSTICS_ESTIMATE = 64


def log_bytes(n_ticks: int, nq: int, nv: int, nj: int,
              n_diagnostics: int = DIAGNOSTICS_ESTIMATE) -> int:
    """Bytes of the :class:`LogRecorder` buffers for ``n_ticks`` rows.

    ``8 (1 + nq + nv + 3 nj + 12 + 3 + 3 + 4 + 4 + k) + 8`` per row (float64 columns, two
    4-flag boolean rows).
    """
    floats = 1 + nq + nv + 3 * nj + 12 + 3 + 3 + 4 + 4 + n_diagnostics
    return int(n_ticks) * (8 * floats + 8)


class LogRecorder:
    """Preallocated per-tick buffers that become a :class:`Log`.

    Args:
        n_max: Capacity in ticks.
        nq: Configuration size.
        nv: Velocity size.
        nj: Joint count.
        diagnostic_names: Diagnostics columns (fixed at the first tick).
    """

    def __init__(self, n_max: int, nq: int, nv: int, nj: int,
                 diagnostic_names: tuple[str, ...] = ()):
        self.n = 0
        self.n_max = int(n_max)
        N = self.n_max
        self.buf = {
            "t": np.zeros(N), "q": np.zeros((N, nq)), "v": np.zeros((N, nv)),
            "tau": np.zeros((N, nj)), "f_contact": np.zeros((N, 4, 3)),
            "contact": np.zeros((N, 4), dtype=bool), "sensor_q_joints": np.zeros((N, nj)),
            "sensor_v_joints": np.zeros((N, nj)), "imu_angular_velocity": np.zeros((N, 3)),
            "imu_specific_force": np.zeros((N, 3)), "imu_orientation_xyzw": np.zeros((N, 4)),
            "foot_force_normal": np.zeros((N, 4)), "contact_switch": np.zeros((N, 4), dtype=bool),
            "diagnostics": np.zeros((N, len(diagnostic_names))),
        }
        self.diagnostic_names = tuple(diagnostic_names)

    def set_diagnostic_names(self, names: tuple[str, ...]) -> None:
        """Fix the diagnostic columns (before the first row)."""
        self.diagnostic_names = tuple(names)
        self.buf["diagnostics"] = np.zeros((self.n_max, len(names)))

    def diagnostics_row(self) -> np.ndarray:
        """The diagnostics row of the tick being recorded (a view to write into).

        For controllers that write their diagnostics in place; :meth:`append` then
        gets ``diagnostics=None`` and leaves the row as written.
        """
        return self.buf["diagnostics"][self.n]

    def append(self, t, q, v, readings, tau, f_contact, contact, diagnostics=None) -> None:
        """Record one tick: :meth:`begin` then :meth:`finish`."""
        self.begin(t, q, v)
        self.finish(readings, tau, f_contact, contact, diagnostics)

    def begin(self, t, q, v) -> None:
        """Write the time and the state at the start of the tick being recorded.

        (Copied now: the run loop passes the simulator's views before it steps.) The
        row counts once :meth:`finish` has run.
        """
        k = self.n
        b = self.buf
        b["t"][k] = t
        b["q"][k] = q
        b["v"][k] = v

    def finish(self, readings, tau, f_contact, contact, diagnostics=None) -> None:
        """Write the rest of the row :meth:`begin` started and count it."""
        k = self.n
        b = self.buf
        b["tau"][k] = tau
        b["f_contact"][k] = f_contact
        b["contact"][k] = contact
        r = readings
        b["sensor_q_joints"][k] = r.q_joints
        b["sensor_v_joints"][k] = r.v_joints
        b["imu_angular_velocity"][k] = r.imu_angular_velocity_in_imu
        b["imu_specific_force"][k] = r.imu_specific_force_in_imu
        b["imu_orientation_xyzw"][k] = r.imu_orientation_xyzw
        b["foot_force_normal"][k] = r.foot_force_normal
        b["contact_switch"][k] = r.contact
        if diagnostics is not None and self.diagnostic_names:
            b["diagnostics"][k] = diagnostics
        self.n = k + 1

    def to_log(self, metadata: dict[str, Any]) -> Log:
        """The recorded rows as a :class:`Log` (copies)."""
        n = self.n
        kw = {a: self.buf[a][:n].copy() for a in _ARRAYS}
        return Log(**kw, diagnostic_names=self.diagnostic_names, metadata=dict(metadata))
