"""The MPC controller of a run: its command schedule from the options, and the factory.

``quad sim --controller mpc`` walks on velocity commands instead of a fixed reference:
``--commands`` gives a schedule (``t:vx,vy,yaw_rate:gait[@Hz];…`` or a TOML file of
``[[step]]`` tables); without it the run stands for ``stand_time`` and then follows
``--gait``/``--speed`` (at ``--frequency``), the command's steps ramped at the
controller's acceleration limits.
"""

from __future__ import annotations

from quadwbc.sim.app.errors import ScenarioError
from quadwbc.trajopt.errors import TrajoptError
from quadwbc.trajopt.mpc import CommandSchedule, SpeedLimit, schedule_from_argument
from quadwbc.trajopt.perception import PerceptionSettings
from quadwbc.wbc.config.locomotion_config import LocomotionConfig
from quadwbc.wbc.controllers.mpc_locomotion import MPCLocomotionController

#: ``LocomotionConfig.velocity_integral_rate`` on the estimated state [1/s]. The IMU's
#: attitude output is off by up to ~0.5° (the VN-100's static accuracy); the controller
#: levels the base on it, so ``m g ε`` acts sideways in its plan and, without integral
#: action, solo12's 0.3 m/s trot drifted at −0.06 m/s and go1's at −0.10 m/s (the truth
#: state: −0.01 m/s). Off on the truth state (the truth-state runs stay as they were).
ESTIMATED_VELOCITY_INTEGRAL_RATE = 2.0

#: ``LocomotionConfig.slip_speed`` on the estimated state [m/s]: slip detection and the
#: friction estimate (``trajopt.mpc.FrictionEstimator``) on the estimate's stance-foot
#: velocities. A foot sliding under an estimate that assumes it still biases the base
#: velocity by the slide (solo12 on μ 0.4 told 0.6 without it: 0.27 m/s for 0.30
#: estimated); with it the plan's μ comes down to the ratio the feet slid at and the
#: slides stop. 0.2 m/s is above the estimate's stance-foot speed when no foot slides
#: (99th percentile 0.2 m/s there, touchdown transients included). Off on the truth
#: state (the truth-state runs stay as they were).
ESTIMATED_SLIP_SPEED = 0.2


def default_schedule_text(gait: str, speed: tuple[float, float, float],
                          stand_time: float) -> str:
    """The schedule of a run without ``--commands``: stand, then the gait at the speed.

    The gait frequency is left to the controller (``--frequency`` at low speed, higher
    where the strides would not fit the legs).
    """
    vx, vy, wz = speed
    if gait == "stand":
        return "0:0,0,0:stand"
    walk = f"{vx:g},{vy:g},{wz:g}:{gait}"
    return f"0:0,0,0:stand;{stand_time:g}:{walk}" if stand_time > 0 else f"0:{walk}"


def command_schedule(opt, robot=None) -> CommandSchedule:
    """The command schedule of ``opt`` (``--commands`` text or file, or the default).

    With ``robot``, every step is checked against the legs' reach at its gait
    (:class:`trajopt.mpc.SpeedLimit`).

    Raises:
        ScenarioError: A malformed schedule or file, an unknown gait, times out of order,
            or a speed beyond the reach (one line naming the step and the allowed range).
    """
    limit = None if robot is None else SpeedLimit(robot)
    text = opt.commands
    try:
        if text is None:
            return CommandSchedule.parse(default_schedule_text(
                opt.gait, opt.speed, opt.stand_time), limit)
        return schedule_from_argument(text, limit)
    except TrajoptError as exc:
        raise ScenarioError(f"commands: {exc}") from None


def mpc_controller(robot, opt, q0, mu: float, estimator=None) -> MPCLocomotionController:
    """The MPC locomotion controller of a run, told ``mu``, starting at ``q0``.

    Blind unless ``opt.perception`` (then on the elevation map of the scans, with
    ``trajopt.perception.PerceptionSettings.for_robot``).

    ``estimator``: the state it acts on (None: the readings' ground truth). On an
    estimate the controller integrates its velocity error
    (:data:`ESTIMATED_VELOCITY_INTEGRAL_RATE`) and detects slips
    (:data:`ESTIMATED_SLIP_SPEED`).
    """
    k = 0.0 if estimator is None else ESTIMATED_VELOCITY_INTEGRAL_RATE
    slip = 0.0 if estimator is None else ESTIMATED_SLIP_SPEED
    return MPCLocomotionController(
        robot, command_schedule(opt, robot),
        LocomotionConfig(mu=mu, f_nominal=opt.frequency, velocity_integral_rate=k,
                         slip_speed=slip), q0=q0,
        t0=0.0, estimator=estimator,
        perception=PerceptionSettings.for_robot(robot) if opt.perception else None)
