"""'pour the mushrooms from the pan into the bowl' pours the pan into the bowl.

It was refused ("unknown source 'mushrooms from the pan'"): a person says what is in the container
and where it comes from, and the robot pours the container it holds. When the 'from' words name no
thing of the world ("the oil from the bottle"), they are the container's own wrapping and the thing
named first is poured. Sweep over the risotto's containers, targets, amounts and word orders.
"""

import itertools

import pytest

from executive.language import parse
from executive.scenario import load_scenario

LEX = load_scenario("risotto").lexicon()
CONTAINERS = ("olive oil", "mushrooms", "shallots", "rice", "white wine", "chicken broth", "sauce pan", "bowl")
TARGETS = {"the pan": "sauce pan", "the bowl": "bowl", "the sauce pan": "sauce pan"}
AMOUNTS = {"": "all", "2 tbsp of ": "2 tbsp", "half a cup of ": "1/2 cup"}


@pytest.mark.parametrize("source", CONTAINERS)
def test_pour_what_is_in_a_container_from_it_pours_the_container(source):
    checked = 0
    for (said_to, target), (said_amount, amount), food, word in itertools.product(
            TARGETS.items(), AMOUNTS.items(), ("mushrooms", "oil", "stuff", "contents"), ("from", "out of")):
        if target == source:
            continue
        text = f"pour {said_amount}the {food} {word} the {source} into {said_to}"
        assert parse(text, LEX).text == f"pour {source} into {target} {amount}", text
        checked += 1
    assert checked >= 12


@pytest.mark.parametrize("wrapper", ["bottle", "jar", "container", "cup"])
def test_from_its_own_wrapping_pours_the_thing_named(wrapper):
    for source, said in (("olive oil", "oil"), ("chicken broth", "broth"), ("white wine", "white wine")):
        text = f"pour the {said} from the {wrapper} into the pan"
        assert parse(text, LEX).text == f"pour {source} into sauce pan all", text
