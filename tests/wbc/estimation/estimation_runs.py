"""An estimator beside the WBC in the simulator (open loop: the WBC runs on the truth)."""

import warnings

from quadwbc import sim, wbc
from quadwbc.sim.app.scenario import auto_physics_dt
from quadwbc.sim.terrain import Flat
from quadwbc.wbc.estimation.evaluation import EstimatorObserver, planned_stance_of


def observe(robot, reference, duration, estimator, sensors=None, log_path=None,
            keep_inputs=False):
    """``(observer, log)`` of a run of the WBC on hard flat ground at 1 kHz.

    The estimator gets the reference's stance flags and the last command's torques; the
    true contact is the simulator's penetration flag with a positive normal force.
    """
    controller = wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=reference)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(robot, surface="hard",
                          physics_dt=auto_physics_dt(robot, Flat(), "hard", 1e-3))
    s.reset(reference.q[0], reference.v[0], t=float(reference.t[0]))
    def true_contact():
        return s.contact_flags & (sim.SensorSuite.true_normal_forces(s) > 0)

    obs = EstimatorObserver(controller, estimator, planned_stance_of(reference), true_contact,
                            keep_inputs)
    log = sim.run(s, obs, duration, 1e-3, progress=False, sensors=sensors, log_path=log_path)
    return obs, log
