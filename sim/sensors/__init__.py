"""Virtual sensors: the exact readings, the sensor models in datasheet units, the suite.

``SensorSuite`` (``suite``) reads the simulator; ``EncoderModel`` (``encoder``), ``ImuModel``
(``imu``), ``FootForceSensor`` and ``ContactSwitch`` (``foot``) and the depth sensor
``HeightScanModel`` (``height_scan``, ray casts in ``raycast``) are the models;
``load_sensor_file`` (``file``) reads a TOML file of them.
"""

from quadwbc.sim.sensors.encoder import EncoderModel
from quadwbc.sim.sensors.exact import normal_force_reading, specific_force
from quadwbc.sim.sensors.file import SENSOR_MODES, load_sensor_file, sensor_suite
from quadwbc.sim.sensors.foot import ContactSwitch, FootForceSensor
from quadwbc.sim.sensors.height_scan import HeightScanModel, HeightScanner
from quadwbc.sim.sensors.imu import ImuModel
from quadwbc.sim.sensors.raycast import cast_rays
from quadwbc.sim.sensors.suite import SensorSuite

__all__ = [
    "SENSOR_MODES",
    "ContactSwitch",
    "EncoderModel",
    "FootForceSensor",
    "HeightScanModel",
    "HeightScanner",
    "ImuModel",
    "SensorSuite",
    "cast_rays",
    "load_sensor_file",
    "normal_force_reading",
    "sensor_suite",
    "specific_force",
]
