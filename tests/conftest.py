import numpy as np
import pytest
import weldcpp

ROBOTS = ["puma_like", "ur_like"]


@pytest.fixture(params=ROBOTS)
def robot_name(request):
    return request.param


@pytest.fixture
def robot(robot_name):
    return weldcpp.robots.load(robot_name)


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)
