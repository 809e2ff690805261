"""Settings of the heuristic reference generator and the checks of a request."""

from __future__ import annotations

import math
from dataclasses import dataclass

from quadwbc.trajopt.errors import InvalidHeuristicParameter
from quadwbc.trajopt.footholds import SPEED_EXPECTED, speed_triple
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.swing import DEFAULT_CLEARANCE_RATIO


@dataclass(frozen=True)
class HeuristicOptions:
    """Settings of :func:`generate`.

    Attributes:
        base_height: Base height to hold [m]; None: the robot's nominal height.
        clearance: Swing apex above the ground [m]; None: ``clearance_ratio`` × leg
            length.
        clearance_ratio: Default clearance as a fraction of the leg length.
        stand_time: Time standing on four feet before the gait starts [s].
        ramp_time: Time over which the speed ramps from 0 to the command after
            ``stand_time`` [s] (quintic smoothstep).
        moment_weight: Weight of the moment rows against staying near an equal force
            share in the force distribution.
        friction_coefficient: μ of the friction pyramid the reference forces respect
            (choose it below the surface's μ, as a margin).
        sway: Sway the base so the centre of pressure stays on the support polygon
            (:mod:`trajopt.sway`; zero for a trot, lateral for a pace, fore-aft for a
            bound); False: the base follows the commanded path exactly.
        sway_blend_ratio: Weight ramp of a foot in the centre of pressure at touchdown
            and lift-off, as a fraction of the gait period.
        sway_in_time: With a sway and a start-up: time after ``stand_time`` during
            which the sway fades in on four feet before the gait and the speed ramp
            start [s]; None: one gait period; 0: the sway fades in with the speed.
        sway_max_acceleration_per_g: Largest horizontal acceleration of the sway, in g
            (= the ``|f_t| / f_n`` it needs): the stance is narrowed per axis until
            the sway fits (:func:`trajopt.sway.fit_stance`), but never inside the hips
            (nor below ``min_stance_scale``). 0.25 leaves the WBC's pyramid (0.38 at
            μ 0.6, margin 0.1) room for feedback. None: nominal stance. Solo12 at
            1.5 Hz, duty 0.6: the pace needs 0.53 at its nominal width and is narrowed
            to the hips (scale 0.6); a trot has no sway and is never changed.
        min_stance_scale: Lower bound of that narrowing (fraction of the nominal
            spread).
        zmp_iterations: Corrections of the sway on a line support so that the
            whole-body centre of pressure (legs included) lies on the line
            (:func:`trajopt.heuristic.sway_correction.correct_sway`); 0: the
            pendulum's only (solo12's bound: up to 6 cm off, a moment no foot force
            can make).
        bounce_gain: On a line-support gait, bounce the base so that every stance
            foot carries the same normal force (1; :func:`trajopt.sway.equal_load_bounce`),
            which minimises the peak hip load (solo12's bound: about 2.1 N·m per hip
            instead of 2.4 of 2.7 on its two-foot phases); > 1 loads the four-foot
            phases more, 0: no bounce.
        stance_inside_hips: Let the narrowing put the feet inside the hips.
        terrain: Anything with ``height(x, y)`` (e.g. a ``sim`` terrain); None: flat
            ground at z = 0. Footholds land on it; the base height follows the mean
            ground height under the four neutral foot points, smoothed twice by a
            moving average over one gait period (C¹, velocity and acceleration by
            finite differences). The base attitude stays level. A reference on
            terrain is not periodic.
    """

    base_height: float | None = None
    clearance: float | None = None
    clearance_ratio: float = DEFAULT_CLEARANCE_RATIO
    stand_time: float = 0.0
    ramp_time: float = 0.0
    moment_weight: float = 1e3
    friction_coefficient: float = 0.5
    sway: bool = True
    sway_blend_ratio: float = 0.1
    sway_in_time: float | None = None
    sway_max_acceleration_per_g: float | None = 0.25
    min_stance_scale: float = 0.25
    zmp_iterations: int = 4
    bounce_gain: float = 1.0
    stance_inside_hips: bool = False
    terrain: object | None = None

    def __post_init__(self):
        if self.sway_max_acceleration_per_g is not None and not (
                math.isfinite(self.sway_max_acceleration_per_g)
                and self.sway_max_acceleration_per_g > 0):
            raise InvalidHeuristicParameter(
                "sway_max_acceleration_per_g",
                f"must be > 0 [g] or None, got {self.sway_max_acceleration_per_g!r}")
        if not (math.isfinite(self.min_stance_scale) and 0 <= self.min_stance_scale <= 1):
            raise InvalidHeuristicParameter(
                "min_stance_scale", f"must be in [0, 1], got {self.min_stance_scale!r}")
        if not (math.isfinite(self.bounce_gain) and self.bounce_gain >= 0):
            raise InvalidHeuristicParameter(
                "bounce_gain", f"must be >= 0 (0: no bounce), got {self.bounce_gain!r}")
        if not (isinstance(self.zmp_iterations, int) and self.zmp_iterations >= 0):
            raise InvalidHeuristicParameter(
                "zmp_iterations", f"must be an integer >= 0, got {self.zmp_iterations!r}")
        if self.sway_in_time is not None and not (
                math.isfinite(self.sway_in_time) and self.sway_in_time >= 0):
            raise InvalidHeuristicParameter(
                "sway_in_time", f"must be >= 0 [s] or None, got {self.sway_in_time!r}")
        for name in ("stand_time", "ramp_time"):
            val = getattr(self, name)
            if not (math.isfinite(val) and val >= 0):
                raise InvalidHeuristicParameter(name, f"must be >= 0 [s], got {val!r}")
        for name in ("base_height", "clearance"):
            val = getattr(self, name)
            if val is not None and not (math.isfinite(val) and val > 0):
                raise InvalidHeuristicParameter(name, f"must be > 0 [m] or None, got {val!r}")
        if not (math.isfinite(self.clearance_ratio) and self.clearance_ratio > 0):
            raise InvalidHeuristicParameter("clearance_ratio", "must be > 0")
        if not (math.isfinite(self.friction_coefficient) and self.friction_coefficient > 0):
            raise InvalidHeuristicParameter(
                "friction_coefficient", f"must be > 0, got {self.friction_coefficient!r}"
            )
        if not self.moment_weight > 0:
            raise InvalidHeuristicParameter("moment_weight", "must be > 0")


