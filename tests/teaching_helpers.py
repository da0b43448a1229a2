"""A teaching session on a fresh real world, for the tests that type instructions one at a time."""

from __future__ import annotations

import contextlib

from executive.hw.world import World
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession


@contextlib.contextmanager
def teaching(scenario: str):
    """(session, world): a started TeachingSession on a fresh PyBullet world of `scenario`, closed after."""
    with World(load_scenario(scenario)) as world:
        session = TeachingSession(world, None, task=scenario, instructor="t", scenario=scenario)
        session.start()
        yield session, world
