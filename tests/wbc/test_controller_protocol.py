"""Every controller speaks the run loop's protocols (models.controller) and names its
diagnostics; a trajopt.Reference is a (buffered) trajopt.ReferenceSource."""

import numpy as np
import pytest
from wbc_helpers import readings_for

from quadwbc import models, trajopt, wbc
from quadwbc.models.controller import Controller, DiagnosedController, RowDiagnosedController
from quadwbc.trajopt.gait import GaitSchedule


def _diagnostics_keys_match(c, t, readings):
    c.reset()
    c(t, readings)
    assert tuple(c.diagnostics()) == c.diagnostic_names


def test_whole_body_controller(solo12, solo12_trot_reference):
    c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=solo12_trot_reference)
    assert isinstance(c, RowDiagnosedController)
    assert c.diagnostic_names == wbc.DIAGNOSTIC_KEYS
    _diagnostics_keys_match(c, 0.0, readings_for(solo12.q_nominal, np.zeros(solo12.nv)))
    row = np.zeros(len(c.diagnostic_names))
    c.diagnostics_into(row)
    assert row.tolist() == list(c.diagnostics().values())


def test_rnea_pd_baseline(solo12, solo12_trot_reference):
    c = wbc.RneaPdController(solo12, solo12_trot_reference)
    assert isinstance(c, DiagnosedController)
    assert c.diagnostic_names == wbc.BASELINE_DIAGNOSTIC_KEYS
    _diagnostics_keys_match(c, 0.0, readings_for(solo12.q_nominal, np.zeros(solo12.nv)))


def test_servo_trot():
    robot = models.load("fivebar12")
    c = wbc.ServoTrotController(robot, GaitSchedule.named("trot", 1.5))
    assert isinstance(c, DiagnosedController) and isinstance(c, Controller)
    assert tuple(c.diagnostics()) == c.diagnostic_names  # before any tick as well
    _diagnostics_keys_match(c, 0.1, readings_for(robot.q_nominal, np.zeros(robot.nv)))


def test_reference_protocol(solo12, solo12_trot_reference):
    assert isinstance(solo12_trot_reference, trajopt.BufferedReferenceSource)

    class Bare:  # has t and contact, but no sample(t) / robot_name / period
        t, contact = solo12_trot_reference.t, solo12_trot_reference.contact

    assert not isinstance(Bare(), trajopt.ReferenceSource)
    for make in (lambda r: wbc.WholeBodyController(solo12, reference=r),
                 lambda r: wbc.RneaPdController(solo12, r)):
        with pytest.raises(wbc.WBCConfigError, match="trajopt.ReferenceSource"):
            make(Bare())
