"""Refusals a newcomer met in the real kitchens that told them the wrong thing (found replaying held-out
natural scripts): "stir the rice" after the rice went into the pan was refused with "the robot must be at
rice first" (the empty rice jar on the table), and "put the bowl in the plate" was refused saying plate 1
"is an object without a flat top" while listing plate 1 among the objects with one. Now the first names
the pan the food is in, the second says things go on the plate; following either refusal's advice works.
Real PyBullet worlds."""

from __future__ import annotations

import re

import pytest

from executive.hw.world import World
from executive.scenario import load_scenario

from kitchen_helpers import run_script

pytestmark = pytest.mark.slow

ADVICE = re.compile(r"say '([^']+)'")


@pytest.mark.parametrize("food, amount", [("rice", "2 cups"), ("olive oil", "2 tablespoons"),
                                          ("white wine", "a cup"), ("chicken broth", "half a cup")])
def test_stirring_a_food_that_is_in_the_pan_names_the_pan(food, amount):
    with World(load_scenario("risotto")) as world:
        script = [f"go to the {food}", f"pick up the {food}", "go to the pan", f"pour {amount} of {food} into the pan",
                  f"put the {food} down", "go to the spoon", "pick up the spoon", "go to the pan", f"stir the {food}"]
        session, results = run_script(world, script, "risotto")
        assert [r.status for r in results[:-1]] == ["success"] * (len(script) - 1), \
            [(r.text, r.reason) for r in results]
        refused = results[-1]
        assert refused.status == "refused" and "sauce pan" in refused.reason, refused.reason
        assert "must be at" not in refused.reason, refused.reason
        advice = ADVICE.search(refused.reason).group(1)
        assert advice == "stir sauce pan"
        assert session.command(advice).status == "success"


def test_stirring_a_jar_whose_food_is_still_in_it_says_what_to_stir():
    with World(load_scenario("risotto")) as world:
        session, results = run_script(world, ["go to the spoon", "pick up the spoon", "go to the rice",
                                              "stir the rice"], "risotto")
        assert results[-1].status == "refused"
        assert "sauce pan" in results[-1].reason and "not something to stir" in results[-1].reason


@pytest.mark.parametrize("relation", ["in", "into", "inside"])
def test_putting_a_thing_in_a_plate_says_it_goes_on_the_plate(relation):
    with World(load_scenario("table_setting")) as world:
        script = ["go to plate 1", "pick up plate 1", "pick up bowl 1", "go to placemat 1",
                  "put plate 1 on placemat 1", f"put the bowl {relation} the plate"]
        session, results = run_script(world, script, "table_setting")
        assert [r.status for r in results[:-1]] == ["success"] * 5, [(r.text, r.reason) for r in results]
        refused = results[-1]
        assert refused.status == "refused" and "without a flat top" not in refused.reason, refused.reason
        advice = ADVICE.search(refused.reason).group(1)
        assert advice == "put bowl 1 on plate 1"
        assert session.command(advice).status == "success"
        assert world.support("bowl 1") == "plate 1" or world.resting_on_top("plate 1") == ["bowl 1"]
