"""``quad terrains``, ``quad actuators``, ``quad sensors``: what the options accept.

What ``--terrain``, ``--actuator`` and ``--sensors`` take, with each parameter's default,
unit and range.

The parameters and their descriptions come from the factories' signatures and docstrings
(``sim.parameters``), so the listings cannot drift from the code.
"""

from __future__ import annotations

import argparse
import math

from quadwbc.sim.actuator_data import ACTUATOR_DATA, ACTUATOR_KINDS
from quadwbc.sim.hydraulic import HYDRAULIC_ROBOTS
from quadwbc.sim.parameters import parameters_of
from quadwbc.sim.sensors.file import SENSOR_MODES, TABLES
from quadwbc.sim.terrain.registry import terrain_listing


def actuator_listing() -> str:
    """The ``--actuator`` kinds and, for ``datasheet``, each robot's published envelope."""
    lines = [f"--actuator {'|'.join(ACTUATOR_KINDS)}",
             "ideal: the commanded torque, saturated at the robot's tau_max (every robot)",
             "datasheet: the published torque-speed envelope |tau| <= tau_max (1 - |v| / "
             "v_no_load) when accelerating, for:"]
    for robot, p in ACTUATOR_DATA.items():
        v = (f"v_no_load = {p.v_no_load:.1f} rad/s" if p.v_no_load is not None else
             f"v_no_load = {p.no_load_factor:g} x robot.v_max")
        bw = "instant torque" if math.isinf(p.bandwidth_hz) else f"{p.bandwidth_hz:g} Hz"
        lines.append(f"    {robot:<8}{v}, {bw}; {p.source}")
    lines.append("hydraulic: servo-valve, cylinder chambers, seal friction, linkage and inner "
                 f"torque loop (sim.hydraulic), for: {', '.join(HYDRAULIC_ROBOTS)}")
    return "\n".join(lines)


def sensor_listing() -> str:
    """The ``--sensors`` modes and the TOML tables of a sensor file with their keys."""
    lines = [f"--sensors {'|'.join(SENSOR_MODES)}|FILE.toml",
             "ideal: exact readings; realistic: every model below but the depth sensor at "
             "its defaults;",
             "FILE.toml: one table per sensor (a missing table: exact; no [height_scan]: no "
             "depth sensor, or --scan's defaults), keys as below:"]
    for table, model in TABLES.items():
        lines.append(f"[{table}]  # sim.sensors.{model.__name__}")
        lines += [f"    {p.line(28)}" for p in parameters_of(model)]
        if table == "height_scan":  # a default of None is not listed by parameters_of
            lines.append("    position_in_base_m = [x, y, z]  the mounting [m] (default: "
                         "the front of the base)")
    return "\n".join(lines)


#: Command name -> (help, listing function).
LISTINGS = {
    "terrains": ("the terrains of --terrain and their parameters (units, ranges)",
                 terrain_listing),
    "actuators": ("the drive models of --actuator", actuator_listing),
    "sensors": ("the sensor models of --sensors and the keys of a sensor file",
                sensor_listing),
}


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``terrains``, ``actuators`` and ``sensors``."""
    for name, (text, listing) in LISTINGS.items():
        p = sub.add_parser(name, help=text, description=text)
        p.set_defaults(func=lambda args, listing=listing: print(listing()) or 0)
