import pytest

from executive.hw.world import World
from executive.scenario import load_scenario


@pytest.fixture(scope="session")
def hanoi():
    return load_scenario("hanoi")


@pytest.fixture(scope="session")
def box_sorting():
    return load_scenario("box_sorting")


@pytest.fixture
def hanoi_world(hanoi):
    with World(hanoi) as w:
        yield w
