"""Regression: `put knife down` crashed in the at-reference precondition (the reference is None)."""

from executive.hw.world import World
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession


def test_put_held_object_down_where_the_robot_stands():
    with World(load_scenario("risotto")) as world:
        s = TeachingSession(world, None, task="risotto", instructor="t", scenario="risotto")
        s.start()
        assert s.command("move to knife").status == "success"
        assert s.command("pick up knife").status == "success"
        result = s.command("put knife down")
        assert result.status == "success", result.reason
        assert world.holder_of("knife") is None and world.support("knife") not in ("floor",)
