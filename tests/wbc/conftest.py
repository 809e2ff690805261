import pytest

from quadwbc import models, wbc


@pytest.fixture(scope="session")
def solo12():
    return models.load("solo12")


@pytest.fixture(scope="session")
def solo12_trot_reference(solo12):
    from quadwbc.trajopt.gait import GaitSchedule
    from quadwbc.trajopt.heuristic import generate

    return generate(solo12, GaitSchedule.named("trot", 1.5), speed=(0.3, 0.0, 0.0), dt=0.005)


@pytest.fixture
def standing_controller(solo12):
    ref = wbc.standing_reference(solo12)
    return wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref)
