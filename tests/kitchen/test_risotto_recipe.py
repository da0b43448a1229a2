"""Issue 5 acceptance 1: the recipe of Figure 6.10 judged from the world and the record, in order."""

import pytest

from executive.domains.kitchen import state as K
from executive.hw.perception import perceive
from executive.hw.world import World
from studies import risotto

from kitchen_helpers import run_script


def cook(scenario, name):
    world = World(scenario)
    session, results = run_script(world, risotto.SCRIPTS[name](), "risotto")
    return world, session, results


@pytest.mark.parametrize("name", risotto.ALLOWED)
def test_allowed_orders_reach_the_goal(risotto, name):
    world, session, results = cook(risotto, name)
    try:
        bad = [(r.text, r.reason) for r in results if r.status != "success"]
        assert bad == []
        assert 95 <= len(results) <= 120  # a whole demonstration, like the seed's 77 ± 28 instructions
        assert world.goal_unmet() == [] and session.summary()["goal_reached"] is True
        state = perceive(world)
        assert state["sauce pan chicken broth"] == "2 cup" and state["sauce pan rice"] == "2 cup"
        assert state["sauce pan white wine"] == "1 cup" and state["sauce pan parmesan cheese"] == "1/2 cup"
        assert state["sauce pan mushrooms"] == "2 cup" and state["bowl mushrooms"] == "none"
        assert state["stove"] == "off" and state["stirred since last addition"] is True
        assert state["mushrooms state"] == "cooked" and state["chives state"] == "chopped"
        assert world.sim_time > 600  # 5 min for the mushrooms, 2 min before the wine, and the work
    finally:
        world.close()


@pytest.mark.parametrize("name, needle", [
    ("wine before rice", "step 4: the white wine went in before the rice"),
    ("broth all at once", "step 5: chicken broth must go in 1/2 cup at a time, but 2 cup went in at once"),
    ("mushrooms left in pan", "step 2: the mushrooms were left in the sauce pan"),
])
def test_broken_orders_fail_and_say_which_requirement(risotto, name, needle):
    world, session, results = cook(risotto, name)
    try:
        assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results if r.reason]
        unmet = world.goal_unmet()
        assert any(u.startswith(needle) for u in unmet), unmet
        assert session.summary()["goal_reached"] is False
    finally:
        world.close()


def test_undo_restores_amounts_cooking_and_the_record(kitchen):
    script = risotto.warm_oil() + risotto.chop("mushrooms") + risotto.add_chopped("mushrooms")[:3]
    session, results = run_script(kitchen, script, "risotto")
    assert all(r.status == "success" for r in results)
    log_len = len(K.state(kitchen).log)
    before = perceive(kitchen)
    assert before["sauce pan mushrooms"] == "2 cup" and before["mushrooms state"] == "cooking"
    assert session.command("wait 5 min").status == "success"
    assert perceive(kitchen)["mushrooms state"] == "cooked"
    assert session.command("undo").status == "undone"
    assert perceive(kitchen) == before and len(K.state(kitchen).log) == log_len
    assert session.command("undo").status == "undone"  # the pour itself
    assert perceive(kitchen)["sauce pan mushrooms"] == "none"
    assert K.amount(kitchen, "mushrooms", "mushrooms") == 32


def test_cooking_needs_the_lit_stove(kitchen):
    script = risotto.chop("mushrooms") + ["pick up mushrooms", "move to sauce pan",
                                          "pour mushrooms into sauce pan all", "wait 10 min"]
    session, results = run_script(kitchen, script, "risotto")
    assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results if r.reason]
    state = perceive(kitchen)
    assert state["stove"] == "off" and state["mushrooms state"] == "chopped"
    assert session.command("turn on stove").status == "success"
    assert perceive(kitchen)["stove holds"].startswith("sauce pan") or "sauce pan" in perceive(kitchen)["stove holds"]
    assert session.command("wait 5 min").status == "success"
    assert perceive(kitchen)["mushrooms state"] == "cooked"
