"""Slip detection and a per-foot friction estimate from the stance feet's motion (blind).

Nothing reads the terrain: a stance foot *slips* when its tangential velocity in the
world (from leg kinematics and the base twist, ``v_foot = v_base + ω × r + J_q q̇``),
low-pass filtered with time constant ``τ``,

    s_i ← s_i + (Δt / τ) (‖v_t,i‖ − s_i),   v_t = v − (v·n) n,

exceeds ``slip_speed`` while the foot carries a normal force ``f_n ≥ f_min``; the slip
lasts (hysteresis) until ``s_i`` falls below ``release · slip_speed`` or the foot lifts.
A sliding foot's friction is saturated, ``‖f_t‖ = μ f_n`` (Coulomb), so the force ratio
``ρ_i = ‖f_t,i‖ / f_n,i`` the foot was asked for while it slid bounds the friction from
above. The filter lags the slide by ~``τ``, so the ratio that made the foot slide is a
held peak that decays with the same ``τ``,

    ρ̄_i ← max(ρ_i, ρ̄_i + (Δt / τ) (ρ_i − ρ̄_i)),

and at the slip's onset the estimate is lowered to it, never below the floor:

    onset: μ̂_i ← max(μ_min, min(μ̂_i, ρ̄_i)).

Only the onset lowers it. While the slide lasts, the force a foot is asked for is not
the one it gets (a sliding foot gets ``μ f_n`` whatever it is asked), and the asked
ratio falls with the estimate itself (the pyramids shrink to the new μ̂) while the foot
is still decelerating to a stop. Lowering to each tick's ratio during the slide, as an
earlier law did, took solo12's μ̂ from 0.51 to the floor within 8 ms of one slip on
μ 0.4 (asked ratio 0.12 → 0.05 while the foot slowed from 0.88 m/s), and the trot then
planned on μ 0.05 fell. A foot that slides again after its slip ended (filtered speed
below ``release · slip_speed``) starts a new onset at its new, lower ratio, and so does
a slide that goes on for ``sustain_time`` after its onset with the foot still moving
(``‖v_t,i‖ > slip_speed``; a foot on ice slides through its stance, a stopping foot
has slowed below that within ~``2τ``): repeated and lasting slides walk the estimate
down, by the plan's margin each time. There is no factor below one on the ratio: it
stops at the ratio at which the foot slid. Without slip on that foot for
``recovery_delay`` [s] it recovers toward the assumed μ at ``recovery_rate`` [1/s],
``μ̂_i ← min(μ_0, μ̂_i + r Δt)`` (the robot walks off the slippery patch); the default
delay, 2 s (three strides of a 1.5 Hz trot), keeps an estimate learnt on uniformly
slippery ground from climbing back into the slip range within a stride (with no delay
solo12 on μ 0.4 told 0.6 slid again every ~1.3 s, each slip a kick to the state
estimate). The floor ``μ_min`` is the friction of wet ice on rubber (≈ 0.05, the
lowest a legged robot's feet meet): a slide at a smaller asked ratio is not a Coulomb
slide but a foot dragged by the body, and says nothing below it. The
force-ratio bound is the friction estimate of Focchi et al. 2018 (slip detection and
recovery for quadrupeds: stance-foot velocity from kinematics, μ from ``f_t / f_n`` at
slip), here per foot and with the plan's forces.
"""

from __future__ import annotations

import math

import numpy as np

from quadwbc.trajopt.errors import InvalidPlannerParameter

#: Friction of wet ice on rubber: the estimate's default floor.
MU_WET_ICE = 0.05


def _check(name: str, value, low: float, high: float = math.inf, open_low: bool = True):
    ok = (isinstance(value, (int, float)) and not isinstance(value, bool)
          and math.isfinite(value) and (value > low if open_low else value >= low)
          and value <= high)
    if not ok:
        bracket = "(" if open_low else "["
        raise InvalidPlannerParameter(name, f"{value!r}; expected a value in "
                                      f"{bracket}{low}, {high}]")


