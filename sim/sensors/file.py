"""A sensor file: the sensor models of a ``SensorSuite`` in TOML, and the ``--sensors`` modes.

One table per sensor, its keys the fields of the model's dataclass in the same units
(a missing table: that sensor reads exactly; an empty table: its defaults)::

    [imu]                      # sim.sensors.ImuModel
    gyro_noise_density = 2.4e-4   # rad/s/sqrt(Hz)
    rate_hz = 1000.0
    [encoders]                 # sim.sensors.EncoderModel
    counts_per_rev = 16384
    [foot_force]               # sim.sensors.FootForceSensor (range_max: the robot's if absent)
    noise_std = 0.5
    [contact_switch]           # sim.sensors.ContactSwitch
    threshold = 5.0
    [height_scan]              # sim.sensors.HeightScanModel (the depth sensor; off if absent)
    resolution_deg = 2.5
    rate_hz = 20.0

An unknown table or key, a wrong type or a value out of range is refused in one line that
names the file, the table and the key.
"""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

import tomllib

from quadwbc.models import Robot
from quadwbc.sim.errors import InvalidParameter, SimError
from quadwbc.sim.sensors.encoder import EncoderModel
from quadwbc.sim.sensors.foot import ContactSwitch, FootForceSensor
from quadwbc.sim.sensors.height_scan import HeightScanModel
from quadwbc.sim.sensors.imu import ImuModel
from quadwbc.sim.sensors.suite import SensorSuite

#: ``--sensors`` names besides a file: every sensor exact, every model at its defaults.
SENSOR_MODES: tuple[str, ...] = ("ideal", "realistic")
#: Table name -> model dataclass (the ``SensorSuite`` argument of the same name).
TABLES = {"encoders": EncoderModel, "imu": ImuModel, "foot_force": FootForceSensor,
          "contact_switch": ContactSwitch, "height_scan": HeightScanModel}


class SensorFileError(SimError, ValueError):
    """A sensor file that cannot be used (one line: file, table, key, what is allowed)."""


def load_sensor_file(path: str | Path) -> dict[str, dict]:
    """The validated tables of a sensor file: ``{table: {field: value}}``.

    Raises:
        SensorFileError: Missing or unreadable file, bad TOML, unknown table or key, a value
            of the wrong type or out of range.
    """
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text())
    except OSError as exc:
        raise SensorFileError(f"sensor file {str(p)!r}: cannot read it ({exc.strerror})"
                              ) from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SensorFileError(f"sensor file {str(p)!r}: not valid TOML ({exc})") from None
    for table, values in data.items():
        if table not in TABLES:
            raise SensorFileError(f"sensor file {str(p)!r}: unknown table [{table}]; known: "
                                  + ", ".join(f"[{t}]" for t in TABLES))
        if not isinstance(values, dict):
            raise SensorFileError(f"sensor file {str(p)!r}: {table} must be a table [{table}]")
        known = [f.name for f in fields(TABLES[table])]
        for key in values:
            if key not in known:
                raise SensorFileError(f"sensor file {str(p)!r}: unknown key {key!r} in "
                                      f"[{table}]; known: {', '.join(known)}")
        try:
            TABLES[table](**values)
        except InvalidParameter as exc:
            raise SensorFileError(f"sensor file {str(p)!r}: [{table}] {exc.name.split('.')[-1]}"
                                  f" = {exc.value!r} is invalid; allowed: {exc.allowed}"
                                  ) from None
    return data


def check_sensor_spec(spec: str) -> None:
    """Raise ``SensorFileError`` unless ``spec`` is a :data:`SENSOR_MODES` name or a file."""
    if spec not in SENSOR_MODES:
        if not Path(spec).is_file():
            raise SensorFileError(f"--sensors {spec!r}: not {' or '.join(SENSOR_MODES)} and "
                                  "no such file (give a TOML sensor file)")
        load_sensor_file(spec)


def sensor_suite(spec: str, robot: Robot, seed: int = 0,
                 height_scan: HeightScanModel | None = None) -> SensorSuite:
    """``"ideal"``, ``"realistic"`` or a sensor file's path -> the ``SensorSuite``.

    ``height_scan`` adds the depth sensor (``quad sim --scan``) unless the file has its
    own ``[height_scan]`` table, which wins.

    Raises:
        SensorFileError: See :func:`load_sensor_file`, or a spec that is neither.
    """
    check_sensor_spec(spec)
    if spec in SENSOR_MODES:
        suite = SensorSuite.ideal(robot, seed) if spec == "ideal" else \
            SensorSuite.realistic(robot, seed)
        if height_scan is None:
            return suite
        return SensorSuite(robot, suite.encoders, suite.imu, suite.foot_force,
                           suite.contact_switch, seed=seed, height_scan=height_scan)
    tables = load_sensor_file(spec)
    models = {t: TABLES[t](**v) for t, v in tables.items() if t != "foot_force"}
    if "foot_force" in tables:
        v = tables["foot_force"]
        models["foot_force"] = FootForceSensor(**v) if "range_max" in v else \
            FootForceSensor.for_robot(robot, **v)
    models.setdefault("height_scan", height_scan)
    return SensorSuite(robot, seed=seed, **models)
