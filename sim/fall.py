"""When a robot has fallen: the base low over the ground or tilted too far.

A fall (one law for the run loop, the study and the robustness benchmark): the base height
above the terrain under it below ``height_fraction`` times the robot's nominal standing
height, or ``|roll|`` or ``|pitch|`` (intrinsic ZYX Euler angles of the base) above
``tilt_deg``. The run loop (``sim.run(fall=...)``) stops a run once the law has held for
``hold_s`` without a break (a robot that stays down, not a dip during a shove; the fall's
time is the first tick of that stretch); a check after the fact applies :meth:`reason` to
each sample.

For a unit quaternion ``(x, y, z, w)`` the third row of the rotation matrix is
``R_2 = (2(xz - wy), 2(yz + wx), 1 - 2(x² + y²))``, so ``pitch = asin(-R_20)`` and
``roll = atan2(R_21, R_22)`` (the roll and pitch of ``pin.rpy.matrixToRpy``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from quadwbc.sim.errors import InvalidParameter

#: :func:`fall_code`'s verdicts.
STANDING, LOW, ROLLED, PITCHED = range(4)


@njit(cache=True, nogil=True)
def roll_pitch_of(x: float, y: float, z: float, w: float
                  ) -> tuple[float, float]:  # pragma: no cover - compiled
    """Roll and pitch [rad] of the base orientation ``(x, y, z, w)`` (module docstring)."""
    n = x * x + y * y + z * z + w * w
    r20 = 2.0 * (x * z - w * y) / n
    r21 = 2.0 * (y * z + w * x) / n
    r22 = 1.0 - 2.0 * (x * x + y * y) / n
    return math.atan2(r21, r22), math.asin(max(-1.0, min(1.0, -r20)))


def roll_pitch(quat_xyzw) -> tuple[float, float]:
    """Roll and pitch [rad] of the base orientation ``(x, y, z, w)`` (module docstring)."""
    x, y, z, w = (float(c) for c in quat_xyzw)
    return roll_pitch_of(x, y, z, w)


@njit(cache=True, nogil=True)
def fall_code(q: np.ndarray, ground_height: float, h_min: float, tilt_deg: float
              ) -> tuple[int, float]:  # pragma: no cover - compiled
    """The fall law at ``q`` (module docstring) as ``(verdict, value)``.

    ``(STANDING, 0)``, ``(LOW, h)`` (the base ``h`` [m] above the ground, below ``h_min``
    [m]), ``(ROLLED, |roll|)`` or ``(PITCHED, |pitch|)`` [deg] beyond ``tilt_deg``.
    """
    h = q[2] - ground_height
    if h < h_min:
        return LOW, h
    roll, pitch = roll_pitch_of(q[3], q[4], q[5], q[6])
    r = abs(math.degrees(roll))
    if r > tilt_deg:
        return ROLLED, r
    p = abs(math.degrees(pitch))
    if p > tilt_deg:
        return PITCHED, p
    return STANDING, 0.0


@dataclass(frozen=True)
class FallCriterion:
    """The fall law (module docstring).

    Attributes:
        height_fraction: Fallen below this fraction of the nominal base height, in (0, 1).
        tilt_deg: Fallen beyond this |roll| or |pitch| [deg], in (0, 90].
        hold_s: The run loop stops once the law has held this long [s], >= 0.
    """

    height_fraction: float = 0.5
    tilt_deg: float = 60.0
    hold_s: float = 0.1

    def __post_init__(self):
        f, tilt = self.height_fraction, self.tilt_deg
        if isinstance(f, bool) or not isinstance(f, (int, float)) or not 0.0 < f < 1.0:
            raise InvalidParameter("FallCriterion.height_fraction", f, "a fraction in (0, 1)")
        if isinstance(tilt, bool) or not isinstance(tilt, (int, float)) \
                or not 0.0 < tilt <= 90.0:
            raise InvalidParameter("FallCriterion.tilt_deg", tilt, "an angle in (0, 90] deg")
        hold = self.hold_s
        if isinstance(hold, bool) or not isinstance(hold, (int, float)) \
                or not 0.0 <= hold < math.inf:
            raise InvalidParameter("FallCriterion.hold_s", hold, "a finite time >= 0 s")

    def reason(self, q, ground_height: float, nominal_height: float) -> str | None:
        """Why the base pose ``q[:7]`` is a fall, or None if it is not.

        Args:
            q: Configuration (``[p_base_world, quat xyzw, ...]``).
            ground_height: Terrain height under the base [m].
            nominal_height: The robot's nominal standing base height [m].
        """
        h_min = self.height_fraction * float(nominal_height)
        code, value = fall_code(np.asarray(q, dtype=float), float(ground_height), h_min,
                                float(self.tilt_deg))
        if code == STANDING:
            return None
        if code == LOW:
            return (f"base {value:.3f} m above the ground < {self.height_fraction:g} x the "
                    f"standing height {nominal_height:.3f} m")
        name = "roll" if code == ROLLED else "pitch"
        return f"|{name}| {value:.1f} deg > {self.tilt_deg:g} deg"

    def describe(self) -> dict:
        """JSON-able description."""
        return {"height_fraction": self.height_fraction, "tilt_deg": self.tilt_deg,
                "hold_s": self.hold_s}


#: The default fall law.
FALL = FallCriterion()