class FrictionEstimator:
    """Per-foot slip flags and friction estimates ``μ̂`` (module docstring).

    Args:
        mu_assumed: ``μ_0``, the friction the controller is told, in (0, 2].
        slip_speed: Filtered tangential foot speed counted as a slip [m/s], > 0.
        time_constant: ``τ`` of the speed filter and of the ratio's peak [s], > 0.
        f_min: Smallest normal force of a foot whose ratio is used [N], ≥ 0.
        mu_min: ``μ_min``, the estimate's floor, in (0, μ_0].
        recovery_rate: ``r`` [1/s] of the recovery without slip, > 0.
        release: A slip ends when the filtered speed is below ``release · slip_speed``,
            in (0, 1].
        recovery_delay: Time [s] without slip on a foot before its estimate recovers,
            ≥ 0.
        sustain_time: A slip whose foot still slides (unfiltered speed above
            ``slip_speed``) this long [s] after its onset is a new onset, > 0.

    Raises:
        InvalidPlannerParameter: A setting out of range (one line naming it).
    """

    def __init__(self, mu_assumed: float, slip_speed: float = 0.05,
                 time_constant: float = 0.01, f_min: float = 1.0,
                 mu_min: float = MU_WET_ICE, recovery_rate: float = 0.1,
                 release: float = 0.5, recovery_delay: float = 2.0,
                 sustain_time: float = 0.1):
        _check("mu_assumed", mu_assumed, 0.0, 2.0)
        _check("slip_speed", slip_speed, 0.0)
        _check("time_constant", time_constant, 0.0)
        _check("f_min", f_min, 0.0, open_low=False)
        _check("mu_min", mu_min, 0.0, float(mu_assumed))
        _check("recovery_rate", recovery_rate, 0.0)
        _check("release", release, 0.0, 1.0)
        _check("recovery_delay", recovery_delay, 0.0, open_low=False)
        _check("sustain_time", sustain_time, 0.0)
        self.mu_assumed = float(mu_assumed)
        self.slip_speed = float(slip_speed)
        self.time_constant = float(time_constant)
        self.f_min = float(f_min)
        self.mu_min = float(mu_min)
        self.recovery_rate = float(recovery_rate)
        self.release = float(release)
        self.recovery_delay = float(recovery_delay)
        self.sustain_time = float(sustain_time)
        self.reset()

    def reset(self) -> None:
        """Back to no slip and ``μ̂ = μ_0`` on every foot."""
        #: ``(4,)`` friction estimate per foot.
        self.mu = np.full(4, self.mu_assumed)
        #: ``(4,)`` filtered tangential speed of the stance feet [m/s].
        self.speed = np.zeros(4)
        #: ``(4,)`` held peak ``ρ̄`` of the asked force ratio.
        self.ratio_peak = np.zeros(4)
        #: ``(4,)`` bool, the feet slipping at the last update.
        self.slipping = np.zeros(4, bool)
        #: ``(4,)`` time since the onset of each foot's current slip [s] (0: none).
        self.slip_time = np.zeros(4)
        #: ``(4,)`` time since each foot last slipped [s].
        self.since_slip = np.full(4, math.inf)
        #: Number of (foot, tick) slip detections since the reset.
        self.slip_count = 0

    @property
    def mu_robot(self) -> float:
        """The lowest foot estimate: the μ a plan for all feet may use."""
        return float(self.mu.min())

    def update(self, dt: float, stance: np.ndarray, v_feet_world: np.ndarray,
               f_feet_world: np.ndarray, normals_world: np.ndarray) -> np.ndarray:
        """One tick of the detector and the estimate; returns :attr:`mu` ``(4,)``.

        Args:
            dt: Time since the last update [s], > 0.
            stance: ``(4,)`` bool, the feet in (fully loaded) stance.
            v_feet_world: ``(4, 3)`` foot velocities in the world [m/s].
            f_feet_world: ``(4, 3)`` the forces the feet were asked for, on the robot [N].
            normals_world: ``(4, 3)`` unit ground normals.
        """
        st = np.asarray(stance, bool)
        n = np.asarray(normals_world, float)
        v = np.asarray(v_feet_world, float)
        f = np.asarray(f_feet_world, float)
        vn = np.sum(v * n, axis=1)
        v_t = np.linalg.norm(v - vn[:, None] * n, axis=1)
        a = min(float(dt) / self.time_constant, 1.0)
        self.speed = np.where(st, self.speed + a * (v_t - self.speed), 0.0)
        fn = np.sum(f * n, axis=1)
        loaded = st & (fn >= max(self.f_min, 1e-9))
        f_t = np.linalg.norm(f - fn[:, None] * n, axis=1)
        ratio = np.where(loaded, f_t / np.where(loaded, fn, 1.0), 0.0)
        peak = self.ratio_peak + a * (ratio - self.ratio_peak)
        self.ratio_peak = np.where(loaded, np.maximum(ratio, peak), 0.0)
        threshold = np.where(self.slipping, self.release * self.slip_speed, self.slip_speed)
        slip = loaded & (self.speed > threshold)
        self.slip_time = np.where(slip & self.slipping, self.slip_time + float(dt), 0.0)
        # a slide still moving after sustain_time counts as a new onset (a foot on ice)
        onset = slip & (~self.slipping | ((self.slip_time >= self.sustain_time)
                                          & (v_t > self.slip_speed)))
        self.slip_time[onset] = 0.0
        self.slipping = slip
        if onset.any():
            bound = np.where(onset, self.ratio_peak, np.inf)
            self.mu = np.minimum(self.mu, np.maximum(self.mu_min, bound))
        if slip.any():
            self.slip_count += int(slip.sum())
        self.since_slip = np.where(slip, 0.0, self.since_slip + float(dt))
        rec = ~slip & (self.since_slip >= self.recovery_delay)
        self.mu[rec] = np.minimum(self.mu_assumed, self.mu[rec] + self.recovery_rate * dt)
        return self.mu
