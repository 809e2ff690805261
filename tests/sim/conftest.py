import pytest

from quadwbc import models


@pytest.fixture(scope="session")
def solo():
    return models.load("solo12")


@pytest.fixture(scope="session")
def go1():
    return models.load("go1")
