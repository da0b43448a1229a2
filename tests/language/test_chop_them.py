"""'chop them' after 'put the mushrooms on the cutting board' chops the mushrooms.

It read 'chop cutting board' (the pronoun took the thing named last, the board) and was refused
for that; what is chopped is food, the movable thing named last. Sweep over the choppable things of
the kitchen worlds and the pronouns people use, then the whole sequence on the robot.
"""

import pytest

from executive.domains.kitchen.state import state
from executive.language import parse
from executive.scenario import load_scenario
from tests.teaching_helpers import teaching


@pytest.mark.parametrize("scenario", ["risotto"])
@pytest.mark.parametrize("pronoun", ["it", "them", "this one", "that one"])
def test_chop_a_pronoun_is_the_food_named_last_not_the_board(scenario, pronoun):
    world = load_scenario(scenario)
    lex = world.lexicon()
    foods = [o.name for o in world.objects if o.choppable]
    assert len(foods) >= 3  # mushrooms, shallots, chives
    boards = [f.name for f in world.fixtures] or ["table"]
    for food in foods:
        for board in boards:
            said = f"chop {pronoun}"
            assert parse(said, lex, it=board, it_object=food, it_fixture=board).text == f"chop {food}", (food, board)
    # with no movable thing named yet, the thing named last is still what the pronoun means
    assert parse("chop it", lex, it=boards[0], it_fixture=boards[0]).obj == boards[0]


def test_chop_them_at_the_board_chops_the_mushrooms():
    with teaching("risotto") as (s, world):
        for said in ("move to the knife", "grab the knife", "go to the mushrooms", "pick them up",
                     "go to the cutting board", "put them on the cutting board"):
            assert s.command(said).status == "success", said
        result = s.command("chop them")
        assert (result.status, result.text) == ("success", "chop mushrooms"), (result.text, result.reason)
        assert state(world).chopped.get("mushrooms") is True
