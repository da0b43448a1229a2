"""'put the olive oil back': where the robot picked the thing up (the session remembers it).

It was refused in every world ("'put ... back' needs where"): the session knew where the thing had
been and did not use it. Sweep over the worlds and their movable things (seeded choice), with the
ways people say it, each checked against where the thing lay before the pick.
"""

import random

import pytest

from executive.language import parse
from tests.teaching_helpers import teaching

SAID = ["put it back", "put the {x} back", "Put the {x} back where it was.", "put it back where you found it",
        "put the {x} back in its place", "put it back please"]


def _movable_on_a_fixture(world, rng, n):
    names = [o for o in sorted(world.objects) if world.support(o) in world.fixtures and not world.on_top_of(o)]
    return rng.sample(names, min(n, len(names)))


@pytest.mark.parametrize("scenario", ["risotto", "table_setting", "box_sorting", "hanoi"])
def test_put_it_back_puts_it_where_it_was_picked_up(scenario):
    rng = random.Random(scenario)
    with teaching(scenario) as (s, world):
        moves = "move to" in world.scenario.verbs
        tried = placed = 0
        for x in _movable_on_a_fixture(world, rng, 3):
            home = world.support(x)
            if moves:
                assert s.command(f"move to {x}").status == "success", x
            picked = s.command(f"pick up {x}")
            if picked.status != "success":  # e.g. a disk under another: not what this test is about
                continue
            if moves:
                assert s.command(f"move to {home}").status == "success"
            said = rng.choice(SAID).format(x=x)
            result = s.command(said)
            # read as the explicit instruction, so it does what that does (a counter may be out of the arm's
            # reach from where 'move to counter' stops: then both are refused for that reason)
            assert result.text == f"put {x} {world.fixtures[home].spec.accepts[0]} {home}", (said, result.text)
            if result.status == "success":
                assert world.support(x) == home and world.holder_of(x) is None
                placed += 1
            else:
                assert result.status == "refused" and "reach" in result.reason, (said, result.reason)
                assert s.command("undo").status == "undone"  # the pick taken back: it lies where it was
            tried += 1
        assert tried >= 1 and placed >= 1, (tried, placed)


def test_back_before_any_pick_says_it_does_not_know_where(hanoi):
    with teaching(hanoi.name) as (s, world):
        result = s.command("put the blue disk back")
        assert result.status == "refused" and "does not know where it was" in result.reason, result.reason
    with pytest.raises(Exception, match="needs where"):
        parse("put the blue disk back", hanoi.lexicon())  # no session: the place must be said
