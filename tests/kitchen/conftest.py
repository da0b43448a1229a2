import pytest

from executive.hw.world import World
from executive.scenario import load_scenario


@pytest.fixture(scope="session")
def risotto():
    return load_scenario("risotto")


@pytest.fixture(scope="session")
def table_setting():
    return load_scenario("table_setting")


@pytest.fixture
def kitchen(risotto):
    with World(risotto) as w:
        yield w


@pytest.fixture
def dining(table_setting):
    with World(table_setting) as w:
        yield w