def validate_request(gait, speed, duration, dt,
                     opt: HeuristicOptions) -> tuple[float, float, float]:
    """Check a :func:`trajopt.heuristic.generate` request; returns the speed as 3 floats.

    Raises:
        InvalidHeuristicParameter: The first bad argument.
    """
    if not isinstance(gait, GaitSchedule):
        raise InvalidHeuristicParameter(
            "gait", f"expected a trajopt.GaitSchedule, got {type(gait).__name__}"
        )
    sp = speed_triple(speed)
    if sp is None:
        raise InvalidHeuristicParameter("speed", f"{SPEED_EXPECTED}, got {speed!r}")
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise InvalidHeuristicParameter("duration", f"must be > 0 [s], got {duration!r}")
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and 0 < dt <= duration):
        raise InvalidHeuristicParameter("dt", f"must be in (0, duration] [s], got {dt!r}")
    if gait.duty_factor >= 1.0 and any(sp):
        raise InvalidHeuristicParameter(
            "speed", f"the {gait.name!r} schedule never lifts a foot, so it cannot move; "
            f"give speed (0, 0, 0) or a stepping gait (got {sp})"
        )
    if opt.stand_time > 0 and opt.ramp_time == 0 and any(sp):
        raise InvalidHeuristicParameter(
            "ramp_time", "starting to move after stand_time needs ramp_time > 0 "
            "(a step in the commanded speed is not a smooth reference)"
        )
    return sp
