"""Issue 5 acceptance 3: refused with the reason, the world unchanged, counted as a bad command."""

import copy

import numpy as np

from executive.domains.kitchen import state as K
from executive.hw.perception import perceive

from kitchen_helpers import run_script


def assert_refused_untouched(session, world, text, *needles):
    poses, state = world.poses(), perceive(world)
    arms = {a: world.robot.arm_q(a).copy() for a in world.robot.ARMS}
    base, held, time = world.robot.base(), dict(world.held), world.sim_time
    extra = copy.deepcopy(world.domain_states)
    bad = session.measures.bad
    result = session.command(text)
    assert result.status == "refused", (text, result)
    for needle in needles:
        assert needle in result.reason, result.reason
    after = world.poses()
    assert all(np.allclose(poses[n][0], after[n][0], atol=1e-9) for n in poses)
    assert perceive(world) == state and world.domain_states == extra and world.held == held
    assert all(np.allclose(world.robot.arm_q(a), q) for a, q in arms.items())
    assert world.robot.base() == base and world.sim_time == time
    assert session.measures.bad == bad + 1 and session.steps[-1].result == "refused"
    return result


def ready(world, script, task="risotto"):
    session, results = run_script(world, script, task)
    assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results]
    return session


def test_pick_up_with_both_grippers_full(kitchen):
    s = ready(kitchen, ["move to olive oil", "pick up olive oil", "move to mushrooms", "pick up mushrooms",
                        "move to rice"])
    assert_refused_untouched(s, kitchen, "pick up rice", "no free gripper", "olive oil", "mushrooms")


def test_pour_from_a_container_not_held(kitchen):
    s = ready(kitchen, ["move to sauce pan"])
    assert_refused_untouched(s, kitchen, "pour olive oil into sauce pan 2 tbsp", "not holding olive oil",
                             "pick it up first")


def test_chop_without_the_knife(kitchen):
    s = ready(kitchen, ["move to mushrooms", "pick up mushrooms", "move to cutting board",
                        "put mushrooms on cutting board"])
    assert_refused_untouched(s, kitchen, "chop mushrooms", "chopping needs the knife", "pick up the knife")


def test_chop_needs_the_cutting_board(kitchen):
    s = ready(kitchen, ["move to knife", "pick up knife", "move to mushrooms"])
    assert_refused_untouched(s, kitchen, "chop mushrooms", "must be on the cutting board", "table")


def test_stir_with_no_spoon(kitchen):
    s = ready(kitchen, ["move to sauce pan"])
    assert_refused_untouched(s, kitchen, "stir sauce pan", "stirring needs the spoon", "both grippers are empty")


def test_pour_more_than_there_is(kitchen):
    s = ready(kitchen, ["move to olive oil", "pick up olive oil", "move to sauce pan"])
    assert_refused_untouched(s, kitchen, "pour olive oil into sauce pan 1 cup", "only 6 tbsp of olive oil")
    assert s.command("pour olive oil into sauce pan 2 tbsp").status == "success"
    assert s.command("put olive oil on stove").status == "success"
    assert s.command("pick up sauce pan").status == "success"
    assert s.command("move to bowl").status == "success"
    assert_refused_untouched(s, kitchen, "pour sauce pan into bowl 3 tbsp", "only 2 tbsp of olive oil in sauce pan")
    assert K.amount(kitchen, "sauce pan", "olive oil") == 2


def test_pour_two_gallons_lists_valid_amounts(kitchen):
    s = ready(kitchen, ["move to olive oil", "pick up olive oil", "move to sauce pan"])
    r = assert_refused_untouched(s, kitchen, "pour olive oil into sauce pan 2 gallons", "invalid amount '2 gallons'",
                                 "tbsp", "cup", "all")
    assert "1/2 cup" in r.reason


def test_turn_on_twice_and_things_without_a_switch(kitchen):
    s = ready(kitchen, ["move to sauce pan", "turn on stove"])
    assert_refused_untouched(s, kitchen, "turn on stove", "already on")
    assert_refused_untouched(s, kitchen, "turn on sauce pan", "cannot be turned on", "stove")


def test_put_left_of_an_object_not_on_a_surface(dining):
    s = ready(dining, ["move to plate 1", "pick up plate 1", "move to bowl 1", "pick up bowl 1",
                       "move to placemat 1"], task="table_setting")
    assert_refused_untouched(s, dining, "put bowl 1 left of plate 1", "plate 1 is not on a surface", "gripper")
    assert_refused_untouched(s, dining, "put bowl 1 left of placemat 1", "not left of it")


def test_the_named_gripper_is_used_or_refused(dining):
    s = ready(dining, ["move to cup 1", "pick up cup 1 with left gripper", "move to cup 2"], task="table_setting")
    assert dining.holder_of("cup 1") == "left" and perceive(dining)["left gripper"] == "cup 1"
    assert_refused_untouched(s, dining, "pick up cup 2 with left gripper", "the left gripper is not free", "cup 1")
    assert s.command("pick up cup 2").status == "success" and dining.holder_of("cup 2") == "right"
