import pytest

from executive.hw.world import World
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession


@pytest.fixture(scope="session")
def risotto():
    return load_scenario("risotto")


@pytest.fixture(scope="session")
def table_setting():
    return load_scenario("table_setting")


def run_script(world, instructions, task):
    """Replay a script through the teaching session (what `executive demonstrate` does)."""
    session = TeachingSession(world, None, task=task, instructor="t", scenario=task)
    session.start()
    results = [session.command(text) for text in instructions]
    return session, results


@pytest.fixture
def kitchen(risotto):
    with World(risotto) as w:
        yield w


@pytest.fixture
def dining(table_setting):
    with World(table_setting) as w:
        yield w
