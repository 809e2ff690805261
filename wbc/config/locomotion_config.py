"""Settings of the MPC locomotion controller (the composition, not the QPs themselves)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from quadwbc.wbc.errors import WBCConfigError


def _positive(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x > 0


@dataclass(frozen=True)
class LocomotionConfig:
    """How :class:`wbc.controllers.MPCLocomotionController` composes its pieces.

    Attributes:
        mpc_rate_hz: Replans per second [Hz] (the MPC runs every ``1/mpc_rate_hz``,
            rounded to whole control ticks), in [10, 1000].
        mu: Friction coefficient the controller assumes (MPC and WBC cones), in (0, 2].
        f_nominal: Gait frequency at low speed [Hz] for commands that leave it free (it
            grows with the commanded or measured speed where the strides would exceed
            the legs' reach), in (0, 5].
        blend_time: Stance activation ramp after touchdown and before lift-off [s].
        max_acceleration: Rate limit of the commanded velocity [m/s²].
        max_yaw_acceleration: Rate limit of the commanded yaw rate [rad/s²].
        max_heading_error: Largest difference of the desired from the measured yaw [rad]
            (the desired heading is integrated from the commanded yaw rate).
        max_position_error: Largest planar distance of the desired from the measured
            base position [m] (integrated from the commanded velocity).
        clearance_per_leg_length: Swing apex above the higher of lift-off and target, per
            leg length (blind: a riser the feet have not felt must be cleared).
        touchdown_speed: Downward foot speed at a planned touchdown and at the start of the
            search below it [m/s] (``trajopt.mpc.SwingPlanner``), > 0.
        search_depth_per_leg_length: Deepest search below the felt ground past a planned
            touchdown, per leg length (a blind step down).
        late_touchdown: Keep a foot whose planned stance has begun in swing (searching
            downward) until its contact switch closes, for at most this fraction of the
            swing duration; 0: trust the schedule.
        velocity_integral_rate: Integral action on the planar velocity [1/s] (0: off).
            At each replan ``b += k Δt clip(v_cmd − v, ±b_max / 2)`` (world frame) and the
            MPC's desired states move at ``v_cmd + b`` (``|b| ≤ b_max``): a constant
            unmodelled force (an attitude estimate tilted by ε puts ``m g ε`` sideways in
            the plan's frame) no longer leaves a steady drift. ``Δt = 1 / mpc_rate_hz``
            at every replan, also those after a contact switch (at the 1.5 Hz trot
            ~13 % more steps than the periodic ones alone). ``quad sim --state
            estimated`` turns it on (``sim.app.locomotion``).
        velocity_integral_max: ``b_max`` [m/s], > 0.
        slip_speed: A loaded stance foot whose filtered tangential speed exceeds this
            [m/s] slips, and the friction estimate (``trajopt.mpc.FrictionEstimator``)
            lowers the MPC's and the WBC's μ; 0: no slip detection (``mu`` always).
            Off by default (with an earlier estimator law and 0.2, solo12's steady 10 s
            pace on the true state fell); ``quad sim`` turns it on on the estimated
            state (``sim.app.locomotion.ESTIMATED_SLIP_SPEED``).
        friction_recovery_rate: Rate [1/s] at which the estimate returns to ``mu``
            while no foot slips, > 0.
        position_velocity_gain: ``k`` [1/s] of the desired planar velocity's pull toward
            the desired position, ``v_ref = v_cmd + k (p_des − p)`` over the horizon (a
            sideways drift the position weight alone left uncorrected where the friction
            pyramids were often saturated, e.g. planning with μ 0.3); only while the
            controller's μ is at most ``mpc_locomotion.PULL_MAX_MU``, ≥ 0.
        replan_on_contact_switch: Replan also on the tick after a foot touches down or
            lifts off (counted apart, ``mpc_contact_replans``): the first forces of a plan
            made before the switch put the lifted feet's share on no foot, or none on the
            landed ones, until the next periodic replan (go1's 0.3 m/s + 0.5 rad/s turn
            got two thirds of its planned centripetal force in the four-feet phases).

    Raises:
        WBCConfigError: A value out of range (one line naming it).
    """

    mpc_rate_hz: float = 50.0
    mu: float = 0.6
    f_nominal: float = 1.5
    blend_time: float = 0.02
    max_acceleration: float = 1.5
    max_yaw_acceleration: float = 3.0
    max_heading_error: float = 0.2
    max_position_error: float = 0.05
    clearance_per_leg_length: float = 0.25
    touchdown_speed: float = 0.4
    search_depth_per_leg_length: float = 0.3
    late_touchdown: float = 0.8
    velocity_integral_rate: float = 0.0
    velocity_integral_max: float = 0.15
    slip_speed: float = 0.0
    friction_recovery_rate: float = 0.2
    position_velocity_gain: float = 2.0
    replan_on_contact_switch: bool = True

    def __post_init__(self):
        if not (_positive(self.mpc_rate_hz) and 10.0 <= self.mpc_rate_hz <= 1000.0):
            raise WBCConfigError("mpc_rate_hz", f"{self.mpc_rate_hz!r}; allowed: 10 to 1000 Hz")
        if not (_positive(self.mu) and self.mu <= 2.0):
            raise WBCConfigError("mu", f"{self.mu!r}; allowed: a friction coefficient in (0, 2]")
        if not (_positive(self.f_nominal) and self.f_nominal <= 5.0):
            raise WBCConfigError("f_nominal", f"{self.f_nominal!r}; allowed: (0, 5] Hz")
        if not (isinstance(self.blend_time, (int, float)) and 0 <= self.blend_time < 0.2):
            raise WBCConfigError("blend_time", f"{self.blend_time!r}; allowed: 0 to 0.2 s")
        for name in ("max_acceleration", "max_yaw_acceleration", "max_heading_error",
                     "max_position_error", "clearance_per_leg_length", "touchdown_speed",
                     "search_depth_per_leg_length"):
            if not _positive(getattr(self, name)):
                raise WBCConfigError(name, f"{getattr(self, name)!r}; allowed: a rate > 0")
        if not (isinstance(self.late_touchdown, (int, float))
                and 0.0 <= self.late_touchdown <= 1.0):
            raise WBCConfigError("late_touchdown",
                                 f"{self.late_touchdown!r}; allowed: a fraction in [0, 1]")
        k = self.velocity_integral_rate
        if not (isinstance(k, (int, float)) and not isinstance(k, bool) and 0.0 <= k <= 20.0):
            raise WBCConfigError("velocity_integral_rate", f"{k!r}; allowed: 0 (off) to 20 /s")
        if not _positive(self.velocity_integral_max):
            raise WBCConfigError("velocity_integral_max",
                                 f"{self.velocity_integral_max!r}; allowed: a speed > 0")
        if not (isinstance(self.slip_speed, (int, float)) and math.isfinite(self.slip_speed)
                and self.slip_speed >= 0):
            raise WBCConfigError("slip_speed", f"{self.slip_speed!r}; allowed: a speed >= 0 "
                                 "m/s (0: no slip detection)")
        if not (isinstance(self.position_velocity_gain, (int, float))
                and math.isfinite(self.position_velocity_gain)
                and self.position_velocity_gain >= 0):
            raise WBCConfigError("position_velocity_gain",
                                 f"{self.position_velocity_gain!r}; allowed: a gain >= 0 1/s")
        if not isinstance(self.replan_on_contact_switch, bool):
            raise WBCConfigError("replan_on_contact_switch", f"{self.replan_on_contact_switch!r}"
                                 "; allowed: True or False")
        if not _positive(self.friction_recovery_rate):
            raise WBCConfigError("friction_recovery_rate",
                                 f"{self.friction_recovery_rate!r}; allowed: a rate > 0 1/s")
