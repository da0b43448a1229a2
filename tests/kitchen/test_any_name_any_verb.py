"""Every verb of a kitchen world said of every name of it, in the real PyBullet world, holding the knife and
the spoon at the cutting board with the mushrooms on it: each is carried out or refused with a reason, never
an internal error (found teaching the risotto live: "go to the board", "chop them" — "them" the board named
last — answered "internal error while handling the instruction: KeyError: 'cutting board'": the
preconditions after the failing one read a fixture as an object). A refused chop at the board names what
lies on it."""

from __future__ import annotations

import pytest

from executive.hw.world import World
from executive.scenario import load_scenario

from kitchen_helpers import run_script

pytestmark = pytest.mark.slow

SETUP = ["move to mushrooms", "pick up mushrooms", "move to cutting board", "put mushrooms on cutting board",
         "move to knife", "pick up knife", "move to spoon", "pick up spoon", "move to cutting board"]


@pytest.mark.parametrize("world_name", ["risotto", "table_setting"])
def test_every_verb_said_of_every_name_is_done_or_refused_with_a_reason(world_name):
    scenario = load_scenario(world_name)
    setup = SETUP if world_name == "risotto" else ["move to counter", "pick up plate 4"]
    with World(scenario) as world:
        session, results = run_script(world, setup, world_name)
        assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results]
        snap = world.snapshot()
        names = scenario.object_names + scenario.fixture_names
        verbs = [v for v in ("chop", "stir", "turn on", "turn off", "open", "close") if v in scenario.verbs]
        for verb in verbs:
            for name in names:
                result = session.command(f"{verb} {name}")
                assert result.status in ("success", "refused", "failed"), (verb, name, result.status)
                assert "internal error" not in (result.reason or ""), (verb, name, result.reason)
                if result.status != "refused":
                    session.undo()
                world.restore(snap)
        if world_name == "risotto":
            for said in ("chop them", "chop it", "chop the board", "chop the knife"):
                session.it, session.it_object = "cutting board", "knife"
                result = session.command(said)
                assert result.status == "refused" and "say 'chop mushrooms'" in result.reason, (said, result.reason)
            assert session.command("chop mushrooms").status == "success"
