"""The perception courses sized for a robot: stepping stones and a flight of stairs.

solo12's lengths are the unit; another robot's course is scaled by its legs,
``s = leg_length(robot) / SOLO12_LEG_LENGTH`` (``models.kinematics.leg_length``), so a
course asks the same steps of every robot relative to its size.
"""

from __future__ import annotations

from quadwbc.models import Robot
from quadwbc.models.kinematics import leg_length
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.terrain.base import Terrain
from quadwbc.sim.terrain.steps import Steps
from quadwbc.sim.terrain.stones import Stones

#: solo12's mean leg length [m] (``models.kinematics.leg_length``): the courses' unit.
SOLO12_LEG_LENGTH = 0.32


def course_scale(robot: Robot) -> float:
    """``s = leg_length(robot) / SOLO12_LEG_LENGTH``: how a course scales to a robot's legs."""
    return leg_length(robot) / SOLO12_LEG_LENGTH


def stones_for(robot: Robot, x_start: float | None = None, stone_length: float = 0.12,
               gap: float = 0.1, depth: float = 0.4, n_stones: int = 6) -> Stones:
    """The stepping stones sized for ``robot``: solo12's lengths times ``course_scale``.

    ``stone_length``, ``gap`` and ``depth`` [m] are solo12's (12 cm stones, 10 cm pits
    0.4 m deep) and are multiplied by ``s = course_scale(robot)``; ``x_start`` [m]
    defaults to ``0.5 s`` (room for the robot on the start platform, its base at the
    origin).
    """
    s = course_scale(robot)
    return Stones(x_start=0.5 * s if x_start is None else x_start,
                  stone_length=stone_length * s, gap=gap * s, depth=depth * s,
                  n_stones=n_stones)


def stairs_for(robot: Robot, x_start: float | None = None, rise: float = 0.05,
               run: float = 0.25, n_steps: int = 5) -> Steps:
    """A flight of ``n_steps`` stairs up sized for ``robot`` (the solid ``Steps``).

    ``rise`` and ``run`` [m] are solo12's (5 cm by 25 cm) times ``s = course_scale(robot)``
    (go1: about 7 cm by 33 cm); ``x_start`` [m] defaults to ``0.5 s``.
    """
    s = course_scale(robot)
    return Steps(step_height=rise * s, step_length=run * s,
                 x_start=0.5 * s if x_start is None else x_start, n_steps=n_steps)


#: Course name -> builder ``(robot) -> Terrain`` (the ``--terrain`` names they match).
COURSES = {"stones": stones_for, "stairs": stairs_for}


def course_for(name: str, robot: Robot) -> Terrain:
    """The course ``name`` (``COURSES``) sized for ``robot``.

    Raises:
        InvalidParameter: ``name`` is not a course.
    """
    if name not in COURSES:
        raise InvalidParameter("course", name, f"one of {', '.join(COURSES)}")
    return COURSES[name](robot)
