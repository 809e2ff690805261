"""``HeightScan``: one sweep of the virtual depth sensor, as the robot receives it.

It lives in ``models`` beside ``SensorReadings`` (which carries it) because the simulator
produces it and the robot-side perception consumes it. The scan is expressed in the sensor's
own frame: turning it into the odometry frame is the robot's job, with its *estimated* base
pose and the known mounting ``base -> sensor`` (a real robot never sees the true pose).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class HeightScan:
    """Ray end points of one scan in the sensor frame.

    A point of the sensor frame maps to the base frame as
    ``p_base = R_base_sensor @ p_sensor + p_sensor_in_base``.

    Attributes:
        t: Time the scan was taken [s] (the scan is sampled at the sensor's own rate and
            reaches the controller with the readings of a later tick).
        p_points_in_sensor: Measured ray end points [m], ``(N, 3)``, noise included; rows
            whose ray found nothing within range are NaN.
        hit: ``(N,)`` bool, True where the ray hit the ground within range.
        range_noise_std_m: The sensor's 1-sigma range noise [m] (the map weighs by it).
        p_sensor_in_base: Mounting position of the sensor in the base frame [m], ``(3,)``.
        R_base_sensor: Mounting rotation, sensor frame to base frame, ``(3, 3)``.
    """

    t: float
    p_points_in_sensor: np.ndarray
    hit: np.ndarray
    range_noise_std_m: float
    p_sensor_in_base: np.ndarray
    R_base_sensor: np.ndarray
