"""The robot registry: every name ``models.load`` accepts and how it is built.

One source of truth: an example-robot-data robot is one ``RobotSpec`` here; the
generated robots (``bionic16``, the bionic-robot paper's; ``fivebar12``, the five-bar
paper's) contribute their spec from their own module, in the same table.
"""

from __future__ import annotations

import math

from quadwbc.models.bionic16 import bionic16_spec
from quadwbc.models.errors import ModelError
from quadwbc.models.fivebar12 import fivebar12_spec
from quadwbc.models.spec import LimitOverride, RobotSpec

_URDF = "URDF of example-robot-data"


def _by_name(specs: tuple[RobotSpec, ...]) -> dict[str, RobotSpec]:
    """Name -> spec; a name given twice is an error (the second would replace the first)."""
    table: dict[str, RobotSpec] = {}
    for spec in specs:
        if spec.name in table:
            raise ModelError(f"robot registry: {spec.name!r} is registered twice")
        table[spec.name] = spec
    return table


SPECS: dict[str, RobotSpec] = _by_name(
    (
        RobotSpec(
            name="solo12",
            urdf="solo_description/robots/solo12.urdf",
            srdf="solo_description/srdf/solo.srdf",
            srdf_state="straight_standing",
            foot_frames=("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"),
            foot_radius=0.016,
            foot_radius_source="ODRI Solo foot: 3-D printed hemisphere of about 16 mm radius",
            position_limits=((-math.pi,) * 3, (math.pi,) * 3),
            position_source="URDF's ±10 rad are placeholders; ±π (one turn, cable routing)",
            velocity=LimitOverride(
                (80.0,) * 3,
                "URDF's 1000 rad/s is a placeholder; T-motor 4004 300 KV at 24 V "
                "(~750 rad/s no-load) through the 9:1 belt drive ≈ 80 rad/s",
            ),
            torque=LimitOverride(
                (2.7,) * 3,
                "URDF's 1000 N·m is a placeholder; ODRI actuator: k_t 0.025 N·m/A × 9:1 "
                "× 12 A = 2.7 N·m",
            ),
            origin="ODRI Solo 12 (example-robot-data)",
        ),
        RobotSpec(
            name="a1",
            urdf="a1_description/urdf/a1.urdf",
            srdf="a1_description/srdf/a1.srdf",
            srdf_state="standing",
            foot_frames=("FL_foot", "FR_foot", "RL_foot", "RR_foot"),
            foot_radius=0.02,
            foot_radius_source="Unitree A1 rubber foot, 20 mm radius (Unitree's MJCF)",
            position_limits=None,
            position_source=_URDF,
            velocity=LimitOverride(None, _URDF + " (Unitree A1 datasheet, 21 rad/s)"),
            torque=LimitOverride(None, _URDF + " (Unitree A1 datasheet, 33.5 N·m)"),
            origin="Unitree A1 (example-robot-data)",
        ),
        RobotSpec(
            name="go1",
            urdf="go1_description/urdf/go1.urdf",
            srdf="go1_description/srdf/go1.srdf",
            srdf_state="standing",
            foot_frames=("FL_foot", "FR_foot", "RL_foot", "RR_foot"),
            foot_radius=0.02,
            foot_radius_source="Unitree Go1 rubber foot, 20 mm radius (Unitree's MJCF)",
            position_limits=None,
            position_source=_URDF,
            velocity=LimitOverride(None, _URDF + " (Unitree Go1: 30.1 hip/thigh, 20.1 calf rad/s)"),
            torque=LimitOverride(None, _URDF + " (Unitree Go1: 23.7 hip/thigh, 35.55 calf N·m)"),
            origin="Unitree Go1 (example-robot-data)",
        ),
        RobotSpec(
            name="go2",
            urdf="go2_description/urdf/go2.urdf",
            srdf="go2_description/srdf/go2.srdf",
            srdf_state="standing",
            foot_frames=("FL_foot", "FR_foot", "RL_foot", "RR_foot"),
            foot_radius=0.022,
            foot_radius_source="Unitree Go2 foot, 22 mm radius (Unitree's MJCF)",
            position_limits=None,
            position_source=_URDF,
            velocity=LimitOverride(None, _URDF + " (Unitree Go2: 30.1 hip/thigh, 15.7 calf rad/s)"),
            torque=LimitOverride(None, _URDF + " (Unitree Go2: 23.7 hip/thigh, 45.43 calf N·m)"),
            origin="Unitree Go2 (example-robot-data)",
        ),
        RobotSpec(
            name="anymal_c",
            urdf="anymal_c_simple_description/urdf/anymal.urdf",
            srdf="anymal_c_simple_description/srdf/anymal.srdf",
            srdf_state="standing",
            foot_frames=("LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"),
            foot_radius=0.03,
            foot_radius_source="ANYmal C foot collision sphere in its URDF, 30 mm",
            position_limits=None,
            position_source=_URDF,
            velocity=LimitOverride(None, _URDF + " (ANYdrive, 7.5 rad/s)"),
            torque=LimitOverride(None, _URDF + " (ANYdrive, 80 N·m)"),
            origin="ANYbotics ANYmal C (example-robot-data, simplified meshes)",
        ),
        RobotSpec(
            name="hyq",
            urdf="hyq_description/robots/hyq_no_sensors.urdf",
            srdf="hyq_description/srdf/hyq.srdf",
            srdf_state="straight_standing",
            foot_frames=("lf_foot", "rf_foot", "lh_foot", "rh_foot"),
            foot_radius=0.02,
            foot_radius_source="HyQ foot, 20 mm radius (IIT HyQ description)",
            position_limits=None,
            position_source=_URDF,
            velocity=LimitOverride(None, _URDF + " (12 rad/s)"),
            torque=LimitOverride(None, _URDF + " (hydraulic actuators, 150 N·m)"),
            origin="IIT HyQ (example-robot-data)",
        ),
        bionic16_spec(),
        fivebar12_spec(),
    )
)
