"""The gait registry: every named gait's phase offsets and default duty factor.

This table is the one source of truth for gait names: :data:`GAIT_NAMES`,
:meth:`trajopt.GaitSchedule.named` and the command-line help read it, so adding a
gait is one entry here.

Default duty factors (a design choice of this table):

- ``trot`` 0.6 — diagonal pairs (LF+RH, RF+LH) half a period apart; 0.6 gives two
  short four-foot support phases per cycle (10 % of the period each), so touchdown
  and lift-off of the two pairs never coincide and contact forces can be handed over
  smoothly. 0.5 is the "pure" trot with instantaneous switching.
- ``pace`` 0.6 — lateral pairs (LF+LH, RF+RH) half a period apart, same reasoning.
- ``bound`` 0.6 — front pair and hind pair half a period apart.
- ``walk`` 0.75 — a lateral-sequence walk (touchdowns LH, LF, RH, RF a quarter
  period apart): three or four feet on the ground at all times.
- ``stand`` — every foot always in stance (``duty_factor = 1``, the only schedule
  allowed to have it). ``frequency`` then only sets the period used for bookkeeping.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class GaitPattern:
    """One named gait of the registry.

    Attributes:
        phase_offsets: Phase of each leg (LF, RF, LH, RH) at t = 0, each in [0, 1).
        duty_factor: Default stance fraction of the cycle.
        description: One line for help texts.
    """

    phase_offsets: tuple[float, float, float, float]
    duty_factor: float
    description: str


#: The named gaits, in the order the help texts list them.
GAITS: dict[str, GaitPattern] = {
    "trot": GaitPattern((0.0, 0.5, 0.5, 0.0), 0.6, "diagonal pairs half a period apart"),
    "pace": GaitPattern((0.0, 0.5, 0.0, 0.5), 0.6, "lateral pairs half a period apart"),
    "bound": GaitPattern((0.0, 0.0, 0.5, 0.5), 0.6, "front and hind pairs half a period apart"),
    "walk": GaitPattern((0.75, 0.25, 0.0, 0.5), 0.75, "lateral-sequence walk, one foot at a time"),
    "stand": GaitPattern((0.0, 0.0, 0.0, 0.0), 1.0, "every foot always in stance"),
}

#: Names accepted by :meth:`trajopt.GaitSchedule.named` (the registry's keys).
GAIT_NAMES: tuple[str, ...] = tuple(GAITS)
