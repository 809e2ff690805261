"""Bad input: one clear line naming what was wrong and what is allowed."""

import dataclasses

import numpy as np
import pytest
from wbc_helpers import readings_for

from quadwbc import wbc
from quadwbc.wbc import MissingGroundTruth, UnknownSolver, WBCConfig, WBCConfigError
from quadwbc.wbc.estimation import NonFiniteEstimate


@pytest.mark.parametrize("mu", [0.0, -0.3, float("nan")])
def test_mu_must_be_positive(mu):
    with pytest.raises(WBCConfigError, match=r"mu: friction coefficient must be > 0"):
        WBCConfig(mu=mu)


def test_zero_torque_limit_in_config(solo12):
    with pytest.raises(WBCConfigError, match=r"tau_max: torque limit of joint 3 is 0.0; every "
                       r"limit must be > 0"):
        WBCConfig(tau_max=(1.0, 1.0, 1.0, 0.0) + (1.0,) * 8)


def test_zero_torque_limit_of_robot(solo12):
    robot = dataclasses.replace(solo12, tau_max=np.zeros(solo12.nj))
    with pytest.raises(WBCConfigError, match=r"joint 'FL_HAA' of solo12 has torque limit 0.0 "
                       r"N·m; every limit must be > 0"):
        wbc.WholeBodyController(robot, WBCConfig(), reference=wbc.standing_reference(solo12))


def test_wrong_number_of_torque_limits(solo12):
    with pytest.raises(WBCConfigError, match=r"needs 12 limits for solo12, got 3"):
        wbc.WholeBodyController(solo12, WBCConfig(tau_max=(1.0, 1.0, 1.0)),
                                reference=wbc.standing_reference(solo12))


def test_flight_phase_not_allowed(solo12):
    ref = wbc.standing_reference(solo12)
    contact = np.ones((2, 4), bool)
    contact[1] = False
    ref = dataclasses.replace(ref, contact=contact)
    with pytest.raises(WBCConfigError, match=r"all four feet are in swing at t = 1.000 s \(a "
                       r"flight phase\) but allow_flight_phase is False"):
        wbc.WholeBodyController(solo12, WBCConfig(), reference=ref)
    # allowed: builds, and a flight tick bounds every force to zero
    c = wbc.WholeBodyController(solo12, WBCConfig(allow_flight_phase=True), reference=ref)
    c(1.5, readings_for(solo12.q_nominal, np.zeros(solo12.nv)))
    d = c.diagnostics()
    assert d["qp_status"] == 0.0
    assert all(d[f"f_{leg}_z"] == pytest.approx(0.0, abs=1e-6) for leg in ("LF", "RF", "LH", "RH"))


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"friction_facets": 6}, r"friction_facets: must be 4 or 8, got 6"),
    ({"contact_mode": "soft"}, r"contact_mode: must be one of \('hard', 'task'\), got 'soft'"),
    ({"friction_margin": 1.0}, r"friction_margin: must be in \[0, 1\), got 1.0"),
    ({"f_min_per_weight": 3.0}, r"f_min_per_weight: must be below f_max_per_weight"),
    ({"blend_time": -0.1}, r"blend_time: must be a finite number >= 0, got -0.1"),
    ({"foothold_deadband_velocity": -0.3},
     r"foothold_deadband_velocity: must be a finite number >= 0, got -0.3"),
    ({"foothold_kv": float("nan")}, r"foothold_kv: must be a finite number >= 0, got nan"),
])
def test_config_fields(kwargs, message):
    with pytest.raises(WBCConfigError, match=message):
        WBCConfig(**kwargs)


def test_unknown_solver(solo12):
    with pytest.raises(UnknownSolver, match=r"unknown QP solver 'gurobi'; available: proxsuite, "):
        wbc.WholeBodyController(solo12, WBCConfig(solver="gurobi"),
                                reference=wbc.standing_reference(solo12))


def test_reference_for_another_robot(solo12):
    from quadwbc import models

    ref = wbc.standing_reference(models.load("go1"))
    with pytest.raises(WBCConfigError, match=r"reference: made for robot 'go1', not 'solo12'"):
        wbc.WholeBodyController(solo12, WBCConfig(), reference=ref)


def test_missing_reference(solo12):
    with pytest.raises(WBCConfigError, match=r"reference: a trajopt.Reference is required"):
        wbc.WholeBodyController(solo12, WBCConfig())


def test_readings_without_ground_truth(standing_controller, solo12):
    r = dataclasses.replace(readings_for(solo12.q_nominal, np.zeros(solo12.nv)),
                            ground_truth=None)
    with pytest.raises(MissingGroundTruth, match=r"ground_truth is None; the controller needs "
                       r"the true state"):
        standing_controller(0.0, r)


def test_contacts_must_be_a_contact_source(solo12):
    with pytest.raises(WBCConfigError, match=r"contacts: a dict is not a trajopt.ContactSource"):
        wbc.WholeBodyController(solo12, reference=wbc.standing_reference(solo12), contacts={})


class _DivergingEstimator:
    """A user's estimator that loses track: a non-finite base position."""

    def reset(self):
        pass

    def update(self, readings, planned_stance, tau_joints):
        q = readings.ground_truth.q.copy()
        q[0] = np.nan
        return dataclasses.replace(readings.ground_truth, q=q)


def test_a_non_finite_estimate_stops_with_the_estimator_named(solo12):
    ref = wbc.standing_reference(solo12)
    with pytest.raises(NonFiniteEstimate, match=r"wbc: _DivergingEstimator estimate at "
                       r"t = 0.0000 s is not finite \(q\[0\] = nan\)"):
        wbc.WholeBodyController(solo12, reference=ref, estimator=_DivergingEstimator())
